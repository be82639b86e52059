gt_add_test_suite(gt_noise_tests
  prng_test.cpp
  seeding_test.cpp
  noise2d_test.cpp
  statistics_test.cpp
  spectrum_test.cpp
)
target_link_libraries(gt_noise_tests PRIVATE gt_noise)

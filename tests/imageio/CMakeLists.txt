gt_add_test_suite(gt_imageio_tests
  image_test.cpp
  image_files_test.cpp
  periodogram_test.cpp
  compare_test.cpp
  assemble_test.cpp
  statistical_compare_test.cpp
  spectral_synthesis_test.cpp
  content_hash_test.cpp
)
target_link_libraries(gt_imageio_tests PRIVATE gt_imageio)

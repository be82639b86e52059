gt_add_test_suite(gt_config_tests
  noise_json_test.cpp
  comparison_noise_json_test.cpp
)
target_link_libraries(gt_config_tests PRIVATE gt_config)

# Runs the gabortrace binary ($GABORTRACE_BIN), so it must be built first.
gt_add_test_suite(gt_app_tests
  noise_command_test.cpp
)
target_link_libraries(gt_app_tests PRIVATE gt_imageio gt_config gt_noise)
add_dependencies(gt_app_tests gabortrace)

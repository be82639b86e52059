# Runs the gabortrace binary ($GABORTRACE_BIN).
gt_add_test_suite(gt_app_tests NEEDS_APP
  noise_command_test.cpp
  study_command_test.cpp
  farm_command_test.cpp
  interrupt_test.cpp
)
target_link_libraries(gt_app_tests PRIVATE gt_imageio gt_config gt_noise)
target_link_libraries(gt_app_tests PRIVATE nlohmann_json::nlohmann_json)

# One GoogleTest executable per layer, beside the source layout.
function(gt_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GABORTRACE_BIN=$<TARGET_FILE:gabortrace>;GABORTRACE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(noise)
add_subdirectory(imageio)
add_subdirectory(config)
add_subdirectory(app)
add_subdirectory(texture)
add_subdirectory(geometry)
add_subdirectory(scene)

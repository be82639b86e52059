# One GoogleTest executable per layer, beside the source layout.
#   gt_add_test_suite(name [NEEDS_APP] sources...)
# Tests find the source tree (and, for suites that run the gabortrace binary, NEEDS_APP,
# the binary) through tests/test_env.h: paths baked in here, overridable by environment
# variables of the same names. Only NEEDS_APP suites wait for the app to build.
function(gt_add_test_suite name)
  cmake_parse_arguments(ARG "NEEDS_APP" "" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE GABORTRACE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
  if(ARG_NEEDS_APP)
    add_dependencies(${name} gabortrace)
    target_compile_definitions(${name} PRIVATE GABORTRACE_BIN_DEFAULT="$<TARGET_FILE:gabortrace>")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# scripts/build.sh --sanitize builds only the suites that read hostile input.
option(GABORTRACE_SANITIZE_SUBSET "Only the config, geometry, scene and imageio suites" OFF)
if(GABORTRACE_SANITIZE_SUBSET)
  foreach(dir config geometry scene imageio)
    add_subdirectory(${dir})
  endforeach()
  return()
endif()

add_subdirectory(noise)
add_subdirectory(texture)
add_subdirectory(config)
add_subdirectory(imageio)
add_subdirectory(geometry)
add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(farm)
add_subdirectory(python)

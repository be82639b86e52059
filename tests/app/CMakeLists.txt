# Runs the gabortrace binary ($GABORTRACE_BIN).
gt_add_test_suite(gt_app_tests NEEDS_APP
  noise_command_test.cpp
  comparison_noise_command_test.cpp
  study_command_test.cpp
  study_methods_test.cpp
  study_spectra_test.cpp
  study_textures_test.cpp
  farm_command_test.cpp
  interrupt_test.cpp
  point_files_render_test.cpp
  skinned_gltf_render_test.cpp
  oiio_module_test.cpp
)
target_link_libraries(gt_app_tests PRIVATE gt_imageio gt_config gt_noise TinyGLTF::TinyGLTF)
target_link_libraries(gt_app_tests PRIVATE nlohmann_json::nlohmann_json)
set_source_files_properties(oiio_module_test.cpp PROPERTIES COMPILE_DEFINITIONS GABORTRACE_TEST_VERSION="${PROJECT_VERSION}")

# The design tool's request handling and HTTP server, in process (no browser).
gt_add_test_suite(gt_design_tests
  design_api_test.cpp
  design_server_test.cpp
)
target_link_libraries(gt_design_tests PRIVATE gt_app)

# The design page in a real browser (headless chromium + selenium; pytest). Skipped (77)
# only when chromium is not installed.
# Debian's interpreter, where install-deps.sh puts selenium, pytest, numpy and
# OpenImageIO's module (a python3 earlier on PATH, e.g. pyenv's, would not have them).
find_program(GT_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME design_browser
  COMMAND ${GT_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_tests.py)
set_tests_properties(design_browser PROPERTIES
  ENVIRONMENT "GABORTRACE_BIN=$<TARGET_FILE:gabortrace>;GABORTRACE_BUILD_DIR=${CMAKE_BINARY_DIR}"
  SKIP_RETURN_CODE 77 TIMEOUT 240
  RUN_SERIAL TRUE)  # it measures the live update rate: no other suite on the cores meanwhile

# A mesh file's MTL materials through `gabortrace render` (own small binary: quick to build).
gt_add_test_suite(gt_mtl_render_tests NEEDS_APP
  mtl_render_test.cpp
)
target_link_libraries(gt_mtl_render_tests PRIVATE gt_imageio)

# The executable must not load OpenImageIO at start-up (imageio/oiio_module.h): only its
# small utility library, for SHA-1.
add_test(NAME app.no_openimageio_at_startup
  COMMAND sh -c "! ldd '$<TARGET_FILE:gabortrace>' | grep -E 'libOpenImageIO\\.so'")

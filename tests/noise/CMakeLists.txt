gt_add_test_suite(gt_noise_tests
  prng_test.cpp
  seeding_test.cpp
  noise2d_test.cpp
  statistics_test.cpp
  spectrum_test.cpp
  surface_noise_test.cpp
  solid_noise_test.cpp
  cached_evaluator_test.cpp
  impulse_cache_test.cpp
  perlin_noise_test.cpp
  sparse_convolution_noise_test.cpp
  wavelet_noise_test.cpp
  phasor_test.cpp
)
target_link_libraries(gt_noise_tests PRIVATE gt_noise)

# Periodograms need an FFT: OpenImageIO's, through the imageio layer (tests only; the
# noise library itself stays dependency-free).
gt_add_test_suite(gt_noise_periodogram_tests periodogram_test.cpp)
target_link_libraries(gt_noise_periodogram_tests PRIVATE gt_noise gt_imageio)

# Structural check of the vector loops (not a timing): no lane function left out of line.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME KernelLoops.LaneFunctionsInlined
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_loops_inlined.sh $<TARGET_OBJECTS:gt_noise>
           COMMAND_EXPAND_LISTS)
endif()

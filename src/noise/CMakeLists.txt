# The noise library: standard C++ only, no third-party headers.
add_library(gt_noise STATIC
  params.cpp
  gabor_noise2d.cpp
  spectrum.cpp
)
target_include_directories(gt_noise PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_features(gt_noise PUBLIC cxx_std_17)

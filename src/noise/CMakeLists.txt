# The noise library: standard C++ only, no third-party headers.
add_library(gt_noise STATIC
  params.cpp
  phasor.cpp
  intensity_filter.cpp
  gabor_noise2d.cpp
  spectrum.cpp
  filter.cpp
  surface_noise.cpp
  gabor_noise3d.cpp
  impulse_cache.cpp
  kernel_loops.cpp
  perlin_noise.cpp
  sparse_convolution_noise.cpp
  wavelet_noise.cpp
)
target_include_directories(gt_noise PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_features(gt_noise PUBLIC cxx_std_17)
# -fno-trapping-math lets GCC if-convert the branch-free selects in fast_math.h so the
# kernel loops vectorise; no result changes (we never rely on FP exceptions).
# -fno-math-errno: sqrt needs no errno branch, so it vectorises (we never read errno).
# -ffp-contract=off: no fused multiply-adds, so the AVX2/AVX-512 clones of
# kernel_loops.cpp, the SSE2 baseline and the scalar twin give the same bits.
target_compile_options(gt_noise PRIVATE -fno-trapping-math -fno-math-errno -ffp-contract=off)

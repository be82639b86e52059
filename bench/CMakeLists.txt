# Google Benchmark targets. Run them by hand (see the top of each file); CI only builds them.
add_executable(gt_noise_bench noise_bench.cpp)
target_link_libraries(gt_noise_bench PRIVATE gt_noise benchmark::benchmark TBB::tbb)
# The floors (Floor, BaselineExpCos) are the noise's loops without the noise: they need
# the flags gt_noise compiles those loops with (src/noise/CMakeLists.txt), or GCC cannot
# if-convert fast_math's selects and the floor runs scalar (measured: 4.7x too slow).
set(floor_flags -fno-trapping-math -fno-math-errno -ffp-contract=off)
add_executable(gt_render_bench render_bench.cpp)
target_link_libraries(gt_render_bench PRIVATE gt_render gt_scene benchmark::benchmark)
add_executable(gt_surface_noise_bench surface_noise_bench.cpp)
target_link_libraries(gt_surface_noise_bench PRIVATE gt_texture benchmark::benchmark TBB::tbb)
target_compile_options(gt_noise_bench PRIVATE ${floor_flags})
target_compile_options(gt_surface_noise_bench PRIVATE ${floor_flags})
add_executable(gt_refit_bench refit_bench.cpp)
target_link_libraries(gt_refit_bench PRIVATE gt_render gt_scene benchmark::benchmark)
add_executable(gt_implicit_bench implicit_bench.cpp)
target_link_libraries(gt_implicit_bench PRIVATE gt_render gt_scene gt_geometry benchmark::benchmark)

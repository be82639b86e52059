# Google Benchmark targets. Run them by hand (see the top of each file); CI only builds them.
add_executable(gt_noise_bench noise_bench.cpp)
target_link_libraries(gt_noise_bench PRIVATE gt_noise benchmark::benchmark TBB::tbb)
add_executable(gt_render_bench render_bench.cpp)
target_link_libraries(gt_render_bench PRIVATE gt_render gt_scene benchmark::benchmark)
add_executable(gt_surface_noise_bench surface_noise_bench.cpp)
target_link_libraries(gt_surface_noise_bench PRIVATE gt_texture benchmark::benchmark TBB::tbb)

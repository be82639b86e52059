# libFuzzer targets (docs/RELIABILITY.md), built only by scripts/fuzz.sh: Clang with
# -fsanitize=fuzzer-no-link,address,undefined on everything (set by the script) and
# -fsanitize=fuzzer on these executables, which supplies main().
foreach(target scene_json noise_spec gltf mesh point_cloud)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endforeach()
target_link_libraries(fuzz_scene_json PRIVATE gt_scene)
target_link_libraries(fuzz_noise_spec PRIVATE gt_config gt_noise)
target_link_libraries(fuzz_gltf PRIVATE gt_scene)
target_link_libraries(fuzz_mesh PRIVATE gt_geometry)
target_link_libraries(fuzz_point_cloud PRIVATE gt_geometry)

gt_add_test_suite(gt_render_tests NEEDS_APP
  furnace_test.cpp
  area_light_test.cpp
  differentials_test.cpp
  determinism_test.cpp
  sampling_test.cpp
  regression_test.cpp
  environment_test.cpp
  robustness_test.cpp
  render_command_test.cpp
  surface_hit_test.cpp
  shading_normal_test.cpp
  gltf_materials_test.cpp
  filtered_textures_test.cpp
  procedural_test.cpp
  implicit_render_test.cpp
  points_render_test.cpp
  animation_render_test.cpp
  part_metadata_test.cpp
)
target_link_libraries(gt_render_tests PRIVATE gt_render gt_geometry)

gt_add_test_suite(gt_scene_tests
  json_scene_test.cpp
  gltf_loader_test.cpp
  gltf_extensions_test.cpp
  mesh_file_points_test.cpp
  animation_test.cpp
  gltf_skin_test.cpp
  mesh_mtl_test.cpp
)
target_link_libraries(gt_scene_tests PRIVATE gt_scene TinyGLTF::TinyGLTF draco::draco OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
target_compile_definitions(gt_scene_tests PRIVATE GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

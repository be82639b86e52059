# Scenes: the JSON scene format, glTF files, the built-in default scene.
add_library(gt_scene STATIC
  texture_image.cpp
  gltf_loader.cpp
  gltf_draco.cpp
  json_scene.cpp
  json_implicit.cpp
  json_points.cpp
  json_animation.cpp
  animation.cpp
  scene_loader.cpp
  mesh_materials.cpp
  default_scene.cpp
)
target_include_directories(gt_scene PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gt_scene
  PUBLIC gt_geometry gt_texture Imath::Imath
  PRIVATE gt_imageio  # image decoding through the OpenImageIO module
  PRIVATE gt_config
  PRIVATE nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF draco::draco)

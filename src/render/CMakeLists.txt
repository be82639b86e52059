# The renderer: Embree scene, cameras with ray differentials, materials, lights, the
# path tracer, the film and the tile scheduler. Consumes gt::scene::Scene.
add_library(gt_render STATIC
  camera.cpp
  surface_hit.cpp
  shading_normal.cpp
  embree_scene.cpp
  implicit_geometry.cpp
  point_geometry.cpp
  ggx.cpp
  bsdf.cpp
  lights.cpp
  distribution.cpp
  texture.cpp
  filtered_textures.cpp
  integrator.cpp
  film.cpp
  progress.cpp
  renderer.cpp
  part_metadata.cpp
  procedural_materials.cpp
)
# Recorded in every render's EXR (render/part_metadata.h).
set_source_files_properties(part_metadata.cpp PROPERTIES COMPILE_DEFINITIONS GABORTRACE_VERSION="${PROJECT_VERSION}")
target_include_directories(gt_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gt_render PUBLIC embree TBB::tbb Imath::Imath gt_scene gt_geometry gt_imageio gt_texture)

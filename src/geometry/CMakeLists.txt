# Triangle meshes: built-in shapes, validation, and mesh files through OpenMesh.
add_library(gt_geometry STATIC
  shapes.cpp
  mesh_validate.cpp
  mesh_prescan.cpp
  mesh_normalise.cpp
  mesh_loader.cpp
  mtl_file.cpp
  mesh_split.cpp
  crease_normals.cpp
  tangents.cpp
  implicit_surface.cpp
  implicit_tessellate.cpp
  point_cloud_ply.cpp point_cloud_estimate.cpp point_cloud_loader.cpp point_cloud_sample.cpp
  deformers.cpp
)
target_include_directories(gt_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gt_geometry PUBLIC Imath::Imath PRIVATE OpenMeshCore TBB::tbb nanoflann::nanoflann)

# Triangle meshes: built-in shapes, validation, and mesh files through OpenMesh.
add_library(gt_geometry STATIC
  shapes.cpp
  mesh_validate.cpp
  mesh_prescan.cpp
  mesh_loader.cpp
)
target_include_directories(gt_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gt_geometry PUBLIC Imath::Imath PRIVATE OpenMeshCore)

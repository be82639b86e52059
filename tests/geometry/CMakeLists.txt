gt_add_test_suite(gt_geometry_tests
  shapes_test.cpp
  implicit_surface_test.cpp
  mesh_loader_test.cpp
  crease_normals_test.cpp
  tangents_test.cpp
  mesh_robustness_test.cpp
  mesh_variants_test.cpp
  point_cloud_test.cpp
  mtl_file_test.cpp
)
target_link_libraries(gt_geometry_tests PRIVATE gt_geometry nanoflann::nanoflann)

gt_add_test_suite(gt_texture_tests
  colormap_test.cpp
)
target_link_libraries(gt_texture_tests PRIVATE gt_texture)

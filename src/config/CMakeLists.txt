# JSON descriptions (nlohmann-json): noise specs and procedural texture slots.
add_library(gt_config STATIC
  noise_json.cpp
  comparison_noise_json.cpp
  texture_json.cpp
)
target_include_directories(gt_config PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gt_config PUBLIC gt_noise gt_texture nlohmann_json::nlohmann_json)

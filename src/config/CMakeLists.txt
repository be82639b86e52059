# JSON descriptions (nlohmann-json): noise specs now, scenes embed them later.
add_library(gt_config STATIC
  noise_json.cpp
)
target_include_directories(gt_config PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gt_config PUBLIC gt_noise nlohmann_json::nlohmann_json)

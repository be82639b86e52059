# Procedural-texture building blocks: colour maps and their prefiltered lookup.
# Standard C++ only (on top of the noise library), so any layer can use it.
add_library(gt_texture STATIC
  colormap.cpp
  noise_texture.cpp
  procedural_texture.cpp
)
target_link_libraries(gt_texture PUBLIC gt_noise)
target_include_directories(gt_texture PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_features(gt_texture PUBLIC cxx_std_17)

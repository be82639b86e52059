# Procedural-texture building blocks: colour maps and their prefiltered lookup.
# Standard C++ only, like the noise library, so any layer can use it.
add_library(gt_texture STATIC
  colormap.cpp
)
target_include_directories(gt_texture PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_features(gt_texture PUBLIC cxx_std_17)

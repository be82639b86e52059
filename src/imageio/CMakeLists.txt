# Image files and image analysis through OpenImageIO.
add_library(gt_imageio STATIC
  atomic_file.cpp
  image.cpp
  imagebuf_convert.cpp
  periodogram.cpp
  compare.cpp
  montage.cpp
  content_hash.cpp
  assemble.cpp
  statistical_compare.cpp
  spectral_synthesis.cpp
)
target_include_directories(gt_imageio PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gt_imageio PUBLIC OpenImageIO::OpenImageIO)

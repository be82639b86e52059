# Layers, bottom up. Each is a library named after its folder; the app links them.
#   noise    - dependency-free Gabor noise (std C++ only)
#   config   - JSON descriptions (nlohmann-json) of noises, later scenes
#   imageio  - image files (atomic writes; EXR/PNG via OpenEXR/libpng, the rest through
#              the OpenImageIO module gabortrace_oiio.so), FFT periodograms
add_subdirectory(noise)
add_subdirectory(config)
add_subdirectory(imageio)
add_subdirectory(app)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(texture)
add_subdirectory(python)  # the Python module for studies (pybind11)

# The OpenImageIO module (imageio/oiio_module.h): each layer's OpenImageIO code, loaded by
# dlopen on first use, beside the executable. Self-contained (--no-undefined): it links
# none of the layers' libraries, only their headers' plain types.
add_library(gabortrace_oiio MODULE
  imageio/oiio_imageio.cpp
  imageio/imagebuf_convert.cpp
  scene/texture_decode_oiio.cpp
  render/filtered_textures_oiio.cpp
)
set_target_properties(gabortrace_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/src/app)
target_include_directories(gabortrace_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gabortrace_oiio PRIVATE OpenImageIO::OpenImageIO Imath::Imath)
if(NOT GABORTRACE_BUILD_FUZZERS)  # sanitizer runtimes are the executable's, not the module's
  target_link_options(gabortrace_oiio PRIVATE -Wl,--no-undefined)
endif()

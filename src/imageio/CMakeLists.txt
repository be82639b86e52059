# Image files and image analysis. EXR and PNG writes go through OpenEXR's core library
# (with libdeflate for its ZIP chunks) and libpng; the
# rest of OpenImageIO is in the module gabortrace_oiio.so, loaded on first use
# (oiio_module.h), so that a process not needing it does not pay for its ~250 libraries.
add_library(gt_imageio STATIC
  atomic_file.cpp
  image.cpp
  exr_file.cpp
  png_file.cpp
  oiio_module.cpp
  periodogram.cpp
  compare.cpp
  montage.cpp
  content_hash.cpp
  assemble.cpp
  statistical_compare.cpp
  spectral_synthesis.cpp
)
target_include_directories(gt_imageio PUBLIC ${PROJECT_SOURCE_DIR}/src)
# content_hash.cpp: SHA-1 from OpenSSL's libcrypto, which the design server's cpp-httplib
# loads anyway (OpenImageIO_Util's SHA-1 cost every process ~14 ms of static start-up).
target_link_libraries(gt_imageio PUBLIC OpenEXR::OpenEXRCore Imath::Imath PkgConfig::LIBDEFLATE TBB::tbb PNG::PNG OpenSSL::Crypto ${CMAKE_DL_LIBS})
# The build tree's module, the last place oiio_module.cpp looks (tests, the Python module).
target_compile_definitions(gt_imageio PRIVATE GT_OIIO_MODULE_BUILD_PATH="$<TARGET_FILE:gabortrace_oiio>")
add_dependencies(gt_imageio gabortrace_oiio)

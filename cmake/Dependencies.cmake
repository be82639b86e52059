# Finds every third-party package once and mends the known quirks of Debian 12's
# CMake configs, so the layers below can link plain targets.

find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenImageIO REQUIRED)     # only in the module gabortrace_oiio.so (imageio/oiio_module.h)
find_package(OpenEXR 3 REQUIRED)       # target OpenEXR::OpenEXRCore: render outputs, without OpenImageIO
find_package(PNG REQUIRED)             # target PNG::PNG (libpng): PNG previews, without OpenImageIO
find_package(OpenSSL 3 REQUIRED)       # target OpenSSL::Crypto: SHA-1 of a scene's files (imageio/content_hash.cpp)
find_package(TBB REQUIRED)
find_package(embree 3.13 REQUIRED)      # target `embree` (no namespace)
find_package(OpenMesh REQUIRED)         # target `OpenMeshCore` (no namespace)
find_package(nanoflann REQUIRED)       # target nanoflann::nanoflann (header-only kd-tree)
find_package(TinyGLTF REQUIRED)         # target TinyGLTF::TinyGLTF (shared lib, no IMPLEMENTATION)
find_package(draco 1.5 REQUIRED)        # target draco::draco (shared): glTF KHR_draco_mesh_compression

# Debian's OpenImageIO targets list /usr/include/opencv4, which does not exist
# unless OpenCV's headers are installed; CMake refuses missing include dirs.
foreach(_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_oiio_target})
    get_target_property(_dirs ${_oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(_dirs)
      list(FILTER _dirs EXCLUDE REGEX "opencv4")
      set_target_properties(${_oiio_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_dirs}")
    endif()
  endif()
endforeach()

if(GABORTRACE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(GABORTRACE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# cpp-httplib (the design tool's local web server). Debian 12 ships it as a compiled
# library with a pkg-config file only (no CMake config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
# libdeflate: the EXR writer's ZIP chunks (imageio/exr_file.cpp), twice zlib's speed.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate>=1.14)

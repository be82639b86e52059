// gabortrace's OpenImageIO code is a module (gabortrace_oiio.so) loaded on first use.
// Linking OpenImageIO costs every process 0.25-0.5 s of dynamic-loader symbol lookups
// (it brings ~250 libraries), yet a render only writes an EXR and a PNG, which go through
// OpenEXR and libpng directly (exr_file.h, png_file.h). Image textures, other formats,
// comparisons, FFTs and montages load the module. Each layer declares the table of its
// own OpenImageIO functions; the module exports one extern "C" function per table.
#pragma once
#include <string>
#include <vector>

#include "imageio/compare.h"
#include "imageio/image.h"
#include "imageio/montage.h"

// What the module's entry points are declared with (visible; the rest of the module is not).
#define GT_OIIO_MODULE_ENTRY extern "C" __attribute__((visibility("default")))

namespace gt::io {

// Bumped whenever a table changes, so a module from another build is refused by name.
inline constexpr int kOiioModuleAbi = 2;

// The module's entry point `name`, loading the module on the first call. Throws IoError
// naming every path tried and `purpose` ("to read 'x.jpg'") if it cannot be loaded.
// Where it looks: $GABORTRACE_OIIO_MODULE alone if set; else beside the running
// executable, beside the shared object holding this code (the Python module), then in the
// build tree.
void* oiioModuleSymbol(const char* name, const std::string& purpose);

// A layer's table: `entry` is an extern "C" function returning a pointer to it.
template <class Table>
const Table& oiioModuleTable(const char* entry, const std::string& purpose) {
  using Get = const Table* (*)();
  return *reinterpret_cast<Get>(oiioModuleSymbol(entry, purpose))();
}

// The imageio layer's table: what image.cpp, compare.cpp, montage.cpp, periodogram.cpp
// and spectral_synthesis.cpp do through OpenImageIO (oiio_imageio.cpp).
struct OiioImageio {
  // Any format OpenImageIO writes, by extension; "" if it has one, else why not.
  std::string (*probeWrite)(const std::string& path);
  // Writes `image` (already checked) to `temp`; messages name `path`.
  void (*writeImage)(const std::string& temp, const std::string& path, const Image& image, bool half);
  Image (*readImage)(const std::string& path);
  ImageSize (*readImageSize)(const std::string& path);
  ImageDifference (*compare)(const Image& a, const Image& b);
  Image (*montage)(const std::vector<MontageTile>& tiles, int columns);
  // Unitary DFT of channel 0 (channels re, im; DC at (0, 0)); its inverse's real part.
  Image (*fft)(const Image& real);
  Image (*ifft)(const Image& complex);
};
inline const OiioImageio& oiioImageio(const std::string& purpose) {
  return oiioModuleTable<OiioImageio>("gabortrace_oiio_imageio", purpose);
}

}  // namespace gt::io

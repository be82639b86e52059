#include "imageio/png_file.h"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <memory>

#include "imageio/quantise8.h"

namespace gt::io {
namespace {

// libpng reports errors by longjmp; the message is kept here before the jump. No C++
// object with a destructor lives between setjmp and a libpng call.
struct PngState {
  char message[256] = "libpng error";
};

void onError(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "%s", message);
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

// What OpenImageIO's PNG writer did to colour under an alpha channel (for 8-bit data
// without a gamma): c * 255 / a in integers, truncated, at most 255; a = 0 leaves it.
void unassociate(std::vector<uint8_t>& bytes, int channels, int alpha) {
  for (std::size_t p = 0; p + std::size_t(channels) <= bytes.size(); p += std::size_t(channels)) {
    const unsigned a = bytes[p + std::size_t(alpha)];
    if (a == 0) continue;
    for (int c = 0; c < channels; ++c)
      if (c != alpha) bytes[p + std::size_t(c)] = uint8_t(std::min(255u, bytes[p + std::size_t(c)] * 255u / a));
  }
}

bool writeRows(FILE* f, const Image& image, const std::vector<uint8_t>& bytes, PngState& state) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, onError, onWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  static const int kColourType[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                    PNG_COLOR_TYPE_RGB_ALPHA};
  png_init_io(png, f);
  // zlib level 3, not its default 6: on rendered previews (320x240, adaptive row filters)
  // 2.5x faster for files no larger (115.6 against 116.1 KB; docs/PERFORMANCE.md).
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, kColourType[image.channels - 1],
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = std::size_t(image.width) * std::size_t(image.channels);
  for (int y = 0; y < image.height; ++y) png_write_row(png, bytes.data() + std::size_t(y) * stride);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void writePng(const std::string& temp, const std::string& path, const Image& image) {
  std::vector<uint8_t> bytes = quantise8(image.pixels);
  int alpha = -1;  // the last channel named "A", as OpenImageIO took it
  for (int c = 0; c < image.channels; ++c)
    if (image.channelNames[std::size_t(c)] == "A") alpha = c;
  if (alpha >= 0) unassociate(bytes, image.channels, alpha);
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(temp.c_str(), "wb"), std::fclose);
  if (!f) throw IoError("cannot write '" + path + "': cannot create the file");
  PngState state;
  if (!writeRows(f.get(), image, bytes, state)) throw IoError("cannot write '" + path + "': " + state.message);
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) throw IoError("cannot write '" + path + "': write error");
  if (std::fclose(f.release()) != 0) throw IoError("cannot write '" + path + "': write error");
}

}  // namespace gt::io

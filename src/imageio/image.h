// Float images and their files: EXR and PNG written through OpenEXR and libpng, other
// formats and every read through OpenImageIO's module (oiio_module.h). Writes are atomic: the image goes
// to a temporary file beside the target and is renamed over it only when complete, so a
// failure never leaves a half-written output.
#pragma once
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gt::io {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> channelNames;  // e.g. {"R","G","B"} or {"Y"}; layers as "albedo.R"
  std::vector<float> pixels;              // row-major, interleaved, top row first
  // Where the pixels sit in a larger image: an EXR data window [originX, originX+width) x
  // [originY, originY+height) inside a fullWidth x fullHeight display window (a render
  // part, pbrt's crop). fullWidth == 0: the image is whole.
  int originX = 0, originY = 0, fullWidth = 0, fullHeight = 0;
  // String metadata in the EXR header (name, value); ignored by 8-bit formats. Reading
  // keeps the "gabortrace:*" ones only, not what OIIO or other tools add (DateTime, ...).
  std::vector<std::pair<std::string, std::string>> attributes;

  Image() = default;
  Image(int w, int h, std::vector<std::string> names)
      : width(w), height(h), channels(int(names.size())), channelNames(std::move(names)),
        pixels(std::size_t(w) * std::size_t(h) * std::size_t(channels), 0.0f) {}
  float& at(int x, int y, int c) { return pixels[(std::size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return pixels[(std::size_t(y) * width + x) * channels + c]; }
  bool isPart() const { return fullWidth > 0; }
  // The attribute's value, or "" when absent.
  std::string attribute(const std::string& name) const {
    for (const auto& a : attributes)
      if (a.first == name) return a.second;
    return {};
  }
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Format from the extension. EXR keeps 32-bit float channels and names, the data and
// display windows and the string attributes; 8-bit formats (PNG, JPEG, TGA) take values
// in [0,1] (clamped, quantised, no transfer curve applied) and write the pixels alone.
// `half`: EXR channels stored as 16-bit floats (for data needing ~3 digits, such as a
// variance image); ignored by 8-bit formats.
void writeImage(const std::string& path, const Image& image, bool half = false);

// `image` with its channels in the order `names` (matched by name: an EXR read back has
// them in the file's order); window and attributes kept. Throws IoError if one is missing.
Image withChannels(const Image& image, const std::vector<std::string>& names);
Image readImage(const std::string& path);

// An image file's size from its header alone, to check memory before reading it.
struct ImageSize {
  int width = 0, height = 0, channels = 0;
  int fullWidth = 0, fullHeight = 0;  // the display window (= width, height if whole)
};
ImageSize readImageSize(const std::string& path);

}  // namespace gt::io

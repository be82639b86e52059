// Float images and their files, through OpenImageIO. Writes are atomic: the image goes
// to a temporary file beside the target and is renamed over it only when complete, so a
// failure never leaves a half-written output.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace gt::io {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> channelNames;  // e.g. {"R","G","B"} or {"Y"}; layers as "albedo.R"
  std::vector<float> pixels;              // row-major, interleaved, top row first

  Image() = default;
  Image(int w, int h, std::vector<std::string> names)
      : width(w), height(h), channels(int(names.size())), channelNames(std::move(names)),
        pixels(std::size_t(w) * std::size_t(h) * std::size_t(channels), 0.0f) {}
  float& at(int x, int y, int c) { return pixels[(std::size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return pixels[(std::size_t(y) * width + x) * channels + c]; }
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Format from the extension. EXR keeps 32-bit float channels and names; 8-bit formats
// (PNG, JPEG, TGA) take values in [0,1] (clamped, quantised, no transfer curve applied).
void writeImage(const std::string& path, const Image& image);
Image readImage(const std::string& path);

}  // namespace gt::io

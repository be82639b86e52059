#include "scene/texture_image.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "scene/scene_error.h"

namespace gt::scene {

float srgbToLinear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

namespace {

// Guards against absurd dimensions before allocating (a corrupt header must give an
// error, not an out-of-memory crash): 16k x 16k is far beyond any scene asset here.
void checkSize(const std::string& name, long long width, long long height, int channels) {
  if (width <= 0 || height <= 0 || channels <= 0 || channels > 4 || width * height > (1ll << 28))
    throw SceneError(name + ": unsupported image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " with " + std::to_string(channels) + " channels");
}

Texture toRgb(const std::string& name, int width, int height, int channels, const float* src, bool srgb) {
  Texture t;
  t.name = name;
  t.width = width;
  t.height = height;
  t.channels = 3;
  t.pixels.resize(size_t(width) * height * 3);
  for (size_t i = 0; i < size_t(width) * height; ++i) {
    const float* p = src + i * channels;
    for (int c = 0; c < 3; ++c) {
      float v = channels >= 3 ? p[c] : p[0];  // grey (+alpha) replicates the first channel
      if (!std::isfinite(v)) v = 0.0f;         // a NaN texel must not reach the film
      t.pixels[i * 3 + c] = srgb ? srgbToLinear(v) : v;
    }
  }
  return t;
}

}  // namespace

Texture loadTextureFile(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string err = OIIO::geterror();
    throw SceneError(path + ": cannot read image" + (err.empty() ? "" : " (" + err + ")"));
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = std::min(spec.nchannels, 4);
  checkSize(path, spec.width, spec.height, channels);
  std::vector<float> data(size_t(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data())) {
    std::string err = in->geterror();
    throw SceneError(path + ": cannot read image pixels" + (err.empty() ? "" : " (" + err + ")"));
  }
  in->close();
  const bool integer = spec.format.basetype == OIIO::TypeDesc::UINT8 || spec.format.basetype == OIIO::TypeDesc::UINT16;
  const std::string space = spec.get_string_attribute("oiio:ColorSpace");
  const bool srgb = integer && space != "Linear" && space != "linear";
  return toRgb(path, spec.width, spec.height, channels, data.data(), srgb);
}

Texture textureFromPixels(const std::string& name, int width, int height, int channels, int bits,
                          const unsigned char* data, std::size_t size, bool srgb) {
  checkSize(name, width, height, channels);
  if (bits != 8 && bits != 16) throw SceneError(name + ": unsupported image bit depth " + std::to_string(bits));
  const size_t count = size_t(width) * height * channels;
  if (size < count * (bits / 8))
    throw SceneError(name + ": image data holds " + std::to_string(size) + " bytes, expected " +
                     std::to_string(count * (bits / 8)));
  std::vector<float> values(count);
  for (size_t i = 0; i < count; ++i) {
    if (bits == 8) {
      values[i] = float(data[i]) / 255.0f;
    } else {
      uint16_t v;
      std::memcpy(&v, data + 2 * i, 2);
      values[i] = float(v) / 65535.0f;
    }
  }
  return toRgb(name, width, height, channels, values.data(), srgb);
}

}  // namespace gt::scene

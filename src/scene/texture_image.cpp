#include "scene/texture_image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "geometry/srgb.h"
#include "scene/scene_error.h"

namespace gt::scene {

float srgbToLinear(float v) { return geom::srgbToLinear(v); }

namespace {

// Guards against absurd dimensions before allocating (a corrupt header must give an
// error, not an out-of-memory crash): 16k x 16k is far beyond any scene asset here.
void checkSize(const std::string& name, long long width, long long height, int channels) {
  if (width <= 0 || height <= 0 || channels <= 0 || channels > 4 || width * height > kMaxTexelsPerImage)
    throw SceneError(name + ": unsupported image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " with " + std::to_string(channels) + " channels");
}

// RGB, plus alpha when the source has one (grey+alpha or RGBA); alpha is never
// sRGB-decoded.
Texture toRgb(const std::string& name, int width, int height, int channels, const float* src, bool srgb) {
  Texture t;
  t.name = name;
  t.width = width;
  t.height = height;
  const bool alpha = channels == 2 || channels == 4;
  t.channels = alpha ? 4 : 3;
  t.pixels.resize(size_t(width) * height * t.channels);
  for (size_t i = 0; i < size_t(width) * height; ++i) {
    const float* p = src + i * channels;
    float* q = &t.pixels[i * t.channels];
    for (int c = 0; c < 3; ++c) {
      float v = channels >= 3 ? p[c] : p[0];  // grey (+alpha) replicates the first channel
      if (!std::isfinite(v)) v = 0.0f;         // a NaN texel must not reach the film
      q[c] = srgb ? srgbToLinear(v) : v;
    }
    if (alpha) q[3] = std::isfinite(p[channels - 1]) ? std::clamp(p[channels - 1], 0.0f, 1.0f) : 1.0f;
  }
  return t;
}

// Every chunk of a PNG must lie in its data, up to IEND. OIIO's PNG reader meets a short
// read with png_error, whose longjmp leaks the message string it was given (found by
// fuzzing, LeakSanitizer); with the chunks checked no read comes up short. `read(at,
// out, n)` copies n bytes at offset `at`, false if they are not there.
template <class Read>
void checkPngChunks(const std::string& name, Read&& read) {
  std::size_t at = 8;
  unsigned char head[8];
  for (;;) {
    if (!read(at, head, 8)) throw SceneError(name + ": truncated PNG (no IEND chunk)");
    const std::size_t length = (std::size_t(head[0]) << 24) | (std::size_t(head[1]) << 16) |
                               (std::size_t(head[2]) << 8) | std::size_t(head[3]);
    unsigned char crc[4];
    if (!read(at + 8 + length, crc, 4))
      throw SceneError(name + ": truncated PNG (a chunk of " + std::to_string(length) + " bytes runs past the end)");
    at += 12 + length;
    if (std::memcmp(head + 4, "IEND", 4) == 0) return;
  }
}

// PNG and glTF alpha is straight (unassociated); OIIO premultiplies colour by it
// unless asked not to, which would darken every translucent texel's colour.
const OIIO::ImageSpec& straightAlpha() {
  static const OIIO::ImageSpec config = [] {
    OIIO::ImageSpec c;
    c.attribute("oiio:UnassociatedAlpha", 1);
    return c;
  }();
  return config;
}

}  // namespace

Texture loadTextureFile(const std::string& path) {
  {
    std::ifstream file(path, std::ios::binary);
    unsigned char magic[8] = {};
    if (file.read(reinterpret_cast<char*>(magic), 8) && std::memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0)
      checkPngChunks(path, [&](std::size_t at, unsigned char* out, std::size_t n) {
        file.clear();
        file.seekg(std::streamoff(at));
        return bool(file.read(reinterpret_cast<char*>(out), std::streamsize(n)));
      });
  }
  auto in = OIIO::ImageInput::open(path, &straightAlpha());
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

DecodedImage decodeImageBytes(const std::string& name, const unsigned char* bytes, std::size_t size,
                              long long maxTexels) {
  // glTF 2.0 core images are PNG or JPEG (3.8.1); the magic number picks OIIO's reader,
  // whatever the mimeType says.
  const char* ext = nullptr;
  if (size >= 8 && std::memcmp(bytes, "\x89PNG\r\n\x1a\n", 8) == 0) ext = "image.png";
  else if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) ext = "image.jpg";
  if (!ext) throw SceneError(name + ": not a PNG or JPEG image");
  if (ext[6] == 'p') checkPngChunks(name, [&](std::size_t at, unsigned char* out, std::size_t n) {
    if (at > size || n > size - at) return false;
    std::memcpy(out, bytes + at, n);
    return true;
  });
  OIIO::Filesystem::IOMemReader reader(bytes, size);
  // With a configuration, OIIO takes the proxy from it ("oiio:ioproxy"), not from the
  // separate argument.
  OIIO::ImageSpec config = straightAlpha();
  OIIO::Filesystem::IOProxy* proxy = &reader;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto in = OIIO::ImageInput::open(ext, &config, &reader);
  if (!in) {
    std::string err = OIIO::geterror();
    throw SceneError(name + ": cannot decode image" + (err.empty() ? "" : " (" + err + ")"));
  }
  const OIIO::ImageSpec& spec = in->spec();
  DecodedImage out;
  out.channels = std::min(spec.nchannels, 4);
  checkSize(name, spec.width, spec.height, out.channels);
  const long long texels = (long long)spec.width * spec.height;
  if (texels > maxTexels)
    throw SceneError(name + ": image of " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                     " texels exceeds what is left of the texture budget (" + std::to_string(maxTexels) +
                     " texels)");
  out.width = spec.width;
  out.height = spec.height;
  out.bits = spec.format.basetype == OIIO::TypeDesc::UINT8 ? 8 : 16;
  // Against the encoded size: deflate expands at most 1032:1 and a flat JPEG about
  // 300:1, so a header promising more than 2048 bytes per encoded byte is a lie (a
  // 100-byte file claiming 16384x16384 RGBA16 would otherwise take 2 GiB first).
  const double decodedBytes = double(texels) * out.channels * (out.bits / 8);
  if (decodedBytes > 2048.0 * double(size) + 65536.0)
    throw SceneError(name + ": its header claims " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                     " texels (" + std::to_string((long long)(decodedBytes / 1048576)) + " MiB decoded) from " +
                     std::to_string(size) + " encoded bytes, more than any PNG or JPEG can hold (corrupt header?)");
  out.data.resize(size_t(texels) * out.channels * (out.bits / 8));
  const OIIO::TypeDesc type = out.bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
  if (!in->read_image(0, 0, 0, out.channels, type, out.data.data())) {
    std::string err = in->geterror();
    throw SceneError(name + ": cannot decode image pixels" + (err.empty() ? "" : " (" + err + ")"));
  }
  return out;
}

}  // namespace gt::scene

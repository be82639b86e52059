#include "scene/texture_image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "geometry/srgb.h"
#include "imageio/oiio_module.h"
#include "scene/scene_error.h"
#include "scene/texture_decode_module.h"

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

// OpenImageIO's decoders, in its module; a missing module is the scene's error.
const OiioTextureDecode& decoders(const std::string& name) {
  try {
    return io::oiioModuleTable<OiioTextureDecode>("gabortrace_oiio_scene", "to read the image '" + name + "'");
  } catch (const io::IoError& e) {
    throw SceneError(name + ": " + e.what());
  }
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
  DecodeHeader spec;
  const std::vector<float> data = decoders(path).readFile(
      path, [&](const DecodeHeader& h) { checkSize(path, h.width, h.height, h.channels); }, &spec);
  const bool srgb = spec.bits != 32 && spec.colorSpace != "Linear" && spec.colorSpace != "linear";
  return toRgb(path, spec.width, spec.height, spec.channels, data.data(), srgb);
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
  DecodedImage out;
  DecodeHeader spec;
  out.data = decoders(name).decodeMemory(name, ext, bytes, size, [&](const DecodeHeader& h) {
    checkSize(name, h.width, h.height, h.channels);
    const long long texels = (long long)h.width * h.height;
    if (texels > maxTexels)
      throw SceneError(name + ": image of " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                       " texels exceeds what is left of the texture budget (" + std::to_string(maxTexels) +
                       " texels)");
    // Against the encoded size: deflate expands at most 1032:1 and a flat JPEG about
    // 300:1, so a header promising more than 2048 bytes per encoded byte is a lie (a
    // 100-byte file claiming 16384x16384 RGBA16 would otherwise take 2 GiB first).
    const double decodedBytes = double(texels) * h.channels * (h.bits / 8);
    if (decodedBytes > 2048.0 * double(size) + 65536.0)
      throw SceneError(name + ": its header claims " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                       " texels (" + std::to_string((long long)(decodedBytes / 1048576)) + " MiB decoded) from " +
                       std::to_string(size) + " encoded bytes, more than any PNG or JPEG can hold (corrupt header?)");
  }, &spec);
  out.width = spec.width;
  out.height = spec.height;
  out.channels = spec.channels;
  out.bits = spec.bits;
  return out;
}

}  // namespace gt::scene

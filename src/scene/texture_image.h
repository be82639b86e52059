// Turning image data into scene::Texture (linear float RGB): image files through
// OpenImageIO, and 8/16-bit pixel buffers already decoded (glTF images).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace gt::scene {

// sRGB transfer function to linear (IEC 61966-2-1).
float srgbToLinear(float v);

// Reads an image file with OpenImageIO into linear RGB (grey is replicated), plus
// alpha as a 4th channel when the image has one. 8/16-bit integer images (PNG, JPEG, ...) are taken as sRGB-encoded
// and decoded unless OIIO reports a linear colour space; float images (EXR, HDR) are
// linear. Throws SceneError("<path>: ...") when the file cannot be read.
Texture loadTextureFile(const std::string& path);

// Converts decoded pixels (`bits` 8 or 16 per channel, `channels` 1..4, row-major,
// top row first) into linear RGB (+ alpha), decoding sRGB colour when `srgb`.
Texture textureFromPixels(const std::string& name, int width, int height, int channels, int bits,
                          const unsigned char* data, std::size_t size, bool srgb);

// A PNG or JPEG held in memory (a glTF image), decoded by OpenImageIO to 8 or 16 bits
// per channel (at most 4 channels). Its header is checked before any pixel memory is
// taken: more than `maxTexels` texels (or the per-image limit) is refused.
struct DecodedImage {
  int width = 0, height = 0, channels = 0, bits = 8;
  std::vector<unsigned char> data;
};
DecodedImage decodeImageBytes(const std::string& name, const unsigned char* bytes, std::size_t size,
                              long long maxTexels);

// The most texels one image may have (2^28: 3 GiB as linear float RGB).
constexpr long long kMaxTexelsPerImage = 1ll << 28;

}  // namespace gt::scene

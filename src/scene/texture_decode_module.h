// The scene layer's table in the OpenImageIO module (imageio/oiio_module.h): image files
// and in-memory PNG/JPEG decoded by OpenImageIO for texture_image.cpp, which checks their
// headers (through `check`, before any pixel memory is taken) and linearises them.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace gt::scene {

struct DecodeHeader {
  int width = 0, height = 0;
  int channels = 0;         // the file's, at most 4 (further channels are dropped)
  int bits = 32;            // 8 or 16 for integer formats, else 32 (read as float)
  std::string colorSpace;   // OpenImageIO's "oiio:ColorSpace" guess
};
using DecodeCheck = std::function<void(const DecodeHeader&)>;

struct OiioTextureDecode {
  // The file as float; straight (unassociated) alpha. Throws SceneError("<path>: ...").
  std::vector<float> (*readFile)(const std::string& path, const DecodeCheck& check, DecodeHeader* header);
  // `bytes` with the reader of `format` ("image.png", "image.jpg"), at 8 or 16 bits per
  // channel; straight alpha. Throws SceneError("<name>: ...").
  std::vector<unsigned char> (*decodeMemory)(const std::string& name, const char* format, const unsigned char* bytes,
                                             std::size_t size, const DecodeCheck& check, DecodeHeader* header);
};

}  // namespace gt::scene

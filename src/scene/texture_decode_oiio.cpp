// The scene layer's OpenImageIO code (texture_decode_module.h), compiled into the module
// gabortrace_oiio.so only.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>

#include "imageio/oiio_module.h"
#include "scene/scene_error.h"
#include "scene/texture_decode_module.h"

namespace gt::scene {
namespace {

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

DecodeHeader headerOf(const OIIO::ImageSpec& spec) {
  DecodeHeader h;
  h.width = spec.width;
  h.height = spec.height;
  h.channels = std::min(spec.nchannels, 4);
  h.bits = spec.format.basetype == OIIO::TypeDesc::UINT8    ? 8
           : spec.format.basetype == OIIO::TypeDesc::UINT16 ? 16
                                                             : 32;
  h.colorSpace = spec.get_string_attribute("oiio:ColorSpace");
  return h;
}

std::vector<float> readFile(const std::string& path, const DecodeCheck& check, DecodeHeader* header) {
  auto in = OIIO::ImageInput::open(path, &straightAlpha());
  if (!in) {
    std::string err = OIIO::geterror();
    throw SceneError(path + ": cannot read image" + (err.empty() ? "" : " (" + err + ")"));
  }
  *header = headerOf(in->spec());
  check(*header);
  std::vector<float> data(size_t(header->width) * header->height * header->channels);
  if (!in->read_image(0, 0, 0, header->channels, OIIO::TypeDesc::FLOAT, data.data())) {
    std::string err = in->geterror();
    throw SceneError(path + ": cannot read image pixels" + (err.empty() ? "" : " (" + err + ")"));
  }
  in->close();
  return data;
}

std::vector<unsigned char> decodeMemory(const std::string& name, const char* format, const unsigned char* bytes,
                                        std::size_t size, const DecodeCheck& check, DecodeHeader* header) {
  OIIO::Filesystem::IOMemReader reader(bytes, size);
  // With a configuration, OIIO takes the proxy from it ("oiio:ioproxy"), not from the
  // separate argument.
  OIIO::ImageSpec config = straightAlpha();
  OIIO::Filesystem::IOProxy* proxy = &reader;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto in = OIIO::ImageInput::open(format, &config, &reader);
  if (!in) {
    std::string err = OIIO::geterror();
    throw SceneError(name + ": cannot decode image" + (err.empty() ? "" : " (" + err + ")"));
  }
  *header = headerOf(in->spec());
  if (header->bits != 8) header->bits = 16;  // PNG and JPEG are 8 or 16 bits
  check(*header);
  std::vector<unsigned char> out(size_t(header->width) * header->height * header->channels * (header->bits / 8));
  const OIIO::TypeDesc type = header->bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
  if (!in->read_image(0, 0, 0, header->channels, type, out.data())) {
    std::string err = in->geterror();
    throw SceneError(name + ": cannot decode image pixels" + (err.empty() ? "" : " (" + err + ")"));
  }
  return out;
}

const OiioTextureDecode kTable{readFile, decodeMemory};

}  // namespace
}  // namespace gt::scene

GT_OIIO_MODULE_ENTRY const gt::scene::OiioTextureDecode* gabortrace_oiio_scene() { return &gt::scene::kTable; }

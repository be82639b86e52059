#include "imageio/imagebuf_convert.h"

namespace gt::io {

OIIO::ImageBuf toImageBuf(const Image& image) {
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  if (int(image.channelNames.size()) == image.channels) spec.channelnames = image.channelNames;
  OIIO::ImageBuf buf(spec);
  if (!image.pixels.empty()) buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, image.pixels.data());
  return buf;
}

Image fromImageBuf(const OIIO::ImageBuf& buf) {
  const OIIO::ImageSpec& spec = buf.spec();
  Image image(spec.width, spec.height, spec.channelnames);
  buf.get_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, image.pixels.data());
  return image;
}

}  // namespace gt::io

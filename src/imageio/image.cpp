#include "imageio/image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>

#include "imageio/atomic_file.h"

namespace gt::io {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool isFloatFormat(const std::string& formatName) {
  return formatName == "openexr" || formatName == "tiff" || formatName == "hdr";
}

void checkShape(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0)
    throw IoError("cannot write '" + path + "': empty image (" + std::to_string(image.width) + "x" +
                  std::to_string(image.height) + "x" + std::to_string(image.channels) + ")");
  if (int(image.channelNames.size()) != image.channels)
    throw IoError("cannot write '" + path + "': " + std::to_string(image.channels) + " channels but " +
                  std::to_string(image.channelNames.size()) + " channel names");
  const std::size_t expected =
      std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels);
  if (image.pixels.size() != expected)
    throw IoError("cannot write '" + path + "': pixel buffer holds " + std::to_string(image.pixels.size()) +
                  " values, expected " + std::to_string(expected));
  if (image.isPart() && (image.originX < 0 || image.originY < 0 || image.fullHeight <= 0 ||
                         image.originX + image.width > image.fullWidth ||
                         image.originY + image.height > image.fullHeight))
    throw IoError("cannot write '" + path + "': data window " + std::to_string(image.width) + "x" +
                  std::to_string(image.height) + " at (" + std::to_string(image.originX) + "," +
                  std::to_string(image.originY) + ") lies outside the " + std::to_string(image.fullWidth) + "x" +
                  std::to_string(image.fullHeight) + " display window");
}

// 8-bit formats: clamp to [0,1] and round to nearest (NaN becomes 0). Done here rather
// than left to OIIO so the quantisation is explicit and the same for every format.
std::vector<uint8_t> quantise8(const std::vector<float>& pixels) {
  std::vector<uint8_t> out(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const float v = pixels[i];
    const float c = std::isnan(v) ? 0.0f : std::min(1.0f, std::max(0.0f, v));
    out[i] = uint8_t(std::lround(c * 255.0f));
  }
  return out;
}

}  // namespace

void writeImage(const std::string& path, const Image& image, bool half) {
  checkShape(path, image);
  requireParentDirectory(path);
  // Probe the format before touching the disk, so an unknown extension is a clear error.
  {
    auto probe = OIIO::ImageOutput::create(path);
    if (!probe)
      throw IoError("cannot write '" + path + "': no image format for extension '" + lowerExtension(path) +
                    "' (" + OIIO::geterror() + ")");
  }
  writeAtomically(path, [&](const std::string& temp) {
    auto out = OIIO::ImageOutput::create(temp);
    if (!out) throw IoError("cannot write '" + path + "': " + OIIO::geterror());
    const bool floatFormat = isFloatFormat(out->format_name());
    OIIO::ImageSpec spec(image.width, image.height, image.channels,
                         floatFormat ? (half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT) : OIIO::TypeDesc::UINT8);
    spec.channelnames = image.channelNames;
    if (floatFormat) {
      if (image.isPart()) {
        spec.x = image.originX;
        spec.y = image.originY;
        spec.full_x = spec.full_y = 0;
        spec.full_width = image.fullWidth;
        spec.full_height = image.fullHeight;
      }
      for (const auto& [name, value] : image.attributes) spec.attribute(name, value);
    }
    // The alpha channel is whichever is named "A" (or none): OIIO would otherwise guess
    // from the channel count and e.g. premultiply-treat a 2-channel image.
    spec.alpha_channel = -1;
    for (int c = 0; c < image.channels; ++c)
      if (image.channelNames[c] == "A") spec.alpha_channel = c;
    if (!floatFormat && image.channels > 4)
      throw IoError("cannot write '" + path + "': " + std::to_string(image.channels) +
                    " channels do not fit an 8-bit " + out->format_name() + " file (at most 4)");
    if (!out->open(temp, spec))
      throw IoError("cannot write '" + path + "': " + out->geterror());
    bool ok;
    if (floatFormat) {
      ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
    } else {
      const std::vector<uint8_t> bytes = quantise8(image.pixels);
      ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    }
    std::string message = ok ? std::string() : out->geterror();
    if (!out->close() && ok) {
      ok = false;
      message = out->geterror();
    }
    if (!ok) throw IoError("cannot write '" + path + "': " + message);
  });
}

ImageSize readImageSize(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("cannot open '" + path + "': no such file");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw IoError("cannot read '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ImageSize size{spec.width, spec.height, spec.nchannels, spec.full_width, spec.full_height};
  in->close();
  return size;
}

Image withChannels(const Image& image, const std::vector<std::string>& names) {
  std::vector<int> from;
  for (const std::string& n : names) {
    const auto it = std::find(image.channelNames.begin(), image.channelNames.end(), n);
    if (it == image.channelNames.end()) throw IoError("image has no channel '" + n + "'");
    from.push_back(int(it - image.channelNames.begin()));
  }
  Image out(image.width, image.height, names);
  out.originX = image.originX, out.originY = image.originY;
  out.fullWidth = image.fullWidth, out.fullHeight = image.fullHeight;
  out.attributes = image.attributes;
  const std::size_t pixels = std::size_t(image.width) * std::size_t(image.height);
  for (std::size_t p = 0; p < pixels; ++p)
    for (std::size_t c = 0; c < from.size(); ++c)
      out.pixels[p * from.size() + c] = image.pixels[p * std::size_t(image.channels) + std::size_t(from[c])];
  return out;
}

Image readImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("cannot open '" + path + "': no such file");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw IoError("cannot read '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.depth > 1) throw IoError("cannot read '" + path + "': volume images are not supported");
  // A header can claim any size; refuse what no render makes before allocating it.
  if (double(spec.width) * spec.height * spec.nchannels > double(uint64_t(1) << 34))
    throw IoError("cannot read '" + path + "': " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                  std::to_string(spec.nchannels) + " values is larger than any image gabortrace reads (64 GiB)");
  Image image(spec.width, spec.height, spec.channelnames);
  // A data window other than the display window: a part of a larger image. (Display
  // windows not starting at 0,0 are taken as whole images of their data window.)
  if (spec.full_x == 0 && spec.full_y == 0 &&
      (spec.x != 0 || spec.y != 0 || spec.width != spec.full_width || spec.height != spec.full_height)) {
    image.originX = spec.x;
    image.originY = spec.y;
    image.fullWidth = spec.full_width;
    image.fullHeight = spec.full_height;
  }
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    if (p.type() == OIIO::TypeDesc::STRING && p.name().string().rfind("gabortrace:", 0) == 0) image.attributes.emplace_back(p.name().string(), p.get_string());
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    const std::string message = in->geterror();
    in->close();
    throw IoError("cannot read '" + path + "': " + message);
  }
  in->close();
  return image;
}

}  // namespace gt::io

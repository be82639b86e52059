#include "imageio/image.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "imageio/atomic_file.h"
#include "imageio/exr_file.h"
#include "imageio/oiio_module.h"
#include "imageio/png_file.h"

namespace gt::io {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

void checkShape(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0)
    throw IoError("cannot write '" + path + "': empty image (" + std::to_string(image.width) + "x" +
                  std::to_string(image.height) + "x" + std::to_string(image.channels) + ")");
  if (int(image.channelNames.size()) != image.channels)
    throw IoError("cannot write '" + path + "': " + std::to_string(image.channels) + " channels but " +
                  std::to_string(image.channelNames.size()) + " channel names");
  for (std::size_t c = 0; c < image.channelNames.size(); ++c)
    if (image.channelNames[c].empty() ||
        std::find(image.channelNames.begin(), image.channelNames.begin() + std::ptrdiff_t(c), image.channelNames[c]) !=
            image.channelNames.begin() + std::ptrdiff_t(c))
      throw IoError("cannot write '" + path + "': channel name '" + image.channelNames[c] + "' is " +
                    (image.channelNames[c].empty() ? "empty" : "used twice"));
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

}  // namespace

void writeImage(const std::string& path, const Image& image, bool half) {
  checkShape(path, image);
  requireParentDirectory(path);
  // EXR and PNG, what every render writes, go through OpenEXR and libpng; other formats
  // load the OpenImageIO module (oiio_module.h). Probe the format before touching the
  // disk, so an unknown extension is a clear error.
  const std::string ext = lowerExtension(path);
  const bool exr = ext == ".exr", png = ext == ".png";
  const OiioImageio* oiio = nullptr;
  if (!exr && !png) {
    oiio = &oiioImageio("to write '" + path + "'");
    const std::string why = oiio->probeWrite(path);
    if (!why.empty())
      throw IoError("cannot write '" + path + "': no image format for extension '" + ext + "' (" + why + ")");
  }
  if (png && image.channels > 4)
    throw IoError("cannot write '" + path + "': " + std::to_string(image.channels) +
                  " channels do not fit an 8-bit png file (at most 4)");
  writeAtomically(path, [&](const std::string& temp) {
    if (exr) writeExr(temp, path, image, half);
    else if (png) writePng(temp, path, image);
    else oiio->writeImage(temp, path, image, half);
  });
}

ImageSize readImageSize(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("cannot open '" + path + "': no such file");
  return oiioImageio("to read '" + path + "'").readImageSize(path);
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
  return oiioImageio("to read '" + path + "'").readImage(path);
}

}  // namespace gt::io

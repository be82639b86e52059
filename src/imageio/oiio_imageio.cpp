// The imageio layer's OpenImageIO code, compiled into the module gabortrace_oiio.so only
// (oiio_module.h says why): image files in any format, comparison, montages, FFTs.
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "imageio/imagebuf_convert.h"
#include "imageio/oiio_module.h"
#include "imageio/quantise8.h"

namespace gt::io {
namespace {

bool isFloatFormat(const std::string& formatName) {
  return formatName == "openexr" || formatName == "tiff" || formatName == "hdr";
}

std::string probeWrite(const std::string& path) {
  auto probe = OIIO::ImageOutput::create(path);
  if (probe) return {};
  const std::string e = OIIO::geterror();
  return e.empty() ? "OpenImageIO has no writer for it" : e;
}

void writeImage(const std::string& temp, const std::string& path, const Image& image, bool half) {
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
  if (!out->open(temp, spec)) throw IoError("cannot write '" + path + "': " + out->geterror());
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
}

ImageSize readImageSize(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw IoError("cannot read '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ImageSize size{spec.width, spec.height, spec.nchannels, spec.full_width, spec.full_height};
  in->close();
  return size;
}

Image readImage(const std::string& path) {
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
    if (p.type() == OIIO::TypeDesc::STRING && p.name().string().rfind("gabortrace:", 0) == 0)
      image.attributes.emplace_back(p.name().string(), p.get_string());
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    const std::string message = in->geterror();
    in->close();
    throw IoError("cannot read '" + path + "': " + message);
  }
  in->close();
  return image;
}

ImageDifference compare(const Image& a, const Image& b) {
  const OIIO::ImageBuf A = toImageBuf(a), B = toImageBuf(b);
  // The thresholds only count "warnings" and "failures", which we do not report (and OIIO
  // flags any failure as an error): set them out of reach so `error` means a real error.
  const float never = std::numeric_limits<float>::max();
  const auto r = OIIO::ImageBufAlgo::compare(A, B, never, never);
  if (r.error) throw std::runtime_error("compareImages: OIIO compare failed: " + OIIO::geterror());
  ImageDifference d;
  d.rmse = r.rms_error;
  d.psnr = r.rms_error > 0.0 ? r.PSNR : std::numeric_limits<double>::infinity();
  d.maxError = r.maxerror;
  d.maxX = r.maxx;
  d.maxY = r.maxy;
  d.maxChannel = r.maxc;
  return d;
}

Image montage(const std::vector<MontageTile>& tiles, int columns) {
  int cellW = 0, cellH = 0;
  for (const MontageTile& t : tiles) {
    cellW = std::max(cellW, t.image.width);
    cellH = std::max(cellH, t.image.height);
  }
  const int fontSize = std::clamp(cellW / 14, 11, 18);
  const int labelH = 2 * fontSize + fontSize / 2 + 4, pad = 6;
  const int rows = (int(tiles.size()) + columns - 1) / columns;
  const int W = columns * (cellW + pad) + pad, H = rows * (cellH + labelH + pad) + pad;
  OIIO::ImageBuf out(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  const float background[3] = {0.12f, 0.12f, 0.12f};
  OIIO::ImageBufAlgo::fill(out, background);
  const float white[3] = {0.95f, 0.95f, 0.95f};
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    const int cx = pad + int(k % columns) * (cellW + pad), cy = pad + int(k / columns) * (cellH + labelH + pad);
    OIIO::ImageBuf tile = toImageBuf(tiles[k].image);
    if (!OIIO::ImageBufAlgo::paste(out, cx, cy + labelH, 0, 0, tile)) throw IoError("montage: " + out.geterror());
    const std::string& label = tiles[k].label;
    const std::size_t nl = label.find('\n');
    const std::string lines[2] = {label.substr(0, nl), nl == std::string::npos ? "" : label.substr(nl + 1)};
    for (int l = 0; l < 2; ++l)
      if (!lines[l].empty() &&
          !OIIO::ImageBufAlgo::render_text(out, cx, cy + fontSize * (l + 1) + 2 * l, lines[l], fontSize, "DejaVuSans", white))
        throw IoError("montage: cannot draw labels (is fonts-dejavu-core installed?): " + out.geterror());
  }
  return fromImageBuf(out);
}

Image fft(const Image& real) {
  OIIO::ImageBuf spectrum = OIIO::ImageBufAlgo::fft(toImageBuf(real));
  if (spectrum.has_error()) throw std::runtime_error("OIIO fft failed: " + spectrum.geterror());
  return fromImageBuf(spectrum);
}

Image ifft(const Image& complex) {
  OIIO::ImageBuf real = OIIO::ImageBufAlgo::ifft(toImageBuf(complex));
  if (real.has_error()) throw std::runtime_error("OIIO ifft failed: " + real.geterror());
  return fromImageBuf(real);
}

const OiioImageio kTable{probeWrite, writeImage, readImage, readImageSize, compare, montage, fft, ifft};

}  // namespace
}  // namespace gt::io

GT_OIIO_MODULE_ENTRY int gabortrace_oiio_abi() { return gt::io::kOiioModuleAbi; }
GT_OIIO_MODULE_ENTRY const gt::io::OiioImageio* gabortrace_oiio_imageio() { return &gt::io::kTable; }

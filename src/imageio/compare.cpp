#include "imageio/compare.h"

#include <OpenImageIO/imagebufalgo.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "imageio/imagebuf_convert.h"

namespace gt::io {

ImageDifference compareImages(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::invalid_argument("compareImages: shapes differ (" + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + "x" + std::to_string(a.channels) + " vs " +
                                std::to_string(b.width) + "x" + std::to_string(b.height) + "x" +
                                std::to_string(b.channels) + ")");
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

}  // namespace gt::io

// Numerical image comparison (ImageBufAlgo::compare), for render regression tests.
#pragma once
#include "imageio/image.h"

namespace gt::io {

struct ImageDifference {
  double rmse = 0.0;      // root mean square difference over all pixels and channels
  double psnr = 0.0;      // 20 log10(1 / rmse) dB, for a peak value of 1 (inf if identical)
  double maxError = 0.0;  // largest absolute difference of any channel
  int maxX = 0, maxY = 0, maxChannel = 0;  // where the largest difference is
};

// Throws std::invalid_argument unless both images have the same width, height, channels.
ImageDifference compareImages(const Image& a, const Image& b);

}  // namespace gt::io

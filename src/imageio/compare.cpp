#include "imageio/compare.h"

#include <stdexcept>
#include <string>

#include "imageio/oiio_module.h"

namespace gt::io {

ImageDifference compareImages(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::invalid_argument("compareImages: shapes differ (" + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + "x" + std::to_string(a.channels) + " vs " +
                                std::to_string(b.width) + "x" + std::to_string(b.height) + "x" +
                                std::to_string(b.channels) + ")");
  // ImageBufAlgo::compare, in the OpenImageIO module.
  return oiioImageio("to compare images").compare(a, b);
}

}  // namespace gt::io

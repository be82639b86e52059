// 8-bit formats' quantisation: clamp to [0,1] and round to nearest (NaN becomes 0). Done
// by us rather than left to a writer, so it is explicit and the same for every format.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gt::io {

inline std::vector<uint8_t> quantise8(const std::vector<float>& pixels) {
  std::vector<uint8_t> out(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const float v = pixels[i];
    const float c = std::isnan(v) ? 0.0f : std::min(1.0f, std::max(0.0f, v));
    out[i] = uint8_t(std::lround(c * 255.0f));
  }
  return out;
}

}  // namespace gt::io

// The sRGB transfer function (IEC 61966-2-1), decoding to linear: for 8-bit colours in
// mesh files here, and for images in the scene layer (scene/texture_image.h).
#pragma once
#include <cmath>

namespace gt::geom {

inline float srgbToLinear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

}  // namespace gt::geom

// Footprint-driven fading shared by the comparison noises that filter by dropping detail
// (Perlin's octaves, after pbrt-v4; wavelet noise's bands, after Cook and DeRose 2005):
// the sampling spacing a pixel footprint implies, and the weight of level i when n
// (a real number) levels are kept, so the texture changes continuously with the footprint.
#pragma once
#include <algorithm>
#include <cmath>

#include "noise/surface_noise.h"

namespace gabor::detail {

inline float smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return float(t * t * (3.0 - 2.0 * t));
}

// 2 sigma max(|dpdx|, |dpdy|): the spacing at which the filter of width sigma pixels
// samples; HUGE_VAL for a NaN footprint (keep nothing).
inline double samplingSpacing(const Footprint& f, float sigma) {
  const double lx = std::sqrt(double(f.dpdx.x) * f.dpdx.x + double(f.dpdx.y) * f.dpdx.y + double(f.dpdx.z) * f.dpdx.z);
  const double ly = std::sqrt(double(f.dpdy.x) * f.dpdy.x + double(f.dpdy.y) * f.dpdy.y + double(f.dpdy.z) * f.dpdy.z);
  return std::isnan(lx) || std::isnan(ly) ? HUGE_VAL : 2.0 * double(sigma) * std::max(lx, ly);
}

// Levels below floor(n) in full, level floor(n) faded in by smoothstep(0.3, 0.7, n -
// floor(n)), the rest dropped.
inline double fadedLevelWeight(int i, double n) {
  const double whole = std::floor(n);
  if (double(i) < whole) return 1.0;
  if (double(i) == whole) return smoothstep(0.3, 0.7, n - whole);
  return 0.0;
}

}  // namespace gabor::detail

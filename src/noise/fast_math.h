// Branch-free float exp, sin and cos for the noise's inner loop. Written so that GCC
// vectorises the loops that call them (std::exp/std::cos do not vectorise without
// -ffast-math). Only +, *, comparisons and int<->float conversion: every ISA path gives
// the same bits (with -ffp-contract=off), which keeps renders deterministic.
#pragma once
#include <cstdint>
#include <cstring>

// Always inlined: the vector loops (kernel_loops.cpp) only vectorise when these are, and
// GCC stops inlining them on its own once a dispatcher holds many loop instantiations
// (the phasor outputs' 18 surface loops per ISA clone did: the calls went scalar).
#if defined(__GNUC__)
#define GT_FASTMATH_INLINE inline __attribute__((always_inline))
#else
#define GT_FASTMATH_INLINE inline
#endif

namespace gabor::fastmath {

// Rounds to the nearest integer for |x| < 2^22 by the 1.5 * 2^23 trick.
GT_FASTMATH_INLINE float roundNearest(float x) {
  constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23
  return (x + kMagic) - kMagic;
}

// exp(x) for x <= 0; relative error ~2e-7, flushes to 0 below -87.
GT_FASTMATH_INLINE float expNonPositive(float x) {
  x = x < -87.0f ? -87.0f : x;
  const float n = roundNearest(x * 1.44269504088896341f);  // x / ln 2
  // Cody-Waite reduction: ln 2 split so n * hi is exact and f keeps full precision.
  const float f = (x - n * 0.693115234375f) - n * 3.194618329871446e-05f;  // |f| <= ln2 / 2
  // Taylor series of e^f to degree 7: truncation error < 1e-8 on this interval.
  float p = 1.0f / 5040.0f;
  p = p * f + 1.0f / 720.0f;
  p = p * f + 1.0f / 120.0f;
  p = p * f + 1.0f / 24.0f;
  p = p * f + 1.0f / 6.0f;
  p = p * f + 0.5f;
  p = p * f + 1.0f;
  p = p * f + 1.0f;
  const int32_t bits = (int32_t(n) + 127) << 23;  // 2^n, n in [-126, 0]
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  const float r = p * scale;
  return x <= -87.0f ? 0.0f : r;
}

// cos and sin of an angle in radians, |angle| < 2^15 * 2 pi; absolute error ~2e-7.
GT_FASTMATH_INLINE void sinCos(float angle, float& s, float& c) {
  constexpr float kInvTwoPi = 0.159154943091895336f;
  constexpr float kPi = 3.14159265358979324f;
  constexpr float kHalfPi = 1.57079632679489662f;
  const float k = roundNearest(angle * kInvTwoPi);
  // Cody-Waite reduction with 2 pi in three parts; k * hi is exact for |k| < 2^15.
  float y = ((angle - k * 6.28125f) - k * 0.0019350051879882812f) - k * 3.019916050561733e-07f;  // ~[-pi, pi]
  // Fold into [-pi/2, pi/2]: cos(pi - y) = -cos(y), sin(pi - y) = sin(y).
  const bool fold = y > kHalfPi || y < -kHalfPi;  // |y| may exceed pi by an ulp: harmless
  const float mirror = y > 0.0f ? kPi : -kPi;
  y = fold ? mirror - y : y;
  const float cosSign = fold ? -1.0f : 1.0f;
  const float y2 = y * y;
  // Taylor series: cos to y^12, sin to y^13; error < 1e-8 on [-pi/2, pi/2].
  float pc = 1.0f / 479001600.0f;
  pc = pc * y2 - 1.0f / 3628800.0f;
  pc = pc * y2 + 1.0f / 40320.0f;
  pc = pc * y2 - 1.0f / 720.0f;
  pc = pc * y2 + 1.0f / 24.0f;
  pc = pc * y2 - 0.5f;
  pc = pc * y2 + 1.0f;
  float ps = 1.0f / 6227020800.0f;
  ps = ps * y2 - 1.0f / 39916800.0f;
  ps = ps * y2 + 1.0f / 362880.0f;
  ps = ps * y2 - 1.0f / 5040.0f;
  ps = ps * y2 + 1.0f / 120.0f;
  ps = ps * y2 - 1.0f / 6.0f;
  ps = ps * y2 + 1.0f;
  s = ps * y;
  c = pc * cosSign;
}

GT_FASTMATH_INLINE float cos(float angle) {
  float s, c;
  sinCos(angle, s, c);
  return c;
}

}  // namespace gabor::fastmath

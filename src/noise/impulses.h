// Generation of a cell's Gabor impulses (Sec. 4): seed the cell's own generator, draw the
// impulse count, then position, weight and kernel parameters of each impulse, in that
// order. Shared by the single-point and batch evaluators so they see the same impulses.
#pragma once
#include <cstdint>

#include "noise/gabor_noise2d.h"
#include "noise/prng.h"
#include "noise/seeding.h"

namespace gabor::detail {

// Draws after the position: weight, then F0 and w0 when they are random.
inline unsigned drawsAfterPosition(uint8_t flags) {
  return 1u + ((flags & GaborNoise2D::kFlagRandomF0) ? 1u : 0u) + ((flags & GaborNoise2D::kFlagRandomW0) ? 1u : 0u);
}

inline uint32_t cellSeed(const Layer2D& L, int32_t i, int32_t j) {
  return scrambleSeed(L.period ? periodicSeed2(i, j, L.period, L.offset) : nonperiodicSeed2(i, j, L.offset));
}

// Visits the impulses of cell (i, j). Positions are in cell units relative to the origin
// of the cell that holds the evaluation point: (di, dj) is this cell's offset from it.
// `accept(x, y)` sees the position first; a rejected impulse skips its remaining draws
// (so culling costs no exp/cos and no sincos of w0). `emit(x, y, w, F0, w0)` gets the rest.
// `counted(n)`, when given, hears the impulse count before the first impulse.
struct NoCount {
  void operator()(unsigned) const {}
};
template <class Accept, class Emit, class Counted = NoCount>
inline void forEachImpulse(const Layer2D& L, int32_t i, int32_t j, float di, float dj, uint32_t skipMul,
                           Accept&& accept, Emit&& emit, Counted&& counted = {}) {
  Prng rng(cellSeed(L, i, j));
  const bool fast = (L.flags & GaborNoise2D::kFlagFast) != 0;
  const unsigned count = fast ? L.fixedCount : rng.poisson(L.expNegMean);
  counted(count);
  const unsigned m = L.strata;
  const float invM = m ? 1.0f / float(m) : 1.0f;
  for (unsigned k = 0; k < count; ++k) {
    float x, y;
    if (m) {  // stratified: impulse k jitters inside stratum (k mod m, k / m)
      x = di + (float(k % m) + rng.uniform()) * invM;
      y = dj + (float(k / m) + rng.uniform()) * invM;
    } else {
      x = di + rng.uniform();
      y = dj + rng.uniform();
    }
    if (!accept(x, y)) {
      rng.skip(skipMul);
      continue;
    }
    // Classic: W uniform on [-1, 1] (E[W^2] = 1/3); fast: W = +-1 (E[W^2] = 1).
    const float u = rng.uniform();
    const float w = fast ? (u < 0.5f ? -1.0f : 1.0f) : 2.0f * u - 1.0f;
    const float F0 = (L.flags & GaborNoise2D::kFlagRandomF0) ? L.F0min + L.F0range * rng.uniform() : L.F0min;
    const float w0 = (L.flags & GaborNoise2D::kFlagRandomW0) ? L.w0min + L.w0range * rng.uniform() : L.w0min;
    emit(x, y, w, F0, w0);
  }
}

}  // namespace gabor::detail

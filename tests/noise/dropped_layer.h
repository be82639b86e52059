// Shared by the surface and solid tests of PixelFilter::negligible: a noise with a fine
// layer appended and the same noise without it, and the check that a footprint which
// makes the fine layer negligible gives the second noise's values bit for bit.
#pragma once
#include <gtest/gtest.h>

#include "noise/params.h"
#include "noise/surface_noise.h"

namespace gabor::test {

struct WithAndWithout {
  NoiseParams with, without;
};

inline WithAndWithout withFineLayer(NoiseParams base, float a, float F0) {
  LayerParams fine;
  fine.a = a, fine.weight = 0.5f, fine.impulses = 24.0f, fine.band = Band::isotropic(F0);
  WithAndWithout p{base, base};
  p.with.layers.push_back(fine);
  return p;
}

// At `wide` (the fine layer negligible) both evaluators give `without`'s value; at
// `narrow` (not negligible) most of 400 points differ.
template <class Noise>
void expectFineLayerDropped(const Noise& with, const Noise& without, const Footprint& wide, const Footprint& narrow,
                            float sigma, const Vec3& n) {
  int differ = 0;
  for (int i = 0; i < 400; ++i) {
    const SurfacePoint s{{1.37f * i, 0.71f * (i % 23), 0.3f}, n, {1, 0, 0}};
    for (Evaluator e : {Evaluator::Cached, Evaluator::Reference})
      EXPECT_EQ(with.evaluateFiltered(s, wide, sigma, e), without.evaluateFiltered(s, wide, sigma, e)) << i;
    differ += with.evaluateFiltered(s, narrow, sigma) != without.evaluateFiltered(s, narrow, sigma);
  }
  EXPECT_GT(differ, 300);
}

}  // namespace gabor::test

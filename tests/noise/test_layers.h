// Layer sets shared by the surface and solid noise tests: a noise with a fine layer
// appended and without it (PixelFilter::negligible), and one layer of each band kind.
#pragma once
#include <gtest/gtest.h>

#include <cmath>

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

// At `wide` (the fine layer negligible) both evaluators give `without`'s value bit for
// bit; at `narrow` (not negligible) most of 400 points differ: a point equals only where
// no fine kernel reaches it, rare at 24 impulses per kernel area (300 leaves room).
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

// base's first layer, then isotropic, sector and a fine isotropic layer of width fineA:
// every band kind, two layers sharing a bandwidth, one that wide footprints drop.
inline NoiseParams everyBand(NoiseParams base, float fineA) {
  LayerParams iso, sector, fine;
  iso.band = Band::isotropic(0.0625f), iso.weight = 0.7f;
  sector.band = Band::sector(0.04f, 0.09f, 0.2f, 1.4f), sector.a = 0.08f;
  fine.band = Band::isotropic(0.5f), fine.a = fineA, fine.weight = 0.4f;
  base.layers = {base.layers[0], iso, sector, fine};
  return base;
}

// Footprints from none to huge and non-finite.
inline const Footprint kFootprints[6] = {{{0.4f, 0, 0}, {0, 0.4f, 0}}, {{3.0f, 0.2f, 0}, {0, 0.7f, 0.1f}},
                                         {{0, 0, 0}, {0, 0, 0}},       {{170.0f, 0, 0}, {0, 170.0f, 0}},
                                         {{NAN, 0, 0}, {0, 1, 0}},     {{1e30f, 0, 0}, {0, 1e30f, 0}}};

}  // namespace gabor::test

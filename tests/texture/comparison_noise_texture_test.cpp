// The comparison noises in texture slots. Perlin: the 3D fractal at the hit position,
// octave-clamped by the footprint (pbrt-v4), with the removed variance handed to the
// colour-map prefiltering and the clamped gradient to bumps. Sparse convolution: the 3D
// noise faded by the footprint. Wavelet: the projected (or plain) 3D noise with the bands
// finer than the footprint dropped.
#include <gtest/gtest.h>

#include <cmath>

#include "noise/prng.h"
#include "texture/procedural_texture.h"

using namespace gt::tex;
using gabor::Vec3;

namespace {

NoiseTextureDesc perlinDesc(float scale) {
  NoiseTextureDesc d;
  d.kind = NoiseKind::Perlin;
  d.perlin.octaves = 6;
  d.perlin.frequency = 2.0f;
  d.scale = scale;
  return d;
}

// A point on the plane z = 0.3 seen from above with a footprint of len units per pixel.
ShadingPoint point(Vec3 p, float len) {
  ShadingPoint s;
  s.p = s.pObject = s.pRest = p;
  s.n = s.nObject = s.nRest = {0, 0, 1};
  s.dpdx = s.dpdxObject = s.dpdxRest = {len, 0, 0};
  s.dpdy = s.dpdyObject = s.dpdyRest = {0, len, 0};
  return s;
}

}  // namespace

TEST(PerlinTexture, EvaluatesTheSolidFractalClampedByTheFootprint) {
  const NoiseTextureDesc d = perlinDesc(3.0f);
  const NoiseTexture tex(d);
  const gabor::PerlinNoise ref(d.perlin);
  EXPECT_EQ(tex.variance(), 1.0);
  gabor::Prng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p{rng.uniform(-5, 5), rng.uniform(-5, 5), 0.3f};
    // No footprint: all octaves, at position * scale.
    EXPECT_EQ(tex.sample(point(p, 0.0f), true, false).value, ref.evaluate(3.0f * p));
    // A footprint: scaled by the texture's scale, clamped as PerlinNoise does it.
    const float len = 0.01f;
    const gabor::Footprint fp{{3.0f * len, 0, 0}, {0, 3.0f * len, 0}};
    const NoiseSample s = tex.sample(point(p, len), true, true);
    EXPECT_EQ(s.value, ref.evaluateFiltered(3.0f * p, fp, kDefaultFilterWidth));
    const double n = ref.octaveCount(fp, kDefaultFilterWidth);
    EXPECT_LT(n, 6.0);
    EXPECT_NEAR(s.removedVariance, 1.0 - ref.clampedVariance(n), 1e-6);
    EXPECT_EQ(s.gradient.z, 0.0f);  // along the surface
  }
}

TEST(PerlinTexture, RemovedVarianceGrowsWithTheFootprintAndFilterOffIgnoresIt) {
  NoiseTextureDesc d = perlinDesc(1.0f);
  const NoiseTexture tex(d);
  const Vec3 p{0.37f, -1.2f, 0.3f};
  float last = -1.0f;
  for (float len : {0.0f, 0.003f, 0.01f, 0.03f, 0.1f, 0.3f, 1.0f}) {
    const float removed = tex.sample(point(p, len), true, false).removedVariance;
    EXPECT_GE(removed, last) << len;
    last = removed;
  }
  EXPECT_EQ(last, 1.0f);  // every octave aliases: the mean, all variance removed
  EXPECT_EQ(tex.sample(point(p, 1.0f), false, false).value, 0.0f);
  d.filter = false;
  const NoiseTexture unfiltered(d);
  EXPECT_EQ(unfiltered.sample(point(p, 1.0f), true, false).value, unfiltered.sample(point(p, 0.0f), true, false).value);
  EXPECT_EQ(unfiltered.sample(point(p, 1.0f), true, false).removedVariance, 0.0f);
}

TEST(PerlinTexture, ColourPrefiltersAndBumpsFadeWithTheOctaves) {
  ProceduralTextureDesc d;
  d.noise = perlinDesc(1.0f);
  d.stops = {{0.0f, {0, 0, 0}}, {1.0f, {1, 1, 1}}};
  d.bump = 0.05f;
  const ProceduralTexture tex(d);
  const Vec3 p{0.61f, 0.23f, 0.3f};
  // Huge footprint: the map averaged over the whole (unit) variance around 0: grey 0.5.
  EXPECT_NEAR(tex.color(point(p, 10.0f)).r, 0.5f, 1e-3f);
  // The bump tilts the normal without a footprint, and not at all once every octave is gone.
  const Vec3 sharp = tex.bumpedNormal(point(p, 0.0f)), gone = tex.bumpedNormal(point(p, 10.0f));
  EXPECT_LT(sharp.z, 0.99999f);
  EXPECT_EQ(gone.z, 1.0f);
}

TEST(SparseConvolutionTexture, EvaluatesTheSolidNoiseFadedByTheFootprint) {
  NoiseTextureDesc d;
  d.kind = NoiseKind::SparseConvolution;
  d.sparse.radius = 0.5f;
  d.scale = 2.0f;
  const NoiseTexture tex(d);
  const gabor::SparseConvolutionNoise ref(d.sparse);
  EXPECT_EQ(tex.variance(), 1.0);
  const Vec3 p{0.3f, -0.8f, 0.3f};
  const NoiseSample sharp = tex.sample(point(p, 0.0f), true, true);
  EXPECT_EQ(sharp.value, ref.evaluate(2.0f * p));
  EXPECT_EQ(sharp.removedVariance, 0.0f);
  EXPECT_EQ(sharp.gradient.z, 0.0f);
  // len = 2 * 0.5 * (0.2 * 2) = 0.4 in noise units, 0.8 r: partly faded.
  const float w = ref.fadeWeight({{0.4f, 0, 0}, {0, 0.4f, 0}}, kDefaultFilterWidth);
  ASSERT_GT(w, 0.0f);
  ASSERT_LT(w, 1.0f);
  const NoiseSample faded = tex.sample(point(p, 0.2f), true, false);
  EXPECT_FLOAT_EQ(faded.value, w * ref.evaluate(2.0f * p));
  EXPECT_NEAR(faded.removedVariance, 1.0 - double(w) * w, 1e-6);
  EXPECT_EQ(tex.sample(point(p, 5.0f), true, false).removedVariance, 1.0f);
}

TEST(WaveletTexture, ProjectsAlongTheNormalAndDropsBandsByTheFootprint) {
  NoiseTextureDesc d;
  d.kind = NoiseKind::Wavelet;
  d.wavelet.bands = 4;
  d.wavelet.frequency = 2.0f;
  d.wavelet.tileSize = 16;
  d.scale = 2.0f;
  const NoiseTexture tex(d);
  const gabor::WaveletNoise ref(d.wavelet);
  EXPECT_EQ(tex.variance(), 1.0);
  const Vec3 p{0.3f, -0.8f, 0.3f}, n{0, 0, 1};
  const NoiseSample sharp = tex.sample(point(p, 0.0f), true, true);
  EXPECT_EQ(sharp.value, ref.evaluateProjected(2.0f * p, n));
  EXPECT_EQ(sharp.removedVariance, 0.0f);
  EXPECT_EQ(sharp.gradient.z, 0.0f);  // along the surface
  // len = 2 * 0.5 * (0.05 * 2) = 0.1 noise units, f len = 0.2: 1 + log2(5) = 3.32 bands.
  const gabor::Footprint fp{{0.1f, 0, 0}, {0, 0.1f, 0}};
  const double bands = ref.bandCount(fp, kDefaultFilterWidth);
  EXPECT_NEAR(bands, 1.0 + std::log2(5.0), 1e-6);
  const NoiseSample s = tex.sample(point(p, 0.05f), true, false);
  EXPECT_EQ(s.value, ref.bandsProjected(2.0f * p, n, bands, nullptr));
  EXPECT_NEAR(s.removedVariance, 1.0 - ref.clampedVariance(bands), 1e-6);
  EXPECT_GT(s.removedVariance, 0.0f);
  EXPECT_EQ(tex.sample(point(p, 5.0f), true, false).removedVariance, 1.0f);  // every band gone
  // "projected": false evaluates the plain 3D noise at the hit.
  d.wavelet.projected = false;
  const NoiseTexture plain(d);
  EXPECT_EQ(plain.sample(point(p, 0.0f), false, false).value, ref.evaluate(2.0f * p));
  EXPECT_NE(plain.sample(point(p, 0.0f), false, false).value, sharp.value);
}

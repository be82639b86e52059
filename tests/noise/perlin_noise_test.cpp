// Improved Perlin noise (Perlin 2002) and its fBm / turbulence with pbrt-v4's octave
// clamping: lattice properties, gradients, normalisation, and the clamping rule.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "noise/perlin_noise.h"
#include "noise/prng.h"

namespace {

using gabor::Footprint;
using gabor::PerlinFractal;
using gabor::PerlinLattice;
using gabor::PerlinNoise;
using gabor::PerlinParams;
using gabor::Vec3;

PerlinParams params(int octaves, float frequency, PerlinFractal fractal = PerlinFractal::Fbm, uint32_t seed = 7) {
  PerlinParams p;
  p.octaves = octaves;
  p.frequency = frequency;
  p.fractal = fractal;
  p.seed = seed;
  return p;
}

// A footprint whose larger differential has length len (sigma 0.5 makes len the rule's).
Footprint footprint(float len) { return {{len, 0, 0}, {0, 0.5f * len, 0}}; }

struct Moments {
  double mean = 0, variance = 0;
};
template <typename F>
Moments moments(int n, F f) {
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = f(i);
    s += v, s2 += v * v;
  }
  Moments m;
  m.mean = s / n;
  m.variance = s2 / n - m.mean * m.mean;
  return m;
}

}  // namespace

TEST(PerlinLattice, ExactlyZeroAtEveryLatticePoint) {
  const PerlinLattice L(3);
  for (int x = -300; x <= 300; x += 7)
    for (int y = -40; y <= 40; y += 3)
      for (int z : {-257, -1, 0, 1, 5, 256, 100000}) {
        Vec3 g;
        EXPECT_EQ(L.noise3({float(x), float(y), float(z)}, &g), 0.0f) << x << "," << y << "," << z;
        EXPECT_EQ(L.noise2(float(x), float(y)), 0.0f) << x << "," << y;
      }
}

TEST(PerlinLattice, ContinuousAcrossCellFaces) {
  // Value and gradient on both sides of a face, e apart. The raw noise's first and
  // second derivatives are bounded (|g| <= sqrt 2 per corner, fade' <= 1.875,
  // fade'' <= 5.78; generous bounds 8 and 60 here), so both jumps must be O(e).
  const PerlinLattice L(11);
  gabor::Prng rng(5);
  const float e = 1e-3f;
  for (int i = 0; i < 2000; ++i) {
    const float k = float(int(rng.uniform(-50, 50)));
    const float y = rng.uniform(-50, 50), z = rng.uniform(-50, 50);
    Vec3 g0, g1;
    const float a = L.noise3({k - e, y, z}, &g0), b = L.noise3({k + e, y, z}, &g1);
    EXPECT_LE(std::fabs(a - b), 2 * e * 8.0f) << k << "," << y << "," << z;
    EXPECT_LE(std::fabs(g0.x - g1.x) + std::fabs(g0.y - g1.y) + std::fabs(g0.z - g1.z), 2 * e * 60.0f);
  }
}

TEST(PerlinLattice, TwoDIsTheZEqualsZeroSliceBitForBit) {
  const PerlinLattice L(99);
  gabor::Prng rng(1);
  for (int i = 0; i < 5000; ++i) {
    const float x = rng.uniform(-600, 600), y = rng.uniform(-600, 600);
    float gx, gy;
    Vec3 g;
    EXPECT_EQ(L.noise2(x, y, &gx, &gy), L.noise3({x, y, 0.0f}, &g));
    EXPECT_EQ(gx, g.x);
    EXPECT_EQ(gy, g.y);
  }
}

TEST(PerlinLattice, SeedsGiveDifferentDeterministicPermutations) {
  const PerlinLattice a(1), a2(1), b(2);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const Vec3 p{0.37f * i, 0.51f * i + 0.2f, 0.13f * i + 0.7f};
    EXPECT_EQ(a.noise3(p), a2.noise3(p));
    differ += a.noise3(p) != b.noise3(p);
  }
  EXPECT_GE(differ, 95);
}

TEST(PerlinLattice, NonFiniteAndHugeCoordinatesGiveFiniteValues) {
  const PerlinLattice L(0);
  Vec3 g;
  EXPECT_EQ(L.noise3({NAN, 0, 0}, &g), 0.0f);
  EXPECT_EQ(L.noise2(INFINITY, 0), 0.0f);
  for (float big : {1e9f, -3e20f, 3e38f}) EXPECT_TRUE(std::isfinite(L.noise3({big, 0.5f, 0.25f})));
  EXPECT_TRUE(std::isfinite(L.noise3({-1e-12f, 0.5f, 0.25f})));  // frac rounds to 1 in float
}

// Central differences with the step actually taken (float positions round the step).
// Truncation error h^2/6 |f'''| and rounding eps |f| / h are both ~1e-4 here; tolerance
// 2e-3 (1 + |g|) leaves a margin of ~10.
TEST(PerlinNoise, GradientMatchesCentralDifferences) {
  gabor::Prng rng(42);
  for (int octaves : {1, 6}) {
    const PerlinNoise n(params(octaves, 0.05f));
    for (int i = 0; i < 2000; ++i) {
      const Vec3 p{rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-100, 100)};
      Vec3 g;
      n.evaluateGrad(p, g);
      const float h = 1e-2f;
      const float d[3][2] = {{p.x - h, p.x + h}, {p.y - h, p.y + h}, {p.z - h, p.z + h}};
      const float fd[3] = {(n.evaluate({d[0][1], p.y, p.z}) - n.evaluate({d[0][0], p.y, p.z})) / (d[0][1] - d[0][0]),
                           (n.evaluate({p.x, d[1][1], p.z}) - n.evaluate({p.x, d[1][0], p.z})) / (d[1][1] - d[1][0]),
                           (n.evaluate({p.x, p.y, d[2][1]}) - n.evaluate({p.x, p.y, d[2][0]})) / (d[2][1] - d[2][0])};
      const float gs[3] = {g.x, g.y, g.z};
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(fd[k], gs[k], 2e-3f * (1.0f + std::fabs(gs[k]))) << i << " axis " << k;
      // 2D: the same check in the plane.
      float gx, gy;
      n.evaluateGrad(p.x, p.y, gx, gy);
      const float fx = (n.evaluate(d[0][1], p.y) - n.evaluate(d[0][0], p.y)) / (d[0][1] - d[0][0]);
      const float fy = (n.evaluate(p.x, d[1][1]) - n.evaluate(p.x, d[1][0])) / (d[1][1] - d[1][0]);
      ASSERT_NEAR(fx, gx, 2e-3f * (1.0f + std::fabs(gx))) << i;
      ASSERT_NEAR(fy, gy, 2e-3f * (1.0f + std::fabs(gy))) << i;
    }
  }
}

// Turbulence has kinks where an octave crosses 0; a central difference straddling one
// disagrees with the one-sided gradient. The kinks are a set of measure zero, hit by a
// step of 2h with probability ~ 2h |grad| / spacing (well under 1 % here): allow 2 %.
TEST(PerlinNoise, TurbulenceGradientMatchesCentralDifferencesAwayFromKinks) {
  gabor::Prng rng(43);
  const PerlinNoise n(params(4, 0.05f, PerlinFractal::Turbulence));
  int bad = 0;
  const int count = 2000;
  for (int i = 0; i < count; ++i) {
    const Vec3 p{rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-100, 100)};
    Vec3 g;
    n.evaluateGrad(p, g);
    const float h = 1e-3f, x0 = p.x - h, x1 = p.x + h;
    const float fd = (n.evaluate({x1, p.y, p.z}) - n.evaluate({x0, p.y, p.z})) / (x1 - x0);
    bad += std::fabs(fd - g.x) > 5e-3f * (1.0f + std::fabs(g.x));
  }
  EXPECT_LE(bad, count / 50);
}

// The closed-form spatial variances (header) against a measurement over 32 seeds x 2^15
// points: one seed's spatial variance scatters by sd ~4 % (measured), so the mean of
// 32 by ~0.7 %; bound 3.5 % (5 sd). The mean |N| / sd scatters by ~1.2 % per seed:
// bound 1 % on the mean of 32 (5 sd).
TEST(PerlinLattice, VarianceAndMeanAbsoluteValueMatchTheConstants) {
  double v2 = 0, v3 = 0, a2 = 0, a3 = 0;
  const int seeds = 32, points = 1 << 15;
  for (int s = 0; s < seeds; ++s) {
    const PerlinLattice L(uint32_t(1000 + s));
    gabor::Prng rng(uint32_t(77 + s));
    for (int i = 0; i < points; ++i) {
      const float x = rng.uniform(0, 256), y = rng.uniform(0, 256), z = rng.uniform(0, 256);
      const double n3 = L.noise3({x, y, z}), n2 = L.noise2(x, y);
      v3 += n3 * n3, v2 += n2 * n2, a3 += std::fabs(n3), a2 += std::fabs(n2);
    }
  }
  const double N = double(seeds) * points;
  EXPECT_NEAR(v3 / N, gabor::kPerlinVariance3D, 0.035 * gabor::kPerlinVariance3D);
  EXPECT_NEAR(v2 / N, gabor::kPerlinVariance2D, 0.035 * gabor::kPerlinVariance2D);
  EXPECT_NEAR(a3 / N / std::sqrt(gabor::kPerlinVariance3D), gabor::kPerlinMeanAbs3D, 0.01);
  EXPECT_NEAR(a2 / N / std::sqrt(gabor::kPerlinVariance2D), gabor::kPerlinMeanAbs2D, 0.01);
}

// fBm and centred turbulence have zero mean and unit variance (octaves independent).
// Points span the first octave's 256-cell period. One seed's variance scatters by ~3 %
// (the first octave carries 3/4 of it, at ~4 %), so over 8 seeds ~1.1 %, plus the
// sampling error sqrt(2 / 2^14) / sqrt(8) ~ 0.4 %: bound 6 % (5 sd). The mean's error
// is below 0.01 per seed for fBm (spatial averages over a full period): bound 0.03.
TEST(PerlinNoise, FractalsHaveZeroMeanAndUnitVariance) {
  for (PerlinFractal fractal : {PerlinFractal::Fbm, PerlinFractal::Turbulence}) {
    double m3 = 0, v3 = 0, m2 = 0, v2 = 0;
    const int seeds = 8;
    for (int s = 0; s < seeds; ++s) {
      const PerlinNoise n(params(8, 0.25f, fractal, uint32_t(s)));
      gabor::Prng rng(uint32_t(300 + s));
      const Moments a = moments(1 << 14, [&](int) {
        return n.evaluate(Vec3{rng.uniform(0, 1024), rng.uniform(0, 1024), rng.uniform(0, 1024)});
      });
      const Moments b = moments(1 << 14, [&](int) { return n.evaluate(rng.uniform(0, 1024), rng.uniform(0, 1024)); });
      m3 += a.mean / seeds, v3 += a.variance / seeds, m2 += b.mean / seeds, v2 += b.variance / seeds;
    }
    SCOPED_TRACE(gabor::toString(fractal));
    // Turbulence's mean carries each seed's E|N| scatter (1.2 %) through
    // sum gain^i / (norm sqrt(1 - m^2)) ~ 3: ~0.036 per seed, 0.013 over 8.
    const double mean = fractal == PerlinFractal::Fbm ? 0.03 : 0.065;
    EXPECT_NEAR(m3, 0.0, mean);
    EXPECT_NEAR(m2, 0.0, mean);
    EXPECT_NEAR(v3, 1.0, 0.06);
    EXPECT_NEAR(v2, 1.0, 0.06);
  }
}

TEST(PerlinNoise, OctaveCountFollowsPbrtsRule) {
  // With f = 1 and lacunarity 2, log_L is pbrt-v4's log2: n = -1 - log2(len).
  PerlinParams p = params(8, 1.0f);
  p.lacunarity = 2.0f;
  const PerlinNoise n(p);
  EXPECT_EQ(n.octaveCount(0.0), 8.0);
  EXPECT_NEAR(n.octaveCount(1.0 / 16), 3.0, 1e-12);
  EXPECT_NEAR(n.octaveCount(0.1), -1.0 - std::log2(0.1), 1e-12);
  EXPECT_EQ(n.octaveCount(1e-9), 8.0);   // clamped to the octaves
  EXPECT_EQ(n.octaveCount(0.5), 0.0);    // the first octave already aliases
  EXPECT_EQ(n.octaveCount(1e300), 0.0);
  EXPECT_EQ(n.octaveCount(NAN), 0.0);
  // The footprint: 2 sigma max(|dpdx|, |dpdy|).
  EXPECT_NEAR(n.octaveCount(footprint(1.0f / 16), 0.5f), 3.0, 1e-6);
  EXPECT_NEAR(n.octaveCount(footprint(1.0f / 16), 1.0f), 2.0, 1e-6);
  EXPECT_EQ(n.octaveCount(footprint(1.0f), 0.0f), 8.0);  // no filter
  EXPECT_EQ(n.octaveCount({{NAN, 0, 0}, {0, 0, 0}}, 0.5f), 0.0);
  // Frequency and lacunarity enter as log_L(1 / (2 f len)).
  PerlinParams q = params(8, 4.0f);
  q.lacunarity = 3.0f;
  EXPECT_NEAR(PerlinNoise(q).octaveCount(1.0 / (2 * 4.0 * 9.0)), 2.0, 1e-9);
  // Fewer octaves are evaluated as the footprint grows.
  EXPECT_EQ(n.octavesEvaluated(8.0), 8);
  EXPECT_EQ(n.octavesEvaluated(3.0), 3);
  EXPECT_EQ(n.octavesEvaluated(3.2), 3);  // smoothstep(0.3, 0.7, 0.2) = 0
  EXPECT_EQ(n.octavesEvaluated(3.5), 4);
  EXPECT_EQ(n.octavesEvaluated(0.0), 0);
}

TEST(PerlinNoise, ZeroFootprintEqualsTheUnclampedSum) {
  gabor::Prng rng(9);
  for (PerlinFractal fractal : {PerlinFractal::Fbm, PerlinFractal::Turbulence}) {
    const PerlinNoise n(params(8, 0.3f, fractal));
    for (int i = 0; i < 500; ++i) {
      const Vec3 p{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)};
      Vec3 g0, g1;
      EXPECT_EQ(n.evaluateFiltered(p, footprint(0.0f), 0.5f, &g0), n.evaluateGrad(p, g1));
      EXPECT_EQ(g0.x, g1.x);
      EXPECT_EQ(n.evaluateFiltered(p, footprint(0.3f), 0.0f), n.evaluate(p));  // filter off
    }
  }
}

// At a whole octave count k the clamped fBm is the sum of the first k octaves (each
// octave's permutation depends on the seed and its index only), rescaled from the
// k-octave normalisation to the full one; past it the next octave fades in continuously.
TEST(PerlinNoise, LargeFootprintGivesTheLowOctaveSum) {
  const PerlinParams full = params(8, 0.5f);
  const PerlinNoise n(full);
  gabor::Prng rng(10);
  for (int k = 1; k <= 7; ++k) {
    PerlinParams fewer = full;
    fewer.octaves = k;
    const PerlinNoise low(fewer);
    double sumFull = 0, sumLow = 0, g2 = 1;
    for (int i = 0; i < 8; ++i, g2 *= 0.25) (i < k ? sumLow : sumFull) += g2;
    const double rescale = std::sqrt(sumLow / (sumLow + sumFull));
    const float len = float(1.0 / (2.0 * 0.5 * std::pow(1.99, k)));  // octaveCount(len) = k
    ASSERT_NEAR(n.octaveCount(footprint(len), 0.5f), k, 1e-5);
    for (int i = 0; i < 200; ++i) {
      const Vec3 p{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)};
      const float clamped = n.fractal3(p, double(k), nullptr);
      EXPECT_NEAR(clamped, rescale * low.evaluate(p), 1e-5f);
      // Continuity in n: just below k the faded octave k-1 has weight 1.
      EXPECT_NEAR(n.fractal3(p, k - 1e-7, nullptr), clamped, 1e-5f);
      // Footprints between k and k + 0.3 add nothing yet: the result approaches the
      // low-octave sum from above as the footprint grows.
      EXPECT_EQ(n.fractal3(p, k + 0.29, nullptr), clamped);
    }
    EXPECT_NEAR(n.clampedVariance(k), sumLow / (sumLow + sumFull), 1e-12);
  }
  // A huge footprint leaves the mean.
  EXPECT_EQ(n.evaluateFiltered({1.3f, 2.7f, 0.1f}, footprint(1e6f), 0.5f), 0.0f);
}

// The measured variance of the clamped fBm falls with the footprint and follows
// clampedVariance (the model: independent unit octaves). 8 seeds x 2^13 points: the
// seed scatter (~3 % of the kept variance) and sampling (~0.6 %) give ~1.2 %; bound
// 7 % of the model plus 0.005 absolute for the tiny variances.
TEST(PerlinNoise, ClampedVarianceFallsWithTheFootprint) {
  // n = -ln(len) / ln(1.99) at f = 0.5: 8, 5.1, 3.3, 1.7, 0.5, 0 octaves; each step
  // removes at least 1e-3 of variance, over 4 sd of the sampling noise of the drop.
  const std::vector<float> lens = {0.0f, 0.03f, 0.1f, 0.3f, 0.7f, 1.2f};
  std::vector<double> measured(lens.size(), 0.0), model(lens.size(), 0.0);
  const int seeds = 8;
  for (int s = 0; s < seeds; ++s) {
    const PerlinNoise n(params(8, 0.5f, PerlinFractal::Fbm, uint32_t(20 + s)));
    for (std::size_t j = 0; j < lens.size(); ++j) {
      gabor::Prng rng(uint32_t(500 + s));
      const Footprint f = footprint(lens[j]);
      measured[j] += moments(1 << 14, [&](int) {
                       return n.evaluateFiltered({rng.uniform(0, 512), rng.uniform(0, 512), rng.uniform(0, 512)}, f, 0.5f);
                     }).variance / seeds;
      model[j] = n.clampedVariance(n.octaveCount(f, 0.5f));
    }
  }
  for (std::size_t j = 0; j < lens.size(); ++j) {
    EXPECT_NEAR(measured[j], model[j], 0.07 * model[j] + 0.005) << "len " << lens[j];
    if (j > 0) {
      EXPECT_LT(measured[j], measured[j - 1]) << "len " << lens[j];
    }
  }
  EXPECT_EQ(model.front(), 1.0);
  EXPECT_EQ(model.back(), 0.0);
}

TEST(PerlinNoise, ImpossibleParametersAreRejected) {
  auto rejects = [](PerlinParams p, const char* field) {
    try {
      PerlinNoise n(p);
      ADD_FAILURE() << "accepted; expected an error at " << field;
    } catch (const gabor::ParamError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  PerlinParams p;
  for (int o : {0, -3, 33}) {
    p = {};
    p.octaves = o;
    rejects(p, "/octaves");
  }
  for (float l : {1.0f, 0.5f, -2.0f, 17.0f, NAN, INFINITY}) {
    p = {};
    p.lacunarity = l;
    rejects(p, "/lacunarity");
  }
  for (float g : {0.0f, 1.0f, -0.5f, 1.5f, NAN}) {
    p = {};
    p.gain = g;
    rejects(p, "/gain");
  }
  for (float f : {0.0f, -1.0f, NAN, INFINITY, 2e7f}) {
    p = {};
    p.frequency = f;
    rejects(p, "/frequency");
  }
  p = {};
  p.frequency = 1000.0f;
  p.octaves = 32;  // 1000 * 1.99^31 = 1.8e12 cycles per unit
  rejects(p, "/frequency");
}

// Sparse convolution noise (Lewis 1989) with the (1 - d^2/r^2)^3 kernel: gradients, the
// closed-form variance and spectrum, determinism, the footprint fade, validation.
#include <gtest/gtest.h>

#include <cmath>

#include "noise/prng.h"
#include "noise/sparse_convolution_noise.h"

namespace {

using gabor::SparseConvolutionNoise;
using gabor::SparseConvolutionParams;
using gabor::Vec3;

SparseConvolutionParams params(float radius, float impulses = 32.0f, uint32_t seed = 1) {
  SparseConvolutionParams p;
  p.radius = radius;
  p.impulses = impulses;
  p.seed = seed;
  return p;
}

}  // namespace

// Central differences with the step actually taken. The kernel is C2 (its third
// derivative jumps at d = r), truncation ~h^2 |h'''| / 6 ~ 1e-4 at h = r / 200; rounding
// eps |n| / h ~ 1e-5. Tolerance 2e-3 (1 + |g|).
TEST(SparseConvolutionNoise, GradientMatchesCentralDifferences) {
  const SparseConvolutionNoise n(params(2.0f));
  gabor::Prng rng(4);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p{rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(-40, 40)};
    Vec3 g;
    n.evaluateGrad(p, g);
    const float h = 0.01f, x0 = p.x - h, x1 = p.x + h, z0 = p.z - h, z1 = p.z + h;
    const float fx = (n.evaluate(Vec3{x1, p.y, p.z}) - n.evaluate(Vec3{x0, p.y, p.z})) / (x1 - x0);
    const float fz = (n.evaluate(Vec3{p.x, p.y, z1}) - n.evaluate(Vec3{p.x, p.y, z0})) / (z1 - z0);
    ASSERT_NEAR(fx, g.x, 2e-3f * (1 + std::fabs(g.x))) << i;
    ASSERT_NEAR(fz, g.z, 2e-3f * (1 + std::fabs(g.z))) << i;
    float gx, gy;
    n.evaluateGrad(p.x, p.y, gx, gy);
    const float y0 = p.y - h, y1 = p.y + h;
    ASSERT_NEAR((n.evaluate(p.x, y1) - n.evaluate(p.x, y0)) / (y1 - y0), gy, 2e-3f * (1 + std::fabs(gy))) << i;
    ASSERT_NEAR((n.evaluate(x1, p.y) - n.evaluate(x0, p.y)) / (x1 - x0), gx, 2e-3f * (1 + std::fabs(gx))) << i;
  }
}

// Normalised by Campbell's theorem's variance, so unit variance and zero mean. Points
// ~10 radii apart are independent: 2^15 of them give the variance to
// sqrt((kurtosis - 1) / N) ~ 1 % (kurtosis ~3.3 at 16 impulses); bound 6 % (5 sd plus
// margin for the kurtosis estimate); the mean to 1 / sqrt(N) = 0.006: bound 0.03.
TEST(SparseConvolutionNoise, UnitVarianceAndZeroMean) {
  for (float impulses : {4.0f, 16.0f}) {
    const SparseConvolutionNoise n(params(1.0f, impulses));
    gabor::Prng rng(8);
    double s2 = 0, m2 = 0, s3 = 0, m3 = 0;
    const int N = 1 << 15;
    for (int i = 0; i < N; ++i) {
      const double a = n.evaluate(rng.uniform(0, 2000), rng.uniform(0, 2000));
      const double b = n.evaluate(Vec3{rng.uniform(0, 2000), rng.uniform(0, 2000), rng.uniform(0, 2000)});
      m2 += a / N, s2 += a * a / N, m3 += b / N, s3 += b * b / N;
    }
    EXPECT_NEAR(m2, 0.0, 0.03) << impulses;
    EXPECT_NEAR(m3, 0.0, 0.03) << impulses;
    EXPECT_NEAR(s2 - m2 * m2, 1.0, 0.06) << impulses;
    EXPECT_NEAR(s3 - m3 * m3, 1.0, 0.06) << impulses;
  }
}

// The closed-form spectrum integrates to the unit variance (Parseval), peaks at f = 0 at
// lambda E[w^2] (int h)^2 / var, and is below 1 % of the peak beyond f = 1 / r.
TEST(SparseConvolutionNoise, SpectrumIntegratesToTheVariance) {
  const SparseConvolutionNoise n(params(3.0f));
  double i2 = 0, i3 = 0;
  const double df = 2e-4;
  for (double f = df / 2; f < 10.0; f += df) {
    i2 += 2 * M_PI * f * n.spectrum2D(f) * df;
    i3 += 4 * M_PI * f * f * n.spectrum3D(f) * df;
  }
  EXPECT_NEAR(i2, 1.0, 1e-4);
  EXPECT_NEAR(i3, 1.0, 1e-4);
  // 2D at 0: lambda/3 (pi r^2 / 4)^2 / (lambda/3 pi r^2 / 7) = 7 pi r^2 / 16.
  EXPECT_NEAR(n.spectrum2D(0.0), 7 * M_PI * 9 / 16, 1e-9);
  EXPECT_NEAR(n.spectrum2D(1e-5), n.spectrum2D(0.0), 1e-6);  // the small-f series joins the Bessel form
  for (double f = 1.0 / 3.0; f < 3.0; f += 0.01) EXPECT_LT(n.spectrum2D(f), 0.01 * n.spectrum2D(0.0)) << f;
}

TEST(SparseConvolutionNoise, DeterministicPerSeedAndFadesWithTheFootprint) {
  const SparseConvolutionNoise a(params(1.5f)), a2(params(1.5f)), b(params(1.5f, 32.0f, 2));
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const Vec3 p{0.37f * i, -0.51f * i, 0.13f * i};
    EXPECT_EQ(a.evaluate(p), a2.evaluate(p));
    differ += a.evaluate(p) != b.evaluate(p);
  }
  EXPECT_GE(differ, 95);
  const Vec3 p{1.1f, 2.2f, -0.7f};
  auto fp = [](float len) { return gabor::Footprint{{len, 0, 0}, {0, len, 0}}; };
  EXPECT_EQ(a.fadeWeight(fp(0.0f), 0.5f), 1.0f);
  EXPECT_EQ(a.fadeWeight(fp(0.75f), 0.5f), 1.0f);  // len = r / 2: kept
  EXPECT_EQ(a.fadeWeight(fp(3.0f), 0.5f), 0.0f);   // len = 2 r: gone
  EXPECT_EQ(a.fadeWeight(fp(3.0f), 0.0f), 1.0f);   // no filter
  EXPECT_EQ(a.fadeWeight(fp(NAN), 0.5f), 0.0f);
  const float w = a.fadeWeight(fp(1.5f), 0.5f);
  EXPECT_GT(w, 0.0f);
  EXPECT_LT(w, 1.0f);
  EXPECT_FLOAT_EQ(a.evaluateFiltered(p, fp(1.5f), 0.5f), w * a.evaluate(p));
  EXPECT_EQ(a.evaluateFiltered(p, fp(0.0f), 0.5f), a.evaluate(p));
  EXPECT_EQ(a.evaluate(Vec3{NAN, 0, 0}), 0.0f);
  EXPECT_EQ(a.evaluate(Vec3{1e30f, 0, 0}), 0.0f);  // beyond the seeding's cells
}

TEST(SparseConvolutionNoise, ImpossibleParametersAreRejected) {
  for (float r : {0.0f, -1.0f, NAN, INFINITY, 1e-9f, 1e7f}) {
    try {
      SparseConvolutionNoise n(params(r));
      ADD_FAILURE() << r;
    } catch (const gabor::ParamError& e) {
      EXPECT_EQ(e.field(), "/radius");
    }
  }
  for (float m : {0.0f, -1.0f, NAN, 2001.0f}) {
    try {
      SparseConvolutionNoise n(params(1.0f, m));
      ADD_FAILURE() << m;
    } catch (const gabor::ParamError& e) {
      EXPECT_EQ(e.field(), "/impulses");
    }
  }
}

TEST(SparseConvolution, ConsecutiveSeedsAreUncorrelated) {
  // Cells are seeded by Morton code + a hash of the seed: with the raw seed, seed + 1
  // gave many cells their neighbour's impulses (correlation 0.52 at a one-cell shift).
  // Over n = 4000 independent points (10 radii apart) the sample correlation of two
  // independent noises has standard deviation 1/sqrt(n) = 0.016: 5 of those bound it,
  // at any shift by whole cells.
  gabor::SparseConvolutionParams a;
  a.seed = 4000;
  gabor::SparseConvolutionParams b = a;
  b.seed = 4001;
  const gabor::SparseConvolutionNoise na(a), nb(b);
  for (float shift : {0.0f, a.radius, -a.radius, 2.0f * a.radius}) {
    double sab = 0, saa = 0, sbb = 0;
    for (int i = 0; i < 4000; ++i) {
      const float x = float(i % 64) * 10.0f * a.radius, y = float(i / 64) * 10.0f * a.radius;
      const double va = na.evaluate(x, y), vb = nb.evaluate(x + shift, y);
      sab += va * vb, saa += va * va, sbb += vb * vb;
    }
    EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 5.0 / std::sqrt(4000.0)) << "shift " << shift;
  }
}

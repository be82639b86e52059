// Solid (3D) Gabor noise: moments against the analytic variance, the isotropic shell's
// total power, gradients, and filtering of its tangent-plane slice.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "noise/filter.h"
#include "noise/gabor_noise3d.h"
#include "noise/spectrum.h"
#include "test_layers.h"

using namespace gabor;

namespace {

NoiseParams solid(Band band, EvalMode mode = EvalMode::Classic, bool window = false) {
  NoiseParams p;
  p.seed = 7u;
  p.mode = mode;
  p.window = window;
  p.layers[0].band = band;
  return p;
}

struct Moments {
  double mean, var, kurtosis;
  int n;
};

// Samples on a 3D lattice 3 cells apart: disjoint 27-cell neighbourhoods, independent.
template <class F>
Moments latticeMoments(float cell, F&& value) {
  std::vector<double> v;
  const float s = 3.0f * cell;
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) v.push_back(value(Vec3{s * (i + 0.29f), s * (j + 0.53f), s * (k + 0.71f)}));
  double m = 0, m2 = 0, m4 = 0;
  for (double x : v) m += x;
  m /= v.size();
  for (double x : v) m2 += (x - m) * (x - m), m4 += std::pow(x - m, 4);
  m2 /= v.size(), m4 /= v.size();
  return {m, m2, m4 / (m2 * m2), int(v.size())};
}

}  // namespace

TEST(SolidNoise, MomentsMatchAnalyticVariance) {
  struct Case {
    std::string name;
    NoiseParams p;
  };
  Band sector = Band::sector(0.04f, 0.09f, 0.2f, 1.2f);
  sector.th0min = 0.5f, sector.th0max = 1.3f;
  const Case cases[] = {
      {"anisotropic", solid(Band::anisotropic(0.0625f, 0.7f))},
      {"isotropic", solid(Band::isotropic(0.0625f))},
      {"sector", solid(sector)},
      {"fast_isotropic_window", solid(Band::isotropic(0.0625f), EvalMode::Fast, true)},
  };
  for (const Case& c : cases) {
    const GaborNoise3D noise(c.p);
    const float cell = truncationRadius(c.p.layers[0].a, c.p.cutoff);
    const Moments m = latticeMoments(cell, [&](Vec3 p) { return noise.evaluate(p); });
    const double s2 = noise.variance();
    // Five standard errors (mean: sigma / sqrt(n); variance: sigma^2 sqrt((kurt - 1) / n)).
    EXPECT_NEAR(m.mean, 0.0, 5.0 * std::sqrt(s2 / m.n)) << c.name;
    EXPECT_NEAR(m.var, s2, 5.0 * s2 * std::sqrt((m.kurtosis - 1.0) / m.n)) << c.name;
  }
}

TEST(SolidNoise, EnergyAndShellSpectrum) {
  const double a = 0.05, F0 = 0.0625, r = truncationRadius(a, 0.05);
  // Truncation at 5 % of the envelope removes ~ the Gaussian tail beyond r; far out the
  // integral converges to the closed form.
  EXPECT_NEAR(kernelEnergy3D(1, a, F0, 12 * r, false) / kernelEnergy3DUntruncated(1, a, F0), 1.0, 1e-9);
  EXPECT_LT(kernelEnergy3D(1, a, F0, r, false), kernelEnergy3DUntruncated(1, a, F0));
  // Parseval for the shell: int 4 pi fr^2 S(fr) dfr = lambda E[W^2] int g^2.
  double total = 0;
  const double df = 1e-4;
  for (double fr = df / 2; fr < 0.6; fr += df) total += 4 * M_PI * fr * fr * isotropicSolidSpectrum(1.0, 1.0, a, F0, fr) * df;
  EXPECT_NEAR(total / kernelEnergy3DUntruncated(1, a, F0), 1.0, 1e-6);
  // The shell peaks near F0.
  double best = 0, bestF = 0;
  for (double fr = 0; fr < 0.2; fr += 1e-4)
    if (double v = isotropicSolidSpectrum(1.0, 1.0, a, F0, fr); v > best) best = v, bestF = fr;
  EXPECT_NEAR(bestF, F0, 0.005);
}

TEST(SolidNoise, GradientMatchesFiniteDifferences) {
  const GaborNoise3D noise(solid(Band::isotropic(0.0625f), EvalMode::Fast, true));
  const double scale = noise.sigma() * 2 * M_PI * (0.0625 + 0.05);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p{2.1f * i, -1.7f * i + 5.0f, 0.9f * i};
    Vec3 g;
    noise.evaluateGrad(p, g);
    const float h = 1e-2f;
    auto fd = [&](Vec3 e) { return (double(noise.evaluate(p + h * e)) - noise.evaluate(p - h * e)) / (2 * h); };
    EXPECT_NEAR(g.x, fd({1, 0, 0}), 0.02 * scale);
    EXPECT_NEAR(g.y, fd({0, 1, 0}), 0.02 * scale);
    EXPECT_NEAR(g.z, fd({0, 0, 1}), 0.02 * scale);
  }
}

TEST(SolidNoise, SliceFilteringDegeneratesGracefully) {
  const GaborNoise3D noise(solid(Band::isotropic(0.0625f)));
  const SurfacePoint s{{3, 4, 5}, {0, 0, 1}, {1, 0, 0}};
  EXPECT_EQ(noise.evaluateFiltered(s, Footprint{}, 0.5f), noise.evaluate(s.p));
  // A tiny footprint: the slice of unfiltered kernels, the same value up to rounding.
  EXPECT_NEAR(noise.evaluateFiltered(s, Footprint{{1e-6f, 0, 0}, {0, 1e-6f, 0}}, 0.5f), noise.evaluate(s.p), 1e-4);
  const float nan = std::nanf("");
  EXPECT_EQ(noise.evaluateFiltered(s, Footprint{{nan, 0, 0}, {0, 1, 0}}, 0.5f), 0.0f);
  EXPECT_LT(std::abs(noise.evaluateFiltered(s, Footprint{{1e30f, 0, 0}, {0, 1e30f, 0}}, 0.5f)), 1e-6);
}

// A slice's projected frequencies reach 0, so a layer is dropped only when the filter's
// amplitude factor itself (a'^2 / a^2) falls below kNegligibleKScale: then from the value
// and the slice variance alike.
TEST(SolidNoise, NegligibleSliceLayersAreDroppedFromValueAndVariance) {
  const test::WithAndWithout p = test::withFineLayer(solid(Band::isotropic(0.0625f)), 0.4f, 0.5f);
  const GaborNoise3D noiseTwo(p.with), noiseOne(p.without);
  const float sigma = 0.5f;
  // For J = s I, a'^2 / a^2 = beta / (A + beta), beta = 2 pi / a^2, A = 4 pi^2 sigma^2 s^2:
  // at 170 units per pixel 1.4e-4 for the fine layer (a = 0.4), 8.7e-3 for the coarse one.
  const Footprint wide{{170.0f, 0, 0}, {0, 170.0f, 0}}, narrow{{0.3f, 0, 0}, {0, 0.3f, 0}};
  const SurfacePoint probe{{0, 0, 0.3f}, {0, 0, 1}, {1, 0, 0}};
  const Jacobian2 J{170.0, 0, 0, 170.0};
  ASSERT_TRUE(PixelFilter(0.4, J, sigma).negligible(0.0));
  ASSERT_FALSE(PixelFilter(0.05, J, sigma).negligible(0.0));
  EXPECT_EQ(noiseTwo.sliceVariance(probe, wide, sigma), noiseOne.sliceVariance(probe, wide, sigma));
  EXPECT_GT(noiseTwo.sliceVariance(probe, narrow, sigma), 1.05 * noiseOne.sliceVariance(probe, narrow, sigma));
  test::expectFineLayerDropped(noiseTwo, noiseOne, wide, narrow, sigma, {0, 0, 1});
}

// The value with its slice variance from one pass equals the two calls bit for bit:
// isotropic, sector and fixed-direction layers (two sharing a bandwidth), footprints from
// zero to huge, a negligible layer, bad points and normals.
TEST(SolidNoise, ValueWithSliceVarianceEqualsTheSeparateCalls) {
  const NoiseParams p = test::everyBand(solid(Band::anisotropic(0.0625f, 0.5f)), 0.4f);
  const GaborNoise3D noise(p);
  uint32_t state = 777u;
  const auto uni = [&] { return (state = state * 1664525u + 1013904223u) / 4294967296.0f; };
  for (int i = 0; i < 600; ++i) {
    SurfacePoint s{{60.0f * uni(), 60.0f * uni(), 60.0f * uni()},
                   normalize(Vec3{uni() - 0.5f, uni() - 0.5f, uni() + 0.2f}), {1, 0, 0}};
    if (i == 7) s.p.x = NAN;
    if (i == 11) s.n = Vec3{0, 0, 0};
    const Footprint& f = test::kFootprints[i % 6];
    double var = -1.0;
    const float v = noise.evaluateFiltered(s, f, 0.5f, var);
    const float ref = noise.evaluateFiltered(s, f, 0.5f);
    EXPECT_TRUE(v == ref || (std::isnan(v) && std::isnan(ref))) << i << " " << v << " " << ref;
    EXPECT_EQ(var, noise.sliceVariance(s, f, 0.5f)) << i;
  }
}

// Filtered slice variance on the plane z = c for a camera facing it (J = s I): the
// analytic value is int S3(f) |F(f_xy)|^2 d^3 f with |F|^2 = exp(-4 pi^2 sigma^2 s^2
// |f_xy|^2) (Eq. 18 squared), integrated numerically over the anisotropic S3.
TEST(SolidNoise, FilteredSliceVarianceMatchesFilteredSpectrum) {
  const float F0 = 0.0625f, w0 = 0.4f, th = 1.1f, a = 0.05f;
  Band band = Band::anisotropic(F0, w0);
  band.th0min = band.th0max = th;
  const NoiseParams p = solid(band);
  const GaborNoise3D noise(p);
  const double lew2 = solidLambdaEW2(p.layers[0], p, 0);
  const double mx = F0 * std::sin(th) * std::cos(w0), my = F0 * std::sin(th) * std::sin(w0), mz = F0 * std::cos(th);
  const float sigma = 0.5f, sc = 3.0f;
  double analytic = 0;
  const double df = 0.004, fmax = 0.3;
  for (double fz = -fmax; fz < fmax; fz += df)
    for (double fy = -fmax; fy < fmax; fy += df)
      for (double fx = -fmax; fx < fmax; fx += df) {
        auto lobe = [&](double sx) {
          const double dx = fx - sx * mx, dy = fy - sx * my, dz = fz - sx * mz;
          return std::exp(-M_PI * (dx * dx + dy * dy + dz * dz) / (a * a));
        };
        const double G = 1.0 / (2 * a * a * a) * (lobe(1) + lobe(-1));
        const double F2 = std::exp(-4 * M_PI * M_PI * sigma * sigma * sc * sc * (fx * fx + fy * fy));
        analytic += lew2 * G * G * F2 * df * df * df;
      }
  const float cell = truncationRadius(a, 0.05);
  std::vector<double> v;
  for (int j = 0; j < 220; ++j)
    for (int i = 0; i < 220; ++i) {
      const SurfacePoint s{{3 * cell * (i + 0.3f), 3 * cell * (j + 0.6f), 11.0f}, {0, 0, 1}, {1, 0, 0}};
      v.push_back(noise.evaluateFiltered(s, Footprint{{sc, 0, 0}, {0, sc, 0}}, sigma));
    }
  double m2 = 0, m4 = 0;
  for (double x : v) m2 += x * x, m4 += x * x * x * x;
  m2 /= v.size(), m4 /= v.size();
  const double kurt = m4 / (m2 * m2);
  // Sampling error (5 sd) plus the energy the unfiltered radius cuts from the widened
  // kernels, at most exp(-2 pi a'^2 r^2) with a' the filtered width (as for surface noise).
  const double ap2 = 1.0 / (1.0 / (a * a) + 2 * M_PI * sigma * sigma * sc * sc);
  const double cut = std::exp(-2 * M_PI * ap2 * cell * cell);
  RecordProperty("measured_over_analytic", std::to_string(m2 / analytic));
  EXPECT_LT(analytic, 0.8 * noise.variance());
  EXPECT_NEAR(m2, analytic, 5.0 * analytic * std::sqrt((kurt - 1) / v.size()) + cut * analytic)
      << "measured " << m2 << " analytic " << analytic;
}

// The slice-variance formula used for colour-map prefiltering: without a footprint it
// equals the 3D variance (untruncated); with one it agrees with the measured variance.
TEST(SolidNoise, SliceVarianceFormula) {
  Band band = Band::anisotropic(0.0625f, 0.4f);
  band.th0min = band.th0max = 1.1f;
  const NoiseParams p = solid(band);
  const GaborNoise3D noise(p);
  const SurfacePoint s{{0, 0, 11}, {0, 0, 1}, {1, 0, 0}};
  const double lew2 = solidLambdaEW2(p.layers[0], p, 0);
  EXPECT_NEAR(noise.sliceVariance(s, Footprint{}, 0.5f) / (lew2 * kernelEnergy3DUntruncated(1, 0.05, 0.0625)), 1.0, 1e-6);
  const GaborNoise3D iso(solid(Band::isotropic(0.0625f)));
  // 48 quadrature directions: the isotropic average is good to ~1 %.
  EXPECT_NEAR(iso.sliceVariance(s, Footprint{}, 0.5f) / (lew2 * kernelEnergy3DUntruncated(1, 0.05, 0.0625)), 1.0, 0.01);
  // Filtered: the formula against the measured variance of the same setup as above.
  const float cell = truncationRadius(0.05, 0.05);
  double m2 = 0;
  int n = 0;
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i, ++n) {
      const SurfacePoint q{{3 * cell * (i + 0.3f), 3 * cell * (j + 0.6f), 11.0f}, {0, 0, 1}, {1, 0, 0}};
      const double v = noise.evaluateFiltered(q, Footprint{{3, 0, 0}, {0, 3, 0}}, 0.5f);
      m2 += v * v;
    }
  // Measured agrees with int S3 |F|^2 within ~1.5 % (test above); allow 6 % (5 sd + cut).
  EXPECT_NEAR(m2 / n / noise.sliceVariance(s, Footprint{{3, 0, 0}, {0, 3, 0}}, 0.5f), 1.0, 0.06);
}

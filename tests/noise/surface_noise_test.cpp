// Setup-free surface noise (Sec. 5.1) and its anisotropic filtering (Sec. 5.2, Eq. 17-23).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "noise/filter.h"
#include "noise/seeding.h"
#include "noise/spectrum.h"
#include "noise/surface_noise.h"
#include "test_layers.h"

using namespace gabor;

namespace {

NoiseParams params(Band band, EvalMode mode = EvalMode::Classic, bool window = false) {
  NoiseParams p;
  p.seed = 99u;
  p.mode = mode;
  p.window = window;
  p.layers[0].band = band;
  return p;
}

const Vec3 kUp{0, 0, 1}, kX{1, 0, 0};

struct Moments {
  double mean, var, kurtosis;
  int n;
};

// Samples on the plane z = 0.3 on a lattice 3 cells apart: the cylinders of two samples
// reach disjoint sets of 3D cells, so samples are independent (standard errors exact).
template <class F>
Moments planeMoments(const SurfaceGaborNoise& noise, F&& value) {
  const float r = truncationRadius(noise.params().layers[0].a, noise.params().cutoff);
  const float spacing = 3.0f * r + 1.0f;
  const int side = 160;
  std::vector<double> v;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) v.push_back(value(SurfacePoint{{spacing * (i + 0.37f), spacing * (j + 0.61f), 0.3f}, kUp, kX}));
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  double m2 = 0, m4 = 0;
  for (double x : v) m2 += (x - m) * (x - m), m4 += std::pow(x - m, 4);
  m2 /= v.size(), m4 /= v.size();
  return {m, m2, m4 / (m2 * m2), int(v.size())};
}

// Five standard errors of the sample variance: sigma^2 sqrt((kurtosis - 1) / n).
double varianceTolerance(const Moments& m, double sigma2) { return 5.0 * sigma2 * std::sqrt((m.kurtosis - 1.0) / m.n); }

}  // namespace

TEST(SurfaceNoise, PlaneHasTheVarianceOfProjected2DNoise) {
  for (EvalMode mode : {EvalMode::Classic, EvalMode::Fast})
    for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f)}) {
      const SurfaceGaborNoise noise(params(band, mode, mode == EvalMode::Fast));
      const Moments m = planeMoments(noise, [&](const SurfacePoint& s) { return noise.evaluate(s); });
      const double s2 = noise.variance();
      EXPECT_NEAR(m.mean, 0.0, 5.0 * std::sqrt(s2 / m.n));
      EXPECT_NEAR(m.var, s2, varianceTolerance(m, s2)) << toString(mode) << " " << toString(band.type);
    }
}

TEST(SurfaceNoise, SamePointSameValueAndFiniteOnBadInput) {
  const SurfaceGaborNoise noise(params(Band::isotropic(0.0625f)));
  const SurfacePoint s{{10.5f, -3.25f, 7.0f}, normalize(Vec3{0.3f, 0.4f, 0.8f}), kX};
  EXPECT_EQ(noise.evaluate(s), noise.evaluate(s));
  EXPECT_NE(noise.evaluate(s), 0.0f);
  SurfacePoint bad = s;
  bad.n = Vec3{std::nanf(""), 0, 1};
  EXPECT_EQ(noise.evaluate(bad), 0.0f);
  bad = s;
  bad.n = Vec3{0, 0, 0};
  EXPECT_EQ(noise.evaluate(bad), 0.0f);
  bad = s;
  bad.t = s.n;  // tangent parallel to the normal: a frame is made up, value still finite
  EXPECT_TRUE(std::isfinite(noise.evaluate(bad)));
}

// Isotropic surface noise on a sphere, sampled along a great circle with exact normals:
// with the C1 window the noise is continuous, so steps of 1e-3 change it by at most
// ~|gradient| 1e-3. Anisotropic noise follows a global direction projected per point.
TEST(SurfaceNoise, ContinuousAlongACurvedSurface) {
  for (Band band : {Band::isotropic(0.0625f), Band::anisotropic(0.0625f, 0.0f)}) {
    const SurfaceGaborNoise noise(params(band, EvalMode::Fast, true));
    const float R = 200.0f;
    const Vec3 dir{0.3f, 0.9f, 0.1f};
    double worst = 0, spread = 0;
    float prev = 0;
    for (int i = 0; i <= 20000; ++i) {
      const float th = 0.5f + 1e-3f * i / R;  // arc steps of 1e-3 units
      const Vec3 n{std::cos(th), 0.0f, std::sin(th)};
      const Vec3 t = normalize(dir - dot(dir, n) * n);
      const float v = noise.evaluate(SurfacePoint{R * n, n, t});
      if (i) worst = std::max(worst, double(std::abs(v - prev)));
      spread = std::max(spread, double(std::abs(v)));
      prev = v;
    }
    EXPECT_GT(spread, 0.5 * std::sqrt(noise.variance()));  // it is not flat
    EXPECT_LT(worst, 2e-3) << toString(band.type);
  }
}

TEST(SurfaceNoise, GradientMatchesFiniteDifferencesOnAPlane) {
  const SurfaceGaborNoise noise(params(Band::isotropic(0.0625f), EvalMode::Fast, true));
  const double scale = std::sqrt(noise.variance()) * 2 * M_PI * (0.0625 + 0.05);
  for (int i = 0; i < 200; ++i) {
    const float x = 3.7f * i - 300.0f, y = 1.3f * i, h = 1e-2f;
    const SurfaceValueGrad g = noise.evaluateGrad(SurfacePoint{{x, y, 0.2f}, kUp, kX});
    auto at = [&](float px, float py) { return double(noise.evaluate(SurfacePoint{{px, py, 0.2f}, kUp, kX})); };
    // Central differences: O(h^2) error plus float noise ~1e-6 / h; 2 % of the scale.
    EXPECT_NEAR(g.gradient.x, (at(x + h, y) - at(x - h, y)) / (2 * h), 0.02 * scale);
    EXPECT_NEAR(g.gradient.y, (at(x, y + h) - at(x, y - h)) / (2 * h), 0.02 * scale);
    EXPECT_NEAR(g.gradient.z, 0.0, 1e-6);
  }
}

TEST(Filter, ZeroFootprintLeavesKernelUnchanged) {
  const FilteredKernel k = filterKernel(1.0, 0.05, 0.0625, 0.7, Jacobian2{}, 0.5);
  EXPECT_DOUBLE_EQ(k.K, 1.0);
  EXPECT_NEAR(k.a, 0.05, 1e-12);
  EXPECT_NEAR(k.F0, 0.0625, 1e-12);
  EXPECT_NEAR(k.w0, 0.7, 1e-12);
}

TEST(Filter, IsotropicFootprintMatchesGaussianProduct) {
  // J = s I: Sigma_F^-1 = 4 pi^2 sigma^2 s^2 I; the product of Gaussians is isotropic, so
  // Eq. 22-23 are exact: 1/a'^2 = 1/a^2 + 2 pi sigma^2 s^2, mu' = mu a'^2 / a^2, and
  // K' = K a'^2/a^2 exp(-pi F0^2 (1/a^2 - a'^2/a^4)).
  const double a = 0.05, F0 = 0.0625, sigma = 0.5, s = 3.0;
  const FilteredKernel k = filterKernel(1.0, a, F0, 0.3, Jacobian2{s, 0, 0, s}, sigma);
  const double a2p = 1.0 / (1.0 / (a * a) + 2 * M_PI * sigma * sigma * s * s);
  EXPECT_NEAR(k.a * k.a, a2p, 1e-12);
  EXPECT_NEAR(k.F0, F0 * a2p / (a * a), 1e-12);
  EXPECT_NEAR(k.w0, 0.3, 1e-12);
  const double Fp = F0 * a2p / (a * a);
  // Amplitude from matching the lobes: K/(2a^2) exp(-pi |f-mu|^2/a^2) F(f) at f = mu'.
  const double lobe = 1.0 / (2 * a * a) * std::exp(-M_PI * (Fp - F0) * (Fp - F0) / (a * a)) *
                      std::exp(-2 * M_PI * M_PI * sigma * sigma * s * s * Fp * Fp);
  EXPECT_NEAR(k.K / (2 * k.a * k.a), lobe, 1e-9 * lobe);
}

TEST(Filter, DegenerateFootprintsGiveTheMeanNotNaN) {
  const double inf = INFINITY, nan = NAN;
  for (Jacobian2 J : {Jacobian2{nan, 0, 0, 1}, Jacobian2{inf, 0, 0, 1}, Jacobian2{1e20, 0, 0, 1e20}}) {
    const FilteredKernel k = filterKernel(1.0, 0.05, 0.0625, 0.7, J, 0.5);
    EXPECT_EQ(k.K, 0.0);
    EXPECT_TRUE(std::isfinite(k.a) && std::isfinite(k.F0) && std::isfinite(k.w0));
  }
  // Grazing: a pixel 1e6 units long along x averages any kernel along a line far longer
  // than the kernel, so little energy survives whatever the kernel's orientation; a
  // kernel whose frequency points along x loses even its slice through f_x = 0.
  const double e0 = kernelEnergyUntruncated(1.0, 0.05, 0.0625);
  const FilteredKernel along = filterKernel(1.0, 0.05, 0.0625, 0.0, Jacobian2{1e6, 0, 0, 0.01}, 0.5);
  const FilteredKernel across = filterKernel(1.0, 0.05, 0.0625, M_PI / 2, Jacobian2{1e6, 0, 0, 0.01}, 0.5);
  EXPECT_TRUE(std::isfinite(along.K) && std::isfinite(across.K) && along.K >= 0.0 && across.K >= 0.0);
  EXPECT_LT(filteredKernelEnergy(along), 1e-6 * e0);
  EXPECT_LT(filteredKernelEnergy(across), 1e-3 * e0);
  EXPECT_LT(filteredKernelEnergy(along), filteredKernelEnergy(across));
}

// The ring's closed form (e^{-c} I0(R) per term) against a 4096-point average over w of
// filteredEnergy: within the I0 approximation's 2e-7, on both sides of its switch at 3.75.
TEST(Filter, RingEnergyMatchesTheAverageOverDirections) {
  const Jacobian2 Js[] = {{3.0, 0, 0, 3.0}, {3.0, 0.4, -0.2, 0.6}, {0.2, 1.5, 2.5, -0.3}, {40.0, 0, 0, 0.5}, {}};
  for (const Jacobian2& J : Js)
    for (double F0 : {0.01, 0.0625, 0.2})
      for (double damp : {1.0, 0.3}) {
        const PixelFilter f(0.05, J, 0.5);
        double avg = 0.0;
        for (int i = 0; i < 4096; ++i) {
          const double w = 2.0 * M_PI * (i + 0.5) / 4096;
          avg += f.filteredEnergy(1.0, F0 * std::cos(w), F0 * std::sin(w), damp) / 4096;
        }
        // The midpoint rule is exact to rounding for this smooth periodic integrand, so the
        // difference is the I0 approximation's (< 2e-7 relative per term): 5e-7 allows it.
        EXPECT_NEAR(f.ringFilteredEnergy(1.0, F0, damp), avg, 5e-7 * avg + 1e-300) << "J00 " << J.j00 << " F0 " << F0;
      }
}

// maxKScale bounds apply()'s amplitude factor over every frequency of magnitude >= fmin,
// and is reached (the eigenvector of the quadratic form), so it is no looser than needed.
TEST(Filter, MaxKScaleBoundsEveryKernelAndIsTight) {
  const Jacobian2 Js[] = {{3.0, 0, 0, 3.0}, {3.0, 0.4, -0.2, 0.6}, {0.2, 1.5, 2.5, -0.3}, {1e3, 0, 0, 0.01}};
  for (const Jacobian2& J : Js)
    for (double fmin : {0.0, 0.03, 0.0625}) {
      const PixelFilter f(0.05, J, 0.5);
      const double bound = f.maxKScale(fmin);
      double reached = 0.0;
      for (int i = 0; i < 4096; ++i) {
        const double w = 2.0 * M_PI * i / 4096;
        for (double F0 : {fmin, 1.3 * fmin + 0.01}) {
          double ux, uy, k;
          f.apply(F0 * std::cos(w), F0 * std::sin(w), ux, uy, k);
          // 1e-12: rounding of the two formulas (double), not a slack in the bound.
          EXPECT_LE(k, bound * (1.0 + 1e-12)) << "J00 " << J.j00 << " fmin " << fmin << " w " << w;
          if (F0 == fmin) reached = std::max(reached, k);
        }
      }
      // The nearest of 4096 directions is within pi/4096 of the bound's eigenvector, so q
      // is off by a relative ~(pi/4096)^2 ~ 6e-7 of a value below ~100: 1e-4 allows that.
      EXPECT_NEAR(reached, bound, 1e-4 * bound) << "J00 " << J.j00 << " fmin " << fmin;
    }
  // negligible() is maxKScale < kNegligibleKScale, its shortcut included: footprints from
  // 0.01 to 1e4 units per pixel, so that the bound crosses the threshold.
  int dropped = 0;
  for (int i = 0; i < 4000; ++i) {
    const double sc = std::pow(10.0, -2.0 + 6.0 * i / 4000.0);
    const PixelFilter f(0.05, Jacobian2{sc, 0.3 * sc, -0.1 * sc, 0.5 * sc}, 0.5);
    EXPECT_EQ(f.negligible(0.0625), f.maxKScale(0.0625) < kNegligibleKScale) << sc;
    dropped += f.negligible(0.0625);
  }
  EXPECT_GT(dropped, 100);
  EXPECT_LT(dropped, 3900);
  EXPECT_EQ(PixelFilter::identity(0.05).maxKScale(0.0625), 1.0);
  EXPECT_EQ(PixelFilter(0.05, Jacobian2{NAN, 0, 0, 1}, 0.5).maxKScale(0.0), 0.0);
}

// A layer whose filtered kernels all keep < kNegligibleKScale of their amplitude is
// dropped from the value and from the filtered variance alike (so a prefiltered colour
// map counts its variance as removed); a layer that keeps more is not.
TEST(SurfaceNoise, NegligibleLayersAreDroppedFromValueAndVariance) {
  const test::WithAndWithout p = test::withFineLayer(params(Band::isotropic(0.0625f)), 0.1f, 0.5f);
  const SurfaceGaborNoise noiseTwo(p.with), noiseOne(p.without);
  const float sigma = 0.5f;
  // 3 units per pixel: the coarse layer keeps ~0.8 of its amplitude, the fine one ~5e-5
  // (beta = 2 pi / a^2, A = 4 pi^2 sigma^2 s^2: amp = beta / (A + beta), q = beta F0^2 A /
  // (A + beta)); at 0.3 units per pixel both keep most of theirs.
  const Footprint wide{{3.0f, 0, 0}, {0, 3.0f, 0}}, narrow{{0.3f, 0, 0}, {0, 0.3f, 0}};
  const SurfacePoint probe{{0, 0, 0.3f}, kUp, kX};
  const Jacobian2 Jw = SurfaceGaborNoise::jacobian(probe, wide), Jn = SurfaceGaborNoise::jacobian(probe, narrow);
  ASSERT_TRUE(PixelFilter(0.1, Jw, sigma).negligible(0.5));
  ASSERT_FALSE(PixelFilter(0.05, Jw, sigma).negligible(0.0625));
  ASSERT_FALSE(PixelFilter(0.1, Jn, sigma).negligible(0.5));
  EXPECT_EQ(noiseTwo.filteredVariance(probe, wide, sigma), noiseOne.filteredVariance(probe, wide, sigma));
  EXPECT_GT(noiseTwo.filteredVariance(probe, narrow, sigma), 1.05 * noiseOne.filteredVariance(probe, narrow, sigma));
  test::expectFineLayerDropped(noiseTwo, noiseOne, wide, narrow, sigma, kUp);
  for (int i = 0; i < 100; ++i) {  // the gradient pass drops it too
    const SurfacePoint s{{1.37f * i, 0.71f * (i % 23), 0.3f}, kUp, kX};
    for (Evaluator e : {Evaluator::Cached, Evaluator::Reference}) {
      const SurfaceValueGrad g2 = noiseTwo.evaluateGrad(s, &wide, sigma, e), g1 = noiseOne.evaluateGrad(s, &wide, sigma, e);
      EXPECT_EQ(g2.value, g1.value);
      EXPECT_EQ(g2.gradient.x, g1.gradient.x);
      EXPECT_EQ(g2.gradient.y, g1.gradient.y);
    }
  }
}

// The value with its filtered variance from one pass equals the two calls bit for bit:
// anisotropic, sector and isotropic layers (two of them sharing a bandwidth, one shared
// with a second noise so that its kept sums serve it), footprints from zero to huge,
// negligible layers, bad points.
TEST(SurfaceNoise, ValueWithVarianceEqualsTheSeparateCalls) {
  const NoiseParams p = test::everyBand(params(Band::anisotropic(0.0625f, 0.5f)), 0.1f);
  NoiseParams firstOnly = p;
  firstOnly.layers.resize(1);
  const SurfaceGaborNoise noise(p), sharer(firstOnly);
  uint32_t state = 12345u;
  const auto uni = [&] { return (state = state * 1664525u + 1013904223u) / 4294967296.0f; };
  for (int i = 0; i < 600; ++i) {
    const Vec3 n = normalize(Vec3{uni() - 0.5f, uni() - 0.5f, uni() + 0.2f});
    SurfacePoint s{{60.0f * uni(), 60.0f * uni(), 60.0f * uni()}, n, kX};
    if (i == 7) s.p.x = NAN;
    const Footprint& f = test::kFootprints[i % 6];
    if (i % 3 == 0) sharer.evaluateFiltered(s, f, 0.5f);  // leaves kept sums for layer 0
    double var = -1.0;
    const float v = noise.evaluateFiltered(s, f, 0.5f, var);
    const float ref = noise.evaluateFiltered(s, f, 0.5f);
    EXPECT_TRUE(v == ref || (std::isnan(v) && std::isnan(ref))) << i << " " << v << " " << ref;
    EXPECT_EQ(var, noise.filteredVariance(s, f, 0.5f)) << i;
  }
}

TEST(SurfaceNoise, DegenerateFootprintsNeverNaN) {
  const SurfaceGaborNoise noise(params(Band::isotropic(0.0625f)));
  const SurfacePoint s{{1.0f, 2.0f, 3.0f}, kUp, kX};
  const float nan = std::nanf(""), inf = INFINITY;
  const Footprint cases[] = {{{nan, 0, 0}, {0, 1, 0}}, {{inf, 0, 0}, {0, inf, 0}}, {{1e30f, 0, 0}, {0, 1e30f, 0}},
                             {{0, 0, 0}, {0, 0, 0}}, {{1e-30f, 0, 0}, {0, 1e-30f, 0}}, {{5e4f, 0, 0}, {0, 1e-3f, 0}}};
  for (const Footprint& f : cases) {
    const float v = noise.evaluateFiltered(s, f, 0.5f);
    SCOPED_TRACE(::testing::Message() << "footprint " << f.dpdx.x << " " << f.dpdy.y << " value " << v);
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_TRUE(std::isfinite(noise.filteredVariance(s, f, 0.5f)));
  }
  EXPECT_EQ(noise.evaluateFiltered(s, cases[0], 0.5f), 0.0f);
  EXPECT_EQ(noise.evaluateFiltered(s, cases[1], 0.5f), 0.0f);
  // A footprint far larger than the kernel averages the noise to its mean.
  EXPECT_LT(std::abs(noise.evaluateFiltered(s, cases[2], 0.5f)), 1e-6);
  // No footprint: exactly the unfiltered noise.
  EXPECT_EQ(noise.evaluateFiltered(s, cases[3], 0.5f), noise.evaluate(s));
  EXPECT_NEAR(noise.evaluateFiltered(s, cases[4], 0.5f), noise.evaluate(s), 1e-6);
}

// The measured variance of filtered surface noise on a plane with a known Jacobian
// equals the analytic variance of the filtered spectrum, lambda E[W^2]/3 int |G F|^2.
TEST(SurfaceNoise, FilteredVarianceMatchesFilteredSpectrum) {
  struct Case {
    Band band;
    Footprint f;
    double approx;  // allowance for the isotropic approximation of Eq. 22 (see below)
  };
  const Case cases[] = {
      {Band::anisotropic(0.0625f, 0.5f), {{3.0f, 0, 0}, {0, 3.0f, 0}}, 0.0},  // camera facing the plane
      {Band::isotropic(0.0625f), {{2.5f, 0, 0}, {0, 2.5f, 0}}, 0.0},
      {Band::isotropic(0.0625f), {{3.0f, 0, 0}, {0, 0.6f, 0}}, 0.05},  // oblique view (measured: 0.4 % off)
  };
  const float sigma = 0.5f;
  for (const Case& c : cases) {
    const SurfaceGaborNoise noise(params(c.band));
    const SurfacePoint probe{{0, 0, 0.3f}, kUp, kX};
    const double analytic = noise.filteredVariance(probe, c.f, sigma);
    const Moments m = planeMoments(noise, [&](const SurfacePoint& s) { return noise.evaluateFiltered(s, c.f, sigma); });
    // The evaluation still cuts kernels at the unfiltered radius r, although filtering
    // widens them (a' < a): the missing energy is at most exp(-2 pi a'^2 r^2) of it.
    const FilteredKernel k = filterKernel(1, 0.05, 0.0625, 0.0, SurfaceGaborNoise::jacobian(probe, c.f), sigma);
    const double r = truncationRadius(0.05, 0.05);
    const double cut = std::exp(-2 * M_PI * k.a * k.a * r * r);
    // For an oblique footprint Eq. 22's product is an anisotropic Gaussian that Eq. 23
    // replaces by an isotropic one of the same determinant: the kernels' energy then
    // differs from int |G F|^2; the allowance bounds that approximation.
    const double tol = varianceTolerance(m, analytic) + (cut + c.approx) * analytic;
    EXPECT_LT(analytic, 0.9 * noise.variance());  // filtering did remove variance
    EXPECT_NEAR(m.var, analytic, tol) << toString(c.band.type) << " measured " << m.var << " analytic " << analytic;
    RecordProperty(std::string("ratio_") + toString(c.band.type) + std::to_string(int(c.f.dpdy.y * 10)), std::to_string(m.var / analytic) + " tol " + std::to_string(tol / analytic));
  }
}

TEST(Seeding3D, MortonInterleavesAndDoesNotRepeat) {
  EXPECT_EQ(spreadBits21(0b111u), 0b1001001ull);
  const uint64_t m = morton3(-1, 0, 1);
  uint32_t x = 0, y = 0, z = 0;
  for (int b = 0; b < 21; ++b) {
    x |= uint32_t((m >> (3 * b)) & 1u) << b;
    y |= uint32_t((m >> (3 * b + 1)) & 1u) << b;
    z |= uint32_t((m >> (3 * b + 2)) & 1u) << b;
  }
  EXPECT_EQ(x, (1u << 20) - 1u);
  EXPECT_EQ(y, 1u << 20);
  EXPECT_EQ(z, (1u << 20) + 1u);
  for (int e = 0; e <= 19; ++e) {  // shifts up to 2^19 keep |cell| < 2^20
    const int s = 1 << e;
    int equal = 0;
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i)
          equal += nonperiodicSeed3(i, j, k, 3u) == nonperiodicSeed3(i + s, j, k - s, 3u);
    EXPECT_LE(equal, 2) << e;
  }
  EXPECT_EQ(periodicSeed3(1, 2, 3, 4, 10u), (3u * 4 + 2) * 4 + 1 + 10u);
  EXPECT_EQ(periodicSeed3(1, 2, 3, 4, 10u), periodicSeed3(5, -2, 7, 4, 10u));
}

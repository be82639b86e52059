// The analytic spectra (Eq. 7, 10, 12-14) against each other and against the variance
// (Rayleigh / Parseval: the total power equals sigma^2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "noise/gabor_noise2d.h"
#include "noise/spectrum.h"

using namespace gabor;

namespace {

NoiseParams noiseWith(Band band, EvalMode mode = EvalMode::Classic, bool window = false) {
  NoiseParams p;
  p.layers[0].band = band;
  p.mode = mode;
  p.window = window;
  return p;
}

// Midpoint rule over a square that holds all the power: S is a sum of Gaussians of
// standard deviation a / (2 sqrt(pi)) ~ 0.014 in frequency, sampled 5 times per sigma
// (the midpoint rule converges exponentially fast for such smooth, decaying integrands).
double totalPower(const AnalyticSpectrum& S, double fmax, double df) {
  double sum = 0;
  for (double fy = -fmax + df / 2; fy < fmax; fy += df)
    for (double fx = -fmax + df / 2; fx < fmax; fx += df) sum += S(fx, fy);
  return sum * df * df;
}

}  // namespace

TEST(Spectrum, TotalPowerEqualsVariance) {
  const Band bands[] = {Band::anisotropic(0.0625f, 0.7f), Band::isotropic(0.0625f), Band::sector(0.03f, 0.09f, 0.2f, 1.4f)};
  for (const Band& b : bands) {
    for (bool exact : {false, true}) {
      const NoiseParams p = noiseWith(b, EvalMode::Fast, exact);
      const AnalyticSpectrum S(p, exact);
      const double power = totalPower(S, 0.09 + 6 * 0.05, 0.0028);
      // Closed form: Gaussian kernel, so total power is Eq. 9 untruncated; exact: the
      // windowed kernel's spectrum must integrate to the windowed kernel's variance.
      const Density d = layerDensity(p.layers[0], p, 0);
      double expected;
      if (exact) {
        expected = noiseVariance(p);
      } else if (b.type == BandType::Sector) {
        double e = 0;  // average Eq. 9 over F0 in [F0min, F0max)
        for (int i = 0; i < 1000; ++i) e += kernelEnergyUntruncated(1, 0.05, b.F0min + (i + 0.5) / 1000 * (b.F0max - b.F0min));
        expected = d.lambda * d.meanSquareWeight * e / 1000;
      } else {
        expected = d.lambda * d.meanSquareWeight * kernelEnergyUntruncated(1, 0.05, b.F0min);
      }
      // Quadrature error of the midpoint rule on this grid is < 1e-6 relative; the E(q)
      // table's linear interpolation adds < 1e-4; the sector's midpoint average over
      // (F0, w0) < 1e-3.
      EXPECT_NEAR(power / expected, 1.0, 2e-3) << toString(b.type) << (exact ? " exact" : " closed form");
    }
  }
}

TEST(Spectrum, IsotropicEq13IsTheOrientationAverageOfEq10) {
  // A full-circle sector with fixed F0 is isotropic noise; its spectrum is computed by
  // averaging Eq. 10 numerically, and must equal Eq. 13's closed form.
  const AnalyticSpectrum sector(noiseWith(Band::sector(0.0625f, 0.0625f, 0.0f, float(2 * M_PI))), false);
  const AnalyticSpectrum iso(noiseWith(Band::isotropic(0.0625f)), false);
  for (double fr = 0.0; fr < 0.2; fr += 0.005) {
    const double ref = iso(fr, 0.0);
    EXPECT_NEAR(sector(fr * 0.6, fr * 0.8), ref, 1e-6 * iso(0.0625, 0.0) + 1e-4 * ref) << fr;
  }
}

TEST(Spectrum, Eq14ApproximatesEq13NearF0) {
  // I0(x) ~ e^x / sqrt(2 pi x) (A&S 9.7.1) turns Eq. 13 into Eq. 14 with sqrt(F0 fr) in
  // place of F0: so e14 / e13 = sqrt(fr / F0) (1 + O(1 / 8x)), x = 4 pi F0 fr / a^2,
  // which is 1 at fr = F0. At F0 / a = 5 the O(1/8x) term is 0.04 %; allow 0.5 %.
  const double a = 0.05, F0 = 0.25, lambdaEW2 = 1.0;
  for (double fr = F0 - a; fr <= F0 + a; fr += a / 10) {
    const double e13 = isotropicSpectrumEq13(lambdaEW2, 1.0, a, F0, fr);
    const double e14 = isotropicSpectrumEq14(lambdaEW2, 1.0, a, F0, fr);
    EXPECT_NEAR(e14 / e13, std::sqrt(fr / F0), 0.005) << fr;
  }
  EXPECT_NEAR(isotropicSpectrumEq14(1, 1, a, F0, F0) / isotropicSpectrumEq13(1, 1, a, F0, F0), 1.0, 0.005);
}

TEST(Spectrum, ExactSpectrumConvergesToClosedFormForTinyCutoff) {
  NoiseParams p = noiseWith(Band::anisotropic(0.0625f, 0.7f));
  p.cutoff = 1e-9f;  // truncation radius ~2.6 / a: the envelope is effectively untruncated
  const AnalyticSpectrum exact(p, true), closed(p, false);
  const double peak = closed(0.0625 * std::cos(0.7), 0.0625 * std::sin(0.7));
  for (double f = -0.2; f <= 0.2; f += 0.01)
    EXPECT_NEAR(exact(f, 0.5 * f), closed(f, 0.5 * f), 1e-4 * peak) << f;
}

TEST(Spectrum, AnisotropicLobesSitAtPlusMinusMu) {
  const double F0 = 0.0625, w0 = 0.7;
  const AnalyticSpectrum S(noiseWith(Band::anisotropic(float(F0), float(w0))), false);
  const double mx = F0 * std::cos(w0), my = F0 * std::sin(w0), h = 1e-3;
  for (double sgn : {1.0, -1.0}) {
    const double c = S(sgn * mx, sgn * my);
    EXPECT_GT(c, S(sgn * mx + h, sgn * my));
    EXPECT_GT(c, S(sgn * mx - h, sgn * my));
    EXPECT_GT(c, S(sgn * mx, sgn * my + h));
    EXPECT_GT(c, S(sgn * mx, sgn * my - h));
  }
  EXPECT_LT(S(0, 0), 1e-3 * S(mx, my));
}

TEST(Spectrum, RadialAverageOfIsotropicIsEq13AndPeaksAtF0) {
  const NoiseParams p = noiseWith(Band::isotropic(0.0625f));
  const AnalyticSpectrum S(p, false);
  const Density d = layerDensity(p.layers[0], p, 0);
  double best = 0, bestF = 0;
  for (double fr = 0.0; fr < 0.2; fr += 0.0005) {
    const double v = S.radial(fr);
    // The spectrum holds its parameters as floats (a = 0.05f): ~1e-7 relative apart.
    const double eq13 = isotropicSpectrumEq13(d.lambda * d.meanSquareWeight, 1.0, 0.05, 0.0625, fr);
    EXPECT_NEAR(v, eq13, 1e-6 * eq13 + 1e-15);
    if (v > best) best = v, bestF = fr;
  }
  // Eq. 13's maximum sits just below F0 (the 1 / sqrt(fr) of I0 pulls it in slightly).
  EXPECT_NEAR(bestF, 0.0625, 0.005);
}

// The grid evaluator (what the design tool draws) is operator() at the cell centres, its
// sector layers summed node by node only near their lobes: equal up to those tails.
TEST(AnalyticSpectrum, GridEqualsPointwise) {
  NoiseParams p;
  p.layers.resize(3);
  p.layers[0].band = Band::sector(0.05f, 0.12f, 0.3f, 1.9f);
  p.layers[0].a = 0.02f;
  p.layers[1].band = Band::sector(0.0f, 0.03f, 0.0f, 6.0f);  // lobes overlap at 0: cross term
  p.layers[1].a = 0.03f;
  p.layers[1].weight = 0.5f;
  p.layers[2].band = Band::isotropic(0.08f);
  for (bool exact : {false, true}) {
    const AnalyticSpectrum S(p, exact);
    const int N = 32;
    const double f0 = -0.2, df = 0.4 / N;
    std::vector<float> g(std::size_t(N) * N);
    S.grid(f0, df, N, g.data());
    double peak = 0.0;
    for (float v : g) peak = std::max(peak, double(v));
    ASSERT_GT(peak, 0.0);
    for (int j = 1; j < N; j += 4)
      for (int i = 0; i < N; i += 3) {
        const double want = S(f0 + (i + 0.5) * df, f0 + (j + 0.5) * df);
        EXPECT_NEAR(g[std::size_t(j) * N + i], want, 1e-6 * want + 1e-9 * peak) << i << "," << j << " exact " << exact;
      }
  }
}

// besselJ0's asymptotic branch (x >= 20) against 30-digit values (mpmath.besselj), and
// against libstdc++ over [0, 4000] (4 pi F0 R for F0 = 5, a = 0.03). libstdc++'s
// continued fraction drifts to ~4e-13 near x = 1000 (at 966.44 it is off by 2.3e-13,
// ours by 1e-15), so the broad comparison allows 1e-12 and the exact points 1e-14
// (the argument's own rounding, ulp(966) ~ 1e-13, moves J0 by |J1| ulp ~ 3e-15).
TEST(Spectrum, BesselJ0MatchesTheStandardLibrary) {
  EXPECT_NEAR(besselJ0(20.0), 0.16702466434058315473, 1e-14);
  EXPECT_NEAR(besselJ0(500.0), -0.0341005568807319982651, 1e-14);
  EXPECT_NEAR(besselJ0(966.44), -0.00964536241162192046834, 1e-14);
  EXPECT_NEAR(besselJ0(3000.0), -0.00779184526188989955152, 1e-14);
  double worst = 0;
  for (double x = 0; x < 4000; x += 0.37) worst = std::max(worst, std::fabs(besselJ0(x) - std::cyl_bessel_j(0.0, x)));
  EXPECT_LT(worst, 1e-12);
  EXPECT_DOUBLE_EQ(besselJ0(-25.0), besselJ0(25.0));
}

// Found by fuzzing (fuzz/corpus/noise_spec/regression-slow-sector.json): a sector band
// of small a and large F0 took 20 s to construct, nearly all in std::cyl_bessel_j. Its
// variance is still the F0-average of Eq. 9's energy, which the truncation (cutoff
// 0.05: the envelope's energy beyond R is cutoff^2 of it) lowers by under 0.3 %.
TEST(Spectrum, SectorBandOfManyOscillationsIsQuickAndRight) {
  NoiseParams p;
  p.layers[0].a = 0.03f;
  p.layers[0].impulses = 48;
  p.layers[0].band = Band{BandType::Sector, 0.03f, 5.09f, 0.0f, 1.5707963f, 1.570796327f, 1.570796327f};
  const Density d = layerDensity(p.layers[0], p, 0);
  double energy = 0;
  for (int i = 0; i < 4000; ++i) energy += kernelEnergyUntruncated(1, 0.03, 0.03 + (i + 0.5) / 4000 * 5.06) / 4000;
  const double expected = d.lambda * d.meanSquareWeight * energy;
  EXPECT_NEAR(noiseVariance(p) / expected, 1.0, 0.003);
  EXPECT_LT(noiseVariance(p), expected);
}

// kernelEnergy's end-point formula (over 32 periods of J0 within R) against brute-force
// quadrature just past the switch, with and without the window: the formula's stated
// remainder is < 1e-7 of the energy; the reference (composite Simpson, 200 points per
// period) is exact to ~1e-12 there.
TEST(Spectrum, KernelEnergyOfManyOscillationsMatchesQuadrature) {
  const double a = 0.05, R = truncationRadius(a, 0.05);
  for (bool win : {false, true})
    for (double periods : {66.0, 1000.0}) {
      const double F0 = periods / (2 * R), b = 4 * M_PI * F0;
      const int n = int(periods * 200) * 2;
      const double h = R / n;
      double sum = 0;
      for (int i = 0; i <= n; ++i) {
        const double rho = i * h, t = 1 - rho * rho / (R * R), w = win ? t * t : 1.0;
        const double f = std::exp(-2 * M_PI * a * a * rho * rho) * w * w * (1 + besselJ0(b * rho)) * rho;
        sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
      }
      const double reference = M_PI * sum * h / 3;
      EXPECT_NEAR(kernelEnergy(1, a, F0, R, win) / reference, 1.0, 1e-7) << "window " << win << ", periods " << periods;
    }
}

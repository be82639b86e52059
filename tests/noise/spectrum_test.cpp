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

// Sample moments of the noise against the analytic results (Eq. 9): mean 0 and variance
// sigma^2, for every band type and both evaluation modes, with fixed seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "noise/gabor_noise2d.h"
#include "noise/spectrum.h"

using namespace gabor;

namespace {

struct Case {
  std::string name;
  NoiseParams params;
};
// gtest prints parameters in test listings: the name, not the struct's bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

NoiseParams make(EvalMode mode, Band band, bool window = false, bool stratified = false, float impulses = 64) {
  NoiseParams p;
  p.mode = mode;
  p.window = window;
  p.stratified = stratified;
  p.seed = 4242u;
  p.layers[0].band = band;
  p.layers[0].impulses = impulses;
  return p;
}

std::vector<Case> cases() {
  const Band aniso = Band::anisotropic(0.0625f, float(M_PI / 4));
  const Band iso = Band::isotropic(0.0625f);
  const Band sector = Band::sector(0.03f, 0.09f, 0.2f, 1.4f);
  std::vector<Case> c = {
      {"classic_anisotropic", make(EvalMode::Classic, aniso)},
      {"classic_isotropic", make(EvalMode::Classic, iso)},
      {"classic_sector", make(EvalMode::Classic, sector)},
      {"classic_sparse", make(EvalMode::Classic, iso, false, false, 4)},
      {"fast_anisotropic", make(EvalMode::Fast, aniso)},
      {"fast_isotropic_window", make(EvalMode::Fast, iso, true)},
      {"fast_sector_stratified", make(EvalMode::Fast, sector, true, true)},
      {"fast_low_frequency", make(EvalMode::Fast, Band::anisotropic(0.01f, 0.0f), false, false, 16)},
  };
  NoiseParams layered = make(EvalMode::Classic, aniso);
  layered.layers.push_back(LayerParams{0.5f, 2.0f, 0.1f, 32.0f, Band::isotropic(0.15f)});
  c.push_back({"classic_two_layers", layered});
  return c;
}

}  // namespace

class NoiseMoments : public ::testing::TestWithParam<Case> {};

TEST_P(NoiseMoments, MeanZeroVarianceMatchesEquation9) {
  const NoiseParams& p = GetParam().params;
  const GaborNoise2D noise(p);
  // Sample on a lattice 3 cells apart (of the widest layer): the 3x3 neighbourhoods of
  // two samples share no cell, so the samples are independent and the usual standard
  // errors apply exactly.
  float spacing = 0;
  for (const Layer2D& L : noise.layers()) spacing = std::max(spacing, 3.0f * L.cellSize);
  const int side = 220;
  const int n = side * side;
  double s1 = 0, s2 = 0, s4 = 0;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const double v = noise.evaluate(spacing * (i + 0.31f), spacing * (j + 0.73f));
      s1 += v;
      s2 += v * v;
    }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const double v = noise.evaluate(spacing * (i + 0.31f), spacing * (j + 0.73f)) - mean;
      s4 += v * v * v * v;
    }
  const double kurtosis = (s4 / n) / (var * var);  // sparse shot noise is leptokurtic
  const double sigma2 = noise.variance();
  // Five standard errors: the mean's is sigma / sqrt(n); the sample variance's is
  // sigma^2 sqrt((kurtosis - 1) / n), with the kurtosis measured from the same samples.
  // With n = 48400 that is ~2-4 % of sigma^2: tight enough to see E[W^2] (1/3 vs 1),
  // the density rounding of the fast mode, or the window's energy loss (~40 %).
  EXPECT_NEAR(mean, 0.0, 5.0 * std::sqrt(sigma2 / n)) << GetParam().name;
  EXPECT_NEAR(var, sigma2, 5.0 * sigma2 * std::sqrt((kurtosis - 1.0) / n)) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Modes, NoiseMoments, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

TEST(NoiseMoments, TruncationChangesEquation9ByTheCutoffSquared) {
  // Cutting at 5 % of the envelope drops exp(-2 pi a^2 r^2) = 0.05^2 of the Gaussian's
  // energy (for F0 = 0 exactly; the cosine term changes it little at these frequencies).
  const double a = 0.05, F0 = 0.0625, r = truncationRadius(a, 0.05);
  const double exact = kernelEnergy(1.0, a, F0, r, false), eq9 = kernelEnergyUntruncated(1.0, a, F0);
  EXPECT_NEAR(exact / eq9, 1.0 - 0.0025, 5e-4);
  EXPECT_NEAR(kernelEnergy(1.0, a, 0.0, r, false) / kernelEnergyUntruncated(1.0, a, 0.0), 1.0 - 0.0025, 1e-9);
  // Far out the truncated integral converges to Eq. 9.
  EXPECT_NEAR(kernelEnergy(1.0, a, F0, 10 * r, false) / eq9, 1.0, 1e-9);
}

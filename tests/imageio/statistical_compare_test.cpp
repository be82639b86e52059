// The statistical render comparison on synthetic "renders" whose distribution is known:
// iid Gaussian draws per pixel, where the t-test is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "imageio/statistical_compare.h"

using namespace gt::io;

TEST(StudentT, TwoSidedPMatchesTables) {
  EXPECT_NEAR(studentTwoSidedP(1.0, 1), 0.5, 1e-15);                         // Cauchy: 1 - 2 atan(1)/pi
  EXPECT_NEAR(studentTwoSidedP(2.0, 2), 1.0 - 2.0 / std::sqrt(6.0), 1e-15);  // 1 - t / sqrt(2 + t^2)
  // Two-sided 5 % and 0.1 % critical values (standard t tables, 4-6 digits).
  EXPECT_NEAR(studentTwoSidedP(12.706, 1), 0.05, 1e-5);
  EXPECT_NEAR(studentTwoSidedP(2.0395, 31), 0.05, 1e-5);
  EXPECT_NEAR(studentTwoSidedP(2.0423, 30), 0.05, 1e-5);
  EXPECT_NEAR(studentTwoSidedP(3.6335, 31), 0.001, 2e-6);
  EXPECT_NEAR(studentTwoSidedP(1.959964, 100000), 0.05, 1e-4);  // the normal limit
  EXPECT_DOUBLE_EQ(studentTwoSidedP(-2.0, 5), studentTwoSidedP(2.0, 5));
  EXPECT_EQ(studentTwoSidedP(0.0, 7), 1.0);
  EXPECT_EQ(studentTwoSidedP(INFINITY, 7), 0.0);
}

TEST(Sidak, LevelKeepsTheFamilyRate) {
  EXPECT_NEAR(sidakLevel(0.01, 1), 0.01, 1e-15);
  const double level = sidakLevel(0.01, 57600);
  EXPECT_NEAR(std::pow(1.0 - level, 57600.0), 0.99, 1e-12);
  EXPECT_GT(level, 0.01 / 57600);  // Sidak is slightly less strict than Bonferroni
}

namespace {

// M renders and one test render of a W x H x 3 image; pixel means and sigmas vary.
struct Synthetic {
  ReferenceMoments ref;
  Image test, sigma;
};
Synthetic draw(unsigned seed, int M = 32, int W = 64, int H = 48) {
  std::mt19937 rng(seed);
  Image mu(W, H, {"R", "G", "B"}), sigma(W, H, {"R", "G", "B"});
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < mu.pixels.size(); ++i) {
    mu.pixels[i] = u(rng);
    sigma.pixels[i] = 0.01f + 0.2f * u(rng);
  }
  std::normal_distribution<float> g(0.0f, 1.0f);
  auto render = [&] {
    Image r = mu;
    for (std::size_t i = 0; i < r.pixels.size(); ++i) r.pixels[i] += sigma.pixels[i] * g(rng);
    return r;
  };
  std::vector<Image> renders;
  for (int k = 0; k < M; ++k) renders.push_back(render());
  return {momentsOf(renders), render(), sigma};
}

}  // namespace

TEST(StatisticalCompare, MomentsAreTheSampleMeanAndVariance) {
  Image a(1, 1, {"Y"}), b = a, c = a;
  a.pixels = {1};
  b.pixels = {2};
  c.pixels = {6};
  const ReferenceMoments m = momentsOf({a, b, c});
  EXPECT_EQ(m.renders, 3);
  EXPECT_FLOAT_EQ(m.mean.pixels[0], 3.0f);
  EXPECT_FLOAT_EQ(m.variance.pixels[0], 7.0f);  // (4 + 1 + 9) / 2
  EXPECT_THROW(momentsOf({a}), std::invalid_argument);
}

// Under the null hypothesis the Sidak-corrected family rate is alpha = 1 %: over 100
// independent images the number with any failing pixel is Binomial(100, 0.01), so at
// most 5 (P(>= 6) = 5e-4; the seeds are fixed, so the outcome is reproducible).
TEST(StatisticalCompare, IidDrawsPassAtTheFamilyRate) {
  int anyPixel = 0, anyBlock = 0;
  for (unsigned seed = 0; seed < 100; ++seed) {
    const Synthetic s = draw(seed);
    const StatisticalComparison r = compareStatistically(s.test, s.ref, 0.01, 8);
    EXPECT_EQ(r.pixels, 64u * 48u);
    EXPECT_EQ(r.blocks, 8u * 6u);
    anyPixel += r.pixelsFailed > 0;
    anyBlock += r.blocksFailed > 0;
  }
  EXPECT_LE(anyPixel, 5);
  EXPECT_LE(anyBlock, 5);
}

// What a bug looks like: a shift of one sigma over a 16 x 16 region (4 blocks) fails
// few single pixels (|t| ~ 1 against a level of |t| ~ 6 for 9216 tests) but each
// block's mean moves by ~8 of its standard errors (1 x sqrt(64)), far past the block
// level for 144 tests (|t| ~ 4.7 at 31 dof; half a sigma, ~4 errors, fails 3 of the 4
// blocks). A single pixel 10 sigma off fails that pixel.
TEST(StatisticalCompare, ShiftsAreFound) {
  Synthetic s = draw(7);
  for (int y = 16; y < 32; ++y)
    for (int x = 16; x < 32; ++x)
      for (int c = 0; c < 3; ++c) s.test.at(x, y, c) += 1.0f * s.sigma.at(x, y, c);
  const StatisticalComparison shifted = compareStatistically(s.test, s.ref, 0.01, 8);
  EXPECT_EQ(shifted.blocksFailed, 4u);
  EXPECT_LT(shifted.failedFraction(), 0.01);
  EXPECT_GE(shifted.worstBlockX, 2);
  EXPECT_LE(shifted.worstBlockX, 3);
  EXPECT_GE(shifted.worstBlockY, 2);
  EXPECT_LE(shifted.worstBlockY, 3);

  Synthetic t = draw(8);
  t.test.at(5, 5, 1) += 10.0f * t.sigma.at(5, 5, 1);
  const StatisticalComparison spike = compareStatistically(t.test, t.ref, 0.01, 8);
  EXPECT_GE(spike.pixelsFailed, 1u);
  EXPECT_LT(spike.pValue.at(5, 5, 0), spike.pixelLevel);
  EXPECT_NEAR(spike.difference.at(5, 5, 1), t.test.at(5, 5, 1) - t.ref.mean.at(5, 5, 1), 1e-6);
}

TEST(StatisticalCompare, ZeroVarianceMustMatchExactly) {
  Image a(2, 1, {"Y"});
  a.pixels = {0.25f, 0.5f};
  const ReferenceMoments ref = momentsOf({a, a});
  Image same = a, other = a;
  other.pixels[1] = 0.5001f;
  EXPECT_EQ(compareStatistically(same, ref, 0.01, 1).pixelsFailed, 0u);
  EXPECT_EQ(compareStatistically(other, ref, 0.01, 1).pixelsFailed, 1u);
  Image nan = a;
  nan.pixels[0] = NAN;
  EXPECT_EQ(compareStatistically(nan, ref, 0.01, 1).pixelsFailed, 1u);
}

// A mean stored as half floats: rounding within 2^-11 relative passes, also where the
// renders did not vary; a difference beyond it does not.
TEST(StatisticalCompare, StoredRoundingIsAllowedFor) {
  Image a(2, 1, {"Y"});
  a.pixels = {0.8f, 0.8f};
  ReferenceMoments ref = momentsOf({a, a});
  ref.relativeRounding = std::ldexp(1.0, -11);
  Image test = a;
  test.pixels[0] = 0.8f * (1 + 0.0004f);  // within 2^-11 = 0.00049
  test.pixels[1] = 0.8f * (1 + 0.002f);   // beyond it
  const StatisticalComparison r = compareStatistically(test, ref, 0.01, 1);
  EXPECT_EQ(r.pValue.pixels[0], 1.0f);
  EXPECT_EQ(r.pValue.pixels[1], 0.0f);
}

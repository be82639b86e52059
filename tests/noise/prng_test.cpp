// The PRNG (Eq. 15) and Knuth's Poisson sampler against their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "noise/prng.h"

using gabor::Prng;

TEST(Prng, FollowsEquation15) {
  Prng rng(12345u);
  uint64_t x = 12345u;
  for (int i = 0; i < 1000; ++i) {
    x = (x * 3039177861ull) % (1ull << 32);
    ASSERT_EQ(rng.next(), uint32_t(x)) << "step " << i;
  }
}

TEST(Prng, SeedZeroBecomesOne) {
  Prng zero(0u), one(1u);
  EXPECT_EQ(zero.state(), 1u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(zero.next(), one.next());
}

TEST(Prng, UniformIsInUnitIntervalWithUniformMoments) {
  Prng rng(777u);
  const int n = 1000000;
  double sum = 0, sum2 = 0;
  float lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const float u = rng.uniform();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    sum2 += double(u) * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // U[0,1): mean 1/2 with standard error sqrt(1/12 / n); variance 1/12 with standard
  // error sqrt((1/80 - 1/144) / n). Five standard errors: a false alarm ~1 in 10^6.
  EXPECT_NEAR(mean, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(var, 1.0 / 12.0, 5.0 * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n));
  EXPECT_LT(lo, 1e-5f);
  EXPECT_GT(hi, 1.0f - 1e-5f);
}

TEST(Prng, SkipEqualsRepeatedDraws) {
  for (unsigned k = 0; k < 5; ++k) {
    Prng a(99u), b(99u);
    for (unsigned i = 0; i < k; ++i) a.next();
    b.skip(Prng::multiplierPower(k));
    EXPECT_EQ(a.state(), b.state()) << k;
  }
}

class PoissonTest : public ::testing::TestWithParam<double> {};

TEST_P(PoissonTest, MeanVarianceAndZeroProbability) {
  const double lambda = GetParam();
  const double expNeg = std::exp(-lambda);
  Prng rng(2024u);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  int zeros = 0;
  for (int i = 0; i < n; ++i) {
    const double k = rng.poisson(expNeg);
    sum += k;
    sum2 += k * k;
    zeros += k == 0;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Poisson(l): mean l (standard error sqrt(l/n)); the sample variance has standard error
  // sqrt((mu4 - l^2)/n) with mu4 = l (1 + 3 l), i.e. sqrt((l + 2 l^2)/n). Five of them.
  EXPECT_NEAR(mean, lambda, 5.0 * std::sqrt(lambda / n));
  EXPECT_NEAR(var, lambda, 5.0 * std::sqrt((lambda + 2.0 * lambda * lambda) / n));
  // P(0) = e^-l: binomial standard error sqrt(p (1-p) / n).
  const double p0 = expNeg;
  EXPECT_NEAR(double(zeros) / n, p0, 5.0 * std::sqrt(p0 * (1 - p0) / n) + 1e-6);
}

// 1, the paper's 32 and 64 impulses per kernel (N / pi per cell), and a large mean.
INSTANTIATE_TEST_SUITE_P(Means, PoissonTest, ::testing::Values(1.0, 32.0 / M_PI, 64.0 / M_PI, 150.0));

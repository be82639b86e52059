// Per-cell seeding (Sec. 4, Eq. 16): Morton order, periodic seeds, and the guarantee the
// authors' 16-bit Morton code lacks: nonperiodic noise does not repeat within 2^20 cells.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "noise/gabor_noise2d.h"
#include "noise/seeding.h"
#include "noise/spectrum.h"

using namespace gabor;

TEST(Seeding, MortonInterleavesBits) {
  EXPECT_EQ(spreadBits32(0b1011u), 0b1000101ull);
  // Cell (i, j) with the 2^31 bias: x bits on even positions, y bits on odd ones.
  const uint64_t m = morton2(3, 5);
  uint32_t x = 0, y = 0;
  for (int b = 0; b < 32; ++b) {
    x |= uint32_t((m >> (2 * b)) & 1u) << b;
    y |= uint32_t((m >> (2 * b + 1)) & 1u) << b;
  }
  EXPECT_EQ(x, 3u ^ 0x80000000u);
  EXPECT_EQ(y, 5u ^ 0x80000000u);
}

TEST(Seeding, NonperiodicSeedsAreUniqueInABlock) {
  std::set<uint32_t> seeds;
  for (int j = -128; j < 128; ++j)
    for (int i = -128; i < 128; ++i) seeds.insert(nonperiodicSeed2(i, j, 42u));
  EXPECT_EQ(seeds.size(), 256u * 256u);
}

TEST(Seeding, PeriodicSeedIsEquation16AndWraps) {
  const uint32_t P = 7, o = 1000;
  EXPECT_EQ(periodicSeed2(2, 3, P, o), 3u * P + 2u + o);
  for (int j = -20; j < 20; ++j)
    for (int i = -20; i < 20; ++i) {
      EXPECT_EQ(periodicSeed2(i, j, P, o), periodicSeed2(i + int(P), j, P, o));
      EXPECT_EQ(periodicSeed2(i, j, P, o), periodicSeed2(i, j - int(P), P, o));
    }
  EXPECT_EQ(periodicSeed2(0, 0, P, 0u), 1u);  // seed 0 becomes 1
}

// For every power-of-two shift up to 2^20 cells (along x, y and the diagonal) the shifted
// block of cells gets other seeds: at most a chance collision or two among 4096 cells.
TEST(Seeding, NonperiodicSeedsDoNotRepeatWithin2To20Cells) {
  for (int e = 0; e <= 20; ++e) {
    const int s = 1 << e;
    for (int dir = 0; dir < 3; ++dir) {
      const int sx = dir != 1 ? s : 0, sy = dir != 0 ? s : 0;
      int equal = 0;
      for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) equal += nonperiodicSeed2(i, j, 7u) == nonperiodicSeed2(i + sx, j + sy, 7u);
      EXPECT_LE(equal, 2) << "shift 2^" << e << " direction " << dir;
    }
  }
}

namespace {
// Correlation between noise values on a patch and on the patch shifted by `cells` cells.
double shiftedCorrelation(const GaborNoise2D& n, double cells) {
  const double cell = n.layers()[0].cellSize;
  std::vector<double> a, b;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const float x = float(0.37 * cell * i), y = float(0.41 * cell * j);
      a.push_back(n.evaluate(x, y));
      b.push_back(n.evaluate(float(x + cells * cell), y));
    }
  double ma = 0, mb = 0;
  for (std::size_t k = 0; k < a.size(); ++k) ma += a[k], mb += b[k];
  ma /= a.size(), mb /= b.size();
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    sab += (a[k] - ma) * (b[k] - mb);
    saa += (a[k] - ma) * (a[k] - ma);
    sbb += (b[k] - mb) * (b[k] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}
}  // namespace

// The same guarantee on the noise values: a patch and its copy 2^16 or 2^20 cells away
// are uncorrelated. A small kernel (a = 16, r ~ 0.06) keeps float positions precise
// 2^20 cells out. The periodic case shows the measurement does detect a repeat.
TEST(Seeding, NonperiodicNoiseValuesDoNotRepeat) {
  NoiseParams p;
  p.layers[0].a = 16.0f;
  p.layers[0].band = Band::anisotropic(20.0f, 0.5f);
  const GaborNoise2D noise(p);
  // 1600 samples with ~0.4 cell spacing: neighbours are correlated, so the effective
  // count is ~1600 / 6; the null correlation's spread is then ~1 / sqrt(270) ~ 0.06.
  EXPECT_LT(std::abs(shiftedCorrelation(noise, 65536.0)), 0.3);
  EXPECT_LT(std::abs(shiftedCorrelation(noise, 1048576.0)), 0.3);

  p.period = 64;
  const GaborNoise2D periodic(p);
  EXPECT_GT(shiftedCorrelation(periodic, 64.0), 0.999);
}

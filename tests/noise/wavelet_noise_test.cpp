// Wavelet noise (Cook & DeRose 2005): the computed filters against the paper's table, the
// tile's determinism and exact normalisation, gradients, unit variance, band-limitedness
// of the 2D tile and of the projected surface noise (against a plain slice), footprint
// band selection and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "noise/prng.h"
#include "noise/wavelet_noise.h"

namespace {

using gabor::Vec3;
using gabor::WaveletNoise;
using gabor::WaveletParams;

WaveletParams params(int bands, float frequency, int tile = 32, uint32_t seed = 3) {
  WaveletParams p;
  p.bands = bands;
  p.frequency = frequency;
  p.tileSize = tile;
  p.seed = seed;
  return p;
}

// Fraction of the energy of an N x N periodic image (mean removed) at radial frequency
// below kcut DFT bins; a separable direct DFT (N = 64: 0.5 M complex products per pass).
double lowFrequencyFraction(const std::vector<float>& img, int N, double kcut) {
  std::vector<std::complex<double>> tw(static_cast<std::size_t>(N)), a(img.size()), b(img.size());
  for (int k = 0; k < N; ++k) tw[std::size_t(k)] = std::polar(1.0, -2 * M_PI * k / N);
  double mean = 0;
  for (float v : img) mean += v / double(img.size());
  for (std::size_t i = 0; i < img.size(); ++i) a[i] = img[i] - mean;
  for (int y = 0; y < N; ++y)
    for (int k = 0; k < N; ++k) {
      std::complex<double> s = 0;
      for (int x = 0; x < N; ++x) s += a[std::size_t(y * N + x)] * tw[std::size_t((k * x) % N)];
      b[std::size_t(y * N + k)] = s;
    }
  double low = 0, total = 0;
  for (int k = 0; k < N; ++k)
    for (int l = 0; l < N; ++l) {
      std::complex<double> s = 0;
      for (int y = 0; y < N; ++y) s += b[std::size_t(y * N + k)] * tw[std::size_t((l * y) % N)];
      const int kk = k > N / 2 ? k - N : k, ll = l > N / 2 ? l - N : l;
      total += std::norm(s);
      if (std::sqrt(double(kk * kk + ll * ll)) < kcut) low += std::norm(s);
    }
  return low / total;
}

}  // namespace

// Our downsampling filter is computed (least-squares projection, wavelet_noise.h); the
// paper's Appendix tabulates it to 6 decimals. The 11 inner taps each side agree to
// rounding (5e-7 plus 1e-6 slack); the outermost holds the folded tail, which the paper
// folded slightly differently (0.000334 against our 0.000338), and its four neighbours
// differ by up to 8e-6 (the paper's own truncation).
TEST(WaveletFilters, DownsamplingFilterIsThePapersAndAProjection) {
  const double paper[16] = {0.000334, -0.001528, 0.000410, 0.003545, -0.000938, -0.008233, 0.002172, 0.019120,
                            -0.005040, -0.044412, 0.011655, 0.103311, -0.025936, -0.243780, 0.033979, 0.655340};
  const auto& a = gabor::waveletDownsampleFilter();
  double sum = 0;
  for (int k = 0; k < 32; ++k) sum += a[std::size_t(k)];
  EXPECT_NEAR(sum, 1.0, 1e-12);  // constants stay constants
  for (int k = 0; k < 16; ++k) {
    EXPECT_NEAR(a[std::size_t(k)], a[std::size_t(31 - k)], 1e-15) << k;  // symmetric about d = 1.5
    EXPECT_NEAR(a[std::size_t(k)], paper[k], k < 5 ? 1e-5 : 1.5e-6) << k;
  }
  // A projection: downsampling an upsampled sequence gives it back, up to the truncation
  // of the filter (its dropped tail is ~5e-4 per side before folding).
  gabor::Prng rng(2);
  for (int n : {8, 32}) {
    std::vector<float> r(static_cast<std::size_t>(n / 2)), fine(static_cast<std::size_t>(n)), back(static_cast<std::size_t>(n / 2));
    for (float& v : r) v = rng.uniform(-1, 1);
    gabor::waveletUpsample(r.data(), fine.data(), n, 1);
    gabor::waveletDownsample(fine.data(), back.data(), n, 1);
    for (int j = 0; j < n / 2; ++j) EXPECT_NEAR(back[std::size_t(j)], r[std::size_t(j)], 2e-3) << n << " " << j;
  }
}

TEST(WaveletTile, DeterministicPerSeedCachedAndExactlyNormalised) {
  const auto a = gabor::WaveletTile::get(5, 16, 3), b = gabor::WaveletTile::get(5, 16, 3);
  EXPECT_EQ(a.get(), b.get());  // cached
  const gabor::WaveletTile fresh(5, 16, 3), other(6, 16, 3);
  EXPECT_EQ(fresh.coefficients(), a->coefficients());  // deterministic
  int differ = 0;
  for (std::size_t i = 0; i < other.coefficients().size(); ++i) differ += other.coefficients()[i] != fresh.coefficients()[i];
  EXPECT_EQ(differ, int(other.coefficients().size()));
  for (int dims : {2, 3}) {
    const gabor::WaveletTile t(9, 32, dims);
    double mean = 1, var = 0;
    gabor::waveletTileMoments(t.coefficients(), 32, dims, mean, var);
    EXPECT_NEAR(mean, 0.0, 1e-6);
    EXPECT_NEAR(var, 1.0, 1e-5);
    // Raw variance per unit white noise (docs/NOISE.md): ~0.196 in 3D, ~0.28 in 2D; a
    // 32-tile's realisation scatters a few per cent (2D: 1024 coefficients).
    EXPECT_NEAR(t.rawVariance(), dims == 3 ? 0.196 : 0.28, dims == 3 ? 0.01 : 0.04) << dims;
  }
}

// Central differences, h = 1e-3 coefficient spacings of band 1. The quadratic B-spline
// sum is C1 and piecewise quadratic, so central differences are exact inside a piece and
// err by at most h/2 |jump of f''| across a knot: f'' jumps by <= 3 max|c| per axis
// (the weights' second derivatives are 1, -2, 1); max|c| = 12.6 for this tile (rms 3.0),
// times band 1's frequency 2: <= 0.04. Rounding adds eps |f| / h ~ 1e-3. Tolerance
// 0.04 + 1e-3 |g|, where |g| is ~10: a wrong factor or sign would miss by O(|g|).
TEST(WaveletNoise, GradientsMatchCentralDifferences) {
  const WaveletNoise n(params(2, 1.0f));
  gabor::Prng rng(7);
  const float h = 1e-3f;
  auto tol = [](float g) { return 4e-2f + 1e-3f * std::fabs(g); };
  for (int i = 0; i < 400; ++i) {
    // Band 1 has frequency 2: h / 2 in position is h in its coefficients.
    const Vec3 p{rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20)};
    const float hp = h / 2;
    float gx, gy;
    n.evaluateGrad(p.x, p.y, gx, gy);
    ASSERT_NEAR((n.evaluate(p.x + hp, p.y) - n.evaluate(p.x - hp, p.y)) / (2 * hp), gx, tol(gx)) << i;
    ASSERT_NEAR((n.evaluate(p.x, p.y + hp) - n.evaluate(p.x, p.y - hp)) / (2 * hp), gy, tol(gy)) << i;
    Vec3 g;
    n.evaluateGrad(p, g);
    ASSERT_NEAR((n.evaluate(Vec3{p.x, p.y, p.z + hp}) - n.evaluate(Vec3{p.x, p.y, p.z - hp})) / (2 * hp), g.z, tol(g.z));
    ASSERT_NEAR((n.evaluate(Vec3{p.x + hp, p.y, p.z}) - n.evaluate(Vec3{p.x - hp, p.y, p.z})) / (2 * hp), g.x, tol(g.x));
    const Vec3 nrm = gabor::normalize(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    Vec3 gp;
    n.evaluateProjected(p, nrm, &gp);
    for (const Vec3 d : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, nrm}) {
      const float fd = (n.evaluateProjected(p + hp * d, nrm) - n.evaluateProjected(p - hp * d, nrm)) / (2 * hp);
      // Still C1 and piecewise quadratic along a line, but up to 6^3 coefficients (not
      // 3^3) have knots near a point, so the knot-jump bound grows: 3x the tolerance.
      ASSERT_NEAR(fd, gabor::dot(gp, d), 3 * tol(gabor::dot(gp, d))) << i;
    }
  }
}

// Single band: the tile's normalisation makes the variance over a period exactly 1, so
// this checks evaluation against the moments' formula: 2^14 random points, sample
// variance to sqrt((kurtosis - 1) / N) ~ 1.1 % (near-Gaussian); bound 5 %. Six bands with
// gain 0.7: the bands are nearly uncorrelated (disjoint octaves), measured 0.99-1.00.
// Projected: kWaveletProjectedVariance holds for random normals; per normal it varies by
// up to 4 %; bound 7 %.
TEST(WaveletNoise, UnitVarianceAndZeroMean) {
  const int N = 1 << 14;
  auto check = [&](const char* what, auto f) {
    gabor::Prng rng(21);
    double s = 0, s2 = 0;
    for (int i = 0; i < N; ++i) {
      const double v = f(rng);
      s += v, s2 += v * v;
    }
    const double mean = s / N;
    EXPECT_NEAR(mean, 0.0, 0.05) << what;  // 1 / sqrt(N) = 0.008, correlated neighbours aside
    EXPECT_NEAR(s2 / N - mean * mean, 1.0, 0.05) << what;
  };
  const WaveletNoise one(params(1, 1.0f));
  check("2D", [&](gabor::Prng& r) { return one.evaluate(r.uniform(0, 32), r.uniform(0, 32)); });
  check("3D", [&](gabor::Prng& r) { return one.evaluate(Vec3{r.uniform(0, 32), r.uniform(0, 32), r.uniform(0, 32)}); });
  WaveletParams six = params(6, 0.25f);
  six.gain = 0.7f;
  const WaveletNoise multi(six);
  check("2D bands", [&](gabor::Prng& r) { return multi.evaluate(r.uniform(0, 500), r.uniform(0, 500)); });
  check("3D bands", [&](gabor::Prng& r) { return multi.evaluate(Vec3{r.uniform(0, 500), r.uniform(0, 500), r.uniform(0, 500)}); });
  const WaveletNoise proj(params(1, 1.0f));
  check("projected", [&](gabor::Prng& r) {
    const Vec3 nrm = gabor::normalize(Vec3{r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1) + 0.01f});
    return proj.evaluateProjected(Vec3{r.uniform(0, 32), r.uniform(0, 32), r.uniform(0, 32)}, nrm);
  });
}

// One band lives in [1/4, 1/2] cycles per coefficient. Sampled at 2 points per
// coefficient over one 32-coefficient tile period the image is periodic (no leakage): the
// band is DFT bins 8-16, and half its lower edge is bin 4. The 2D tile has almost nothing
// below it (measured < 1e-4). A slice z = const of the 3D noise collects every k_z, so its
// low frequencies fill in (measured 5-7 % below bin 4); the projected noise keeps the band
// limit (measured 0.8-0.9 %).
TEST(WaveletNoise, TwoDTileAndProjectedNoiseAreBandLimitedUnlikeASlice) {
  const WaveletNoise n(params(1, 1.0f, 32, 4));
  std::vector<float> tile2(64 * 64), slice(64 * 64), projected(64 * 64);
  int differ = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double q[3] = {0.5 * x, 0.5 * y, 7.37};
      const std::size_t i = std::size_t(y * 64 + x);
      tile2[i] = n.band2(q[0], q[1], nullptr, nullptr);
      slice[i] = n.band3(q, nullptr);
      projected[i] = n.bandProjected(q, Vec3{0, 0, 1}, nullptr);
      differ += std::fabs(slice[i] - projected[i]) > 0.1f;
    }
  EXPECT_GT(differ, 64 * 64 / 2);
  const double f2 = lowFrequencyFraction(tile2, 64, 4), fs = lowFrequencyFraction(slice, 64, 4),
               fp = lowFrequencyFraction(projected, 64, 4);
  EXPECT_LT(f2, 1e-3);
  EXPECT_GT(fs, 0.03);
  EXPECT_LT(fp, 0.02);
  EXPECT_LT(fp, fs / 3);
}

TEST(WaveletNoise, FootprintDropsTheBandsFinerThanIt) {
  WaveletNoise n(params(5, 2.0f));
  EXPECT_EQ(n.bandCount(0.0), 5.0);
  EXPECT_DOUBLE_EQ(n.bandCount(0.5), 1.0);   // f len = 1: band 0 reaches Nyquist, band 1 aliases
  EXPECT_DOUBLE_EQ(n.bandCount(0.125), 3.0);
  EXPECT_EQ(n.bandCount(1e-9), 5.0);
  EXPECT_EQ(n.bandCount(10.0), 0.0);
  EXPECT_EQ(n.bandCount(NAN), 0.0);
  EXPECT_EQ(n.bandCount(gabor::Footprint{{0.25f, 0, 0}, {0, 0.1f, 0}}, 0.5f), 2.0);  // len = 2 sigma max = 0.25
  EXPECT_EQ(n.bandCount(gabor::Footprint{{0.25f, 0, 0}, {0, 0.1f, 0}}, 0.0f), 5.0);  // no filter
  EXPECT_EQ(n.bandsEvaluated(2.0), 2);
  EXPECT_EQ(n.bandsEvaluated(2.5), 3);
  // Gain 0.5: weights^2 1, 1/4, 1/16, ... of 1 + 1/4 + ... + 1/256.
  const double total = (1 - std::pow(0.25, 5)) / 0.75;
  EXPECT_NEAR(n.clampedVariance(2.0), 1.25 / total, 1e-6);
  EXPECT_NEAR(n.clampedVariance(5.0), 1.0, 1e-6);
  const Vec3 p{0.3f, -1.7f, 2.2f};
  EXPECT_NEAR(n.bands3(p, 2.0, nullptr), n.bands3(p, 2.0, nullptr), 0.0);
  EXPECT_EQ(n.bands3(p, 0.0, nullptr), 0.0f);
  // Continuous in the footprint: just above an integer count the fade weight is 0.
  EXPECT_FLOAT_EQ(n.bands3(p, 2.01, nullptr), n.bands3(p, 2.0, nullptr));
  EXPECT_FLOAT_EQ(n.bandsProjected(p, Vec3{0, 0, 1}, 3.99, nullptr), n.bandsProjected(p, Vec3{0, 0, 1}, 4.0, nullptr));
  // A degenerate normal falls back to the 3D noise; NaN positions give the mean.
  EXPECT_EQ(n.evaluateProjected(p, Vec3{0, 0, 0}), n.evaluate(p));
  EXPECT_EQ(n.evaluate(Vec3{NAN, 0, 0}), 0.0f);
  EXPECT_EQ(n.evaluate(NAN, 0.0f), 0.0f);
  // Explicit weights: a zero weight drops its band.
  WaveletParams w = params(3, 1.0f);
  w.weights = {1.0f, 0.0f, 1.0f};
  EXPECT_NEAR(WaveletNoise(w).clampedVariance(2.0), 0.5, 1e-6);
}

TEST(WaveletNoise, ImpossibleParametersAreRejected) {
  auto field = [](WaveletParams p) {
    try {
      WaveletNoise n(p);
    } catch (const gabor::ParamError& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  WaveletParams p;
  p.bands = 0;
  EXPECT_EQ(field(p), "/bands");
  p = {}, p.bands = 25;
  EXPECT_EQ(field(p), "/bands");
  p = {}, p.gain = 0.0f;
  EXPECT_EQ(field(p), "/gain");
  p = {}, p.gain = 1.5f;
  EXPECT_EQ(field(p), "/gain");
  p = {}, p.tileSize = 33;
  EXPECT_EQ(field(p), "/tile_size");
  p = {}, p.tileSize = 4;
  EXPECT_EQ(field(p), "/tile_size");
  p = {}, p.tileSize = 512;
  EXPECT_EQ(field(p), "/tile_size");
  p = {}, p.frequency = NAN;
  EXPECT_EQ(field(p), "/frequency");
  p = {}, p.frequency = 1e6f, p.bands = 10;
  EXPECT_EQ(field(p), "/frequency");
  p = {}, p.weights = {1.0f, 2.0f};
  EXPECT_EQ(field(p), "/weights");  // 2 weights, 4 bands
  p = {}, p.bands = 2, p.weights = {1.0f, -2.0f};
  EXPECT_EQ(field(p), "/weights/1");
  p = {}, p.bands = 2, p.weights = {0.0f, 0.0f};
  EXPECT_EQ(field(p), "/weights");
}

// The FFT reference noise (white noise filtered to a target spectrum): its averaged
// periodogram converges to the target, its variance is the target's integral, and bad
// targets are refused.
#include "imageio/spectral_synthesis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "imageio/periodogram.h"

namespace {

using gt::io::Image;

// Two Gaussian blobs at +-mu (an anisotropic, band-limited spectrum, even as a real
// image's must be), of total integral `variance`.
struct Blobs {
  double mux = 0.11, muy = -0.06, s = 0.02, variance = 2.0;
  double operator()(double fx, double fy) const {
    auto g = [&](double x, double y) { return std::exp(-(x * x + y * y) / (2 * s * s)); };
    return variance / (2.0 * 2.0 * M_PI * s * s) * (g(fx - mux, fy - muy) + g(fx + mux, fy + muy));
  }
};

}  // namespace

TEST(SpectralSynthesis, AveragedPeriodogramAndVarianceMatchTheTarget) {
  // Not square, so a transposed or mirrored filter would put the blobs elsewhere.
  const int W = 128, H = 96, R = 16, B = 8;
  const Blobs target;
  const Image S = gt::io::sampleSpectrum(W, H, 1.0, target);
  const gt::io::SpectralSynthesis synth(S, 1.0);
  // The Riemann sum of the target over the frequency grid (df = 1/W x 1/H): the blobs
  // are ~2.5 samples wide in x, so it equals the integral to rounding.
  EXPECT_NEAR(synth.variance(), target.variance, 1e-3 * target.variance);

  Image mean(W, H, {"Y"});
  double meanSquare = 0.0;
  for (int r = 0; r < R; ++r) {
    const Image x = synth.realise(100 + r);
    ASSERT_EQ(x.width, W);
    ASSERT_EQ(x.height, H);
    ASSERT_EQ(x.channels, 1);
    for (float v : x.pixels) meanSquare += double(v) * v / (double(W) * H * R);
    const Image p = gt::io::periodogram(x, 1.0);
    for (std::size_t i = 0; i < p.pixels.size(); ++i) mean.pixels[i] += p.pixels[i] / R;
  }
  // The mean square of R images is sum_k P_k df^2 averaged over R (Parseval); each P_k is
  // S_k |w_k|^2 with |w_k|^2 exponential (variance 1), P_k = P_-k: so its variance is
  // 2 sum_k S_k^2 df^4 / R. Five standard deviations.
  double sumS = 0, sumS2 = 0;
  for (float s : S.pixels) sumS += s, sumS2 += double(s) * s;
  const double df2 = 1.0 / (double(W) * H), sd = std::sqrt(2.0 * sumS2 / R) * df2;
  EXPECT_NEAR(meanSquare, sumS * df2, 5.0 * sd) << "sd " << sd;

  // The averaged periodogram against S in 8x8 blocks. Block error variance: the block
  // mean of R exponential-scaled values, sum_k S_k^2 / (R B^4) (no block holds both f and
  // -f here: the blobs are away from DC). Its expected relative L2 `floor`; 2x allows the
  // fluctuation of a sum over the ~20 blocks that carry the energy, while a wrong scale
  // (x2), orientation or layout gives >= 100 %.
  double num = 0, den = 0, floor2 = 0;
  for (int by = 0; by < H / B; ++by)
    for (int bx = 0; bx < W / B; ++bx) {
      double est = 0, ref = 0, ref2 = 0;
      for (int j = 0; j < B; ++j)
        for (int i = 0; i < B; ++i) {
          const int px = bx * B + i, py = by * B + j;
          est += mean.at(px, py, 0) / (B * B);
          ref += S.at(px, py, 0) / (B * B);
          ref2 += double(S.at(px, py, 0)) * S.at(px, py, 0);
        }
      num += (est - ref) * (est - ref);
      den += ref * ref;
      floor2 += ref2 / (double(R) * B * B * B * B);
    }
  const double err = std::sqrt(num / den), floor = std::sqrt(floor2 / den);
  EXPECT_LT(err, 2.0 * floor) << "relative L2 " << err << ", expected from R = 16: " << floor;
  EXPECT_GT(err, 0.3 * floor) << "suspiciously exact: " << err;  // it is a random estimate
}

TEST(SpectralSynthesis, SeedsGiveRepeatableDistinctImages) {
  const Image S = gt::io::sampleSpectrum(64, 64, 0.5, Blobs{0.3, 0.2, 0.05, 1.0});
  const gt::io::SpectralSynthesis synth(S, 0.5);
  const Image a = synth.realise(7), b = synth.realise(7), c = synth.realise(8);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
}

TEST(SpectralSynthesis, RefusesBadTargets) {
  Image S(16, 16, {"Y"});
  EXPECT_THROW(gt::io::SpectralSynthesis(S, 1.0), std::invalid_argument);  // no energy
  S.at(3, 4, 0) = 1.0f;
  EXPECT_THROW(gt::io::SpectralSynthesis(S, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(gt::io::SpectralSynthesis(S, 1.0));
  S.at(5, 5, 0) = -1.0f;
  EXPECT_THROW(gt::io::SpectralSynthesis(S, 1.0), std::invalid_argument);
  S.at(5, 5, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(gt::io::SpectralSynthesis(S, 1.0), std::invalid_argument);
  EXPECT_THROW(gt::io::SpectralSynthesis(Image(4, 4, {"R", "G"}), 1.0), std::invalid_argument);
}

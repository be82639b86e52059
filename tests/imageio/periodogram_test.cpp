#include "imageio/periodogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using gt::io::Image;

namespace {

double meanSquare(const Image& img) {
  double s = 0.0;
  for (float v : img.pixels) s += double(v) * v;
  return s / img.pixels.size();
}

double psdSum(const Image& psd, double spacing) {
  const double df2 = 1.0 / (psd.width * spacing) / (psd.height * spacing);
  double s = 0.0;
  for (float v : psd.pixels) s += v;
  return s * df2;
}

}  // namespace

// A non-square image and a spacing != 1 catch swapped axes and missing scale factors.
TEST(Periodogram, CosinePeaksAtItsFrequencyWithTheRightPower) {
  const int W = 64, H = 32, kx = 5, ky = 3;
  const double spacing = 0.5, A = 1.5;
  Image img(W, H, {"Y"});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      img.at(x, y, 0) = float(A * std::cos(2.0 * M_PI * (double(kx) * x / W + double(ky) * y / H)));
  const Image psd = gt::io::periodogram(img, spacing);
  ASSERT_EQ(psd.width, W);
  ASSERT_EQ(psd.height, H);
  // DFT of a cos: two lines of magnitude A N / 2, so S_hat = spacing^2 N A^2 / 4 at +-k.
  const double peak = spacing * spacing * W * H * A * A / 4.0;
  const int px = W / 2 + kx, py = H / 2 + ky, qx = W / 2 - kx, qy = H / 2 - ky;
  EXPECT_NEAR(psd.at(px, py, 0), peak, 1e-4 * peak);
  EXPECT_NEAR(psd.at(qx, qy, 0), peak, 1e-4 * peak);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (!((x == px && y == py) || (x == qx && y == qy))) {
        ASSERT_LT(psd.at(x, y, 0), 1e-6 * peak) << "leak at " << x << "," << y;
      }
  // The peak's frequency in cycles per unit: k / (N spacing).
  EXPECT_DOUBLE_EQ((px - W / 2) / (W * spacing), kx / (W * spacing));
  EXPECT_NEAR(psdSum(psd, spacing), meanSquare(img), 1e-4 * meanSquare(img));
}

TEST(Periodogram, OddSizesPutDcAtHalfTheSizeRoundedDown) {
  // Like numpy's fftshift: DC at (W/2, H/2) in integer division, frequency index px - W/2.
  const int W = 15, H = 9, kx = 2, ky = 1;
  Image img(W, H, {"Y"});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      img.at(x, y, 0) = float(std::cos(2.0 * M_PI * (double(kx) * x / W + double(ky) * y / H)));
  const Image psd = gt::io::periodogram(img, 1.0);
  const double peak = W * H / 4.0;
  EXPECT_NEAR(psd.at(7 + kx, 4 + ky, 0), peak, 1e-4 * peak);
  EXPECT_NEAR(psd.at(7 - kx, 4 - ky, 0), peak, 1e-4 * peak);
  EXPECT_LT(psd.at(7, 4, 0), 1e-6 * peak);  // zero mean: no DC
}

TEST(Periodogram, ParsevalHoldsForRandomData) {
  const int W = 48, H = 40;  // not powers of two
  const double spacing = 2.0;
  Image img(W, H, {"Y"});
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 3.0f);  // non-zero mean: DC included
  for (float& v : img.pixels) v = u(rng);
  const Image psd = gt::io::periodogram(img, spacing);
  const double ms = meanSquare(img);
  EXPECT_NEAR(psdSum(psd, spacing), ms, 1e-4 * ms);
  // DC sits at the centre and holds spacing^2 N mean^2.
  double mean = 0.0;
  for (float v : img.pixels) mean += v;
  mean /= img.pixels.size();
  const double dc = spacing * spacing * W * H * mean * mean;
  EXPECT_NEAR(psd.at(W / 2, H / 2, 0), dc, 1e-4 * dc);
}

TEST(Periodogram, RejectsBadSpacing) {
  Image img(4, 4, {"Y"});
  EXPECT_THROW(gt::io::periodogram(img, 0.0), std::invalid_argument);
  EXPECT_THROW(gt::io::periodogram(img, std::nan("")), std::invalid_argument);
  EXPECT_THROW(gt::io::periodogram(Image(), 1.0), std::invalid_argument);
}

TEST(RadialAverage, WhiteNoiseIsFlat) {
  const int N = 256, bins = 32;
  const double spacing = 0.25, s = 2.0;
  Image img(N, N, {"Y"});
  std::mt19937 rng(12345);
  std::normal_distribution<float> g(0.0f, float(s));
  for (float& v : img.pixels) v = g(rng);
  const auto radial = gt::io::radialAverage(gt::io::periodogram(img, spacing), spacing, bins);
  ASSERT_EQ(int(radial.size()), bins);
  // White noise of variance s^2 sampled every h has the flat PSD s^2 h^2 up to Nyquist.
  const double expected = s * s * spacing * spacing;
  const double binWidth = 0.5 / spacing / bins;
  for (int b = 0; b < bins; ++b) {
    const auto& bin = radial[b];
    EXPECT_NEAR(bin.frequency, (b + 0.5) * binWidth, 1e-12);
    ASSERT_GT(bin.samples, 10);
    // Each periodogram ordinate is S times an Exp(1) variable (relative sd 1); ordinates come
    // in Hermitian pairs, so a bin of n samples averages n/2 independent ones: relative sd
    // sqrt(2/n). 5 sd with a fixed seed cannot fail by chance in practice.
    const double tol = 5.0 * std::sqrt(2.0 / bin.samples) * expected;
    EXPECT_NEAR(bin.meanPsd, expected, tol) << "bin " << b << " (" << bin.samples << " samples)";
  }
  // The annuli cover the inscribed disc: pi (N/2)^2 samples in all, to within a perimeter.
  int total = 0;
  for (const auto& bin : radial) total += bin.samples;
  EXPECT_NEAR(total, M_PI * (N / 2) * (N / 2), 4.0 * M_PI * (N / 2));
}

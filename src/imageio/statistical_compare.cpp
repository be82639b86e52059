#include "imageio/statistical_compare.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gt::io {
namespace {

void requireSameShape(const Image& a, const Image& b, const char* what) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::invalid_argument(std::string(what) + ": images differ in size or channels");
}

// One channel's two-sided p-value; zero variance only matches the mean itself (within
// its storage rounding r).
double channelP(double x, double mean, double variance, int renders, double r) {
  if (!std::isfinite(x)) return 0.0;
  const double rounding = r * std::fabs(mean);
  if (variance <= 0.0)
    return std::fabs(x - mean) <= std::max(rounding, 1e-6 * std::max(1.0, std::fabs(mean))) ? 1.0 : 0.0;
  const double t = (x - mean) / std::sqrt(variance * (1.0 + 1.0 / renders) + rounding * rounding / 3.0);
  return studentTwoSidedP(t, renders - 1);
}

}  // namespace

ReferenceMoments momentsOf(const std::vector<Image>& renders) {
  if (renders.size() < 2) throw std::invalid_argument("momentsOf: needs at least 2 renders");
  ReferenceMoments m;
  m.renders = int(renders.size());
  m.mean = Image(renders[0].width, renders[0].height, renders[0].channelNames);
  m.variance = m.mean;
  for (const Image& r : renders) requireSameShape(r, renders[0], "momentsOf");
  const double n = double(renders.size());
  for (std::size_t i = 0; i < m.mean.pixels.size(); ++i) {
    double sum = 0;
    for (const Image& r : renders) sum += r.pixels[i];
    const double mean = sum / n;
    double ss = 0;
    for (const Image& r : renders) ss += (r.pixels[i] - mean) * (r.pixels[i] - mean);  // two-pass: no cancellation
    m.mean.pixels[i] = float(mean);
    m.variance.pixels[i] = float(ss / (n - 1));
  }
  return m;
}

double studentTwoSidedP(double t, int dof) {
  if (dof < 1) throw std::invalid_argument("studentTwoSidedP: dof must be >= 1");
  if (!std::isfinite(t)) return std::isnan(t) ? 1.0 : 0.0;
  const double theta = std::atan(std::fabs(t) / std::sqrt(double(dof)));
  const double c = std::cos(theta), s = std::sin(theta), c2 = c * c;
  double inside;  // A(t|dof) = P(|T| < |t|)
  if (dof % 2 == 1) {
    // 26.7.3: (2/pi) (theta + s c (1 + 2/3 c^2 + 2.4/(3.5) c^4 + ... to c^(dof-3))).
    double term = 1.0, sum = dof > 1 ? 1.0 : 0.0;
    for (int k = 2; k <= dof - 3; k += 2) {
      term *= c2 * k / (k + 1);
      sum += term;
    }
    inside = 2.0 / 3.14159265358979323846 * (theta + s * c * sum);
  } else {
    // 26.7.4: s (1 + 1/2 c^2 + 1.3/(2.4) c^4 + ... to c^(dof-2)).
    double term = 1.0, sum = 1.0;
    for (int k = 1; k <= dof - 3; k += 2) {
      term *= c2 * k / (k + 1);
      sum += term;
    }
    inside = s * sum;
  }
  return std::clamp(1.0 - inside, 0.0, 1.0);
}

double sidakLevel(double alpha, std::size_t n) {
  // 1 - (1 - alpha)^(1/n) without cancellation.
  return -std::expm1(std::log1p(-alpha) / double(std::max<std::size_t>(n, 1)));
}

StatisticalComparison compareStatistically(const Image& test, const ReferenceMoments& ref, double alpha, int block) {
  requireSameShape(test, ref.mean, "compareStatistically");
  requireSameShape(test, ref.variance, "compareStatistically");
  if (ref.renders < 2) throw std::invalid_argument("compareStatistically: the reference needs M >= 2 renders");
  if (block < 1) throw std::invalid_argument("compareStatistically: block must be >= 1");
  const int W = test.width, H = test.height, C = test.channels, M = ref.renders;
  StatisticalComparison out;
  out.pixels = std::size_t(W) * H;
  out.pixelLevel = sidakLevel(alpha, out.pixels * C);
  out.pValue = Image(W, H, {"p"});
  out.difference = Image(W, H, test.channelNames);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double least = 1.0;
      for (int c = 0; c < C; ++c) {
        const double v = test.at(x, y, c), mu = ref.mean.at(x, y, c);
        out.difference.at(x, y, c) = float(v - mu);
        least = std::min(least, channelP(v, mu, ref.variance.at(x, y, c), M, ref.relativeRounding));
      }
      out.pValue.at(x, y, 0) = float(least);
      if (least < out.pixelLevel) ++out.pixelsFailed;
    }
  const int bw = W / block, bh = H / block;
  out.blocks = std::size_t(bw) * bh;
  out.blockLevel = sidakLevel(alpha, out.blocks * C);
  const double n = double(block) * block;
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      double least = 1.0;
      for (int c = 0; c < C; ++c) {
        double sx = 0, smu = 0, svar = 0;
        for (int j = 0; j < block; ++j)
          for (int i = 0; i < block; ++i) {
            const int x = bx * block + i, y = by * block + j;
            sx += test.at(x, y, c);
            smu += ref.mean.at(x, y, c);
            svar += ref.variance.at(x, y, c);
          }
        // Stored means' rounding does not average out over a block: where the image is
        // flat every pixel's mean rounds the same way. Keep it whole.
        least = std::min(least, channelP(sx / n, smu / n, svar / (n * n), M, ref.relativeRounding));
      }
      if (least < out.blockLevel) ++out.blocksFailed;
      if (least < out.worstBlockP) {
        out.worstBlockP = least;
        out.worstBlockX = bx;
        out.worstBlockY = by;
      }
    }
  return out;
}

}  // namespace gt::io

#include "noise/intensity_filter.h"

#include <cmath>

namespace gabor {
namespace {

// P(|c| < r) for c ~ N(0, diag(l1, l2)) in 2D (the covariance's eigenvalues: the disc is
// rotation invariant). In polar coordinates the radial integral is closed,
// (1 - e^{-r^2 q / 2}) / q with q = cos^2 / l1 + sin^2 / l2; the angular one is smooth and
// symmetric in each quadrant, so midpoints over a quarter turn converge fast (16 agree
// with 4096 to 1e-12 up to anisotropy 100:1).
double discProbability(double l1, double l2, double r) {
  constexpr int kAngles = 16;
  double sum = 0.0;
  for (int k = 0; k < kAngles; ++k) {
    const double th = 0.5 * M_PI * (k + 0.5) / kAngles, c = std::cos(th), s = std::sin(th);
    const double q = c * c / l1 + s * s / l2;
    sum += -std::expm1(-0.5 * r * r * q) / q;
  }
  return sum / kAngles / std::sqrt(l1 * l2);
}

// The same in 3D with a third axis of variance sn2: the disc probability of the slice at
// height z (radius sqrt(r^2 - z^2), 0 beyond r), averaged over z ~ N(0, sn2) by 6-point
// Gauss-Hermite (symmetric: 3 evaluations; within 1e-3 relative of a 2000-height
// quadrature for the default cutoff's kernels, 1e-5 for narrower ones).
double ballProbability(double l1, double l2, double sn2, double r) {
  constexpr double kNode[3] = {0.4360774119276165, 1.3358490740136970, 2.3506049736744923};
  constexpr double kWeight[3] = {0.7246295952243925, 0.1570673203228566, 0.0045300099055088};
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double z = std::sqrt(2.0 * sn2) * kNode[k], rz2 = r * r - z * z;
    if (rz2 > 0.0) sum += 2.0 * kWeight[k] * discProbability(l1, l2, std::sqrt(rz2));
  }
  return sum / std::sqrt(M_PI);
}

double keptFraction(double s00, double s01, double s11, double sn2, double r, bool ball) {
  const double mean = 0.5 * (s00 + s11), d = std::sqrt(0.25 * (s00 - s11) * (s00 - s11) + s01 * s01);
  const double l1 = mean + d, l2 = std::max(mean - d, 1e-300);
  return ball ? ballProbability(l1, l2, sn2, r) : discProbability(l1, l2, r);
}

}  // namespace

IntensityProfile IntensityProfile::of(double weight, double lambdaEW2, double K, double a, double r, bool window,
                                      bool ball) {
  // int |g|^2 and its second moment over the disc or ball: |g|^2 = K^2 e^{-2 pi a^2 rho^2}
  // W(rho)^2, W the fast mode's window (1 - rho^2 / r^2)^2 or 1.
  constexpr int kSteps = 512;
  double i0 = 0.0, i2 = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double rho = r * (k + 0.5) / kSteps, t = 1.0 - rho * rho / (r * r);
    const double w = window ? t * t : 1.0;
    const double shell = ball ? 4.0 * M_PI * rho * rho : 2.0 * M_PI * rho;
    const double g2 = K * K * std::exp(-2.0 * M_PI * a * a * rho * rho) * w * w * shell * (r / kSteps);
    i0 += g2;
    i2 += g2 * rho * rho;
  }
  IntensityProfile p;
  p.ez2 = weight * weight * lambdaEW2 * i0;
  p.s2 = i0 > 0.0 ? i2 / i0 / (ball ? 3.0 : 2.0) : 0.0;
  p.r = r;
  p.ball = ball;
  p.kept0 = p.s2 > 0.0 ? keptFraction(p.s2, 0.0, p.s2, p.s2, r, ball) : 1.0;
  return p;
}

double IntensityProfile::missing(const Jacobian2& J, double sigma) const {
  // The footprint's covariance in the plane (Eq. 17's Gaussian of width sigma pixels
  // through J), plus the kernel's own spread.
  const double f00 = sigma * sigma * (J.j00 * J.j00 + J.j01 * J.j01);
  const double f01 = sigma * sigma * (J.j00 * J.j10 + J.j01 * J.j11);
  const double f11 = sigma * sigma * (J.j10 * J.j10 + J.j11 * J.j11);
  const double trace = f00 + f11;
  if (!(ez2 > 0.0) || !(s2 > 0.0) || std::isnan(trace + f01)) return 0.0;
  if (!std::isfinite(trace + f01)) return ez2;  // an infinite footprint keeps nothing
  // Footprints far inside r lose nothing measurable (below 2e-4 of E|z|^2).
  if (trace < 1e-3 * r * r) return 0.0;
  const double kept = keptFraction(f00 + s2, f01, f11 + s2, s2, r, ball);
  return ez2 * std::max(0.0, 1.0 - kept / kept0);
}

double footprintMeanIntensity2(const std::vector<PlaneKernels>& groups, const Jacobian2& J, double sigma) {
  constexpr double kTwoPi = 6.283185307179586;
  double total = 0.0;
  for (std::size_t gi = 0; gi < groups.size(); ++gi)
    for (std::size_t gj = gi; gj < groups.size(); ++gj) {
      const PlaneKernels& A = groups[gi];
      const PlaneKernels& B = groups[gj];
      const double ai = M_PI * A.a * A.a, aj = M_PI * B.a * B.a, sum = ai + aj;
      const PixelFilter filter(std::sqrt(A.a * A.a + B.a * B.a), J, sigma);
      if (filter.killsAll()) continue;
      const double piA2 = M_PI * filter.a() * filter.a();
      for (std::size_t i = 0; i < A.amp.size(); ++i)
        for (std::size_t j = gi == gj ? i : 0; j < B.amp.size(); ++j) {
          const double dx = A.cx[i] - B.cx[j], dy = A.cy[i] - B.cy[j];
          const double mx = (ai * A.cx[i] + aj * B.cx[j]) / sum, my = (ai * A.cy[i] + aj * B.cy[j]) / sum;
          const double theta = kTwoPi * (A.fx[i] * (mx - A.cx[i]) + A.fy[i] * (my - A.cy[i])) -
                               kTwoPi * (B.fx[j] * (mx - B.cx[j]) + B.fy[j] * (my - B.cy[j])) + A.theta[i] - B.theta[j];
          double ux, uy, kScale;
          filter.apply(A.fx[i] - B.fx[j], A.fy[i] - B.fy[j], ux, uy, kScale);
          // The filtered product at the point (x = 0): centre m, so x - m = -m.
          const double v = A.amp[i] * B.amp[j] * std::exp(-ai * aj / sum * (dx * dx + dy * dy)) * kScale *
                           std::exp(-piA2 * (mx * mx + my * my)) * std::cos(-kTwoPi * (ux * mx + uy * my) + theta);
          // Pairs (i, j) and (j, i) are conjugates: the real part twice, the diagonal once.
          total += (gi == gj && i == j) ? v : 2.0 * v;
        }
    }
  return total;
}

}  // namespace gabor

#include "noise/filter.h"

#include <cmath>

namespace gabor {

PixelFilter::PixelFilter(double a, const Jacobian2& J, double sigma) : a_(a) {
  const double e[4] = {J.j00, J.j01, J.j10, J.j11};
  for (double v : e)
    if (!std::isfinite(v) || std::abs(v) > kMaxFootprint) {
      kill_ = true;
      return;
    }
  if (!std::isfinite(sigma) || sigma <= 0.0 || (J.j00 == 0 && J.j01 == 0 && J.j10 == 0 && J.j11 == 0)) {
    nothing_ = true;
    beta_ = 1.0, S00_ = S11_ = 1.0;  // apply() is then the identity with amp 1
    return;
  }
  // A = Sigma_F^-1 = 4 pi^2 sigma^2 J J^T (symmetric: A01 = A10).
  const double c = 4.0 * M_PI * M_PI * sigma * sigma;
  const double A00 = c * (J.j00 * J.j00 + J.j01 * J.j01);
  const double A01 = c * (J.j00 * J.j10 + J.j01 * J.j11);
  const double A11 = c * (J.j10 * J.j10 + J.j11 * J.j11);
  beta_ = 2.0 * M_PI / (a * a);  // Sigma_G^-1 = beta I
  // Sigma_FG = (A + beta I)^-1, positive definite since beta > 0.
  const double M00 = A00 + beta_, M01 = A01, M11 = A11 + beta_;
  const double det = M00 * M11 - M01 * M01;
  if (!(det > 0.0) || !std::isfinite(det)) {
    kill_ = true;
    return;
  }
  S00_ = M11 / det, S01_ = -M01 / det, S11_ = M00 / det;
  // (Sigma_F + Sigma_G)^-1 = A Sigma_FG beta: the matrix T = A Sigma_FG of the quadratic form.
  T00_ = A00 * S00_ + A01 * S01_, T01_ = A00 * S01_ + A01 * S11_;
  T10_ = A01 * S00_ + A11 * S01_, T11_ = A01 * S01_ + A11 * S11_;
  const double a2p = 2.0 * M_PI / std::sqrt(det);  // 2 pi sqrt(det Sigma_FG)
  a_ = std::sqrt(a2p);
  amp_ = a2p / (a * a);
}

FilteredKernel filterKernel(double K, double a, double F0, double w0, const Jacobian2& J, double sigma) {
  const PixelFilter f(a, J, sigma);
  if (f.killsAll()) return {0.0, a, F0, w0};
  if (f.nothing()) return {K, a, F0, w0};
  double ux, uy, kScale;
  f.apply(F0 * std::cos(w0), F0 * std::sin(w0), ux, uy, kScale);
  return {K * kScale, f.a(), std::hypot(ux, uy), (ux == 0.0 && uy == 0.0) ? w0 : std::atan2(uy, ux)};
}

double filteredKernelEnergy(const FilteredKernel& k) {
  if (k.K == 0.0) return 0.0;
  return k.K * k.K / (4.0 * k.a * k.a) * (1.0 + std::exp(-2.0 * M_PI * k.F0 * k.F0 / (k.a * k.a)));
}

}  // namespace gabor

#include "noise/filter.h"

#include <cmath>

namespace gabor {

FilteredKernel filterKernel(double K, double a, double F0, double w0, const Jacobian2& J, double sigma) {
  const double e[4] = {J.j00, J.j01, J.j10, J.j11};
  for (double v : e)
    if (!std::isfinite(v) || std::abs(v) > kMaxFootprint) return {0.0, a, F0, w0};
  if (!std::isfinite(sigma) || sigma <= 0.0) return {K, a, F0, w0};
  // A = Sigma_F^-1 = 4 pi^2 sigma^2 J J^T (symmetric: A01 = A10).
  const double c = 4.0 * M_PI * M_PI * sigma * sigma;
  const double A00 = c * (J.j00 * J.j00 + J.j01 * J.j01);
  const double A01 = c * (J.j00 * J.j10 + J.j01 * J.j11);
  const double A11 = c * (J.j10 * J.j10 + J.j11 * J.j11);
  const double beta = 2.0 * M_PI / (a * a);  // Sigma_G^-1 = beta I
  // Sigma_FG = (A + beta I)^-1, positive definite since beta > 0.
  const double M00 = A00 + beta, M01 = A01, M11 = A11 + beta;
  const double det = M00 * M11 - M01 * M01;
  if (!(det > 0.0) || !std::isfinite(det)) return {0.0, a, F0, w0};
  const double S00 = M11 / det, S01 = -M01 / det, S11 = M00 / det;
  const double mx = F0 * std::cos(w0), my = F0 * std::sin(w0);
  // mu_FG = Sigma_FG beta mu_G.
  const double ux = beta * (S00 * mx + S01 * my), uy = beta * (S01 * mx + S11 * my);
  // (Sigma_F + Sigma_G)^-1 = A Sigma_FG beta; quadratic form mu_G^T (.) mu_G.
  const double T00 = A00 * S00 + A01 * S01, T01 = A00 * S01 + A01 * S11;
  const double T10 = A01 * S00 + A11 * S01, T11 = A01 * S01 + A11 * S11;
  const double q = beta * (mx * (T00 * mx + T01 * my) + my * (T10 * mx + T11 * my));
  const double a2p = 2.0 * M_PI / std::sqrt(det);  // 2 pi sqrt(det Sigma_FG)
  FilteredKernel k;
  k.a = std::sqrt(a2p);
  k.K = K * (a2p / (a * a)) * std::exp(-0.5 * q);
  k.F0 = std::hypot(ux, uy);
  k.w0 = (ux == 0.0 && uy == 0.0) ? w0 : std::atan2(uy, ux);
  return k;
}

double filteredKernelEnergy(const FilteredKernel& k) {
  if (k.K == 0.0) return 0.0;
  return k.K * k.K / (4.0 * k.a * k.a) * (1.0 + std::exp(-2.0 * M_PI * k.F0 * k.F0 / (k.a * k.a)));
}

}  // namespace gabor

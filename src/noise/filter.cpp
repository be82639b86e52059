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

namespace {
// e^{-c} I0(R) for R >= 0 (the average over w of e^{-c - R cos(2w - phi)}), with
// Abramowitz & Stegun 9.8.1-9.8.2 for I0 (relative error < 2e-7): one exp either way.
double expI0(double c, double R) {
  if (R <= 3.75) {
    const double t = (R / 3.75) * (R / 3.75);
    const double i0 =
        1.0 + t * (3.5156229 + t * (3.0899424 + t * (1.2067492 + t * (0.2659732 + t * (0.0360768 + t * 0.0045813)))));
    return i0 * std::exp(-c);
  }
  const double u = 3.75 / R;
  const double p = 0.39894228 + u * (0.01328592 + u * (0.00225319 + u * (-0.00157565 + u * (0.00916281 +
                   u * (-0.02057706 + u * (0.02635537 + u * (-0.01647633 + u * 0.00392377)))))));
  return p / std::sqrt(R) * std::exp(R - c);  // I0(R) ~ e^R p / sqrt(R)
}
}  // namespace

double PixelFilter::filteredEnergy(double K, double mx, double my, double damp) const {
  if (kill_) return 0.0;
  double ux, uy, kScale;
  apply(mx, my, ux, uy, kScale);
  const double Kp = K * kScale, a2 = a_ * a_;
  return Kp * Kp / (4.0 * a2) * (1.0 + damp * std::exp(-2.0 * M_PI * (ux * ux + uy * uy) / a2));
}

double PixelFilter::ringFilteredEnergy(double K, double F0, double damp) const {
  if (kill_) return 0.0;
  // K'^2 = K^2 amp^2 e^{-q}, q = beta mu^T T mu; F0'^2 = |beta S mu|^2 = beta^2 mu^T S^2 mu.
  // Each quadratic form in mu = F0 (cos w, sin w) is c + alpha cos 2w + gamma sin 2w.
  const double f2 = F0 * F0, a2 = a_ * a_, kappa = 2.0 * M_PI / a2;
  const double c1 = beta_ * f2 * 0.5 * (T00_ + T11_);
  const double al1 = beta_ * f2 * 0.5 * (T00_ - T11_), ga1 = beta_ * f2 * 0.5 * (T01_ + T10_);
  const double P00 = S00_ * S00_ + S01_ * S01_, P11 = S01_ * S01_ + S11_ * S11_, P01 = S01_ * (S00_ + S11_);
  const double b2 = kappa * beta_ * beta_ * f2;
  const double c2 = c1 + b2 * 0.5 * (P00 + P11);
  const double al2 = al1 + b2 * 0.5 * (P00 - P11), ga2 = ga1 + b2 * P01;
  // No need for hypot's overflow guard: below kMaxFootprint these squares stay far inside
  // double range, and sqrt is several times cheaper.
  const double R1 = std::sqrt(al1 * al1 + ga1 * ga1), R2 = std::sqrt(al2 * al2 + ga2 * ga2);
  const double avg1 = expI0(c1, R1);  // <e^{-q}>
  const double avg2 = expI0(c2, R2);  // <e^{-q - kappa F0'^2}>
  return K * K * amp_ * amp_ / (4.0 * a2) * (avg1 + damp * avg2);
}

double filteredKernelEnergy(const FilteredKernel& k) {
  if (k.K == 0.0) return 0.0;
  return k.K * k.K / (4.0 * k.a * k.a) * (1.0 + std::exp(-2.0 * M_PI * k.F0 * k.F0 / (k.a * k.a)));
}

}  // namespace gabor

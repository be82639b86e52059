// Anisotropic filtering of Gabor kernels (Sec. 5.2, Eq. 17-23): the image-space Gaussian
// pixel filter, carried into texture space by the Jacobian J of the image-to-texture
// map, multiplies each kernel's spectrum; the product is again a Gabor kernel with
// parameters (K', a', F0', w0').
#pragma once
#include <algorithm>
#include <cmath>

namespace gabor {

// J maps pixel offsets (dx, dy) to tangent-plane / texture offsets (du, dv) in the
// kernel's frame: [du dv]^T = J [dx dy]^T, J = [[j00, j01], [j10, j11]]. From ray
// differentials: j00 = t.dpdx, j01 = t.dpdy, j10 = b.dpdx, j11 = b.dpdy.
struct Jacobian2 {
  double j00 = 0, j01 = 0, j10 = 0, j11 = 0;
};

// Footprints whose Jacobian entries exceed this (units per pixel) are treated as
// infinitely large: the filtered kernel is the noise's mean, zero.
constexpr double kMaxFootprint = 1e12;

// See PixelFilter::negligible.
constexpr double kNegligibleKScale = 1e-3;

struct FilteredKernel {
  double K, a, F0, w0;
};

// Eq. 20-23 for one kernel (K, a, F0, w0) and image-space filter width sigma (pixels):
//   Sigma_F^-1 = 4 pi^2 sigma^2 J J^T,  Sigma_G^-1 = (2 pi / a^2) I,
//   Sigma_FG = (Sigma_F^-1 + Sigma_G^-1)^-1,  mu_FG = Sigma_FG Sigma_G^-1 mu_G,
//   (F0', w0') = polar(mu_FG),  a'^2 = 2 pi sqrt(det Sigma_FG),
//   K' = K a'^2 / a^2 N(0; mu_G, Sigma_F + Sigma_G).
// (Sigma_F + Sigma_G)^-1 is computed as Sigma_F^-1 Sigma_FG Sigma_G^-1, which stays finite
// when J is singular (no filtering along a direction). A zero J leaves the kernel as it
// is; a non-finite or huge J gives K' = 0 (the noise's mean) rather than NaN.
FilteredKernel filterKernel(double K, double a, double F0, double w0, const Jacobian2& J, double sigma);

// The same computation split for speed: everything that depends only on the footprint
// and the layer's a (Sigma_FG, a', the quadratic form's matrix) is done once per pixel,
// leaving a few multiplies and one exp per kernel. Same results as filterKernel.
class PixelFilter {
 public:
  PixelFilter(double a, const Jacobian2& J, double sigma);
  // No footprint: kernels pass unchanged (what PixelFilter(a, {}, 0) gives, without its checks).
  static PixelFilter identity(double a) {
    PixelFilter f;
    f.a_ = a, f.nothing_ = true, f.beta_ = 1.0, f.S00_ = f.S11_ = 1.0;
    return f;
  }
  bool nothing() const { return nothing_; }  // zero footprint: kernels pass unchanged
  bool killsAll() const { return kill_; }    // non-finite or huge footprint: K' = 0
  double a() const { return a_; }            // filtered a'
  // Filtered frequency (cycles per unit, Cartesian) and amplitude factor K'/K of a
  // kernel whose frequency is (mx, my).
  void apply(double mx, double my, double& ux, double& uy, double& kScale) const {
    ux = beta_ * (S00_ * mx + S01_ * my);
    uy = beta_ * (S01_ * mx + S11_ * my);
    const double q = beta_ * (mx * (T00_ * mx + T01_ * my) + my * (T10_ * mx + T11_ * my));
    kScale = amp_ * std::exp(-0.5 * q);
  }
  // Energy (Eq. 9 with the primed parameters) of the filtered kernel of magnitude K and
  // frequency (mx, my): K'^2 / (4 a'^2) (1 + damp e^{-2 pi F0'^2 / a'^2}). `damp` scales
  // the cross term (solid slices: the average of cos 2 phase). 0 when killsAll().
  double filteredEnergy(double K, double mx, double my, double damp = 1.0) const;
  // An upper bound of apply()'s kScale over every frequency |mu| >= fmin: amp
  // e^{-beta fmin^2 lambda_min(T) / 2}, T = A Sigma_FG being symmetric (A and Sigma_FG
  // share eigenvectors). 1 without a footprint, 0 when killsAll().
  double maxKScale(double fmin) const {
    if (kill_) return 0.0;
    return amp_ * std::exp(-0.5 * beta_ * fmin * fmin * lambdaMinT());
  }
  // A layer whose kernels (frequencies |mu| >= fmin) all keep less than
  // kNegligibleKScale of their amplitude is dropped (frequency clamping, as Cook and
  // DeRose drop octaves): its filtered value is < 0.1 % of its unfiltered standard
  // deviation, ~25x below an 8-bit step of a colour map spanning +-3 sigma. Its variance
  // counts as removed, so prefiltered colour maps stay consistent.
  bool negligible(double fmin) const {
    if (kill_) return true;
    if (nothing_) return false;  // no footprint: maxKScale is 1 (every unfiltered layer asks)
    // Most footprints keep far more: amp (1 - x/8)^8 <= amp e^{-x} = maxKScale settles
    // those without the exp (the same answer: only a bound >= the threshold returns here).
    const double x = 0.5 * beta_ * fmin * fmin * lambdaMinT(), y = 1.0 - 0.125 * x;
    if (y > 0.0) {
      const double y2 = y * y, y4 = y2 * y2;
      if (amp_ * (y4 * y4) >= kNegligibleKScale) return false;
    }
    return maxKScale(fmin) < kNegligibleKScale;
  }
  // The same averaged over w0 uniform on the circle, mu = F0 (cos w0, sin w0), in closed
  // form: both terms are e^{-c - alpha cos 2w - gamma sin 2w}, whose average is
  // e^{-c} I0(hypot(alpha, gamma)). Exact where a quadrature over w0 would not be.
  double ringFilteredEnergy(double K, double F0, double damp = 1.0) const;

  // apply() as two matrices: u = M mu and q = mu^T Q mu (M = beta Sigma_FG, Q = beta T),
  // for evaluators that fold them into float lanes (kernel_lanes.h).
  struct Matrices {
    double m00, m01, m11, q00, q01, q10, q11, amp;
  };
  Matrices matrices() const {
    return {beta_ * S00_, beta_ * S01_, beta_ * S11_, beta_ * T00_, beta_ * T01_, beta_ * T10_, beta_ * T11_, amp_};
  }

 private:
  PixelFilter() = default;
  double lambdaMinT() const {  // the smaller eigenvalue of T (symmetric in exact arithmetic), >= 0
    const double t01 = 0.5 * (T01_ + T10_), d = 0.5 * (T00_ - T11_);
    return std::max(0.0, 0.5 * (T00_ + T11_) - std::sqrt(d * d + t01 * t01));
  }
  bool nothing_ = false, kill_ = false;
  double a_ = 0, beta_ = 0, amp_ = 1;
  double S00_ = 0, S01_ = 0, S11_ = 0, T00_ = 0, T01_ = 0, T10_ = 0, T11_ = 0;
};

// Energy (integral of g^2) of the filtered kernel, Eq. 9 with the primed parameters.
double filteredKernelEnergy(const FilteredKernel& k);

}  // namespace gabor

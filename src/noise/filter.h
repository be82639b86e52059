// Anisotropic filtering of Gabor kernels (Sec. 5.2, Eq. 17-23): the image-space Gaussian
// pixel filter, carried into texture space by the Jacobian J of the image-to-texture
// map, multiplies each kernel's spectrum; the product is again a Gabor kernel with
// parameters (K', a', F0', w0').
#pragma once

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

// Energy (integral of g^2) of the filtered kernel, Eq. 9 with the primed parameters.
double filteredKernelEnergy(const FilteredKernel& k);

}  // namespace gabor

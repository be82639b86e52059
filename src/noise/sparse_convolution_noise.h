// Sparse convolution noise (J. P. Lewis, "Algorithms for solid noise synthesis",
// SIGGRAPH 1989, the sparse convolution algorithm): a Poisson process of impulses with
// random weights convolved with a kernel, n(x) = sum_k w_k h(x - x_k), so the power
// spectrum is lambda E[w^2] |H(f)|^2 (Lewis' point: the kernel chooses the spectrum, and
// no lattice shows). A comparison noise beside Gabor (which is itself a sparse
// convolution noise with a Gabor kernel, Lagae et al. 2009 Sec. 2) and Perlin: value and
// gradient, 2D and 3D (solid, evaluated at a surface's hit position). Standard C++ only.
//
// Our choices (Lewis leaves the kernel to the user): impulses on a grid of cells of the
// kernel's radius r, a Poisson count per cell seeded by the cell (Sec. 4 of Lagae et al.,
// this library's seeding.h), weights uniform on [-1, 1], and the compact, smooth,
// radially symmetric low-pass kernel h(d) = (1 - d^2 / r^2)^3 for d < r (C2 at d = r),
// whose spectrum is known in closed form (Stein & Weiss: the Fourier transform of
// (1 - |x|^2)_+^v in n dimensions is Gamma(v + 1) pi^-v |f|^-(v + n/2) J_{v + n/2}(2 pi |f|)).
// The spectrum falls to 1 % of its peak by f = 1/r: a practical band limit.
#pragma once
#include <cstdint>

#include "noise/params.h"
#include "noise/surface_noise.h"
#include "noise/vec3.h"

namespace gabor {

struct SparseConvolutionParams {
  uint32_t seed = 0;
  float radius = 16.0f;     // kernel radius r, units (the grid's cell size)
  float impulses = 32.0f;   // expected impulses per kernel area pi r^2 (2D) / volume 4/3 pi r^3 (3D)
};

constexpr float kMaxSparseImpulses = 2000.0f;  // per kernel, as Gabor's limit

// Throws ParamError ("/radius", "/impulses") for NaN, non-positive or absurd values.
void validate(const SparseConvolutionParams& params);

class SparseConvolutionNoise {
 public:
  explicit SparseConvolutionNoise(const SparseConvolutionParams& params);  // throws ParamError

  // Normalised to unit variance (divided by the analytic sd below).
  float evaluate(float x, float y) const { return eval2(x, y, nullptr, nullptr); }
  float evaluateGrad(float x, float y, float& gx, float& gy) const { return eval2(x, y, &gx, &gy); }
  float evaluate(Vec3 p) const { return eval3(p, nullptr); }
  float evaluateGrad(Vec3 p, Vec3& gradient) const { return eval3(p, &gradient); }

  // Footprint fade (no closed-form filtered kernel exists for this kernel): the noise is
  // faded to its mean, 0, by w = 1 - smoothstep(0.5, 2, len / r) as the sampling spacing
  // len = 2 sigma max(|dpdx|, |dpdy|) grows past the kernel's detail (at len = r / 2 the
  // Nyquist frequency 1/r lies beyond 99 % of the spectrum's peak; at len = 2 r it is
  // 0.25 / r, below most of its energy): the RenderMan-era "fade to the average near
  // Nyquist" (e.g. Ebert et al., Texturing & Modeling). Removed variance: 1 - w^2.
  float fadeWeight(const Footprint& f, float sigma) const;
  float evaluateFiltered(Vec3 p, const Footprint& f, float sigma, Vec3* gradient = nullptr) const;

  // Unit by construction; the raw noise's analytic variances are lambda E[w^2] int h^2:
  // 2D lambda / 3 * pi r^2 / 7, 3D lambda / 3 * pi^1.5 Gamma(7) / Gamma(8.5) r^3.
  double variance() const { return 1.0; }
  double sigma() const { return 1.0; }
  double rawVariance2D() const { return raw2_; }
  double rawVariance3D() const { return raw3_; }

  // Analytic power spectrum of the normalised noise at radial frequency f (cycles per
  // unit): lambda E[w^2] |H(f)|^2 / rawVariance (its integral over the plane / space is 1).
  double spectrum2D(double f) const;
  double spectrum3D(double f) const;

  const SparseConvolutionParams& params() const { return params_; }

 private:
  float eval2(float x, float y, float* gx, float* gy) const;
  float eval3(Vec3 p, Vec3* gradient) const;

  SparseConvolutionParams params_;
  double lambda2_ = 0, lambda3_ = 0;       // impulses per unit area / volume
  double expNegMean2_ = 0, expNegMean3_ = 0;  // exp(-impulses per cell), Knuth's Poisson
  double raw2_ = 1, raw3_ = 1;
  float scale2_ = 1, scale3_ = 1;          // 1 / sqrt(raw variance)
  // The seed hashed (as Gabor's layer offsets): cells are seeded by Morton code + offset,
  // and the raw seed would make seed + 1 hand each cell its neighbour's impulses
  // (consecutive seeds correlated 0.52, measured by study spectra).
  uint32_t offset_ = 0;
};

}  // namespace gabor

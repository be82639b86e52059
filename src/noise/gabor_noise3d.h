// Solid (3D) Gabor noise: 3D kernels g(x) = K exp(-pi a^2 |x|^2) cos(2 pi F0 d.x) on a 3D
// grid of cell size r (27 cells per evaluation), impulses N per kernel volume 4/3 pi r^3.
// The paper's Sec. 2-4 in three dimensions; filtering (which the paper leaves to future
// work) acts on the tangent-plane slice at a surface point, as OSL does.
#pragma once
#include <cstdint>
#include <vector>

#include "noise/filter.h"
#include "noise/intensity_filter.h"
#include "noise/params.h"
#include "noise/surface_noise.h"
#include "noise/vec3.h"

namespace gabor {

class GaborNoise3D {
 public:
  // Bands: anisotropic = fixed direction (w0, theta0) and F0; isotropic = directions
  // uniform on the sphere; sector = F0, w0 and cos(theta0) uniform in their ranges.
  explicit GaborNoise3D(const NoiseParams& params);

  float evaluate(Vec3 p, Evaluator e = Evaluator::Cached) const;
  // Value and 3D gradient (for bump mapping).
  float evaluateGrad(Vec3 p, Vec3& gradient, Evaluator e = Evaluator::Cached) const;

  // The noise as seen on a surface: each 3D kernel's restriction to the tangent plane
  // through s.p is a 2D Gabor kernel (amplitude K exp(-pi a^2 h^2), the in-plane part of
  // its frequency, a phase from the normal part), which is filtered by Eq. 22-23 for the
  // pixel footprint. Equals evaluate(s.p) when the footprint is zero.
  float evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma, Evaluator e = Evaluator::Cached) const;
  // The same value, and sliceVariance(s, f, sigma) (bit for bit) from the same pass.
  float evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma, double& sliceVariance,
                         Evaluator e = Evaluator::Cached) const;

  // The sum of complex kernels (noise/phasor.h): re = evaluate(p) bit for bit, im the
  // same kernels with sin for cos; filtered: the complex kernels of the filtered slice
  // (re = evaluateFiltered).
  Phasor evaluatePhasor(Vec3 p, Evaluator e = Evaluator::Cached) const;
  Phasor evaluatePhasorFiltered(const SurfacePoint& s, const Footprint& f, float sigma,
                                Evaluator e = Evaluator::Cached) const;
  // The intensity output on the surface, filtered: sqrt of the footprint average of |z|^2
  // over the slice's complex kernels, exact (noise/intensity_filter.h).
  double filteredIntensity(const SurfacePoint& s, const Footprint& f, float sigma) const;
  // Analytic variance: lambda E[W^2] int g^2 with the exact energy of the truncated (or
  // windowed) 3D kernel: K^2 int_0^r 4 pi rho^2 e^{-2 pi a^2 rho^2} W^2 (1 + sinc(4 pi F0 rho)) / 2.
  double variance() const { return variance_; }
  double sigma() const;

  // Analytic variance of the filtered slice at s (and, with a zero footprint, of the
  // unfiltered slice), untruncated kernels. A 3D kernel sliced at normal offset h is a 2D
  // kernel of amplitude K e^{-pi a^2 h^2} and phase 2 pi F0 (d.n) h; integrating its
  // filtered energy over h gives lambda E[W^2] / (a sqrt 2) times the filtered energy of
  // the unit 2D kernel with frequency F0 (d.t, d.b), whose cross term is damped by
  // e^{-2 pi F0^2 (d.n)^2 / a^2} (the average of cos 2 phase). Directions are averaged over
  // the band: for isotropic noise the in-plane azimuth in closed form (I0) and d.n by
  // 8-point Gauss-Legendre; sectors by a fixed set of 48. For colour-map prefiltering.
  double sliceVariance(const SurfacePoint& s, const Footprint& f, float sigma) const;

  const NoiseParams& params() const { return params_; }

 private:
  struct Layer {
    float weight, K, a, radius, cell, invCell;
    float F0min, F0range, w0min, w0range, cosThMin, cosThRange;
    float dirX, dirY, dirZ;  // fixed direction (anisotropic)
    double expNegMean;
    uint32_t offset, period;
    uint16_t fixedCount;
    uint8_t type;
    bool fast, window;
    uint64_t id;  // the impulse caches' key (impulse_cache.h)
    lanes::ImpulseGen gen;  // how a cell's impulses are drawn
    IntensityProfile intensity;  // what the filtered intensity adds for kernels beyond r
    // Isotropic bands' slice variance: per Gauss-Legendre node z = d.n, the in-plane
    // frequency F0 sqrt(1 - z^2) and the phase damping e^{-2 pi F0^2 z^2 / a^2}, which
    // depend on the layer alone (sliceVariance).
    double sliceF0[8], sliceDamp[8];
    double isoSliceUnfiltered;  // that energy without a footprint (isotropic: any normal)
    double lambdaEW2;           // solidLambdaEW2 of the layer
  };
  // kMode: lanes::SolidMode (value, gradient, filtered slice); frame: the slice's n, t, b
  // (slice modes only).
  template <int kMode>
  // variance: when given (slice modes), sliceVariance's terms are added to it.
  float evaluateImpl(Vec3 p, Vec3* grad, const Vec3* frame, const Jacobian2* J, float sigma, Evaluator e,
                     float* imag = nullptr, double* variance = nullptr) const;
  // A layer's term of sliceVariance for its filter and the slice's frame; 0 when dropped.
  static double sliceLayerVariance(const Layer& L, const PixelFilter& filter, bool drop, Vec3 n, Vec3 t, Vec3 b);

  lanes::SolidFrame layerFrame(const Layer& L, Vec3 p) const;
  const detail::Neighbourhood& layerNeighbourhood(const Layer& L, int32_t ci, int32_t cj, int32_t ck) const;

  NoiseParams params_;
  std::vector<Layer> layers_;
  double variance_ = 0.0;
};

// Energy of a truncated 3D Gabor kernel (integral of g^2), optionally windowed; and the
// untruncated closed form K^2 / 2 (2 a^2)^{-3/2} (1 + exp(-2 pi F0^2 / a^2)).
double kernelEnergy3D(double K, double a, double F0, double radius, bool window);
double kernelEnergy3DUntruncated(double K, double a, double F0);

// Power spectrum of an isotropic solid noise layer (the shell of radius F0):
// S(fr) = lambda E[W^2] K^2 / (2 a^6) e^{-2 pi (fr^2 + F0^2) / a^2} (1 + sinh(x) / x),
// x = 4 pi F0 fr / a^2 (untruncated kernels).
double isotropicSolidSpectrum(double lambdaEW2, double K, double a, double F0, double fr);

// lambda E[W^2] of a solid layer: classic lambda = N / (4/3 pi r^3), E[W^2] = 1/3;
// fast: count / cell^3 and 1.
double solidLambdaEW2(const LayerParams& layer, const NoiseParams& noise, std::size_t index);

}  // namespace gabor

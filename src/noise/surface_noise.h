// Setup-free surface noise (Sec. 5.1) with anisotropic filtering (Sec. 5.2).
// At a surface point p with smooth normal n, the 3D Poisson impulses inside the cylinder
// of radius r and height 2r around p along n are projected onto the tangent plane and
// evaluated as 2D Gabor kernels there, weighted by 1 - |h| / r (h: distance to the
// plane). No parameterisation, no set-up: any surface with normals will do.
#pragma once
#include <cstdint>
#include <vector>

#include "noise/filter.h"
#include "noise/impulse_cache.h"
#include "noise/intensity_filter.h"
#include "noise/kernel_lanes.h"
#include "noise/params.h"
#include "noise/phasor.h"
#include "noise/vec3.h"

namespace gabor {
namespace detail {
struct Neighbourhood;
}

// Where and how to evaluate: position, unit smooth normal, and the unit tangent t that
// anisotropic kernels measure w0 from (towards b = n x t). For isotropic bands t only
// sets the frame the result's gradient is expressed in.
struct SurfacePoint {
  Vec3 p, n, t;
};

// Position differentials per pixel (ray differentials), for filtering.
struct Footprint {
  Vec3 dpdx, dpdy;
};

// Which evaluator runs: the cached, vectorised one (impulse_cache.h, kernel_loops.h), or
// the straightforward reference that generates every impulse of every cell for every
// point and evaluates it scalar. Both give the same bits; the reference is the baseline
// of the benchmarks and of the tests.
enum class Evaluator : uint8_t { Cached, Reference };

struct SurfaceValueGrad {
  float value = 0.0f;
  Vec3 gradient;  // derivative along the tangent plane (world units), for bump mapping
};

class SurfaceGaborNoise {
 public:
  // The 2D description (bands, layers, mode) is reused as is; w0 is measured in the
  // tangent plane from t. Throws ParamError like GaborNoise2D.
  explicit SurfaceGaborNoise(const NoiseParams& params);

  float evaluate(const SurfacePoint& s, Evaluator e = Evaluator::Cached) const;
  // Each kernel replaced by its filtered version (Eq. 22-23) for the Gaussian pixel
  // filter of width sigma (pixels) carried by the footprint.
  float evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma, Evaluator e = Evaluator::Cached) const;
  // The same value, and filteredVariance(s, f, sigma) (bit for bit) from the same pass:
  // the layers' filters are built once for both (what a prefiltered colour map asks for).
  float evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma, double& filteredVariance,
                         Evaluator e = Evaluator::Cached) const;
  // Value and gradient in one pass; with a footprint, of the filtered noise (the
  // gradient of the filtered kernels, so a bump fades where the noise does).
  SurfaceValueGrad evaluateGrad(const SurfacePoint& s, const Footprint* f = nullptr, float sigma = 0.0f,
                                Evaluator e = Evaluator::Cached) const;

  // The sum of complex kernels (noise/phasor.h): re is the value (evaluate, or with a
  // footprint evaluateFiltered, bit for bit), im the same kernels with sin for cos.
  Phasor evaluatePhasor(const SurfacePoint& s, const Footprint* f = nullptr, float sigma = 0.0f,
                        Evaluator e = Evaluator::Cached) const;

  // The intensity output filtered: sqrt of the footprint average of |z|^2, exact
  // (noise/intensity_filter.h; quadratic in the kernels reaching the point). With a zero
  // footprint, |z| (up to rounding).
  double filteredIntensity(const SurfacePoint& s, const Footprint& f, float sigma) const;

  // Analytic variance (Eq. 9 with the projected density lambda, E[W^2] and
  // E[(1 - |h|/r)^2] = 1/3), of the unfiltered and of the filtered noise at a footprint.
  double variance() const { return variance_; }
  double filteredVariance(const SurfacePoint& s, const Footprint& f, float sigma) const;
  // Variance of the untruncated kernels (the reference the filtered variance is
  // compared to; the truncation at r removes ~cutoff^2 of it).
  double untruncatedVariance() const;

  const NoiseParams& params() const { return params_; }

  // The Jacobian of the pixel -> tangent-plane map in the frame (t, n x t) at s.
  static Jacobian2 jacobian(const SurfacePoint& s, const Footprint& f);

 private:
  struct Layer {
    float weight, K, a, radius, invCell, cell;
    float F0min, F0range, w0min, w0range;
    double expNegMean;
    uint32_t offset, period;
    uint16_t fixedCount;
    uint8_t type;  // BandType
    bool fast, window;
    double lambdaEW2;  // projected density times E[W^2] times E[(1-|h|/r)^2]
    uint64_t id;       // the impulse caches' key (impulse_cache.h)
    detail::SharedLayer ref;  // counts the live layers with this id (id == ref.id())
    int orient;        // lanes::Orient
    float cosW0, sinW0;  // of w0min (anisotropic kernels' direction from t)
    lanes::ImpulseGen gen;  // how a cell's impulses are drawn
    IntensityProfile intensity;  // what the filtered intensity adds for kernels beyond r
    float keptSumsKey[8];  // the fields a shared layer's kept sums depend on (surface_noise.cpp)
  };
  // f: the pixel footprint, nullptr for none (then, or when noFiltering, unfiltered).
  // termOut: lanes::TermOut; with kTermGrad the gradient goes to *gradient, with
  // kTermPhasor the imaginary part to *imag. Returns the value as a float: a returned
  // SurfaceValueGrad was packed through the stack (a store-forwarding stall per call).
  // variance: when given, filteredVariance(s, *f, sigma) is added to it.
  float evaluateImpl(const SurfacePoint& s, const Footprint* f, float sigma, int termOut, Evaluator e,
                     Vec3* gradient = nullptr, float* imag = nullptr, double* variance = nullptr) const;
  // A layer's term of filteredVariance for its filter; 0 when dropped (negligible).
  static double layerVariance(const Layer& L, const PixelFilter& filter, bool drop);

  // The frame by reference: by value, its floats were stored one by one and reloaded as
  // pairs for the call (a store-forwarding stall per layer).
  void layerFrame(const Layer& L, const SurfacePoint& s, const Vec3& n, const Vec3& t, const Vec3& b,
                  const PixelFilter& filter, lanes::SurfaceFrame& F, int32_t lo[3], int32_t hi[3]) const;
  const detail::Neighbourhood& layerNeighbourhood(const Layer& L, const int32_t lo[3], const int32_t hi[3]) const;

  NoiseParams params_;
  std::vector<Layer> layers_;
  double variance_ = 0.0;
};

}  // namespace gabor

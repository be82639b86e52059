// 2D Gabor noise (Sec. 2-4): a sum of layers, each a sparse convolution of Gabor
// kernels with impulses generated per grid cell on the fly.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "noise/params.h"

namespace gabor {

struct ValueGrad2 {
  float value = 0.0f;
  float dx = 0.0f, dy = 0.0f;  // gradient with respect to the evaluation point
};

// Per-layer constants, precomputed once so the inner loop does no needless work. This is
// the whole state of one noise realisation: a few dozen bytes, as in the paper (32).
struct Layer2D {
  double expNegMean;   // exp(-expected impulses per cell), for Knuth's sampler (classic)
  float weight;        // linear-combination coefficient
  float K;             // magnitude
  float piA2;          // pi a^2 (envelope exponent)
  float radius2;       // truncation radius squared
  float invRadius2;    // 1 / r^2 (window)
  float cellSize;      // >= r; equals r unless a tile size forces a slightly larger cell
  float invCellSize;
  float F0min, F0range;  // F0 = F0min + F0range * U
  float w0min, w0range;  // w0 = w0min + w0range * U
  uint32_t offset;     // seed offset o of this layer
  uint32_t period;     // cells per tile, 0 = nonperiodic
  uint16_t fixedCount; // impulses per cell in fast mode
  uint8_t strata;      // m for m x m stratification (fast, stratified), else 0
  uint8_t flags;       // kFlag* below
};
static_assert(sizeof(Layer2D) <= 64, "noise state must stay a few dozen bytes");

class GaborNoise2D {
 public:
  static constexpr uint8_t kFlagFast = 1, kFlagWindow = 2, kFlagRandomF0 = 4, kFlagRandomW0 = 8;

  // Validates (throws ParamError) and precomputes every layer's constants.
  explicit GaborNoise2D(const NoiseParams& params);

  float evaluate(float x, float y) const;
  ValueGrad2 evaluateGrad(float x, float y) const;

  // Batches: arrays in, array out. Consecutive points in the same cell share the cell
  // neighbourhood's impulses, so coherent batches (image rows) are much cheaper per point.
  void evaluate(const float* xs, const float* ys, float* out, std::size_t n) const;
  void evaluateGrad(const float* xs, const float* ys, ValueGrad2* out, std::size_t n) const;

  // Analytic variance of the noise (Eq. 9 summed over layers, with the exact energy of
  // the truncated or windowed kernel and the mode's impulse density and E[W^2]).
  double variance() const { return variance_; }
  double sigma() const;

  const NoiseParams& params() const { return params_; }
  const std::vector<Layer2D>& layers() const { return layers_; }

 private:
  NoiseParams params_;
  std::vector<Layer2D> layers_;
  double variance_ = 0.0;
};

}  // namespace gabor

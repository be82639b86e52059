// 2D Gabor noise (Sec. 2-4): a sum of layers, each a sparse convolution of Gabor
// kernels with impulses generated per grid cell on the fly.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "noise/params.h"
#include "noise/phasor.h"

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
  float cellSize;      // >= r; equals r unless a tile size forces a slightly larger cell
  float invCellSize;
  float F0min, F0range;  // F0 = F0min + F0range * U
  float w0min, w0range;  // w0 = w0min + w0range * U
  uint32_t offset;     // seed offset o of this layer
  uint32_t period;     // cells per tile, 0 = nonperiodic
  uint16_t fixedCount; // impulses per cell in fast mode
  uint8_t strata;      // m for m x m stratification (fast, stratified), else 0
  uint8_t flags;       // kFlag* below
  uint32_t id;         // key of the layer's cells in the thread's impulse cache (newLayerId:
                       // one per layer constructed, far below 2^32 in any process)
};
static_assert(sizeof(Layer2D) <= 64, "noise state must stay a few dozen bytes");

class GaborNoise2D {
 public:
  static constexpr uint8_t kFlagFast = 1, kFlagWindow = 2, kFlagRandomF0 = 4, kFlagRandomW0 = 8;

  // Validates (throws ParamError) and precomputes every layer's constants.
  explicit GaborNoise2D(const NoiseParams& params);

  float evaluate(float x, float y) const;
  ValueGrad2 evaluateGrad(float x, float y) const;

  // Batches: arrays in, array out (out must not overlap xs or ys). Consecutive points in
  // the same cell share the cell neighbourhood's impulses, so coherent batches (image rows)
  // are much cheaper per point.
  void evaluate(const float* xs, const float* ys, float* out, std::size_t n) const;
  void evaluateGrad(const float* xs, const float* ys, ValueGrad2* out, std::size_t n) const;
  // The sum of complex kernels (noise/phasor.h): re equals evaluate() bit for bit, im is
  // the same kernels with sin for cos. Point and batch (same bits).
  Phasor evaluatePhasor(float x, float y) const;
  void evaluatePhasor(const float* xs, const float* ys, Phasor* out, std::size_t n) const;

  // Raster evaluation: the noise at the pixel centres x = ox + (i + 0.5) scale,
  // y = oy + (j + 0.5) scale of a W x H image (row j = 0 first), into out[j * W + i].
  // Impulse-centric (splatting): the same impulses and truncated kernels as evaluate()
  // (Eq. 6 over each cell's impulses, Sec. 4), but each kernel is separable on the pixel
  // grid, K w e^{-pi a^2 (dx^2 + dy^2)} cos(fx dx + fy dy) = Re[(K w e^{-pi a^2 dx^2} e^{i fx dx})
  // (e^{-pi a^2 dy^2} e^{i fy dy})], so it costs one row and one column of exp/sincos and
  // a few multiplies per covered pixel. Agrees with evaluate() to ~1e-4 sigma RMS
  // (evaluate's exp/cos are fast polynomials), except that a pixel lying on a truncation
  // circle may fall inside for one and outside for the other (a difference of at most
  // cutoff K |w|); not bit-identical: use evaluate() where images must match exactly.
  // Interactive views (gabortrace design) use it while parameters are being dragged.
  // Layers whose cells are much smaller than the pixels (splatting would visit more cells
  // than there are pixels) make it fall back to evaluate() for the whole image.
  void rasterize(double ox, double oy, double scale, int W, int H, float* out) const;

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

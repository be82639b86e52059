// Piecewise-constant distributions for importance sampling (pbrt's Distribution1D/2D):
// light selection, triangle selection by area, environment maps by luminance.
#pragma once
#include <vector>

#include "render/math_util.h"

namespace gt::render {

class Distribution1D {
 public:
  Distribution1D() = default;
  // Weights >= 0; if they are all 0 the distribution is uniform.
  explicit Distribution1D(std::vector<float> weights);
  int size() const { return int(func_.size()); }
  float integral() const { return integral_; }
  // Discrete sample: index, its probability, and u remapped to [0,1) within the bin.
  int sampleDiscrete(float u, float* probability = nullptr, float* uRemapped = nullptr) const;
  float discreteProbability(int i) const;
  // Continuous sample in [0,1) with density pdf (relative to [0,1]).
  float sampleContinuous(float u, float* pdf, int* index = nullptr) const;
  float func(int i) const { return func_[i]; }

 private:
  std::vector<float> func_;
  std::vector<double> cdf_;  // size n+1
  float integral_ = 0.0f;    // of func over [0,1]
};

// Over [0,1]^2 from a row-major nu x nv grid (u across, v down).
class Distribution2D {
 public:
  Distribution2D() = default;
  Distribution2D(const std::vector<float>& weights, int nu, int nv);
  V2f sample(const V2f& u, float* pdf) const;
  float pdf(const V2f& uv) const;
  bool empty() const { return rows_.empty(); }

 private:
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
};

}  // namespace gt::render

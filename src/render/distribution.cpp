#include "render/distribution.h"

#include <algorithm>

namespace gt::render {

Distribution1D::Distribution1D(std::vector<float> weights) : func_(std::move(weights)) {
  const int n = int(func_.size());
  cdf_.assign(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!(func_[i] >= 0.0f) || !std::isfinite(func_[i])) func_[i] = 0.0f;
    cdf_[i + 1] = cdf_[i] + double(func_[i]) / n;
  }
  double total = n > 0 ? cdf_[n] : 0.0;
  integral_ = float(total);
  if (total <= 0.0) {
    for (int i = 1; i <= n; ++i) cdf_[i] = double(i) / n;
  } else {
    for (int i = 1; i <= n; ++i) cdf_[i] /= total;
  }
}

int Distribution1D::sampleDiscrete(float u, float* probability, float* uRemapped) const {
  const int n = size();
  // The last bin whose cdf start is <= u.
  int i = int(std::upper_bound(cdf_.begin(), cdf_.end(), double(u)) - cdf_.begin()) - 1;
  i = std::clamp(i, 0, n - 1);
  // Skip zero-width bins (upper_bound can land on them when u equals a cdf value).
  while (i < n - 1 && cdf_[i + 1] <= cdf_[i]) ++i;
  double width = cdf_[i + 1] - cdf_[i];
  if (probability) *probability = float(width);
  if (uRemapped)
    *uRemapped = width > 0 ? std::min(float((u - cdf_[i]) / width), 0.99999994f) : 0.0f;
  return i;
}

float Distribution1D::discreteProbability(int i) const {
  if (i < 0 || i >= size()) return 0.0f;
  return float(cdf_[i + 1] - cdf_[i]);
}

float Distribution1D::sampleContinuous(float u, float* pdf, int* index) const {
  float prob, remapped;
  int i = sampleDiscrete(u, &prob, &remapped);
  if (index) *index = i;
  if (pdf) *pdf = prob * float(size());
  return std::min((float(i) + remapped) / float(size()), 0.99999994f);
}

Distribution2D::Distribution2D(const std::vector<float>& weights, int nu, int nv) {
  std::vector<float> marginal(nv);
  rows_.reserve(nv);
  for (int v = 0; v < nv; ++v) {
    rows_.emplace_back(std::vector<float>(weights.begin() + std::size_t(v) * nu,
                                          weights.begin() + std::size_t(v + 1) * nu));
    marginal[v] = rows_.back().integral();
  }
  marginal_ = Distribution1D(std::move(marginal));
}

V2f Distribution2D::sample(const V2f& u, float* pdf) const {
  float pdfV, pdfU;
  int row;
  float v = marginal_.sampleContinuous(u.y, &pdfV, &row);
  float uu = rows_[row].sampleContinuous(u.x, &pdfU);
  *pdf = pdfV * pdfU;
  return {uu, v};
}

float Distribution2D::pdf(const V2f& uv) const {
  int nv = int(rows_.size()), nu = rows_[0].size();
  int iv = std::clamp(int(uv.y * nv), 0, nv - 1);
  int iu = std::clamp(int(uv.x * nu), 0, nu - 1);
  return marginal_.discreteProbability(iv) * nv * rows_[iv].discreteProbability(iu) * nu;
}

}  // namespace gt::render

// The GGX (Trowbridge-Reitz) microfacet distribution, isotropic, in the local shading
// frame (z = normal): D, Smith's masking G1/G, and visible-normal sampling (Heitz 2018,
// "Sampling the GGX Distribution of Visible Normals").
#pragma once
#include "render/math_util.h"

namespace gt::render {

class Ggx {
 public:
  // alpha = perceptual roughness squared, clamped away from 0 (callers treat tiny alphas
  // as perfectly specular, see effectivelySmooth).
  explicit Ggx(float alpha) : alpha_(std::max(alpha, 1e-4f)) {}
  static Ggx fromRoughness(float roughness) { return Ggx(roughness * roughness); }
  float alpha() const { return alpha_; }
  // Below this the lobe is narrower than float precision handles gracefully.
  bool effectivelySmooth() const { return alpha_ < 1e-3f; }

  float D(const V3f& wm) const;
  float lambda(const V3f& w) const;
  float G1(const V3f& w) const { return 1.0f / (1.0f + lambda(w)); }
  // Height-correlated Smith masking-shadowing.
  float G(const V3f& wo, const V3f& wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }
  // Density of visible normals seen from w: G1(w) max(0, w.wm) D(wm) / |cos w|.
  float pdfVisible(const V3f& w, const V3f& wm) const;
  // A visible normal for w (any hemisphere: w is flipped to +z, the normal returned is in +z).
  V3f sampleVisible(const V3f& w, const V2f& u) const;

 private:
  float alpha_;
};

}  // namespace gt::render

#include "render/ggx.h"

namespace gt::render {

float Ggx::D(const V3f& wm) const {
  float cos2 = wm.z * wm.z;
  if (cos2 <= 0.0f) return 0.0f;
  float a2 = alpha_ * alpha_;
  // D = a^2 / (pi (cos^2 (a^2 - 1) + 1)^2), the tan-free form (stable at normal incidence).
  float k = cos2 * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * k * k);
}

float Ggx::lambda(const V3f& w) const {
  float cos2 = w.z * w.z;
  if (cos2 <= 0.0f) return std::numeric_limits<float>::infinity();
  float tan2 = std::max(0.0f, 1.0f - cos2) / cos2;
  return 0.5f * (std::sqrt(1.0f + alpha_ * alpha_ * tan2) - 1.0f);
}

float Ggx::pdfVisible(const V3f& w, const V3f& wm) const {
  float cosW = std::abs(w.z);
  if (cosW == 0.0f) return 0.0f;
  return G1(w) * std::abs(dot(w, wm)) * D(wm) / cosW;
}

V3f Ggx::sampleVisible(const V3f& wIn, const V2f& u) const {
  V3f w = wIn.z < 0.0f ? -wIn : wIn;
  // Heitz 2018, listing 1: stretch, sample the projected hemisphere, unstretch.
  V3f vh = normalize(V3f(alpha_ * w.x, alpha_ * w.y, w.z));
  float lensq = vh.x * vh.x + vh.y * vh.y;
  V3f t1 = lensq > 0.0f ? V3f(-vh.y, vh.x, 0.0f) / std::sqrt(lensq) : V3f(1, 0, 0);
  V3f t2 = cross(vh, t1);
  float r = std::sqrt(u.x);
  float phi = 2.0f * kPi * u.y;
  float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
  float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
  V3f nh = t1 * p1 + t2 * p2 + vh * safeSqrt(1.0f - p1 * p1 - p2 * p2);
  return normalize(V3f(alpha_ * nh.x, alpha_ * nh.y, std::max(1e-6f, nh.z)));
}

}  // namespace gt::render

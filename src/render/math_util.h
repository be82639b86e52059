// Small vector helpers of the render layer: orthonormal frames, reflection and
// refraction, hemisphere sampling, MIS weights.
#pragma once
#include <Imath/ImathColor.h>
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::render {

using Imath::C3f;
using Imath::V2f;
using Imath::V3f;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;

// Shape transforms are affine (Imath row-vector matrices): skip Imath's projective divide
// (hit records are hot). xformDir applies the linear part only.
inline V3f xformPoint(const Imath::M44f& m, const V3f& p) {
  return {p.x * m[0][0] + p.y * m[1][0] + p.z * m[2][0] + m[3][0],
          p.x * m[0][1] + p.y * m[1][1] + p.z * m[2][1] + m[3][1],
          p.x * m[0][2] + p.y * m[1][2] + p.z * m[2][2] + m[3][2]};
}
inline V3f xformDir(const Imath::M44f& m, const V3f& d) {
  return {d.x * m[0][0] + d.y * m[1][0] + d.z * m[2][0], d.x * m[0][1] + d.y * m[1][1] + d.z * m[2][1],
          d.x * m[0][2] + d.y * m[1][2] + d.z * m[2][2]};
}

inline float dot(const V3f& a, const V3f& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3f cross(const V3f& a, const V3f& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(const V3f& v) { return std::sqrt(dot(v, v)); }
inline V3f normalize(const V3f& v) {
  float l = length(v);
  return l > 0.0f ? v / l : v;
}
inline float safeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float sqr(float x) { return x * x; }
inline float luminance(const C3f& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
inline float maxComponent(const C3f& c) { return std::max(c.x, std::max(c.y, c.z)); }
inline bool isBlack(const C3f& c) { return c.x == 0.0f && c.y == 0.0f && c.z == 0.0f; }
inline bool isFinite(const C3f& c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z);
}
inline C3f mul(const C3f& a, const C3f& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

// Orthonormal basis around a unit normal (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited"): branchless and continuous except at n.z = -0 / +0.
inline void orthonormalBasis(const V3f& n, V3f& s, V3f& t) {
  float sign = std::copysign(1.0f, n.z);
  float a = -1.0f / (sign + n.z);
  float b = n.x * n.y * a;
  s = V3f(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  t = V3f(b, sign + n.y * n.y * a, -n.y);
}

// A local shading frame: z = shading normal.
struct Frame {
  V3f s{1, 0, 0}, t{0, 1, 0}, n{0, 0, 1};
  V3f toLocal(const V3f& v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  V3f toWorld(const V3f& v) const { return s * v.x + t * v.y + n * v.z; }
};

inline V3f reflect(const V3f& wo, const V3f& n) { return -wo + n * (2.0f * dot(wo, n)); }

// Refraction of wo (pointing away from the surface) through normal n on wo's side;
// eta = eta_transmitted / eta_incident. False on total internal reflection.
inline bool refract(const V3f& wo, const V3f& n, float eta, V3f& wt) {
  float cosI = dot(n, wo);
  float sin2I = std::max(0.0f, 1.0f - cosI * cosI);
  float sin2T = sin2I / (eta * eta);
  if (sin2T >= 1.0f) return false;
  float cosT = safeSqrt(1.0f - sin2T);
  wt = -wo / eta + n * (cosI / eta - cosT);
  return true;
}

// Unpolarised Fresnel reflectance of a dielectric interface; cosI < 0 means the ray
// arrives from inside (eta is then inverted).
inline float fresnelDielectric(float cosI, float eta) {
  cosI = std::clamp(cosI, -1.0f, 1.0f);
  if (cosI < 0.0f) {
    eta = 1.0f / eta;
    cosI = -cosI;
  }
  float sin2T = (1.0f - cosI * cosI) / (eta * eta);
  if (sin2T >= 1.0f) return 1.0f;
  float cosT = safeSqrt(1.0f - sin2T);
  float rParl = (eta * cosI - cosT) / (eta * cosI + cosT);
  float rPerp = (cosI - eta * cosT) / (cosI + eta * cosT);
  return 0.5f * (rParl * rParl + rPerp * rPerp);
}

inline C3f fresnelSchlick(const C3f& f0, float cosTheta) {
  float m = std::clamp(1.0f - cosTheta, 0.0f, 1.0f);
  float m5 = (m * m) * (m * m) * m;
  return f0 + (C3f(1.0f) - f0) * m5;
}

// Concentric square-to-disk map (Shirley & Chiu 1997).
inline V2f sampleUniformDisk(const V2f& u) {
  float ox = 2.0f * u.x - 1.0f, oy = 2.0f * u.y - 1.0f;
  if (ox == 0.0f && oy == 0.0f) return {0.0f, 0.0f};
  float r, theta;
  if (std::abs(ox) > std::abs(oy)) {
    r = ox;
    theta = (kPi / 4.0f) * (oy / ox);
  } else {
    r = oy;
    theta = kPi / 2.0f - (kPi / 4.0f) * (ox / oy);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

inline V3f sampleCosineHemisphere(const V2f& u) {
  V2f d = sampleUniformDisk(u);
  return {d.x, d.y, safeSqrt(1.0f - d.x * d.x - d.y * d.y)};
}

// Balance of two sampling strategies (Veach 1997, power heuristic with beta = 2).
inline float powerHeuristic(float pdfA, float pdfB) {
  float a = pdfA * pdfA, b = pdfB * pdfB;
  if (std::isinf(a)) return 1.0f;
  return a + b > 0.0f ? a / (a + b) : 0.0f;
}

}  // namespace gt::render

#include "geometry/deformers.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace gt::geom {

using Imath::V3f;

Mat3 Mat3::operator*(const Mat3& b) const {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = m[i][0] * b.m[0][j] + m[i][1] * b.m[1][j] + m[i][2] * b.m[2][j];
  return r;
}

Mat3 Mat3::cofactor() const {
  Mat3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c.m[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
    }
  return c;
}

namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

// Rotation by theta about unit axis a (Rodrigues), column-vector convention.
Mat3 rotation(const V3f& a, float theta) {
  const float c = std::cos(theta), s = std::sin(theta), t = 1.0f - c;
  Mat3 r;
  r.m[0][0] = c + a.x * a.x * t;
  r.m[0][1] = a.x * a.y * t - a.z * s;
  r.m[0][2] = a.x * a.z * t + a.y * s;
  r.m[1][0] = a.y * a.x * t + a.z * s;
  r.m[1][1] = c + a.y * a.y * t;
  r.m[1][2] = a.y * a.z * t - a.x * s;
  r.m[2][0] = a.z * a.x * t - a.y * s;
  r.m[2][1] = a.z * a.y * t + a.x * s;
  r.m[2][2] = c + a.z * a.z * t;
  return r;
}

Mat3 outer(const V3f& u, const V3f& v) {
  Mat3 r;
  const float uu[3] = {u.x, u.y, u.z}, vv[3] = {v.x, v.y, v.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = uu[i] * vv[j];
  return r;
}

Mat3 add(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[i][j] + b.m[i][j];
  return r;
}

// sin(x)/x and (1 - cos x)/x, stable near 0 (bend with tiny curvature).
float sinc(float x) { return std::abs(x) < 1e-4f ? 1.0f - x * x / 6.0f : std::sin(x) / x; }
float cosc(float x) { return std::abs(x) < 1e-4f ? x * 0.5f : (1.0f - std::cos(x)) / x; }

}  // namespace

Deformer::State Deformer::at(float t) const {
  return {angle.at(t, angleValue),   amplitude.at(t, amplitudeValue), wavelength.at(t, wavelengthValue),
          speed.at(t, speedValue),   phase.at(t, phaseValue),         t};
}

V3f Deformer::apply(const State& s, const V3f& p, Mat3& J) const {
  const V3f q = p - origin;
  const float h = q.dot(axis);
  const bool inside = h >= lo && h <= hi;
  const float hc = std::clamp(h, lo, hi);
  switch (type) {
    case DeformerType::Twist: {
      const float theta = s.angle * hc;
      const Mat3 R = rotation(axis, theta);
      const V3f rq = R * q;
      J = R;
      // d(R(theta) q)/dh = axis x (R q) * dtheta/dh, dtheta/dh = angle inside the range.
      if (inside) J = add(R, outer(axis.cross(rq) * s.angle, axis));
      return origin + rq;
    }
    case DeformerType::Bend: {
      const V3f& d = direction;
      const V3f w = axis.cross(d);
      const float x = q.dot(d), z = q.dot(w);
      const float k = s.angle, theta = k * hc;
      const float c = std::cos(theta), sn = std::sin(theta), rest = h - hc;
      // sin(theta)/k = hc sinc(theta), (1 - cos theta)/k = hc cosc(theta): no 1/k blow-up.
      const float h2 = hc * sinc(theta) - x * sn + c * rest;
      const float x2 = x * c + hc * cosc(theta) + sn * rest;
      // Local Jacobian in (axis, d, w): [[c s, -sn], [sn s, c]] with s = 1 - k x inside.
      const float sc = inside ? 1.0f - k * x : 1.0f;
      J = add(add(outer(axis * (c * sc) + d * (sn * sc), axis), outer(axis * (-sn) + d * c, d)), outer(w, w));
      return origin + axis * h2 + d * x2 + w * z;
    }
    case DeformerType::Wave: {
      const float omega = kTwoPi / s.wavelength;
      const float phi = omega * (hc - s.speed * s.time) + s.phase;
      J = Mat3();
      if (inside) J = add(J, outer(direction * (s.amplitude * omega * std::cos(phi)), axis));
      return p + direction * (s.amplitude * std::sin(phi));
    }
  }
  J = Mat3();
  return p;
}

void deform(const std::vector<Deformer>& deformers, float time, const std::vector<V3f>& rest,
            const std::vector<V3f>& restNormals, std::vector<V3f>& positions, std::vector<V3f>& normals) {
  std::vector<Deformer::State> states;
  for (const Deformer& d : deformers) states.push_back(d.at(time));
  positions.resize(rest.size());
  const bool withNormals = !restNormals.empty();
  normals.resize(withNormals ? restNormals.size() : 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rest.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      V3f p = rest[i];
      Mat3 total, J;
      for (std::size_t k = 0; k < deformers.size(); ++k) {
        p = deformers[k].apply(states[k], p, J);
        total = J * total;
      }
      positions[i] = p;
      if (withNormals) {
        const V3f n = total.cofactor() * restNormals[i];
        const float len = n.length();
        normals[i] = len > 0.0f ? n / len : restNormals[i];
      }
    }
  });
}

void linearBlendSkin(const std::vector<Imath::M44f>& jointMatrices, int influences,
                     const std::vector<std::uint16_t>& joints, const std::vector<float>& weights,
                     const std::vector<V3f>& rest, const std::vector<V3f>& restNormals,
                     const std::vector<Imath::V4f>& restTangents, std::vector<V3f>& positions,
                     std::vector<V3f>& normals, std::vector<Imath::V4f>& tangents) {
  const std::size_t n = rest.size();
  positions.resize(n);
  normals.resize(restNormals.empty() ? 0 : restNormals.size());
  tangents.resize(restTangents.empty() ? 0 : restTangents.size());
  const std::size_t stride = std::size_t(std::max(influences, 0));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      Imath::M44f m(0.0f);
      for (std::size_t k = 0; k < stride; ++k) {
        const float w = weights[i * stride + k];
        if (w == 0.0f) continue;
        const Imath::M44f& j = jointMatrices[joints[i * stride + k]];
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) m[a][b] += w * j[a][b];
      }
      V3f p;
      m.multVecMatrix(rest[i], p);
      positions[i] = p;
      if (normals.empty() && tangents.empty()) continue;
      // Row vectors: a direction d maps to d A with A = m's 3x3 block, a normal to
      // n (A^-1)^T = n C / det A, C the cofactor matrix (C[r][c] = cofactor of A[r][c]).
      Mat3 a;
      for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) a.m[x][y] = m[x][y];
      const Mat3 c = a.cofactor();
      const float det = a.m[0][0] * c.m[0][0] + a.m[0][1] * c.m[0][1] + a.m[0][2] * c.m[0][2];
      const float sign = det < 0.0f ? -1.0f : 1.0f;
      if (i < normals.size()) {
        const V3f& q = restNormals[i];
        const V3f v = V3f(q.x * c.m[0][0] + q.y * c.m[1][0] + q.z * c.m[2][0],
                          q.x * c.m[0][1] + q.y * c.m[1][1] + q.z * c.m[2][1],
                          q.x * c.m[0][2] + q.y * c.m[1][2] + q.z * c.m[2][2]) * sign;
        const float len = v.length();
        normals[i] = len > 0.0f ? v / len : q;
      }
      if (i < tangents.size()) {
        const Imath::V4f& t = restTangents[i];
        V3f v;
        m.multDirMatrix(V3f(t.x, t.y, t.z), v);
        const float len = v.length();
        if (len > 0.0f) v /= len;
        else v = V3f(t.x, t.y, t.z);
        tangents[i] = Imath::V4f(v.x, v.y, v.z, t.w * sign);
      }
    }
  });
}

}  // namespace gt::geom

#include "geometry/shapes.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gt::geom {
namespace {

constexpr float kPi = 3.14159265358979323846f;

void requirePositive(float v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0f)
    throw std::invalid_argument(std::string("shape: ") + what + " must be finite and > 0, got " +
                                std::to_string(v));
}

void requireSegments(int segments) {
  // Upper bound keeps index arithmetic in 32 bits and memory sane.
  if (segments < 3 || segments > 65536)
    throw std::invalid_argument("shape: segments must be in [3, 65536], got " +
                                std::to_string(segments));
}

void addTriangle(TriangleMesh& m, uint32_t a, uint32_t b, uint32_t c) {
  m.indices.push_back(a);
  m.indices.push_back(b);
  m.indices.push_back(c);
}

}  // namespace

TriangleMesh makeSphere(float radius, int segments) {
  requirePositive(radius, "sphere radius");
  requireSegments(segments);
  const int rings = std::max(2, segments / 2);
  TriangleMesh m;
  m.name = "sphere";
  // (segments+1) x (rings+1) grid: the seam column and the pole rows are duplicated so
  // each vertex has its own uv and a well-defined tangent.
  for (int j = 0; j <= rings; ++j) {
    const float theta = kPi * (1.0f - float(j) / float(rings));  // polar angle from +Y
    const float v = theta / kPi;
    const float st = std::sin(theta), ct = std::cos(theta);
    for (int i = 0; i <= segments; ++i) {
      const float u = float(i) / float(segments);
      const float phi = 2.0f * kPi * u;
      const float sp = std::sin(phi), cp = std::cos(phi);
      const Imath::V3f n(st * cp, ct, -st * sp);
      m.positions.push_back(n * radius);
      m.normals.push_back(n);
      m.uvs.emplace_back(u, v);
      // dP/du is along (-sin phi, 0, -cos phi); decreasing v points north, and so
      // does cross(N, T) with N outward: handedness +1.
      m.tangents.emplace_back(-sp, 0.0f, -cp, 1.0f);
    }
  }
  const uint32_t row = uint32_t(segments) + 1;
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < segments; ++i) {
      const uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      // Skip the triangle that would collapse onto a pole.
      if (j != 0) addTriangle(m, a, b, d);
      if (j != rings - 1) addTriangle(m, a, d, c);
    }
  }
  return m;
}

TriangleMesh makeQuad(float sx, float sy) {
  requirePositive(sx, "quad width");
  requirePositive(sy, "quad height");
  TriangleMesh m;
  m.name = "quad";
  const float hx = 0.5f * sx, hy = 0.5f * sy;
  const Imath::V2f uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& t : uv) {
    m.positions.emplace_back((t.x - 0.5f) * 2.0f * hx, (t.y - 0.5f) * 2.0f * hy, 0.0f);
    m.normals.emplace_back(0.0f, 0.0f, 1.0f);
    m.uvs.emplace_back(t.x, 1.0f - t.y);  // v grows downwards (towards -y)
    m.tangents.emplace_back(1.0f, 0.0f, 0.0f, 1.0f);
  }
  addTriangle(m, 0, 1, 2);
  addTriangle(m, 0, 2, 3);
  return m;
}

TriangleMesh makeBox(float sx, float sy, float sz) {
  requirePositive(sx, "box size x");
  requirePositive(sy, "box size y");
  requirePositive(sz, "box size z");
  TriangleMesh m;
  m.name = "box";
  const Imath::V3f half(0.5f * sx, 0.5f * sy, 0.5f * sz);
  // Each face: normal n, tangent t (the u direction), bitangent b = cross(n, t)
  // (image up, i.e. decreasing v).
  struct Face { Imath::V3f n, t; };
  const Face faces[6] = {
      {{1, 0, 0}, {0, 0, -1}}, {{-1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {1, 0, 0}},
      {{0, -1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}},  {{0, 0, -1}, {-1, 0, 0}},
  };
  const Imath::V2f uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const Face& f : faces) {
    const Imath::V3f b = f.n.cross(f.t);
    const uint32_t base = uint32_t(m.positions.size());
    for (const auto& t : uv) {
      const Imath::V3f p = f.n + f.t * (2.0f * t.x - 1.0f) + b * (2.0f * t.y - 1.0f);
      m.positions.emplace_back(p.x * half.x, p.y * half.y, p.z * half.z);
      m.normals.push_back(f.n);
      m.uvs.emplace_back(t.x, 1.0f - t.y);
      m.tangents.emplace_back(f.t.x, f.t.y, f.t.z, 1.0f);
    }
    addTriangle(m, base, base + 1, base + 2);
    addTriangle(m, base, base + 2, base + 3);
  }
  return m;
}

TriangleMesh makeDisk(float radius, int segments) {
  requirePositive(radius, "disk radius");
  requireSegments(segments);
  TriangleMesh m;
  m.name = "disk";
  auto addVertex = [&](float x, float y) {
    m.positions.emplace_back(x, y, 0.0f);
    m.normals.emplace_back(0.0f, 0.0f, 1.0f);
    m.uvs.emplace_back(0.5f + 0.5f * x / radius, 0.5f - 0.5f * y / radius);
    m.tangents.emplace_back(1.0f, 0.0f, 0.0f, 1.0f);
  };
  addVertex(0.0f, 0.0f);
  for (int i = 0; i < segments; ++i) {
    const float phi = 2.0f * kPi * float(i) / float(segments);
    addVertex(radius * std::cos(phi), radius * std::sin(phi));
  }
  for (int i = 0; i < segments; ++i)
    addTriangle(m, 0, 1 + i, 1 + (i + 1) % segments);
  return m;
}

}  // namespace gt::geom

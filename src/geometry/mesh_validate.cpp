#include "geometry/mesh_validate.h"

#include <cmath>
#include <sstream>

namespace gt::geom {
namespace {

bool finite(const Imath::V3f& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

[[noreturn]] void fail(const TriangleMesh& m, const std::string& what) {
  throw MeshError((m.name.empty() ? std::string("mesh") : m.name) + ": " + what);
}

void warn(const TriangleMesh& m, std::vector<std::string>* warnings, const std::string& what) {
  if (warnings) warnings->push_back((m.name.empty() ? std::string("mesh") : m.name) + ": " + what);
}

template <class Attr>
void checkSize(const TriangleMesh& m, const std::vector<Attr>& attr, const char* what) {
  if (!attr.empty() && attr.size() != m.positions.size()) {
    std::ostringstream os;
    os << "has " << attr.size() << " " << what << " for " << m.positions.size() << " vertices";
    fail(m, os.str());
  }
}

}  // namespace

void validateMesh(TriangleMesh& m, std::vector<std::string>* warnings) {
  const size_t n = m.positions.size();
  if (m.indices.size() % 3 != 0)
    fail(m, "index count " + std::to_string(m.indices.size()) + " is not a multiple of 3");
  checkSize(m, m.normals, "normals");
  checkSize(m, m.uvs, "uvs");
  checkSize(m, m.tangents, "tangents");
  checkSize(m, m.colors, "colours");
  for (size_t i = 0; i < n; ++i)
    if (!finite(m.positions[i])) fail(m, "vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (size_t i = 0; i < m.normals.size(); ++i)
    if (!finite(m.normals[i])) fail(m, "vertex " + std::to_string(i) + " has a non-finite normal");
  for (size_t i = 0; i < m.uvs.size(); ++i)
    if (!std::isfinite(m.uvs[i].x) || !std::isfinite(m.uvs[i].y))
      fail(m, "vertex " + std::to_string(i) + " has a non-finite uv");
  for (size_t i = 0; i < m.tangents.size(); ++i) {
    const auto& t = m.tangents[i];
    if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z) || !std::isfinite(t.w))
      fail(m, "vertex " + std::to_string(i) + " has a non-finite tangent");
  }
  for (size_t i = 0; i < m.colors.size(); ++i) {
    const auto& c = m.colors[i];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.w))
      fail(m, "vertex " + std::to_string(i) + " has a non-finite colour");
  }
  for (size_t k = 0; k < m.indices.size(); ++k)
    if (m.indices[k] >= n) {
      std::ostringstream os;
      os << "triangle " << k / 3 << " references vertex " << m.indices[k] << " but there are only "
         << n << " vertices";
      fail(m, os.str());
    }

  // Drop degenerate triangles: they have no normal and Embree would never hit them
  // anyway, but they would break normal computation and area-light sampling.
  size_t dropped = 0, firstDropped = 0;
  std::vector<uint32_t> kept;
  kept.reserve(m.indices.size());
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
    const Imath::V3f g = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    if (a == b || b == c || a == c || !(g.length2() > 0.0f)) {
      if (dropped++ == 0) firstDropped = t;
      continue;
    }
    kept.insert(kept.end(), {a, b, c});
  }
  if (dropped) {
    m.indices.swap(kept);
    warn(m, warnings, "dropped " + std::to_string(dropped) + " degenerate triangle" +
                          (dropped > 1 ? "s" : "") + " (first: triangle " +
                          std::to_string(firstDropped) + ")");
  }
  if (m.indices.empty()) fail(m, n == 0 ? "no vertices and no triangles" : "no triangles");

  if (!m.normals.empty()) {
    std::vector<Imath::V3f> faceSum;  // area-weighted, computed only when needed
    std::vector<bool> used;
    size_t repaired = 0;
    for (size_t i = 0; i < m.normals.size(); ++i) {
      const float len = m.normals[i].length();
      if (len > 1e-20f) {
        m.normals[i] /= len;
        continue;
      }
      if (faceSum.empty()) {
        faceSum.assign(n, Imath::V3f(0.0f));
        used.assign(n, false);
        for (size_t t = 0; t < m.triangleCount(); ++t) {
          const uint32_t* f = &m.indices[3 * t];
          const Imath::V3f g =
              (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]);
          for (int k = 0; k < 3; ++k) {
            faceSum[f[k]] += g;
            used[f[k]] = true;
          }
        }
      }
      const float fl = faceSum[i].length();
      // A vertex no triangle uses (left over by a dropped degenerate one) is never
      // shaded: any unit normal will do, and it is not worth a warning.
      m.normals[i] = fl > 0.0f ? faceSum[i] / fl : Imath::V3f(0.0f, 0.0f, 1.0f);
      if (used[i]) ++repaired;
    }
    if (repaired)
      warn(m, warnings, "replaced " + std::to_string(repaired) +
                            " zero-length vertex normal(s) by face normals");
  }
  // A zero tangent cannot be repaired locally; without tangents the renderer builds
  // its frame from the normal, so drop them all rather than hand out a broken frame.
  for (size_t i = 0; i < m.tangents.size(); ++i) {
    auto& t = m.tangents[i];
    Imath::V3f v(t.x, t.y, t.z);
    const float len = v.length();
    if (!(len > 1e-20f)) {
      warn(m, warnings, "vertex " + std::to_string(i) + " has a zero tangent; tangents dropped");
      m.tangents.clear();
      break;
    }
    v /= len;
    t = Imath::V4f(v.x, v.y, v.z, t.w < 0.0f ? -1.0f : 1.0f);
  }
}

}  // namespace gt::geom

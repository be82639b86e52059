#include "geometry/tangents.h"

#include <cmath>

namespace gt::geom {
namespace {

using Imath::V2f;
using Imath::V3f;
using Imath::V4f;

float cornerAngle(const V3f& a, const V3f& b, const V3f& c) {
  const V3f e1 = b - a, e2 = c - a;
  return std::atan2(e1.cross(e2).length(), e1.dot(e2));
}

// Any unit vector orthogonal to n.
V3f perpendicular(const V3f& n) {
  const V3f t = std::abs(n.x) < 0.9f ? V3f(1, 0, 0).cross(n) : V3f(0, 1, 0).cross(n);
  return t.normalized();
}

}  // namespace

void generateTangents(TriangleMesh& mesh) {
  if (!mesh.hasNormals() || !mesh.hasUvs() || mesh.normals.size() != mesh.positions.size() ||
      mesh.uvs.size() != mesh.positions.size())
    return;
  const size_t n = mesh.positions.size(), faces = mesh.triangleCount();
  // Accumulated tangents per (vertex, handedness): index 2v for w = +1, 2v+1 for -1.
  std::vector<V3f> acc(2 * n, V3f(0.0f));
  std::vector<uint8_t> used(2 * n, 0);
  std::vector<uint8_t> cornerFlip(3 * faces, 0);
  for (size_t f = 0; f < faces; ++f) {
    const uint32_t* t = &mesh.indices[3 * f];
    const V3f &p0 = mesh.positions[t[0]], &p1 = mesh.positions[t[1]], &p2 = mesh.positions[t[2]];
    const V2f &w0 = mesh.uvs[t[0]], &w1 = mesh.uvs[t[1]], &w2 = mesh.uvs[t[2]];
    const V3f e1 = p1 - p0, e2 = p2 - p0;
    const V2f d1 = w1 - w0, d2 = w2 - w0;
    const float r = d1.x * d2.y - d2.x * d1.y;
    V3f dpdu(0.0f), dpdv(0.0f);
    if (std::abs(r) > 1e-20f && std::isfinite(r)) {
      dpdu = (e1 * d2.y - e2 * d1.y) / r;
      dpdv = (e2 * d1.x - e1 * d2.x) / r;
    }
    const float angle[3] = {cornerAngle(p0, p1, p2), cornerAngle(p1, p2, p0), cornerAngle(p2, p0, p1)};
    for (int k = 0; k < 3; ++k) {
      const V3f& nv = mesh.normals[t[k]];
      V3f tp = dpdu - nv * nv.dot(dpdu);
      const float len = tp.length();
      // Bitangent towards decreasing v (glTF): w = sign(cross(n, t) . -dp/dv).
      const bool flip = nv.cross(tp).dot(-dpdv) < 0.0f;
      cornerFlip[3 * f + k] = flip;
      const size_t slot = 2 * size_t(t[k]) + flip;
      used[slot] = 1;
      if (len > 0.0f && std::isfinite(len)) acc[slot] += tp * (angle[k] / len);
    }
  }
  // Output vertices: one per used (vertex, handedness).
  std::vector<uint32_t> newIndex(2 * n, UINT32_MAX);
  TriangleMesh out;
  out.name = mesh.name;
  const bool rest = mesh.deforming();
  for (size_t slot = 0; slot < 2 * n; ++slot) {
    if (!used[slot]) continue;
    const size_t v = slot / 2;
    newIndex[slot] = uint32_t(out.positions.size());
    out.positions.push_back(mesh.positions[v]);
    out.normals.push_back(mesh.normals[v]);
    out.uvs.push_back(mesh.uvs[v]);
    if (mesh.hasColors()) out.colors.push_back(mesh.colors[v]);
    if (rest) out.restPositions.push_back(mesh.restPositions[v]);
    if (rest && !mesh.restNormals.empty()) out.restNormals.push_back(mesh.restNormals[v]);
    const V3f& nv = mesh.normals[v];
    V3f t = acc[slot] - nv * nv.dot(acc[slot]);
    const float len = t.length();
    t = len > 1e-20f && std::isfinite(len) ? t / len : perpendicular(nv);
    out.tangents.emplace_back(t.x, t.y, t.z, (slot & 1) ? -1.0f : 1.0f);
  }
  out.indices.resize(mesh.indices.size());
  for (size_t c = 0; c < mesh.indices.size(); ++c)
    out.indices[c] = newIndex[2 * size_t(mesh.indices[c]) + cornerFlip[c]];
  mesh = std::move(out);
}

}  // namespace gt::geom

// Marching tetrahedra (see the header). Hand-written rather than taken from a library:
// OpenVDB's volumeToMesh (the maintained option, Debian's libopenvdb-dev) is not a
// dependency of the project and would add a large one for ~100 lines of code; libigl is
// not packaged in Debian 12.
#include "geometry/implicit_tessellate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace gt::geom {

using Imath::V3f;

namespace {
inline float dot3(const V3f& a, const V3f& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3f cross3(const V3f& a, const V3f& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// The six tetrahedra of the Kuhn split of a cube (corner bits: x = 1, y = 2, z = 4).
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
}  // namespace

TriangleMesh tessellate(const ImplicitSurface& surface, int resolution) {
  if (resolution < 2 || resolution > 1024) throw std::invalid_argument("tessellation resolution must be in [2, 1024]");
  const Imath::Box3f b = surface.bounds();
  if (b.isEmpty()) throw std::invalid_argument("cannot tessellate an empty surface");
  const V3f ext = b.size();
  const float cell = std::max({ext.x, ext.y, ext.z}) / float(resolution);
  // The grid starts an odd fraction of a cell outside the bounds so that grid points
  // rarely fall exactly on the surface of simple shapes (a zero corner would give
  // coinciding edge vertices and degenerate triangles, which are dropped).
  const V3f lo = b.min - V3f(cell * 1.3819660f);
  const int nx = int(std::ceil(ext.x / cell)) + 3, ny = int(std::ceil(ext.y / cell)) + 3,
            nz = int(std::ceil(ext.z / cell)) + 3;  // cells per axis
  const uint64_t sx = uint64_t(nx) + 1, sy = uint64_t(ny) + 1;
  auto gridPoint = [&](int i, int j, int k) { return lo + V3f(float(i), float(j), float(k)) * cell; };

  TriangleMesh mesh;
  mesh.name = surface.name.empty() ? "implicit" : surface.name;
  std::unordered_map<uint64_t, uint32_t> edgeVertex;  // (lower grid id, higher grid id) -> vertex
  const uint64_t gridCount = sx * sy * (uint64_t(nz) + 1);
  auto vertexOn = [&](uint64_t ga, const V3f& pa, float va, uint64_t gb, const V3f& pb, float vb) -> uint32_t {
    const uint64_t key = std::min(ga, gb) * gridCount + std::max(ga, gb);
    auto it = edgeVertex.find(key);
    if (it != edgeVertex.end()) return it->second;
    const float w = va / (va - vb);
    V3f p = pa + (pb - pa) * w;
    const V3f start = p;
    for (int it2 = 0; it2 < 2; ++it2) {  // Newton steps onto the zero set
      V3f g;
      const float f = surface.valueAndGradient(p, g);
      const float gg = dot3(g, g);
      if (!(gg > 0.0f)) break;
      const V3f q = p - g * (f / gg);
      if ((q - start).length() > cell) break;
      p = q;
    }
    V3f n = surface.gradient(p);
    const float nl = n.length();
    n = nl > 0.0f ? n / nl : V3f(0, 1, 0);
    const uint32_t index = uint32_t(mesh.positions.size());
    mesh.positions.push_back(p);
    mesh.normals.push_back(n);
    edgeVertex.emplace(key, index);
    return index;
  };
  auto emit = [&](uint32_t a, uint32_t bb, uint32_t c) {
    if (a == bb || bb == c || a == c) return;
    const V3f& p0 = mesh.positions[a];
    const V3f n = cross3(mesh.positions[bb] - p0, mesh.positions[c] - p0);
    if (!(dot3(n, n) > 0.0f)) return;
    const V3f g = mesh.normals[a] + mesh.normals[bb] + mesh.normals[c];
    if (dot3(n, g) < 0.0f) std::swap(bb, c);
    mesh.indices.insert(mesh.indices.end(), {a, bb, c});
  };

  // Two layers of samples at a time: memory O(nx ny), not O(n^3).
  std::vector<float> layer0(sx * sy), layer1(sx * sy);
  auto sampleLayer = [&](int k, std::vector<float>& out) {
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        float v = surface.value(gridPoint(i, j, k));
        out[uint64_t(j) * sx + uint64_t(i)] = v == 0.0f ? 1e-30f : v;  // no vertex exactly on a corner
      }
  };
  sampleLayer(0, layer0);
  for (int k = 0; k < nz; ++k) {
    sampleLayer(k + 1, layer1);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::array<uint64_t, 8> gid;
        std::array<float, 8> val;
        std::array<V3f, 8> pos;
        for (int c = 0; c < 8; ++c) {
          const int ci = i + (c & 1), cj = j + ((c >> 1) & 1), ck = k + ((c >> 2) & 1);
          gid[c] = (uint64_t(ck) * sy + uint64_t(cj)) * sx + uint64_t(ci);
          val[c] = ((c & 4) ? layer1 : layer0)[uint64_t(cj) * sx + uint64_t(ci)];
          pos[c] = gridPoint(ci, cj, ck);
        }
        bool anyIn = false, anyOut = false;
        for (float v : val) (v < 0.0f ? anyIn : anyOut) = true;
        if (!anyIn || !anyOut) continue;
        for (const auto& tet : kTets) {
          int in[4], out[4], nin = 0, nout = 0;
          for (int c : tet) (val[c] < 0.0f ? in[nin++] : out[nout++]) = c;
          if (nin == 0 || nout == 0) continue;
          auto v = [&](int a, int bb) { return vertexOn(gid[a], pos[a], val[a], gid[bb], pos[bb], val[bb]); };
          if (nin == 1) {
            emit(v(in[0], out[0]), v(in[0], out[1]), v(in[0], out[2]));
          } else if (nout == 1) {
            emit(v(out[0], in[0]), v(out[0], in[1]), v(out[0], in[2]));
          } else {  // a quad: the cycle in0-out0, in0-out1, in1-out1, in1-out0
            const uint32_t q0 = v(in[0], out[0]), q1 = v(in[0], out[1]), q2 = v(in[1], out[1]), q3 = v(in[1], out[0]);
            emit(q0, q1, q2);
            emit(q0, q2, q3);
          }
        }
      }
    std::swap(layer0, layer1);
  }
  return mesh;
}

}  // namespace gt::geom

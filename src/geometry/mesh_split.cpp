#include "geometry/mesh_split.h"

#include <cstdint>
#include <map>
#include <stdexcept>

namespace gt::geom {

std::vector<std::pair<int, TriangleMesh>> splitByTriangleGroup(const TriangleMesh& mesh,
                                                               const std::vector<int>& group) {
  if (group.size() != mesh.triangleCount())
    throw std::invalid_argument("splitByTriangleGroup: one group per triangle expected");
  std::map<int, std::vector<size_t>> triangles;
  for (size_t t = 0; t < group.size(); ++t) triangles[group[t]].push_back(t);
  std::vector<std::pair<int, TriangleMesh>> out;
  if (triangles.size() <= 1) {
    out.emplace_back(triangles.empty() ? -1 : triangles.begin()->first, mesh);
    return out;
  }
  for (const auto& [id, list] : triangles) {
    TriangleMesh m;
    m.name = mesh.name;
    std::vector<uint32_t> remap(mesh.positions.size(), UINT32_MAX);
    auto copy = [&](auto& dst, const auto& src, uint32_t v) {
      if (!src.empty()) dst.push_back(src[v]);
    };
    for (size_t t : list)
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = mesh.indices[3 * t + k];
        if (remap[v] == UINT32_MAX) {
          remap[v] = uint32_t(m.positions.size());
          m.positions.push_back(mesh.positions[v]);
          copy(m.normals, mesh.normals, v);
          copy(m.uvs, mesh.uvs, v);
          copy(m.tangents, mesh.tangents, v);
          copy(m.colors, mesh.colors, v);
          copy(m.restPositions, mesh.restPositions, v);
          copy(m.restNormals, mesh.restNormals, v);
        }
        m.indices.push_back(remap[v]);
      }
    out.emplace_back(id, std::move(m));
  }
  return out;
}

}  // namespace gt::geom

// An indexed triangle mesh as the renderer consumes it: positions, optional smooth
// normals, uvs and tangents, three indices per triangle. Loaders and built-in shapes
// produce it; the render layer hands it to Embree.
#pragma once
#include <Imath/ImathVec.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gt::geom {

struct TriangleMesh {
  std::string name;                    // for messages: file name or shape name
  std::vector<Imath::V3f> positions;
  std::vector<Imath::V3f> normals;     // per vertex, unit length; empty = faceted shading
  std::vector<Imath::V2f> uvs;         // per vertex; empty = none
  std::vector<Imath::V4f> tangents;    // per vertex, xyz + handedness w (glTF); empty = none
  std::vector<uint32_t> indices;       // 3 per triangle, each < positions.size()

  std::size_t triangleCount() const { return indices.size() / 3; }
  bool hasNormals() const { return !normals.empty(); }
  bool hasUvs() const { return !uvs.empty(); }
  bool hasTangents() const { return !tangents.empty(); }
};

}  // namespace gt::geom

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
  // per vertex; empty = none. glTF convention everywhere: (0,0) is the top-left of a
  // texture image (row 0 of scene::Texture::pixels), v grows downwards. OBJ/PLY/OFF
  // store OpenGL-style uvs (v up) and are flipped (v' = 1 - v) by loadMesh.
  std::vector<Imath::V2f> uvs;
  // per vertex, xyz = direction of increasing u, w = +-1 handedness as in glTF:
  // bitangent = w * cross(normal, xyz) points towards decreasing v (image "up").
  std::vector<Imath::V4f> tangents;    // empty = none
  // per vertex linear RGBA (glTF COLOR_0, PLY/OBJ vertex colours): multiplies the base
  // colour, alpha multiplies the material's alpha. Empty = none.
  std::vector<Imath::V4f> colors;
  std::vector<uint32_t> indices;       // 3 per triangle, each < positions.size()
  // Rest pose of a deforming mesh (animation): the undeformed positions and normals,
  // which positions/normals are recomputed from every frame. Empty = not deforming.
  // restNormals is empty when the mesh has no normals.
  std::vector<Imath::V3f> restPositions;
  std::vector<Imath::V3f> restNormals;

  std::size_t triangleCount() const { return indices.size() / 3; }
  bool hasNormals() const { return !normals.empty(); }
  bool hasUvs() const { return !uvs.empty(); }
  bool hasTangents() const { return !tangents.empty(); }
  bool hasColors() const { return !colors.empty(); }
  bool deforming() const { return !restPositions.empty(); }
};

}  // namespace gt::geom

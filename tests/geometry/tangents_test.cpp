// Generated tangents (MikkTSpace's rules): along +u in the normal's plane, handedness
// from the uv layout, and vertices split where mirrored uvs meet.
#include "geometry/tangents.h"

#include <gtest/gtest.h>

using gt::geom::generateTangents;
using gt::geom::TriangleMesh;
using Imath::V2f;
using Imath::V3f;

TEST(Tangents, FollowIncreasingUWithGltfHandedness) {
  // A quad in z = 0 with u along +x and v growing towards -y (glTF: v down the image):
  // tangent +x, bitangent = w cross(n, t) = w (+y) must point to decreasing v: w = +1.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.normals.assign(4, V3f(0, 0, 1));
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  generateTangents(m);
  ASSERT_EQ(m.tangents.size(), 4u);
  for (const auto& t : m.tangents) EXPECT_EQ(t, Imath::V4f(1, 0, 0, 1));
  // v growing with +y instead (an OpenGL-style layout): the bitangent flips, w = -1.
  TriangleMesh g = m;
  g.tangents.clear();
  g.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  generateTangents(g);
  for (const auto& t : g.tangents) EXPECT_EQ(t, Imath::V4f(1, 0, 0, -1));
}

TEST(Tangents, MirroredUvsSplitVerticesAndBareMeshesGetNone) {
  // Two triangles sharing the edge x = 0, the right one with its u mirrored (a
  // symmetric model's texture reused): the shared vertices get one tangent per side.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};
  m.normals.assign(4, V3f(0, 0, 1));
  m.uvs = {{1, 1}, {1, 0}, {0, 1}, {0, 1}};  // u grows towards x = 0 from both sides
  m.indices = {2, 0, 1, 0, 3, 1};
  generateTangents(m);
  EXPECT_EQ(m.positions.size(), 6u);  // vertices 0 and 1 split
  for (size_t c = 0; c < 6; ++c) {
    const auto& t = m.tangents[m.indices[c]];
    const float expectX = c < 3 ? 1.0f : -1.0f;  // +u is +x on the left, -x on the right
    EXPECT_NEAR(t.x, expectX, 1e-6f) << c;
    EXPECT_NEAR(t.w, c < 3 ? 1.0f : -1.0f, 0.0f) << c;
  }
  // Without uvs or normals nothing is generated.
  TriangleMesh bare;
  bare.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bare.indices = {0, 1, 2};
  generateTangents(bare);
  EXPECT_TRUE(bare.tangents.empty());
}

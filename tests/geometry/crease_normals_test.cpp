// Crease-angle vertex normals for meshes that come without any: sharp edges stay sharp,
// smooth surfaces stay smooth, and high-valence fans stay cheap.
#include "geometry/crease_normals.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "geometry/shapes.h"

using gt::geom::computeCreaseNormals;
using gt::geom::TriangleMesh;
using Imath::V3f;

namespace {

// The 8-vertex cube of a typical OBJ export: shared corners, no normals.
TriangleMesh cube() {
  TriangleMesh m;
  m.name = "cube";
  for (int i = 0; i < 8; ++i) m.positions.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  return m;
}

V3f faceNormal(const TriangleMesh& m, size_t tri) {
  const V3f& a = m.positions[m.indices[3 * tri]];
  return (m.positions[m.indices[3 * tri + 1]] - a).cross(m.positions[m.indices[3 * tri + 2]] - a).normalized();
}

}  // namespace

TEST(CreaseNormals, CubeKeepsItsFaceNormals) {
  TriangleMesh m = cube();
  computeCreaseNormals(m, 30.0f);
  EXPECT_EQ(m.positions.size(), 24u);  // each corner split three ways, one per face
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (size_t c = 0; c < m.indices.size(); ++c)
    EXPECT_EQ(m.normals[m.indices[c]], faceNormal(m, c / 3)) << "corner " << c;
}

TEST(CreaseNormals, AtOneEightyTheCubeIsSmoothedAndAtZeroFaceted) {
  TriangleMesh smooth = cube();
  computeCreaseNormals(smooth, 180.0f);
  ASSERT_EQ(smooth.positions.size(), 8u);
  // Each corner touches three faces with equal (90 degree) corner angles in total per
  // face, so its normal points along the diagonal.
  for (size_t v = 0; v < 8; ++v)
    EXPECT_NEAR((smooth.normals[v] - smooth.positions[v].normalized()).length(), 0.0f, 1e-6f);
  TriangleMesh faceted = cube();
  computeCreaseNormals(faceted, 0.0f);
  EXPECT_EQ(faceted.positions.size(), 24u);
}

TEST(CreaseNormals, AngleWeightingIgnoresHowAQuadWasTriangulated) {
  // A vertex at the corner of a fold: on one side one triangle (90 degree corner), on
  // the other the same quad split into three fan triangles (30 degrees each). Angle
  // weights give both faces equal say; counting faces would give the fan 3x the weight.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};  // face A in z = 0
  m.indices = {0, 1, 2};
  const uint32_t base = 3;
  const float s = std::sqrt(0.5f);
  // Face B in the plane y = 0, fanned around the origin between +x and +z in 30 degrees.
  for (int k = 0; k <= 3; ++k) {
    const float a = float(M_PI) / 6.0f * k;
    m.positions.emplace_back(std::cos(a), 0.0f, std::sin(a));
  }
  for (uint32_t k = 0; k < 3; ++k) m.indices.insert(m.indices.end(), {0, base + k + 1, base + k});
  computeCreaseNormals(m, 180.0f);
  const V3f n0 = m.normals[m.indices[0]];
  EXPECT_NEAR((n0 - V3f(0, s, s)).length(), 0.0f, 1e-5f) << n0;
  EXPECT_EQ(m.normals[m.indices[3]], n0);  // one vertex at the shared corner: not split
}

TEST(CreaseNormals, FinelyTessellatedSphereIsNotSplit) {
  TriangleMesh m = gt::geom::makeSphere(1.0f, 48);  // faces meet at 7.5 degrees
  const size_t vertices = m.positions.size();
  m.normals.clear();
  // The shape's pole copies differ by sin(pi) ~ 1e-7; a file would store them rounded.
  for (V3f& p : m.positions)
    for (int k = 0; k < 3; ++k) p[k] = std::round(p[k] * 1e6f) / 1e6f;
  computeCreaseNormals(m, 30.0f);
  EXPECT_LE(m.positions.size(), vertices);  // uv-seam copies may merge normals, never more
  double worst = 0;
  size_t at = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const double e = (m.normals[v] - m.positions[v].normalized()).length();
    if (e > worst) worst = e, at = v;
  }
  std::printf("largest normal error %g at (%g %g %g)\n", worst, m.positions[at].x, m.positions[at].y,
              m.positions[at].z);
  // Angle-weighted normals of a 48 x 24 uv sphere are off by 0.0027 (measured), a
  // fiftieth of the 0.13 rad between neighbouring faces; one face's normal would be
  // off by half that angle, 0.065.
  EXPECT_LT(worst, 0.01);
}

TEST(CreaseNormals, HighValenceFanStaysLinear) {
  // A cone with 200000 triangles around one apex: pairwise comparison there would
  // take 4e10 steps; clustering makes it a few million.
  TriangleMesh m;
  m.name = "cone";
  const int n = 200000;
  m.positions.emplace_back(0.0f, 0.0f, 1.0f);
  for (int k = 0; k < n; ++k) {
    const float a = 2.0f * float(M_PI) * k / n;
    m.positions.emplace_back(std::cos(a), std::sin(a), 0.0f);
  }
  for (int k = 0; k < n; ++k) m.indices.insert(m.indices.end(), {0u, uint32_t(1 + k), uint32_t(1 + (k + 1) % n)});
  const auto t0 = std::chrono::steady_clock::now();
  computeCreaseNormals(m, 30.0f);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Not a speed assertion: a quadratic loop would not finish within the test timeout.
  std::printf("cone with %d triangles: %.3f s\n", n, seconds);
  EXPECT_EQ(m.triangleCount(), size_t(n));
  for (const V3f& nrm : m.normals) EXPECT_NEAR(nrm.length(), 1.0f, 1e-5f);
}

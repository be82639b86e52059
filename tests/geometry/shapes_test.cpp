#include "geometry/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using gt::geom::TriangleMesh;
using Imath::V3f;

namespace {

constexpr float kPi = 3.14159265358979323846f;

// Properties every built-in shape must have: consistent array sizes, valid indices,
// unit normals, tangents orthogonal to normals, and counter-clockwise winding seen
// from the normal side (geometric normal agrees with the vertex normals).
void expectWellFormed(const TriangleMesh& m) {
  const size_t n = m.positions.size();
  ASSERT_GT(m.triangleCount(), 0u);
  ASSERT_EQ(m.indices.size() % 3, 0u);
  ASSERT_EQ(m.normals.size(), n);
  ASSERT_EQ(m.uvs.size(), n);
  ASSERT_EQ(m.tangents.size(), n);
  for (uint32_t i : m.indices) ASSERT_LT(i, n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(m.normals[i].length(), 1.0f, 1e-5f) << "vertex " << i;
    const V3f t(m.tangents[i].x, m.tangents[i].y, m.tangents[i].z);
    EXPECT_NEAR(t.length(), 1.0f, 1e-5f) << "vertex " << i;
    EXPECT_NEAR(t.dot(m.normals[i]), 0.0f, 1e-5f) << "vertex " << i;
    EXPECT_EQ(std::abs(m.tangents[i].w), 1.0f);
  }
  // Tangent and bitangent agree with the uv parametrisation on every triangle:
  // dP/du is along T, and dP/dv against the bitangent B = w cross(N, T).
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
    const V3f e1 = m.positions[i1] - m.positions[i0], e2 = m.positions[i2] - m.positions[i0];
    const Imath::V2f d1 = m.uvs[i1] - m.uvs[i0], d2 = m.uvs[i2] - m.uvs[i0];
    const float det = d1.x * d2.y - d1.y * d2.x;
    if (std::abs(det) < 1e-12f) continue;  // uv-degenerate (sphere seam/pole corners)
    const V3f dpdu = (e1 * d2.y - e2 * d1.y) / det, dpdv = (e2 * d1.x - e1 * d2.x) / det;
    const auto& tg = m.tangents[i0];
    const V3f T(tg.x, tg.y, tg.z), B = m.normals[i0].cross(T) * tg.w;
    EXPECT_GT(dpdu.dot(T), 0.0f) << "triangle " << t;
    EXPECT_LT(dpdv.dot(B), 0.0f) << "triangle " << t;
  }
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
    const V3f g = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    ASSERT_GT(g.length(), 0.0f) << "degenerate triangle " << t;
    const V3f avg = m.normals[a] + m.normals[b] + m.normals[c];
    EXPECT_GT(g.dot(avg), 0.0f) << "triangle " << t << " winds against its normals";
  }
}

double surfaceArea(const TriangleMesh& m) {
  double area = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const V3f& a = m.positions[m.indices[3 * t]];
    const V3f& b = m.positions[m.indices[3 * t + 1]];
    const V3f& c = m.positions[m.indices[3 * t + 2]];
    area += 0.5 * (b - a).cross(c - a).length();
  }
  return area;
}

}  // namespace

TEST(Shapes, SphereIsWellFormedAndOnTheSurface) {
  const TriangleMesh m = gt::geom::makeSphere(2.0f, 32);
  expectWellFormed(m);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(m.positions[i].length(), 2.0f, 1e-5f);
    EXPECT_NEAR((m.positions[i] / 2.0f - m.normals[i]).length(), 0.0f, 1e-5f);
  }
  // 32 segments x 16 rings, minus one collapsed triangle per segment at each pole.
  EXPECT_EQ(m.triangleCount(), size_t(32 * 16 * 2 - 2 * 32));
  // A polyhedron inscribed in the sphere: area below 4 pi r^2 and approaching it;
  // at 32 segments the chord error in area is below 2%.
  const double exact = 4.0 * kPi * 4.0;
  const double area = surfaceArea(m);
  EXPECT_LT(area, exact);
  EXPECT_GT(area, 0.98 * exact);
}

TEST(Shapes, SphereTangentFollowsU) {
  const TriangleMesh m = gt::geom::makeSphere(1.0f, 16);
  // At the equator vertex with u = 0.25 (phi = pi/2 -> position -Z), dP/du is along -X.
  const int row = 17, ring = 4;  // rings = 8, equator is ring 4
  const int i = ring * row + 4;
  EXPECT_NEAR(m.uvs[i].x, 0.25f, 1e-6f);
  EXPECT_NEAR(m.uvs[i].y, 0.5f, 1e-6f);
  EXPECT_NEAR((m.positions[i] - V3f(0, 0, -1)).length(), 0.0f, 1e-5f);
  EXPECT_NEAR(m.tangents[i].x, -1.0f, 1e-5f);
  // v = 0 at the north pole (top of the image), bitangent w*cross(N,T) points north.
  for (size_t k = 0; k < m.positions.size(); ++k)
    if (m.positions[k].y > 0.999f) {
      EXPECT_NEAR(m.uvs[k].y, 0.0f, 1e-6f);
    }
  const V3f t(m.tangents[i].x, m.tangents[i].y, m.tangents[i].z);
  EXPECT_GT((m.normals[i].cross(t) * m.tangents[i].w).y, 0.99f);
}

TEST(Shapes, QuadIsUnitSquareFacingZ) {
  const TriangleMesh m = gt::geom::makeQuad();
  expectWellFormed(m);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_NEAR(surfaceArea(m), 1.0, 1e-6);
  for (const V3f& p : m.positions) {
    EXPECT_EQ(std::abs(p.x), 0.5f);
    EXPECT_EQ(std::abs(p.y), 0.5f);
    EXPECT_EQ(p.z, 0.0f);
  }
  for (const V3f& n : m.normals) EXPECT_EQ(n, V3f(0, 0, 1));
  const TriangleMesh big = gt::geom::makeQuad(4.0f, 2.0f);
  EXPECT_NEAR(surfaceArea(big), 8.0, 1e-5);
  // uv (0,0) is the image's top-left: the -x,+y corner.
  for (size_t i = 0; i < big.positions.size(); ++i) {
    EXPECT_EQ(big.uvs[i].x > 0.5f, big.positions[i].x > 0.0f);
    EXPECT_EQ(big.uvs[i].y > 0.5f, big.positions[i].y < 0.0f);
  }
}

TEST(Shapes, BoxHasSixOutwardFaces) {
  const TriangleMesh m = gt::geom::makeBox(1.0f, 2.0f, 3.0f);
  expectWellFormed(m);
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_NEAR(surfaceArea(m), 2.0 * (1 * 2 + 2 * 3 + 1 * 3), 1e-5);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    // Each vertex lies on the face its normal points out of.
    const V3f& p = m.positions[i];
    const V3f& n = m.normals[i];
    EXPECT_NEAR(p.dot(n), std::abs(n.x) * 0.5f + std::abs(n.y) * 1.0f + std::abs(n.z) * 1.5f, 1e-6f);
  }
}

TEST(Shapes, DiskAreaApproachesPiR2) {
  const TriangleMesh m = gt::geom::makeDisk(2.0f, 64);
  expectWellFormed(m);
  EXPECT_EQ(m.triangleCount(), 64u);
  // Inscribed 64-gon: area = n/2 r^2 sin(2pi/n), exactly.
  EXPECT_NEAR(surfaceArea(m), 32.0 * 4.0 * std::sin(2.0 * kPi / 64.0), 1e-4);
}

TEST(Shapes, RejectsBadParameters) {
  EXPECT_THROW(gt::geom::makeSphere(0.0f), std::invalid_argument);
  EXPECT_THROW(gt::geom::makeSphere(NAN), std::invalid_argument);
  EXPECT_THROW(gt::geom::makeSphere(1.0f, 2), std::invalid_argument);
  EXPECT_THROW(gt::geom::makeQuad(-1.0f, 1.0f), std::invalid_argument);
  EXPECT_THROW(gt::geom::makeBox(1.0f, INFINITY, 1.0f), std::invalid_argument);
  EXPECT_THROW(gt::geom::makeDisk(1.0f, 1), std::invalid_argument);
}

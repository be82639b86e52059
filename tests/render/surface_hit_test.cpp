// The hit record: positions, normals (smooth, faceted, under non-uniform and mirroring
// transforms), the tangent frame and uvs, for instanced meshes.
#include <gtest/gtest.h>

#include <cmath>

#include "render/integrator.h"
#include "test_scenes.h"

namespace gt::render::test {
namespace {

void expectOrthonormal(const Frame& f) {
  EXPECT_NEAR(length(f.s), 1.0f, 1e-5f);
  EXPECT_NEAR(length(f.t), 1.0f, 1e-5f);
  EXPECT_NEAR(length(f.n), 1.0f, 1e-5f);
  EXPECT_NEAR(dot(f.s, f.t), 0.0f, 1e-5f);
  EXPECT_NEAR(dot(f.s, f.n), 0.0f, 1e-5f);
  EXPECT_NEAR(dot(f.t, f.n), 0.0f, 1e-5f);
}

TEST(SurfaceHit, InstancesOfOneMeshWithSmoothFacetedScaledAndMirroredPlacements) {
  scene::Scene s;
  int m = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f));
  addShape(s, geom::makeSphere(1.0f, 64), m, translate(V3f(0, 0, 0)));
  // Three more placements of mesh 0 (instancing: shapes share the mesh index).
  auto place = [&](const Imath::M44f& toWorld, bool faceted) {
    scene::Shape shape;
    shape.mesh = 0;
    shape.material = m;
    shape.objectToWorld = toWorld;
    shape.faceted = faceted;
    s.shapes.push_back(shape);
  };
  place(translate(V3f(5, 0, 0)), true);                                   // 1: faceted
  place(scale(V3f(2, 1, 1)) * translate(V3f(0, 5, 0)), false);            // 2: ellipsoid
  place(scale(V3f(-1, 1, 1)) * translate(V3f(0, -5, 0)), false);          // 3: mirrored
  ASSERT_EQ(s.meshes.size(), 1u);
  Tracer t(s, 16, 16);

  const V3f dir(0, 0, -1);
  SurfaceHit h;
  // Smooth: the interpolated normal is the sphere's normal up to the tessellation.
  ASSERT_TRUE(t.trace(V3f(0.3f, 0.2f, 5), dir, h));
  EXPECT_EQ(h.shapeId, 0);
  EXPECT_NEAR(length(h.p), 1.0f, 2e-3f);
  EXPECT_GT(dot(h.ns, normalize(h.p)), 0.9999f);
  EXPECT_GT(dot(h.ng, h.ns), 0.99f);
  EXPECT_TRUE(h.frontFace);
  EXPECT_TRUE(h.hasUv);
  expectOrthonormal(h.shading);
  EXPECT_EQ(h.shading.n, h.ns);
  // The tangent follows dP/du: the sphere's u runs along longitude (horizontal), so
  // the tangent has no vertical part at the equator-ish hit.
  EXPECT_LT(std::abs(h.shading.s.y), 0.3f);
  EXPECT_GT(length(h.dpdu), 0.0f);

  // Faceted: the shading normal is the geometric one.
  ASSERT_TRUE(t.trace(V3f(5.3f, 0.2f, 5), dir, h));
  EXPECT_EQ(h.shapeId, 1);
  EXPECT_EQ(h.ns, h.ng);
  EXPECT_EQ(h.dndu, V3f(0, 0, 0));

  // Non-uniform scale: normals transform by the inverse transpose. The ellipsoid
  // x^2/4 + y^2 + z^2 = 1 has normal (x/4, y, z).
  ASSERT_TRUE(t.trace(V3f(0.8f, 5.3f, 5), V3f(0, 0, -1), h));
  EXPECT_EQ(h.shapeId, 2);
  V3f q = h.p - V3f(0, 5, 0);
  EXPECT_NEAR(q.x * q.x / 4 + q.y * q.y + q.z * q.z, 1.0f, 5e-3f);
  EXPECT_GT(dot(h.ns, normalize(V3f(q.x / 4, q.y, q.z))), 0.9999f);
  expectOrthonormal(h.shading);

  // Mirroring transform: the winding flips, the normal must still point outwards.
  ASSERT_TRUE(t.trace(V3f(0.3f, -4.8f, 5), dir, h));
  EXPECT_EQ(h.shapeId, 3);
  V3f c = h.p - V3f(0, -5, 0);
  EXPECT_GT(dot(h.ng, c), 0.0f);
  EXPECT_GT(dot(h.ns, normalize(c)), 0.9999f);
  EXPECT_TRUE(h.frontFace);
}

TEST(SurfaceHit, MeshWithoutUvsGetsAnArbitraryOrthonormalFrame) {
  scene::Scene s;
  geom::TriangleMesh tri;
  tri.name = "tri";
  tri.positions = {V3f(-1, -1, 0), V3f(1, -1, 0), V3f(0, 1, 0)};
  tri.indices = {0, 1, 2};
  addShape(s, tri, addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f)), Imath::M44f());
  Tracer t(s, 16, 16);
  SurfaceHit h;
  ASSERT_TRUE(t.trace(V3f(0.1f, 0, 3), V3f(0, 0, -1), h));
  EXPECT_FALSE(h.hasUv);
  EXPECT_EQ(h.ng, V3f(0, 0, 1));
  EXPECT_EQ(h.ns, h.ng);  // no vertex normals: faceted shading
  expectOrthonormal(h.shading);
  // Hit from behind: frontFace false (a one-sided emitter would be dark here).
  ASSERT_TRUE(t.trace(V3f(0.1f, 0, -3), V3f(0, 0, 1), h));
  EXPECT_FALSE(h.frontFace);
}

// A flat face's equal vertex normals give every hit on it the same shading normal and
// frame, bit for bit (the barycentric sum of three equal normals rounds differently from
// hit to hit; the noise's sub-boxes and frame memos need a plane's points to share them).
// Unequal normals are still interpolated.
TEST(SurfaceHit, EqualVertexNormalsGiveOneShadingFrame) {
  scene::Scene s;
  geom::TriangleMesh quad = geom::makeQuad(4.0f, 4.0f);
  ASSERT_TRUE(quad.hasNormals());
  Imath::M44f tilt;
  tilt.setAxisAngle(V3f(1, 0, 0), -1.1f);  // normals with no exact components
  addShape(s, quad, addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f)), tilt);
  Tracer t(s, 16, 16);
  SurfaceHit first, h;
  ASSERT_TRUE(t.trace(V3f(0.0f, 3.0f, 3.0f), normalize(V3f(0.0f, -1.0f, -1.0f)), first));
  int traced = 0;
  for (int k = 0; k < 200; ++k) {
    const V3f o(-1.5f + 0.0153f * float(k), 3.0f + 0.0071f * float(k % 17), 3.0f);
    if (!t.trace(o, normalize(V3f(0.01f * float(k % 7), -1.0f, -1.0f)), h)) continue;
    ++traced;
    EXPECT_TRUE(h.ns.x == first.ns.x && h.ns.y == first.ns.y && h.ns.z == first.ns.z) << k;
    EXPECT_TRUE(h.shading.s.x == first.shading.s.x && h.shading.s.y == first.shading.s.y &&
                h.shading.s.z == first.shading.s.z) << k;
  }
  EXPECT_GT(traced, 150);
}

TEST(Camera, ThinLensRaysThroughOnePixelMeetOnTheFocalPlane) {
  scene::Camera desc;
  desc.fovY = 40;
  desc.lensRadius = 0.2f;
  desc.focusDistance = 4.0f;
  desc.cameraToWorld = lookAt(V3f(1, 2, 3), V3f(0, 0, 0));
  Camera cam(desc, 64, 48);
  V3f forward = cam.forward();
  V3f ref(0, 0, 0);
  for (int i = 0; i < 5; ++i) {
    V2f lens(0.1f + 0.2f * i, 0.9f - 0.17f * i);
    RayDifferential r = cam.generateRay(V2f(20.5f, 30.5f), lens);
    // Distance along the view axis to the focal plane.
    float t = (4.0f - dot(r.o - V3f(1, 2, 3), forward)) / dot(r.d, forward);
    V3f p = r.o + r.d * t;
    if (i == 0) ref = p;
    EXPECT_LT(length(p - ref), 1e-4f) << i;
    EXPECT_LE(length(r.o - V3f(1, 2, 3)), 0.2f + 1e-5f);  // origins on the lens disk
  }
}

}  // namespace
}  // namespace gt::render::test

// Ray differentials against closed forms: a camera facing a plane sees a footprint of
// (distance x pixel angle); through a flat mirror the footprint is that of the mirrored
// camera; through a flat glass slab of thickness T the spread inside shrinks by 1/eta.
#include <gtest/gtest.h>

#include <cmath>

#include "render/integrator.h"
#include "test_scenes.h"

namespace gt::render::test {
namespace {

Imath::M44f rotateY(float radians) {
  Imath::M44f m;
  m.setAxisAngle(V3f(0, 1, 0), radians);
  return m;
}

// The shared Tracer, expecting every ray to hit.
struct Fixture : Tracer {
  Fixture(const scene::Scene& s, int w, int h) : Tracer(s, w, h, 8) {}
  SurfaceHit hit(const RayDifferential& r) const {
    SurfaceHit out;
    EXPECT_TRUE(trace(r, out));
    return out;
  }
};

void expectVecNear(const V3f& a, const V3f& b, float tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

TEST(Differentials, PerspectiveCameraFacingAPlane) {
  const float d = 3.0f, fov = 30.0f;
  const int W = 40, H = 30;
  scene::Scene s;
  s.camera.fovY = fov;  // identity cameraToWorld: at the origin looking down -Z
  addShape(s, geom::makeQuad(10, 10), addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f)),
           translate(V3f(0, 0, -d)));
  Fixture f(s, W, H);
  // For a plane perpendicular to the view axis the offset rays (direction + one pixel
  // step on the z = -1 plane) meet it exactly one step x d away, at every pixel.
  const float step = 2.0f * std::tan(fov * kPi / 360.0f) / H;
  for (V2f px : {V2f(20.5f, 15.5f), V2f(0.5f, 0.5f), V2f(39.2f, 29.9f), V2f(7.3f, 22.1f)}) {
    SurfaceHit h = f.hit(f.camera.generateRay(px, V2f(0.5f, 0.5f)));
    EXPECT_TRUE(h.exactDifferentials);
    expectVecNear(h.dpdx, V3f(step * d, 0, 0), 1e-5f, "dpdx");
    expectVecNear(h.dpdy, V3f(0, -step * d, 0), 1e-5f, "dpdy");
    EXPECT_NEAR(h.footprint(), step * d, 1e-5f);
    // uv derivatives: the 10 x 10 quad maps 10 units to 1 in u.
    EXPECT_NEAR(h.dudx, step * d / 10.0f, 1e-6f);
  }
  // The camera-based approximation agrees with the exact differentials for a point the
  // camera sees directly.
  SurfaceHit h = f.hit(f.camera.generateRay(V2f(9.5f, 3.5f), V2f(0.5f, 0.5f)));
  V3f ax, ay;
  f.camera.approximateDpDxy(h.p, h.ng, ax, ay);
  expectVecNear(ax, h.dpdx, 1e-5f, "approx dpdx");
  expectVecNear(ay, h.dpdy, 1e-5f, "approx dpdy");
}

// After a rough bounce (no differentials) the camera-based footprint is widened, shape
// kept, to the path's ray cone when the cone is wider; a narrower cone leaves it alone.
TEST(Differentials, RoughBounceFootprintWidensToTheRayCone) {
  const float d = 3.0f;
  scene::Scene s;
  s.camera.fovY = 30.0f;
  addShape(s, geom::makeQuad(10, 10), addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f)),
           translate(V3f(0, 0, -d)));
  Fixture f(s, 40, 30);
  RayDifferential r;  // a bounce ray: no differentials
  r.o = V3f(0.3f, -0.2f, -1.0f);
  r.d = normalize(V3f(0.1f, 0.05f, -1.0f));
  RayHit rh;
  ASSERT_TRUE(f.embree.intersect(r, rh));
  const SurfaceHit camera = f.integrator.hitRecord(r, rh);
  ASSERT_FALSE(camera.exactDifferentials);
  const float w = camera.footprint();
  ASSERT_GT(w, 0.0f);
  const SurfaceHit narrow = f.integrator.hitRecord(r, rh, 0.5f * w);
  EXPECT_EQ(narrow.dpdx, camera.dpdx);
  EXPECT_EQ(narrow.dpdy, camera.dpdy);
  const SurfaceHit wide = f.integrator.hitRecord(r, rh, 40.0f * w);
  EXPECT_NEAR(wide.footprint(), 40.0f * w, 1e-4f * 40.0f * w);
  expectVecNear(wide.dpdx, camera.dpdx * 40.0f, 1e-4f * length(wide.dpdx), "dpdx scaled");
  expectVecNear(wide.dpdy, camera.dpdy * 40.0f, 1e-4f * length(wide.dpdy), "dpdy scaled");
  EXPECT_NEAR(wide.dudx, camera.dudx * 40.0f, 1e-4f * std::abs(wide.dudx) + 1e-9f);
  const SurfaceHit bad = f.integrator.hitRecord(r, rh, INFINITY);
  EXPECT_EQ(bad.dpdx, camera.dpdx);
}

// A lobe's spread: the half-angle of a cone of solid angle 1 / pdf, capped.
TEST(Differentials, LobeSpreadFromThePdf) {
  EXPECT_NEAR(lobeSpread(1.0f / kPi), 1.0f, 1e-6f);             // diffuse at normal incidence
  EXPECT_NEAR(lobeSpread(100.0f), std::sqrt(0.01f / kPi), 1e-6f);  // a narrow glossy lobe
  EXPECT_LT(lobeSpread(1000.0f), lobeSpread(100.0f));
  EXPECT_EQ(lobeSpread(0.0f), kMaxConeSpread);
  EXPECT_EQ(lobeSpread(NAN), kMaxConeSpread);
  EXPECT_EQ(lobeSpread(1e-6f), kMaxConeSpread);
}

TEST(Differentials, OrthographicCameraFootprintIsThePixelSize) {
  scene::Scene s;
  s.camera.type = scene::CameraType::Orthographic;
  s.camera.orthoHeight = 3.0f;
  addShape(s, geom::makeQuad(10, 10), addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f)),
           rotateY(0.3f) * translate(V3f(0, 0, -2)));
  Fixture f(s, 32, 24);
  SurfaceHit h = f.hit(f.camera.generateRay(V2f(16, 12), V2f(0.5f, 0.5f)));
  // A plane tilted by 0.3 rad about Y stretches the x footprint by 1/cos(0.3).
  float px = 3.0f / 24;
  EXPECT_NEAR(length(h.dpdx), px / std::cos(0.3f), 1e-5f);
  EXPECT_NEAR(length(h.dpdy), px, 1e-5f);
}

TEST(Differentials, ThroughAMirrorTheyMatchTheMirroredCamera) {
  const int W = 33, H = 25;
  scene::Scene s;
  s.camera.fovY = 30.0f;
  // Mirror through (0,0,-2) facing (1,0,1)/sqrt2; target plane x = 3 facing -X.
  Imath::M44f mirrorToWorld = rotateY(kPi / 4) * translate(V3f(0, 0, -2));
  addShape(s, geom::makeQuad(4, 4), addMaterial(s, scene::MaterialType::Mirror, C3f(1.0f), 0.0f),
           mirrorToWorld);
  addShape(s, geom::makeQuad(10, 10), addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f)),
           rotateY(-kPi / 2) * translate(V3f(3, 0, -2)));
  Fixture f(s, W, H);
  V3f mc, mn;
  mirrorToWorld.multVecMatrix(V3f(0, 0, 0), mc);
  mirrorToWorld.multDirMatrix(V3f(0, 0, 1), mn);
  mn = normalize(mn);
  auto mirrorPoint = [&](const V3f& p) { return p - mn * (2 * dot(p - mc, mn)); };
  auto mirrorDir = [&](const V3f& d) { return d - mn * (2 * dot(d, mn)); };
  auto onTarget = [&](const V3f& o, const V3f& d) { return o + d * ((3.0f - o.x) / d.x); };

  for (V2f px : {V2f(16.5f, 12.5f), V2f(3.5f, 20.5f), V2f(30.5f, 2.5f)}) {
    RayDifferential r = f.camera.generateRay(px, V2f(0.5f, 0.5f));
    SurfaceHit h1 = f.hit(r);
    ASSERT_EQ(h1.shapeId, 0);
    Bsdf mirror(resolveMaterial(f.scene, h1), h1, -r.d);
    BsdfSample bs;
    ASSERT_TRUE(mirror.sample(-r.d, 0.5f, V2f(0.5f, 0.5f), bs));
    RayDifferential r2 = reflectDifferential(r, h1, bs.wi, offsetOrigin(h1, bs.wi));
    SurfaceHit h2 = f.hit(r2);
    ASSERT_EQ(h2.shapeId, 1);
    EXPECT_TRUE(h2.exactDifferentials);
    // The mirrored camera: the same rays reflected as straight lines.
    V3f p = onTarget(mirrorPoint(r.o), mirrorDir(r.d));
    V3f px2 = onTarget(mirrorPoint(r.rxOrigin), mirrorDir(r.rxDirection));
    V3f py2 = onTarget(mirrorPoint(r.ryOrigin), mirrorDir(r.ryDirection));
    expectVecNear(h2.p, p, 1e-3f, "position");
    float scale = length(px2 - p);
    expectVecNear(h2.dpdx, px2 - p, 1e-3f * scale, "dpdx");
    expectVecNear(h2.dpdy, py2 - p, 1e-3f * scale, "dpdy");
  }
}

TEST(Differentials, ThroughAGlassSlabTheSpreadShrinksByEta) {
  const int W = 33, H = 33;  // odd: the centre pixel's ray is the optical axis
  const float eta = 1.5f, fov = 30.0f;
  scene::Scene s;
  s.camera.fovY = fov;
  int glass = addMaterial(s, scene::MaterialType::Glass, C3f(1.0f), 0.0f, eta);
  addShape(s, geom::makeQuad(10, 10), glass, translate(V3f(0, 0, -1.0f)));                   // front, faces +Z
  addShape(s, geom::makeQuad(10, 10), glass, rotateY(kPi) * translate(V3f(0, 0, -1.5f)));    // back, faces -Z
  addShape(s, geom::makeQuad(10, 10), addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f)),
           translate(V3f(0, 0, -3.0f)));
  Fixture f(s, W, H);
  RayDifferential r = f.camera.generateRay(V2f(16.5f, 16.5f), V2f(0.5f, 0.5f));
  for (int surface = 0; surface < 2; ++surface) {
    SurfaceHit h = f.hit(r);
    ASSERT_EQ(h.shapeId, surface);
    Bsdf bsdf(resolveMaterial(f.scene, h), h, -r.d);
    BsdfSample bs;
    ASSERT_TRUE(bsdf.sample(-r.d, 0.999f, V2f(0.5f, 0.5f), bs));  // 0.999 > F: refraction
    ASSERT_TRUE(bs.transmission);
    r = refractDifferential(r, h, bs.wi, offsetOrigin(h, bs.wi), bs.eta);
  }
  SurfaceHit target = f.hit(r);
  ASSERT_EQ(target.shapeId, 2);
  // Paraxial optics: the one-pixel angle spreads over 1 + 1.5 units of air and 0.5/eta
  // of glass. The residual is second order in the pixel angle (~3e-4 relative).
  const float step = 2.0f * std::tan(fov * kPi / 360.0f) / H;
  const float expected = step * (1.0f + 1.5f + 0.5f / eta);
  EXPECT_NEAR(length(target.dpdx), expected, 2e-3f * expected);
  EXPECT_NEAR(length(target.dpdy), expected, 2e-3f * expected);
  // Without the slab's 1/eta the footprint would be step * 3: clearly distinguishable.
  EXPECT_GT(std::abs(step * 3.0f - expected), 20 * 2e-3f * expected);
}

}  // namespace
}  // namespace gt::render::test

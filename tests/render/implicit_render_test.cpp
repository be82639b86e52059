// Implicit surfaces in the renderer: the implicit sphere renders like a fine mesh sphere,
// hit records (normals under transforms, frames, curvature), surface noise with finite
// footprints, keyframed blobs moving in the Embree scene, and the scene syntax's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "geometry/implicit_surface.h"
#include "imageio/compare.h"
#include "render/implicit_geometry.h"
#include "render/integrator.h"
#include "scene/scene_loader.h"
#include "test_env.h"
#include "test_scenes.h"

namespace gt::render::test {
namespace {

using geom::ImplicitSurface;
using geom::SdfNode;

int addImplicit(scene::Scene& s, ImplicitSurface surface, int material, const Imath::M44f& toWorld) {
  s.implicits.push_back(std::move(surface));
  scene::Shape shape;
  shape.name = "implicit" + std::to_string(s.shapes.size());
  shape.kind = scene::ShapeKind::Implicit;
  shape.implicit = int(s.implicits.size()) - 1;
  shape.material = material;
  shape.objectToWorld = toWorld;
  s.shapes.push_back(shape);
  return int(s.shapes.size()) - 1;
}

io::Image rgb(const io::Image& img) {
  io::Image out(img.width, img.height, {"R", "G", "B"});
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = img.at(x, y, c);
  return out;
}

// A diffuse unit sphere lit by one directional light, nothing else: every bounce ray
// escapes into a black environment, so the image is the direct light alone and the
// same pixel seeds give the same jittered camera samples for both geometries.
scene::Scene litSphere(bool implicit) {
  scene::Scene s;
  s.source = implicit ? "implicit" : "mesh";
  s.camera.cameraToWorld = lookAt(V3f(0.5f, 0.8f, 4), V3f(0, 0, 0));
  s.camera.fovY = 36.0f;
  const int m = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.8f));
  const Imath::M44f place = scale(V3f(1.0f, 0.8f, 1.2f)) * translate(V3f(0.1f, 0, 0));
  if (implicit)
    addImplicit(s, ImplicitSurface::makeSdf("sphere", {SdfNode::sphere(1.0f)}), m, place);
  else
    addShape(s, geom::makeSphere(1.0f, 1024), m, place);
  scene::Light l;
  l.type = scene::LightType::Directional;
  l.direction = normalize(V3f(-0.4f, -1.0f, -0.6f));
  l.intensity = C3f(3.0f);
  s.lights.push_back(l);
  return s;
}

TEST(ImplicitRender, ImplicitSphereMatchesFinelyTessellatedMeshSphere) {
  const RenderOptions o = smallOptions(96, 72, 8, 3);
  const RenderResult a = render(litSphere(true), o), b = render(litSphere(false), o);
  EXPECT_EQ(a.nonFiniteSamples, 0u);
  const io::ImageDifference d = io::compareImages(rgb(a.image), rgb(b.image));
  // Same seeds, no Monte Carlo term left (bounces escape into black), so the images
  // differ only through the geometry. The mesh (1024 segments, chord angle 2pi/1024)
  // sags r (1 - cos(pi/1024)) ~ 5e-6 below the sphere and its interpolated normals err
  // by ~(pi/1024)^2 / 8 ~ 1e-6 rad: shading differences of order 1e-5 of the radiance
  // (peak 0.8/pi * 3 ~ 0.76). The one visible difference is a camera sample within the
  // sag of the silhouette hitting one and missing the other: at most one of 8 samples
  // of a pixel, 0.76 / 8 ~ 0.1, and rare (a ~5e-6 band against pixels of ~0.03): the
  // RMSE bound 1e-3 allows a handful of such pixels among the 6912.
  RecordProperty("rmse", std::to_string(d.rmse));
  RecordProperty("maxError", std::to_string(d.maxError));
  EXPECT_LT(d.rmse, 1e-3) << "max " << d.maxError << " at " << d.maxX << "," << d.maxY;
  EXPECT_LT(d.maxError, 0.1);
  // And the sphere is really there: a good part of the image is lit.
  int lit = 0;
  for (int y = 0; y < a.image.height; ++y)
    for (int x = 0; x < a.image.width; ++x) lit += a.image.at(x, y, 0) > 0.05f;
  EXPECT_GT(lit, 1500);
}

TEST(ImplicitRender, HitRecordUnderNonUniformScaleHasTheEllipsoidNormalAndCurvature) {
  scene::Scene s = litSphere(true);
  const V3f radii(1.0f, 0.8f, 1.2f), centre(0.1f, 0, 0);
  Tracer t(s, 64, 64);
  int hits = 0;
  for (int py = 4; py < 64; py += 6)
    for (int px = 4; px < 64; px += 6) {
      const RayDifferential r = t.camera.generateRay(V2f(px + 0.5f, py + 0.5f), V2f(0.5f, 0.5f));
      SurfaceHit h;
      if (!t.trace(r, h)) continue;
      ++hits;
      // On the ellipsoid ((p - c) / radii)^2 = 1, normal along (p - c) / radii^2.
      const V3f q = h.p - centre;
      const V3f e(q.x / radii.x, q.y / radii.y, q.z / radii.z);
      EXPECT_NEAR(e.length(), 1.0f, 1e-5f);
      const V3f n = normalize(V3f(e.x / radii.x, e.y / radii.y, e.z / radii.z));
      EXPECT_NEAR(dot(h.ng, n), 1.0f, 1e-5f);
      EXPECT_EQ(h.ng, h.ns);
      EXPECT_TRUE(h.frontFace);
      EXPECT_NEAR(dot(h.shading.s, h.shading.t), 0.0f, 1e-5f);
      EXPECT_NEAR(dot(h.shading.s, h.ns), 0.0f, 1e-5f);
      EXPECT_NEAR(length(cross(h.shading.s, h.shading.t) - h.ns), 0.0f, 1e-5f);
      EXPECT_EQ(h.dpdu, h.shading.s);
      EXPECT_FALSE(h.hasUv);
      // Footprint from the camera's differentials.
      EXPECT_TRUE(h.exactDifferentials);
      EXPECT_GT(h.footprint(), 0.0f);
      EXPECT_TRUE(std::isfinite(h.footprint()));
      // Curvature: the normal turns towards the tangent it moves along (convex), and at
      // most as fast as on the most curved section (1.2 / 0.8^2 = 1.875 per unit).
      EXPECT_GT(dot(h.dndu, h.shading.s), 0.3f);
      EXPECT_LT(length(h.dndu), 1.9f);
      EXPECT_NEAR(dot(h.dndu, h.ns), 0.0f, 1e-4f);
    }
  EXPECT_GT(hits, 30);
}

TEST(ImplicitRender, SphereCurvatureIsOneOverTheRadius) {
  // dn/du along a unit tangent of a sphere of radius R is that tangent / R; the
  // difference step (1e-3 of the size) errs by O(step^2) relative, ~1e-6.
  scene::Scene s;
  const int m = addMaterial(s, scene::MaterialType::Mirror, C3f(1.0f));
  addImplicit(s, ImplicitSurface::makeSdf("ball", {SdfNode::sphere(0.5f)}), m, scale(V3f(3.0f)));  // R = 1.5
  s.camera.cameraToWorld = lookAt(V3f(0, 0, 6), V3f(0, 0, 0));
  Tracer t(s, 64, 64);
  for (float x : {-0.8f, 0.0f, 0.6f}) {
    RayDifferential r;
    r.o = V3f(x, 0.3f, 6.0f);
    r.d = V3f(0, 0, -1);
    SurfaceHit h;
    ASSERT_TRUE(t.trace(r, h));
    EXPECT_NEAR(length(h.p), 1.5f, 1e-5f);
    EXPECT_NEAR(length(h.dndu - h.shading.s / 1.5f), 0.0f, 2e-3f);
    EXPECT_NEAR(length(h.dndv - h.shading.t / 1.5f), 0.0f, 2e-3f);
  }
}

const char* kNoiseScene = R"({
  "render": { "resolution": [48, 36], "spp": 4, "max_depth": 3 },
  "camera": { "look_at": { "from": [0, 1.5, 4], "to": [0, 0.3, 0] }, "fov": 40 },
  "environment": { "color": [0.5, 0.5, 0.55] },
  "textures": { "n": { "noise": { "seed": 1, "layers": [
      { "type": "isotropic", "weight": 1, "a": 1.0, "F0": 1.0, "impulses": 16 } ] }, "scale": 8, "colormap": "granite" } },
  "materials": { "stone": { "type": "plastic", "roughness": 0.3, "slots": { "color": "n" } },
                 "glass": { "type": "mirror" } },
  "shapes": [
    { "type": "implicit", "name": "csg", "material": "stone",
      "sdf": { "union": { "k": 0.2, "children": [
        { "rounded_box": { "size": [1, 0.6, 1], "radius": 0.1 } },
        { "torus": { "major_radius": 0.5, "minor_radius": 0.15 }, "translate": [0, 0.4, 0] } ] } } },
    { "type": "implicit", "name": "blobs", "material": "glass",
      "transform": [ { "translate": [1.4, 0.3, 0] } ],
      "metaballs": { "threshold": 0.3, "balls": [ { "center": [0, 0, 0], "radius": 0.6 },
                                                   { "center": [0, 0.5, 0], "radius": 0.5, "strength": 0.8 } ] } }
  ]
})";

TEST(ImplicitRender, SurfaceNoiseOnImplicitSurfacesIsFiniteWithFootprints) {
  const scene::Scene s = scene::parseJsonScene(kNoiseScene, "noise.json", "");
  ASSERT_EQ(s.implicits.size(), 2u);
  ASSERT_TRUE(s.implicits[1].isMetaballs());
  const RenderResult res = render(s, optionsFromScene(s));
  EXPECT_EQ(res.nonFiniteSamples, 0u);
  double sum = 0;
  for (float v : res.image.pixels) {
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
  // Camera rays at both surfaces: exact differentials and a positive, finite footprint
  // (the noise filter's input); for the mirror metaballs, the reflected differentials
  // (through dndu/dndv) are finite too.
  Tracer t(s, 64, 64);
  int hits[2] = {0, 0};
  for (int py = 0; py < 64; py += 3)
    for (int px = 0; px < 64; px += 3) {
      const RayDifferential r = t.camera.generateRay(V2f(px + 0.5f, py + 0.5f), V2f(0.5f, 0.5f));
      SurfaceHit h;
      if (!t.trace(r, h)) continue;
      ++hits[h.shapeId];
      EXPECT_TRUE(h.exactDifferentials);
      EXPECT_GT(h.footprint(), 0.0f);
      EXPECT_TRUE(std::isfinite(h.footprint()));
      const RayDifferential refl = reflectDifferential(r, h, reflect(-r.d, h.ns), h.p);
      EXPECT_TRUE(std::isfinite(length(refl.rxDirection) + length(refl.ryDirection)));
    }
  EXPECT_GT(hits[0], 20);
  EXPECT_GT(hits[1], 20);
}

bool rawHit(RTCScene scene, const V3f& o, const V3f& d) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = 1e30f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &context, &rh);
  return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

TEST(ImplicitRender, SetTimeMovesBlobsInTheEmbreeScene) {
  geom::Metaball a, b;
  a.center = V3f(-2, 0, 0);
  a.centerKeys.times = {0.0f, 1.0f};
  a.centerKeys.values = {V3f(-2, 0, 0), V3f(0, 3, 0)};  // moves up and right
  b.center = V3f(2, 0, 0);
  ImplicitSurface blobs = ImplicitSurface::makeMetaballs("blobs", {a, b}, 0.5f);
  RTCScene scene = newImplicitScene(embreeDevice(), blobs);
  const V3f down(0, -1, 0);
  EXPECT_TRUE(rawHit(scene, V3f(-2, 5, 0), down));
  EXPECT_FALSE(rawHit(scene, V3f(0, 5, 0), down));
  blobs.setTime(1.0f);
  updateImplicitScene(scene);
  EXPECT_FALSE(rawHit(scene, V3f(-2, 5, 0), down));
  EXPECT_TRUE(rawHit(scene, V3f(0, 5, 0), down));  // outside the old bounds: the BVH was refreshed
  EXPECT_TRUE(rawHit(scene, V3f(2, 5, 0), down));
  rtcReleaseScene(scene);

  // And through EmbreeScene (instanced) built at that time.
  scene::Scene s;
  const int m = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f));
  addImplicit(s, blobs, m, translate(V3f(0, 0, 1)));
  EmbreeScene es(s);
  RayHit h;
  Ray r;
  r.o = V3f(0, 10, 1);
  r.d = down;
  ASSERT_TRUE(es.intersect(r, h));
  EXPECT_NEAR(r.o.y - h.t, 3.0f + 0.454f, 1e-3f);  // top of a unit blob at threshold 0.5
  EXPECT_EQ(h.shape, 0);

  // The frame loop's path: pose the scene in place, then EmbreeScene::update (which
  // calls updateImplicitScene and re-commits the instance and the top level).
  s.implicits[0].setTime(0.0f);
  EmbreeScene animated(s);
  r.o = V3f(-2, 10, 1);
  ASSERT_TRUE(animated.intersect(r, h));
  s.implicits[0].setTime(1.0f);
  animated.update(s);
  EXPECT_FALSE(animated.intersect(r, h));
  r.o = V3f(0, 10, 1);
  ASSERT_TRUE(animated.intersect(r, h));
  EXPECT_NEAR(r.o.y - h.t, 3.454f, 1e-3f);
}

void expectError(const std::string& shape, const std::string& expected) {
  const std::string text = R"({"materials": {"m": {"type": "diffuse"}}, "shapes": [)" + shape + "]}";
  try {
    scene::parseJsonScene(text, "x.json", "");
    ADD_FAILURE() << "no error for: " << shape;
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what() << "\nexpected: " << expected;
  }
}

TEST(ImplicitParse, ValidShapes) {
  const scene::Scene s = scene::parseJsonScene(kNoiseScene, "noise.json", "");
  ASSERT_EQ(s.shapes.size(), 2u);
  EXPECT_EQ(s.shapes[0].kind, scene::ShapeKind::Implicit);
  EXPECT_EQ(s.implicits[0].name, "csg");
  EXPECT_FALSE(s.implicits[0].isMetaballs());
  EXPECT_EQ(s.implicits[0].nodes().size(), 3u);
  EXPECT_NEAR(s.implicits[0].nodes()[1].translate.y, 0.4f, 1e-7f);
  EXPECT_FLOAT_EQ(s.implicits[1].threshold(), 0.3f);
  EXPECT_FLOAT_EQ(s.implicits[1].balls()[1].strength, 0.8f);
  // Keys live in the ball, in frames (fps 1 here: frame = second); the still is frame 0.
  const scene::Scene k = scene::parseJsonScene(
      R"({"animation": {"fps": 1}, "shapes": [{"type": "implicit", "metaballs": {"balls": [{"center": [9, 9, 9], "radius": 1,
          "keys": {"center": [[0, [1, 2, 3]], [2, [3, 2, 1]]], "radius": [[1, 1], [2, 3]], "interpolation": "step"}}]}}]})",
      "k.json", "");
  EXPECT_TRUE(k.implicits[0].animated());
  EXPECT_EQ(k.implicits[0].balls()[0].center, V3f(1, 2, 3));
  ImplicitSurface copy = k.implicits[0];
  copy.setTime(1.5f);
  EXPECT_EQ(copy.balls()[0].center, V3f(1, 2, 3));  // step interpolation
  copy.setTime(2.0f);
  EXPECT_EQ(copy.balls()[0].center, V3f(3, 2, 1));
  EXPECT_FLOAT_EQ(copy.balls()[0].radius, 3.0f);
}

TEST(ImplicitParse, BadFieldsNameTheirPointer) {
  expectError(R"({"type": "implicit"})", "x.json: /shapes/0: an implicit shape needs exactly one of \"sdf\" and \"metaballs\"");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {"radius": 1}}, "metaballs": {}})", "exactly one of");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {"radius": 1}}, "colour": 1})",
              "x.json: /shapes/0/colour: unknown key 'colour'");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {"radius": -1}}})",
              "x.json: /shapes/0/sdf/sphere/radius: value -1 is out of range");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {"radius": "big"}}})",
              "x.json: /shapes/0/sdf/sphere/radius: expected a number, got string");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {"radius": 1e9}}})", "/shapes/0/sdf/sphere/radius: value 1e+09 is out of range");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {}}})", "/shapes/0/sdf/sphere: missing required key 'radius'");
  expectError(R"({"type": "implicit", "sdf": {"cube": {"size": 1}}})", "/shapes/0/sdf/cube: unknown key 'cube'");
  expectError(R"({"type": "implicit", "sdf": {"translate": [1, 2, 3]}})", "/shapes/0/sdf: a node needs one of");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {"radius": 1}, "box": {"size": [1, 1, 1]}}})",
              "/shapes/0/sdf: a node has exactly one of");
  expectError(R"({"type": "implicit", "sdf": {"union": {"children": []}}})", "/shapes/0/sdf/union/children: must not be empty");
  expectError(R"({"type": "implicit", "sdf": {"union": {"k": -0.1, "children": [{"sphere": {"radius": 1}}]}}})",
              "/shapes/0/sdf/union/k: value -0.1 is out of range");
  expectError(R"({"type": "implicit", "sdf": {"union": {"children": [{"sphere": {"radius": 1}}, {"box": {"size": [1, 0, 1]}}]}}})",
              "/shapes/0/sdf/union/children/1/box/size/1: value 0 is out of range");
  expectError(R"({"type": "implicit", "sdf": {"rounded_box": {"size": [1, 1, 1], "radius": 0.7}}})",
              "/shapes/0/sdf/rounded_box/radius: rounded box radius must be at most half the smallest size");
  expectError(R"({"type": "implicit", "sdf": {"plane": {"normal": [0, 1, 0]}}})", "/shapes/0/sdf: the surface is unbounded");
  expectError(R"({"type": "implicit", "sdf": {"plane": {"normal": [0, 0, 0]}}})", "/shapes/0/sdf/plane/normal: direction must not be zero");
  expectError(R"({"type": "implicit", "sdf": {"sphere": {"radius": 1}, "translate": [1, 2]}})",
              "/shapes/0/sdf/translate: expected an array of 3 numbers");
  expectError(R"({"type": "implicit", "metaballs": {"balls": []}})", "/shapes/0/metaballs/balls: must not be empty");
  expectError(R"({"type": "implicit", "metaballs": {"threshold": 0, "balls": [{"center": [0, 0, 0], "radius": 1}]}})",
              "/shapes/0/metaballs/threshold: value 0 is out of range");
  expectError(R"({"type": "implicit", "metaballs": {"balls": [{"center": [0, 0, 0]}]}})",
              "/shapes/0/metaballs/balls/0: missing required key 'radius'");
  expectError(R"({"type": "implicit", "metaballs": {"balls": [{"center": [0, 0, 0], "radius": 1, "strength": -1}]}})",
              "/shapes/0/metaballs/balls: at least one ball must have a positive strength");
  expectError(R"({"type": "implicit", "metaballs": {"balls": [{"center": [0, 0, 0], "radius": 1,
                 "keys": {"center": [[1, [0, 0, 0]], [1, [1, 0, 0]]]}}]}})",
              "/shapes/0/metaballs/balls/0/keys/center/1/0: key frames must be strictly increasing");
  expectError(R"({"type": "implicit", "metaballs": {"balls": [{"center": [0, 0, 0], "radius": 1,
                 "keys": {"radius": [[0, 1], [1, -2]]}}]}})",
              "/shapes/0/metaballs/balls/0/keys/radius/1/1: value -2 is out of range");
  expectError(R"({"type": "implicit", "metaballs": {"balls": [{"center": [0, 0, 0], "radius": 1,
                 "keys": {"radius": [[0, 1]], "interpolation": "cubic"}}]}})",
              "/shapes/0/metaballs/balls/0/keys/interpolation: unknown interpolation 'cubic'");
  expectError(R"({"type": "implicit", "metaballs": {"balls": [{"center": [0, 0, 0], "radius": 1, "keys": {"center": [0, 1]}}]}})",
              "/shapes/0/metaballs/balls/0/keys/center/0: expected [frame, value]");
  // Nesting bombs stop at a depth limit instead of overflowing the stack.
  std::string deep = R"({"sphere": {"radius": 1}})";
  for (int i = 0; i < 80; ++i) deep = R"({"union": {"children": [)" + deep + "]}}";
  expectError(R"({"type": "implicit", "sdf": )" + deep + "}", "is nested deeper than 64 levels");
}

}  // namespace
}  // namespace gt::render::test

namespace gt::render::test {
namespace {

// Connected pieces of the inside (value < 0) of a surface, sampled on an n^3 grid over
// its bounds (6-connected flood fill). A grid of 1/64 of the extent resolves necks down
// to ~2 cells; the example's blobs are 10+ cells across.
int insideComponents(const ImplicitSurface& s, int n) {
  const Imath::Box3f b = s.bounds();
  const V3f step = (b.max - b.min) / float(n);
  std::vector<int> label(std::size_t(n) * n * n, -1);  // -1 outside, 0 inside unvisited, >0 component
  auto at = [n](int x, int y, int z) { return (std::size_t(z) * n + y) * n + x; };
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (s.value(b.min + V3f((x + 0.5f) * step.x, (y + 0.5f) * step.y, (z + 0.5f) * step.z)) < 0.0f)
          label[at(x, y, z)] = 0;
  int components = 0;
  std::vector<std::array<int, 3>> stack;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        if (label[at(x, y, z)] != 0) continue;
        ++components;
        stack.push_back({x, y, z});
        label[at(x, y, z)] = components;
        while (!stack.empty()) {
          const auto c = stack.back();
          stack.pop_back();
          const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
          for (const auto& o : d) {
            const int X = c[0] + o[0], Y = c[1] + o[1], Z = c[2] + o[2];
            if (X < 0 || Y < 0 || Z < 0 || X >= n || Y >= n || Z >= n || label[at(X, Y, Z)] != 0) continue;
            label[at(X, Y, Z)] = components;
            stack.push_back({X, Y, Z});
          }
        }
      }
  return components;
}

// The metaball example does what it says (the paper's Fig. 1 right): over its frames the
// blobs merge and split, so the number of separate pieces goes down and up again.
TEST(ImplicitRender, MetaballExampleChangesTopologyOverItsFrames) {
  const scene::Scene s =
      scene::loadJsonScene(std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/metaballs.json");
  ASSERT_EQ(s.implicits.size(), 1u);
  ASSERT_TRUE(s.animation.present);
  std::vector<int> pieces;
  ImplicitSurface blobs = s.implicits[0];
  for (int f = s.animation.firstFrame; f <= s.animation.lastFrame; f += 4) {
    blobs.setTime(s.animation.timeOfFrame(float(f)));
    pieces.push_back(insideComponents(blobs, 64));
  }
  int merges = 0, splits = 0;
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    merges += pieces[i] < pieces[i - 1];
    splits += pieces[i] > pieces[i - 1];
  }
  const int most = *std::max_element(pieces.begin(), pieces.end());
  const int fewest = *std::min_element(pieces.begin(), pieces.end());
  EXPECT_GE(most, 3);
  EXPECT_LE(fewest, 2);
  EXPECT_GE(merges, 1);
  EXPECT_GE(splits, 1);
  std::string trace;
  for (int p : pieces) trace += std::to_string(p) + " ";
  RecordProperty("pieces_every_4_frames", trace);
  std::printf("metaball pieces every 4 frames: %s\n", trace.c_str());
}

}  // namespace
}  // namespace gt::render::test

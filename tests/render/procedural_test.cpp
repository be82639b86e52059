// Procedural textures in the renderer: surface noise is seamless across the shared
// edges of a smoothly shaded mesh (and not across faceted ones, the paper's Fig. 5f),
// object-space noise sticks to a moving shape, textured renders are deterministic across
// thread counts, and bad texture fields fail with the file and pointer.
#include <gtest/gtest.h>

#include <cmath>

#include "render/integrator.h"
#include "render/procedural_materials.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace gt::render::test {
namespace {

tex::ProceduralTextureDesc surfaceNoise(float scale) {
  tex::ProceduralTextureDesc d;
  d.noise.noise.layers[0].band = gabor::Band::isotropic(0.0625f);
  d.noise.scale = scale;
  d.noise.filter = false;
  d.stops = {{0, {0, 0, 0}}, {1, {1, 1, 1}}};
  return d;
}

struct TexturedScene {
  explicit TexturedScene(const scene::Scene& s)
      : scene(s), embree(scene), procedural(scene), lights(scene, embree, &procedural), camera(scene.camera, 16, 16),
        integrator(scene, embree, lights, camera, 2, &procedural) {}
  // The noise value seen by a ray from the origin towards q.
  float noiseTowards(const V3f& q) const {
    RayDifferential r;
    r.o = V3f(0, 0, 0);
    r.d = normalize(q);
    RayHit h;
    if (!embree.intersect(r, h)) return NAN;
    const SurfaceHit hit = integrator.hitRecord(r, h);
    return tex::ProceduralTexture(scene.textureSlots.at("n")).noise().sample(procedural.shadingPoint(hit), false, false).value;
  }
  scene::Scene scene;
  EmbreeScene embree;
  ProceduralMaterials procedural;
  LightSet lights;
  Camera camera;
  Integrator integrator;
};

scene::Scene sphereWithNoise(bool faceted) {
  scene::Scene s;
  s.textureSlots["n"] = surfaceNoise(40.0f);
  int m = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f));
  s.materials[m].slots["baseColor"] = "n";
  // A coarse sphere (radius 2, 24 segments): its triangles are ~0.5 units wide, 20 noise
  // units at scale 40, so an edge cuts through many kernels.
  addShape(s, geom::makeSphere(2.0f, 24), m, Imath::M44f(), faceted);
  return s;
}

}  // namespace

// Points 1e-4 units either side of each of 200 shared edges: with interpolated normals
// both sides see the same tangent plane (up to O(1e-4) changes), so the noise agrees to
// ~|gradient| 1e-4; with face normals the tangent plane jumps at the edge and so does the
// noise (Sec. 5.1: "a discontinuity in the surface normal results in a discontinuity").
TEST(ProceduralMaterials, SurfaceNoiseHasNoSeamsAcrossSmoothEdges) {
  const TexturedScene smooth(sphereWithNoise(false)), faceted(sphereWithNoise(true));
  const geom::TriangleMesh& mesh = smooth.scene.meshes[0];
  const double sigma = tex::NoiseTexture(smooth.scene.textureSlots.at("n").noise).sigma();
  double worstSmooth = 0, worstFaceted = 0;
  int edges = 0;
  for (std::size_t t = 0; t + 1 < mesh.triangleCount() && edges < 200; t += 3) {
    // The edge between vertices 0 and 1 of triangle t, and the triangle's own interior.
    const V3f a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]];
    const V3f c = mesh.positions[mesh.indices[3 * t + 2]];
    const V3f mid = (a + b) * 0.5f;
    const V3f inward = normalize((c - mid) - (b - a) * (dot(c - mid, b - a) / dot(b - a, b - a)));
    if (length(b - a) < 1e-3f) continue;
    const V3f q1 = mid + inward * 1e-4f, q2 = mid - inward * 1e-4f;  // this side, the neighbour's
    const float s1 = smooth.noiseTowards(q1), s2 = smooth.noiseTowards(q2);
    const float f1 = faceted.noiseTowards(q1), f2 = faceted.noiseTowards(q2);
    if (std::isnan(s1) || std::isnan(s2) || std::isnan(f1) || std::isnan(f2)) continue;
    worstSmooth = std::max(worstSmooth, double(std::abs(s1 - s2)));
    worstFaceted = std::max(worstFaceted, double(std::abs(f1 - f2)));
    ++edges;
  }
  ASSERT_GE(edges, 100);
  // Gradient scale sigma 2 pi (F0 + a) x scale 40 ~ 30 sigma per unit: 2e-4 units move the
  // noise by ~6e-3 sigma; the hard kernel cut-off can add K * 0.05 where an impulse
  // crosses r: allow 0.06 sigma. Faceted edges jump by ~sigma.
  EXPECT_LT(worstSmooth, 0.06 * sigma);
  EXPECT_GT(worstFaceted, 0.5 * sigma);
}

TEST(ProceduralMaterials, ObjectSpaceNoiseMovesWithTheShape) {
  auto sceneAt = [](float dx) {
    scene::Scene s;
    tex::ProceduralTextureDesc d = surfaceNoise(10.0f);
    d.noise.space = tex::NoiseSpace::Object;
    s.textureSlots["n"] = d;
    int m = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f));
    s.materials[m].slots["baseColor"] = "n";
    addShape(s, geom::makeQuad(4, 4), m, translate(V3f(dx, 0, -3)));
    return s;
  };
  const scene::Scene a = sceneAt(0.0f), b = sceneAt(0.7f);
  const TexturedScene sa(a), sb(b);
  for (int i = 0; i < 20; ++i) {
    const float x = -1.0f + 0.1f * i;
    // The same object point: at x in scene a, at x + 0.7 in scene b.
    EXPECT_NEAR(sa.noiseTowards(V3f(x, 0.3f, -3)), sb.noiseTowards(V3f(x + 0.7f, 0.3f, -3)), 1e-4f);
  }
}

TEST(ProceduralMaterials, TexturedRendersAreDeterministicAcrossThreads) {
  scene::Scene s = sphereWithNoise(false);
  s.textureSlots["n"].noise.filter = true;
  s.camera.cameraToWorld = lookAt(V3f(0, 1, 7), V3f(0, 0, 0));
  s.environment.color = C3f(1.0f);
  RenderOptions o;
  o.width = 48, o.height = 32, o.spp = 2, o.progress = false;
  o.threads = 1;
  const RenderResult one = render(s, o);
  o.threads = 2;
  o.tileSize = 7;
  const RenderResult two = render(s, o);
  ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
  EXPECT_EQ(one.image.pixels, two.image.pixels);
  // And the texture is there: the sphere's pixels vary.
  float lo = 1e9f, hi = -1e9f;
  for (int y = 8; y < 24; ++y)
    for (int x = 18; x < 30; ++x) lo = std::min(lo, one.image.at(x, y, 3)), hi = std::max(hi, one.image.at(x, y, 3));
  EXPECT_GT(hi - lo, 0.2f);  // albedo AOV (channel 3) spans the colour map
}

TEST(ProceduralMaterials, BadSlotsFailWithFileAndPointer) {
  try {
    scene::parseJsonScene(R"({"textures": {"t": {"noise": {"type": "sector", "F0": [0.2, 0.1], "omega0": [0, 1]}}}})",
                          "x.json", ".");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("x.json: /textures/t/noise/F0: range is empty"), std::string::npos) << e.what();
  }
}

}  // namespace gt::render::test

namespace gt::render::test {

// A mix of a black and a white diffuse material by a noise mask: the albedo AOV follows
// the mask, averaging to its mean over many samples; a constant mask of 0 or 1 selects
// one material exactly.
TEST(ProceduralMaterials, MixOfTwoMaterialsByANoiseMask) {
  auto sceneWithMask = [](float lo, float hi) {
    scene::Scene s;
    tex::ProceduralTextureDesc mask = surfaceNoise(10.0f);
    mask.stops = {{0, {lo, lo, lo}}, {1, {hi, hi, hi}}};
    s.textureSlots["mask"] = mask;
    const int black = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.0f));
    const int white = addMaterial(s, scene::MaterialType::Diffuse, C3f(1.0f));
    const int mix = addMaterial(s, scene::MaterialType::Mix, C3f(0.5f));
    s.materials[mix].mixA = black, s.materials[mix].mixB = white;
    s.materials[mix].slots["mask"] = "mask";
    addShape(s, geom::makeQuad(8, 8), mix, translate(V3f(0, 0, -3)));
    s.camera.cameraToWorld = Imath::M44f();
    return s;
  };
  RenderOptions o;
  o.width = 24, o.height = 24, o.spp = 256, o.progress = false, o.maxDepth = 1;
  // Mask fixed at 1 (white) and 0 (black): exact at any spp.
  RenderOptions few = o;
  few.spp = 4;
  EXPECT_EQ(render(sceneWithMask(1, 1), few).image.at(12, 12, 3), 1.0f);
  EXPECT_EQ(render(sceneWithMask(0, 0), few).image.at(12, 12, 3), 0.0f);
  // A noise mask: the pixel's albedo estimates the mask there (256 Bernoulli draws: sd
  // <= 0.5 / 16 = 0.031); compare with the mask evaluated directly at the pixel centre.
  const scene::Scene s = sceneWithMask(0, 1);
  const RenderResult r = render(s, o);
  const TexturedScene ts(s);
  const Camera camera(s.camera, o.width, o.height);  // the render's camera
  double worst = 0, spread = 0;
  for (int y = 4; y < 20; y += 5)
    for (int x = 4; x < 20; x += 5) {
      RayDifferential ray = camera.generateRay(V2f(x + 0.5f, y + 0.5f), V2f(0.5f, 0.5f));
      RayHit h;
      ASSERT_TRUE(ts.embree.intersect(ray, h));
      const SurfaceHit hit = ts.integrator.hitRecord(ray, h);
      const float m = ts.procedural.mask(s.materials[2], hit);
      worst = std::max(worst, double(std::abs(r.image.at(x, y, 3) - m)));
      spread = std::max(spread, double(std::abs(m - 0.5f)));
    }
  EXPECT_GT(spread, 0.1);  // the mask does vary
  // 5 sd of the Bernoulli average plus the mask's variation within the pixel (jitter).
  EXPECT_LT(worst, 5 * 0.031 + 0.05);
}

// Slots are resolved once per scene material; a copy of a material (not one of the
// scene's) is looked up by name and gets the same textures: the same mask bits, and the
// same answer for a slot it lacks.
TEST(ProceduralMaterials, SlotsOfACopiedMaterialAreTheSceneMaterials) {
  scene::Scene s;
  tex::ProceduralTextureDesc mask = surfaceNoise(10.0f);
  s.textureSlots["mask"] = mask;
  const int plain = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f));
  const int masked = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.5f));
  s.materials[masked].slots["mask"] = "mask";
  addShape(s, geom::makeQuad(8, 8), masked, translate(V3f(0, 0, -3)));
  s.camera.cameraToWorld = Imath::M44f();
  const TexturedScene ts(s);
  const Camera camera(s.camera, 16, 16);
  const std::vector<scene::Material>& own = ts.scene.materials;  // the scene the textures were built for
  const scene::Material copy = own[masked], plainCopy = own[plain];
  int varied = 0;
  for (int x = 0; x < 16; x += 3) {
    RayDifferential ray = camera.generateRay(V2f(x + 0.5f, 8.5f), V2f(0.5f, 0.5f));
    RayHit h;
    ASSERT_TRUE(ts.embree.intersect(ray, h));
    const SurfaceHit hit = ts.integrator.hitRecord(ray, h);
    const float a = ts.procedural.mask(own[masked], hit), b = ts.procedural.mask(copy, hit);
    EXPECT_EQ(a, b);
    varied += a != 0.5f;
    EXPECT_EQ(ts.procedural.mask(own[plain], hit), 0.5f);  // no mask slot
    EXPECT_EQ(ts.procedural.mask(plainCopy, hit), 0.5f);
  }
  EXPECT_GT(varied, 0);
  EXPECT_FALSE(ts.procedural.hasEmissionSlot(copy));
}

TEST(ProceduralMaterials, MixNeedsTwoMaterialsAndAMask) {
  auto error = [](const char* json) {
    try {
      scene::parseJsonScene(json, "m.json", ".");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"({"materials": {"m": {"type": "mix", "materials": ["a", "b"]}}})").find("m.json: /materials/m/materials/0: no material named 'a'"), std::string::npos);
  EXPECT_NE(error(R"({"materials": {"a": {"type": "diffuse"}, "m": {"type": "mix", "materials": ["a", "a"]}}})").find("/materials/m/slots: a mix needs a \"mask\""), std::string::npos);
}

}  // namespace gt::render::test

namespace gt::render::test {
namespace {

// A hit with a rest pose: the shading point's rest fields are the hit's rest position
// and normal, the footprint mapped by restFromWorld, and the gradient map its transpose;
// without one they fall back to the object-space fields.
TEST(ProceduralMaterials, RestFieldsComeFromTheHitsRestPose) {
  scene::Scene s;
  s.shapes.push_back(scene::Shape{});
  ProceduralMaterials procedural(s);
  SurfaceHit hit;
  hit.shapeId = 0;
  hit.p = V3f(1, 2, 3);
  hit.ns = V3f(0, 0, 1);
  hit.dpdx = V3f(0.5f, 0, 0);
  hit.dpdy = V3f(0, 0.25f, 0);
  tex::ShadingPoint plain = procedural.shadingPoint(hit);
  EXPECT_EQ(plain.pRest.x, 1.0f);
  EXPECT_EQ(plain.dpdyRest.y, 0.25f);

  hit.hasRest = true;
  hit.pRest = V3f(-4, 5, 6);
  hit.nRest = V3f(0, 2, 0);  // normalised on the way
  const float M[9] = {0, 2, 0, 1, 0, 0, 0, 0, 3};  // r = M w
  std::copy(M, M + 9, hit.restFromWorld);
  tex::ShadingPoint sp = procedural.shadingPoint(hit);
  EXPECT_EQ(sp.pRest.x, -4.0f);
  EXPECT_FLOAT_EQ(sp.nRest.y, 1.0f);
  EXPECT_FLOAT_EQ(sp.dpdxRest.x, 0.0f);  // M (0.5, 0, 0) = (0, 0.5, 0)
  EXPECT_FLOAT_EQ(sp.dpdxRest.y, 0.5f);
  EXPECT_FLOAT_EQ(sp.dpdyRest.x, 0.5f);  // M (0, 0.25, 0) = (0.5, 0, 0)
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(sp.restGradientToWorld[3 * r + c], M[3 * c + r]);
  EXPECT_EQ(sp.pObject.x, 1.0f);  // the object fields still describe the deformed pose
}


// A shading point asked for one space holds that space's fields exactly as the full one
// does (the textures of that space read nothing else), and skips the others' transforms.
TEST(ProceduralMaterials, ShadingPointFillsTheSpacesAskedFor) {
  scene::Scene s;
  s.shapes.push_back(scene::Shape{});
  s.shapes[0].objectToWorld.setScale(Imath::V3f(2, 3, 4));
  s.shapes[0].objectToWorld[3][0] = 5;  // and a translation
  ProceduralMaterials procedural(s);
  SurfaceHit hit;
  hit.shapeId = 0;
  hit.p = V3f(1, 2, 3);
  hit.ns = normalize(V3f(1, 1, 1));
  hit.dpdx = V3f(0.5f, 0, 0.1f);
  hit.dpdy = V3f(0, 0.25f, 0.2f);
  const auto bit = [](tex::NoiseSpace k) { return 1u << unsigned(k); };
  const auto same = [](const gabor::Vec3& a, const gabor::Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
  for (bool rest : {false, true}) {
    hit.hasRest = rest;
    hit.pRest = V3f(-4, 5, 6);
    hit.nRest = V3f(0, 2, 0);
    const tex::ShadingPoint all = procedural.shadingPoint(hit);
    const tex::ShadingPoint world = procedural.shadingPoint(hit, bit(tex::NoiseSpace::World));
    EXPECT_TRUE(same(world.p, all.p) && same(world.n, all.n) && same(world.dpdx, all.dpdx) && same(world.dpdy, all.dpdy));
    EXPECT_TRUE(same(world.pObject, gabor::Vec3{0, 0, 0}));  // not transformed
    EXPECT_TRUE(same(world.pRest, gabor::Vec3{0, 0, 0}));
    const tex::ShadingPoint object = procedural.shadingPoint(hit, bit(tex::NoiseSpace::Object));
    EXPECT_TRUE(same(object.pObject, all.pObject) && same(object.nObject, all.nObject) &&
                same(object.dpdxObject, all.dpdxObject) && same(object.dpdyObject, all.dpdyObject));
    EXPECT_EQ(object.pObject.x, -2.0f);  // (1 - 5) / 2
    for (int k = 0; k < 9; ++k) EXPECT_EQ(object.gradientToWorld[k], all.gradientToWorld[k]);
    const tex::ShadingPoint restOnly = procedural.shadingPoint(hit, bit(tex::NoiseSpace::Rest));
    EXPECT_TRUE(same(restOnly.pRest, all.pRest) && same(restOnly.nRest, all.nRest) &&
                same(restOnly.dpdxRest, all.dpdxRest) && same(restOnly.dpdyRest, all.dpdyRest));
    for (int k = 0; k < 9; ++k) EXPECT_EQ(restOnly.restGradientToWorld[k], all.restGradientToWorld[k]);
  }
}

}  // namespace
}  // namespace gt::render::test

// Animated scenes through the renderer: refit and rebuild give identical images, frames
// are deterministic (alone or in a sequence), the BVH follows the deformation, and the
// rest-pose data at a point of a deforming mesh is the same in every frame.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "render/embree_scene.h"
#include "render/procedural_materials.h"
#include "render/renderer.h"
#include "scene/animation.h"
#include "scene/scene_loader.h"
#include "../scene/skinned_strip.h"

namespace gt::render {
namespace {

// A twisted and waved sphere (deforming), a box flying past (rigid keyed transform) on
// a floor, under a point light: every kind of per-frame change.
const char* kScene = R"({
  "render": {"resolution": [64, 48], "spp": 4, "max_depth": 2},
  "camera": {"look_at": {"from": [0, 1, 4], "to": [0, 0.2, 0]}, "fov": 40},
  "lights": [{"type": "point", "position": [2, 3, 2], "intensity": 20}],
  "materials": {"grey": {"type": "diffuse", "color": 0.7}},
  "shapes": [
    {"type": "quad", "name": "floor", "size": [6, 6], "material": "grey",
     "transform": [{"rotate": {"angle": -90, "axis": [1, 0, 0]}}, {"translate": [0, -0.8, 0]}]},
    {"type": "sphere", "name": "blob", "segments": 48, "material": "grey", "transform": [{"scale": [0.6, 0.8, 0.6]}]},
    {"type": "box", "name": "cube", "size": [0.3, 0.3, 0.3], "material": "grey"}
  ],
  "animation": {"fps": 24, "frames": [0, 8], "tracks": [
    {"type": "twist", "shape": "blob", "axis": [0, 1, 0], "angle": {"keys": [[0, 0], [8, 120]]}},
    {"type": "wave", "shape": "blob", "axis": [0, 1, 0], "direction": [1, 0, 0], "amplitude": 0.15,
     "wavelength": 0.8, "speed": 2},
    {"type": "transform", "shape": "cube", "keys": [{"frame": 0, "translate": [-1.2, 0.2, 0.5]},
                                                   {"frame": 8, "translate": [1.2, 0.4, 0.5],
                                                    "rotate": {"angle": 90, "axis": [0, 1, 0]}}]}
  ]}
})";

scene::Scene load() { return scene::parseJsonScene(kScene, "anim.json", ""); }

bool identical(const io::Image& a, const io::Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

RenderOptions options(const scene::Scene& s) {
  RenderOptions o = optionsFromScene(s);
  o.progress = false;
  return o;
}

TEST(AnimationRender, RefitAndRebuildGiveIdenticalImages) {
  // Embree's refitted BVH and a freshly built one differ in shape, but traversal finds
  // the closest hit on the same triangles with the same watertight test, so the hit
  // records, hence the images, must be bit-identical.
  scene::Scene a = load(), b = load();
  SequenceRenderer refit(a, options(a), RebuildMode::Refit), rebuild(b, options(b), RebuildMode::Rebuild);
  for (int f : {0, 3, 8}) {
    const RenderResult ra = refit.renderFrame(float(f)), rb = rebuild.renderFrame(float(f));
    EXPECT_TRUE(identical(ra.image, rb.image)) << "frame " << f;
  }
}

TEST(AnimationRender, FramesAreDeterministicAloneOrInSequence) {
  scene::Scene seq = load();
  SequenceRenderer frames(seq, options(seq));
  RenderResult first = frames.renderFrame(0), inSequence;
  for (int f = 1; f <= 5; ++f) inSequence = frames.renderFrame(float(f));
  scene::Scene alone = load();
  SequenceRenderer single(alone, options(alone));
  const RenderResult a = single.renderFrame(5);
  EXPECT_TRUE(identical(a.image, inSequence.image));
  const RenderResult again = single.renderFrame(5);  // the same frame twice
  EXPECT_TRUE(identical(a.image, again.image));
  // And the still path (render(scene, options)) of the posed scene agrees too.
  scene::Scene still = load();
  scene::applyFrame(still, still.animation.timeOfFrame(5));
  EXPECT_TRUE(identical(render(still, options(still)).image, a.image));
  // The animation does change the picture.
  EXPECT_FALSE(identical(first.image, a.image));
}

// The world point of barycentrics (b1, b2) on triangle `prim` of shape `shape`.
V3f worldPoint(const scene::Scene& s, int shape, int prim, float b1, float b2) {
  const auto& m = s.meshes[s.shapes[shape].mesh];
  const uint32_t* t = &m.indices[3 * prim];
  const V3f p = m.positions[t[0]] * (1 - b1 - b2) + m.positions[t[1]] * b1 + m.positions[t[2]] * b2;
  V3f w;
  s.shapes[shape].objectToWorld.multVecMatrix(p, w);
  return w;
}

TEST(AnimationRender, RestPositionIsTheSameAcrossFrames) {
  scene::Scene s = load();
  const int blob = 1, prim = 1500;
  const float b1 = 0.3f, b2 = 0.25f;
  scene::applyFrame(s, 0.0f);
  EmbreeScene embree(s);
  const auto& mesh = s.meshes[s.shapes[blob].mesh];
  ASSERT_TRUE(mesh.deforming());
  const uint32_t* t = &mesh.indices[3 * prim];
  const V3f expected = mesh.restPositions[t[0]] * (1 - b1 - b2) + mesh.restPositions[t[1]] * b1 + mesh.restPositions[t[2]] * b2;
  V3f restAt[2];
  for (int k = 0; k < 2; ++k) {
    if (k == 1) {
      scene::applyFrame(s, s.animation.timeOfFrame(7));
      embree.update(s);
    }
    // Aim at the point from outside along the triangle's world normal.
    const V3f target = worldPoint(s, blob, prim, b1, b2);
    V3f p0, p1, p2;
    embree.worldTriangle(blob, prim, p0, p1, p2);
    const V3f n = normalize(cross(p1 - p0, p2 - p0));
    Ray ray;
    ray.o = target + n * 0.05f;
    ray.d = -n;
    RayHit hit;
    ASSERT_TRUE(embree.intersect(ray, hit)) << "frame " << k;
    ASSERT_EQ(hit.shape, blob);
    ASSERT_EQ(hit.prim, prim) << "the refitted BVH must find the moved triangle";
    EXPECT_NEAR(hit.t, 0.05f, 1e-5f);
    const SurfaceHit sh = embree.surfaceHit(ray, hit);
    ASSERT_TRUE(sh.hasRest);
    restAt[k] = sh.pRest;
    // float32 barycentrics from Embree: ~1e-6 relative on a unit-size object.
    EXPECT_NEAR(length(sh.pRest - expected), 0.0f, 2e-5f);
    EXPECT_NEAR(length(sh.nRest), 1.0f, 1e-5f);
    // restFromWorld maps the world edges to the rest edges.
    const auto& r = mesh.restPositions;
    const V3f we = p1 - p0, re = r[t[1]] - r[t[0]];
    const float* M = sh.restFromWorld;
    const V3f mapped(M[0] * we.x + M[1] * we.y + M[2] * we.z, M[3] * we.x + M[4] * we.y + M[5] * we.z,
                     M[6] * we.x + M[7] * we.y + M[8] * we.z);
    EXPECT_NEAR(length(mapped - re), 0.0f, 1e-5f);
  }
  EXPECT_NEAR(length(restAt[0] - restAt[1]), 0.0f, 2e-5f);
  // The same surface point (triangle and barycentrics) in two frames has bit-identical
  // rest data: the ray-found hits above differ only by Embree's float barycentrics.
  RayHit same;
  same.shape = blob;
  same.prim = prim;
  same.u = b1;
  same.v = b2;
  same.t = 1.0f;
  Ray any;
  any.o = V3f(0, 0, 5);
  any.d = V3f(0, 0, -1);
  const SurfaceHit late = embree.surfaceHit(any, same);
  scene::applyFrame(s, s.animation.timeOfFrame(2));
  embree.update(s);
  const SurfaceHit early = embree.surfaceHit(any, same);
  EXPECT_NE(late.p, early.p);
  EXPECT_EQ(late.pRest, early.pRest);
  EXPECT_EQ(late.nRest, early.nRest);
  // The surface did move between the two frames.
  scene::Scene s0 = load();
  scene::applyFrame(s0, 0.0f);
  EXPECT_GT(length(worldPoint(s0, blob, prim, b1, b2) - worldPoint(s, blob, prim, b1, b2)), 0.01f);
}

TEST(AnimationRender, RigidShapeMovesWithoutRebuild) {
  scene::Scene s = load();
  scene::applyFrame(s, 0.0f);
  EmbreeScene embree(s);
  scene::applyFrame(s, s.animation.timeOfFrame(8));
  embree.update(s);
  // The cube's centre is now at (1.2, 0.4, 0.5): a ray down onto it hits its top face.
  Ray ray;
  ray.o = V3f(1.2f, 2.0f, 0.5f);
  ray.d = V3f(0, -1, 0);
  RayHit hit;
  ASSERT_TRUE(embree.intersect(ray, hit));
  EXPECT_EQ(hit.shape, 2);
  EXPECT_NEAR(hit.t, 2.0f - 0.4f - 0.15f, 1e-5f);
  EXPECT_THROW(embree.update(load()), RenderError);  // only the scene it was built from
}

}  // namespace
}  // namespace gt::render

namespace gt::render {
namespace {

// What rest data is for: at one point of the deforming blob (same triangle and
// barycentrics) rest-space noise has the same value in every frame, bit for bit, while
// world-space noise changes as the surface slides through it.
TEST(AnimationRender, RestSpaceNoiseSticksToTheDeformingSurface) {
  scene::Scene s = load();
  tex::ProceduralTextureDesc d;
  d.noise.noise.layers[0].band = gabor::Band::isotropic(0.0625f);
  d.noise.scale = 40.0f;  // kernels ~0.05 across: the wave and twist move points by many of them
  d.noise.filter = false;
  d.stops = {{0, {0, 0, 0}}, {1, {1, 1, 1}}};
  d.noise.space = tex::NoiseSpace::Rest;
  const tex::ProceduralTexture rest(d);
  d.noise.space = tex::NoiseSpace::World;
  const tex::ProceduralTexture world(d);
  const int blob = 1;
  RayHit at;
  at.shape = blob;
  at.u = 0.2f;
  at.v = 0.7f;
  at.t = 1.0f;
  Ray any;
  any.o = V3f(0, 0, 5);
  any.d = V3f(0, 0, -1);
  scene::applyFrame(s, 0.0f);
  EmbreeScene embree(s);
  int worldChanged = 0;
  const std::size_t triangles = s.meshes[s.shapes[blob].mesh].triangleCount();  // 2 x 48 x 24 = 2304
  for (int prim : {100, 700, 1300, 1900}) {
    ASSERT_LT(std::size_t(prim), triangles);
    at.prim = prim;
    float restValue[2], worldValue[2];
    for (int k = 0; k < 2; ++k) {
      scene::applyFrame(s, s.animation.timeOfFrame(k == 0 ? 1 : 7));
      embree.update(s);
      const ProceduralMaterials procedural(s);
      const tex::ShadingPoint sp = procedural.shadingPoint(embree.surfaceHit(any, at));
      restValue[k] = rest.noise().sample(sp, false, false).value;
      worldValue[k] = world.noise().sample(sp, false, false).value;
    }
    EXPECT_EQ(restValue[0], restValue[1]) << "triangle " << prim;
    // Values of order sigma; the point moved by many kernel widths between the frames.
    if (std::abs(worldValue[0] - worldValue[1]) > 1e-3f * float(world.noise().sigma())) ++worldChanged;
  }
  EXPECT_GE(worldChanged, 3);
}

}  // namespace
}  // namespace gt::render

namespace gt::render {
namespace {

// The same for a glTF skin (tests/scene/skinned_strip.h): the strip's tip triangles turn
// by 90 degrees between frames 0 and 24, their rest data stays the bind pose.
TEST(AnimationRender, RestSpaceNoiseSticksToASkinnedSurface) {
  const std::string path = (std::filesystem::temp_directory_path() / "gt_anim_render_strip.glb").string();
  const tinygltf::Model model = gt::test::skinnedStrip();
  tinygltf::TinyGLTF writer;
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&model, path, true, true, true, true));
  scene::Scene s = scene::loadScene(path);
  std::filesystem::remove(path);
  tex::ProceduralTextureDesc d;
  d.noise.noise.layers[0].band = gabor::Band::isotropic(0.0625f);
  d.noise.scale = 40.0f;  // kernels ~0.05 across: the tip moves by up to 1.4
  d.noise.filter = false;
  d.stops = {{0, {0, 0, 0}}, {1, {1, 1, 1}}};
  d.noise.space = tex::NoiseSpace::Rest;
  const tex::ProceduralTexture rest(d);
  d.noise.space = tex::NoiseSpace::World;
  const tex::ProceduralTexture world(d);
  RayHit at;
  at.shape = 0;
  at.u = 0.3f;
  at.v = 0.3f;
  at.t = 1.0f;
  Ray any;
  any.o = V3f(0, 0, 5);
  any.d = V3f(0, 0, -1);
  scene::applyFrame(s, 0.0f);
  EmbreeScene embree(s);
  const auto& mesh = s.meshes[s.shapes[0].mesh];
  ASSERT_TRUE(mesh.deforming());
  int worldChanged = 0;
  for (int prim : {6, 7}) {  // the outer segment, x in [1.5, 2], all on joint 1
    at.prim = prim;
    const uint32_t* t = &mesh.indices[3 * prim];
    const V3f bind = mesh.restPositions[t[0]] * 0.4f + mesh.restPositions[t[1]] * 0.3f + mesh.restPositions[t[2]] * 0.3f;
    float restValue[2], worldValue[2];
    V3f p[2];
    for (int k = 0; k < 2; ++k) {
      scene::applyFrame(s, s.animation.timeOfFrame(k == 0 ? 0 : 24));
      embree.update(s);
      const SurfaceHit hit = embree.surfaceHit(any, at);
      ASSERT_TRUE(hit.hasRest);
      EXPECT_NEAR(length(hit.pRest - bind), 0.0f, 1e-6f);
      p[k] = hit.p;
      const ProceduralMaterials procedural(s);
      const tex::ShadingPoint sp = procedural.shadingPoint(hit);
      restValue[k] = rest.noise().sample(sp, false, false).value;
      worldValue[k] = world.noise().sample(sp, false, false).value;
    }
    EXPECT_GT(length(p[0] - p[1]), 0.5f) << "triangle " << prim;
    EXPECT_EQ(restValue[0], restValue[1]) << "triangle " << prim;
    if (std::abs(worldValue[0] - worldValue[1]) > 1e-3f * float(world.noise().sigma())) ++worldChanged;
  }
  EXPECT_GE(worldChanged, 1);
}

}  // namespace
}  // namespace gt::render

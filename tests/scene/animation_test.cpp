// The animation block: parsing and its errors, keyed transforms, the deformers'
// formulas and normals, copy on deform, and applyFrame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "geometry/deformers.h"
#include "geometry/shapes.h"
#include "scene/animation.h"
#include "scene/scene_loader.h"

using namespace gt::scene;
using gt::geom::Deformer;
using gt::geom::DeformerType;
using gt::geom::Mat3;

namespace {

constexpr float kPi = 3.14159265358979323846f;

std::string sceneWith(const std::string& animation, const std::string& extraShapes = "") {
  return R"({"shapes": [{"type": "box", "name": "bar", "size": [0.5, 2, 0.5]},
                        {"type": "sphere", "name": "ball", "segments": 8},
                        {"type": "sphere", "name": "ball2", "segments": 8})" +
         extraShapes + R"(], "animation": )" + animation + "}";
}

void expectError(const std::string& animation, const std::string& expected) {
  try {
    parseJsonScene(sceneWith(animation), "x.json", "");
    ADD_FAILURE() << "no error for: " << animation;
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), expected) << "for: " << animation;
  }
}

V3f apply(const M44f& m, const V3f& p) {
  V3f r;
  m.multVecMatrix(p, r);
  return r;
}

}  // namespace

TEST(AnimationParse, FramesFpsAndDefaults) {
  Scene s = parseJsonScene(sceneWith(R"({"fps": 30, "frames": [5, 20]})"), "x.json", "");
  EXPECT_TRUE(s.animation.present);
  EXPECT_FLOAT_EQ(s.animation.fps, 30.0f);
  EXPECT_EQ(s.animation.firstFrame, 5);
  EXPECT_EQ(s.animation.lastFrame, 20);
  // Without "frames": [0, last key frame rounded up].
  Scene d = parseJsonScene(
      sceneWith(R"({"tracks": [{"type": "transform", "shape": "ball", "keys": [{"frame": 0, "translate": [0,0,0]},
                                                                             {"frame": 12.5, "translate": [1,0,0]}]}]})"),
      "x.json", "");
  EXPECT_EQ(d.animation.firstFrame, 0);
  EXPECT_EQ(d.animation.lastFrame, 13);
  EXPECT_FALSE(parseJsonScene(sceneWith("{}"), "x.json", "").shapes.empty());
}

TEST(AnimationParse, Errors) {
  expectError(R"({"fps": 0})", "x.json: /animation/fps: value 0 is out of range [0.001, 1000]");
  expectError(R"({"frames": [10, 2]})", "x.json: /animation/frames: first frame 10 is after last frame 2");
  expectError(R"({"frames": [0, 1.5]})", "x.json: /animation/frames: expected [first, last] as two integers");
  expectError(R"({"frames": 3})", "x.json: /animation/frames: expected [first, last] as two integers");
  expectError(R"({"speed": 3})", "x.json: /animation/speed: unknown key 'speed' (allowed: fps, frames, tracks)");
  expectError(R"({"tracks": {}})", "x.json: /animation/tracks: expected an array, got object");
  expectError(R"({"tracks": [{"type": "transform", "shape": "nope", "keys": [{"frame": 0, "scale": 2}]}]})",
              "x.json: /animation/tracks/0/shape: no shape named 'nope'");
  expectError(R"({"tracks": [{"type": "spin", "shape": "ball"}]})",
              "x.json: /animation/tracks/0/type: unknown track type 'spin' (transform, twist, bend, wave)");
  expectError(R"({"tracks": [{"type": "transform", "shape": "ball", "keys": [{"frame": 3, "scale": 2}, {"frame": 3, "scale": 1}]}]})",
              "x.json: /animation/tracks/0/keys/1/frame: key frames must be strictly increasing (frame 3.000000 does not "
              "follow the previous key)");
  expectError(R"({"tracks": [{"type": "transform", "shape": "ball", "keys": [{"frame": 0, "translate": [0, "a", 0]}]}]})",
              "x.json: /animation/tracks/0/keys/0/translate/1: expected a number, got string");
  expectError(R"({"tracks": [{"type": "transform", "shape": "ball", "keys": [{"frame": 0, "translate": [0, 1e999, 0]}]}]})",
              "x.json: JSON error: number overflow parsing '1e999'");
  expectError(R"({"tracks": [{"type": "transform", "shape": "ball", "keys": [{"frame": 0}]}]})",
              "x.json: /animation/tracks/0/keys/0: a key needs at least one of translate, rotate, quaternion, scale");
  expectError(R"({"tracks": [{"type": "transform", "shape": "ball", "keys": []}]})",
              "x.json: /animation/tracks/0/keys: needs at least one key");
  expectError(R"({"tracks": [{"type": "transform", "shape": "ball", "keys": [{"frame": 0, "quaternion": [0,0,0,0]}]}]})",
              "x.json: /animation/tracks/0/keys/0/quaternion: quaternion must not be zero");
  expectError(R"({"tracks": [{"type": "twist", "shape": "bar"}]})",
              "x.json: /animation/tracks/0: missing required key 'angle'");
  expectError(R"({"tracks": [{"type": "twist", "shape": "bar", "angle": 10, "range": [1, -1]}]})",
              "x.json: /animation/tracks/0/range: range must be [lo, hi] with lo < hi");
  expectError(R"({"tracks": [{"type": "bend", "shape": "bar", "angle": 10, "axis": [0,1,0], "direction": [0,2,0]}]})",
              "x.json: /animation/tracks/0/direction: direction must not be parallel to the axis");
  expectError(R"({"tracks": [{"type": "wave", "shape": "bar", "amplitude": 1, "wavelength": 0}]})",
              "x.json: /animation/tracks/0/wavelength: value 0 is out of range [1e-06, 1e+06]");
  expectError(R"({"tracks": [{"type": "twist", "shape": "bar", "angle": {"keys": [[0, 1], [0, 2]]}}]})",
              "x.json: /animation/tracks/0/angle/keys/1/0: key frames must be strictly increasing (frame 0.000000 does not "
              "follow the previous key)");
  expectError(R"({"tracks": [{"type": "twist", "shape": "bar", "angle": {"keys": [[0, 1, 2]]}}]})",
              "x.json: /animation/tracks/0/angle/keys/0: expected [frame, value]");
  expectError(R"({"tracks": [{"type": "twist", "shape": "bar", "angle": "big"}]})",
              "x.json: /animation/tracks/0/angle: expected a number or {\"keys\": [[frame, value], ...]}, got string");
  expectError(R"({"tracks": [{"type": "twist", "shape": "bar", "angle": 1, "interpolation": "cubic"}]})",
              "x.json: /animation/tracks/0/interpolation: unknown key 'interpolation' (allowed: type, shape, axis, origin, "
              "range, angle)");
}

TEST(AnimationParse, DeformerNeedsAMeshButTransformsTakeAnyShape) {
  const std::string shapes = R"({"shapes": [{"type": "implicit", "name": "blob", "sdf": {"sphere": {"radius": 0.5}}}],
      "animation": {"tracks": [)";
  try {
    parseJsonScene(shapes + R"({"type": "twist", "shape": "blob", "angle": 1}]}})", "x.json", "");
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.json: /animation/tracks/0/shape: shape 'blob' is not a triangle mesh (deformers need one)");
  }
  Scene s = parseJsonScene(shapes + R"({"type": "transform", "shape": "blob", "keys": [
      {"frame": 0, "translate": [0, 0, 0]}, {"frame": 24, "translate": [0, 2, 0]}]}]}})", "x.json", "");
  applyFrame(s, 0.5f);
  EXPECT_NEAR(apply(s.shapes[0].objectToWorld, V3f(0, 0, 0)).y, 1.0f, 1e-6f);
}

TEST(AnimationApply, KeyedTransformActsAfterStaticTransform) {
  Scene s = parseJsonScene(R"({"shapes": [{"type": "sphere", "name": "ball", "segments": 8,
                                            "transform": [{"scale": 2}]}],
      "animation": {"fps": 10, "tracks": [{"type": "transform", "shape": "ball", "keys": [
        {"frame": 0, "translate": [0, 0, 0], "rotate": {"angle": 0, "axis": [0, 0, 1]}},
        {"frame": 10, "translate": [4, 0, 0], "rotate": {"angle": 90, "axis": [0, 0, 1]}}]}]}})",
                           "x.json", "");
  applyFrame(s, 0.5f);  // halfway: translate (2,0,0), rotate 45 degrees about z
  const V3f p = apply(s.shapes[0].objectToWorld, V3f(1, 0, 0));
  // static scale 2 first: (2,0,0); then rotation by 45 degrees, then translation.
  EXPECT_NEAR(p.x, 2.0f + 2.0f * std::cos(kPi / 4), 1e-5f);
  EXPECT_NEAR(p.y, 2.0f * std::sin(kPi / 4), 1e-5f);
  applyFrame(s, 5.0f);  // after the last key: the last value holds
  const V3f q = apply(s.shapes[0].objectToWorld, V3f(1, 0, 0));
  EXPECT_NEAR(q.x, 4.0f, 1e-5f);
  EXPECT_NEAR(q.y, 2.0f, 1e-5f);
  applyFrame(s, 0.0f);  // back to the start: the same as the static transform
  const V3f r = apply(s.shapes[0].objectToWorld, V3f(1, 0, 0));
  EXPECT_NEAR(r.x, 2.0f, 1e-6f);
  EXPECT_NEAR(r.y, 0.0f, 1e-6f);
}

TEST(AnimationApply, QuaternionKeysSlerp) {
  Scene s = parseJsonScene(R"({"shapes": [{"type": "sphere", "name": "ball", "segments": 8}],
      "animation": {"tracks": [{"type": "transform", "shape": "ball", "keys": [
        {"frame": 0, "quaternion": [0, 0, 0, 1]}, {"frame": 24, "quaternion": [0, 0, 1, 0]}]}]}})",
                           "x.json", "");
  applyFrame(s, 0.5f);  // half of a 180 degree turn about z
  const V3f p = apply(s.shapes[0].objectToWorld, V3f(1, 0, 0));
  EXPECT_NEAR(p.x, 0.0f, 1e-5f);
  EXPECT_NEAR(std::abs(p.y), 1.0f, 1e-5f);
}

TEST(AnimationApply, CopyOnDeformKeepsOtherInstancesStill) {
  // ball and ball2 share one built-in sphere mesh; deforming ball must not move ball2.
  Scene s = parseJsonScene(sceneWith(R"({"tracks": [{"type": "wave", "shape": "ball", "amplitude": 0.3,
                                                      "wavelength": 1, "axis": [0, 1, 0], "direction": [1, 0, 0]}]})"),
                           "x.json", "");
  ASSERT_NE(s.shapes[1].mesh, s.shapes[2].mesh);
  const auto before = s.meshes[s.shapes[2].mesh].positions;
  applyFrame(s, 0.25f);
  EXPECT_EQ(s.meshes[s.shapes[2].mesh].positions, before);
  EXPECT_NE(s.meshes[s.shapes[1].mesh].positions, before);
  EXPECT_EQ(s.meshes[s.shapes[1].mesh].restPositions, before);
  EXPECT_FALSE(s.meshes[s.shapes[2].mesh].deforming());
}

TEST(AnimationApply, KeyedTwistAngleAndRestKept) {
  Scene s = parseJsonScene(sceneWith(R"({"fps": 24, "tracks": [{"type": "twist", "shape": "bar", "axis": [0, 1, 0],
      "angle": {"keys": [[0, 0], [24, 90]]}}]})"),
                           "x.json", "");
  const auto& mesh = s.meshes[s.shapes[0].mesh];
  const std::vector<V3f> rest = mesh.restPositions;
  applyFrame(s, 0.0f);
  for (std::size_t i = 0; i < rest.size(); ++i) EXPECT_NEAR((mesh.positions[i] - rest[i]).length(), 0.0f, 1e-6f);
  applyFrame(s, 0.5f);  // 45 degrees per unit length
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const V3f r = rest[i], p = mesh.positions[i];
    const float th = 45.0f * kPi / 180.0f * r.y;
    // Rotation about +y by th: x' = x cos + z sin, z' = -x sin + z cos.
    EXPECT_NEAR(p.x, r.x * std::cos(th) + r.z * std::sin(th), 1e-5f);
    EXPECT_NEAR(p.z, -r.x * std::sin(th) + r.z * std::cos(th), 1e-5f);
    EXPECT_FLOAT_EQ(p.y, r.y);
  }
  EXPECT_EQ(mesh.restPositions, rest);
}

// ---- deformers ------------------------------------------------------------------

namespace {

// The normal of the deformed surface at p from finite differences: the deformed images
// of two rest tangent directions, crossed. Rest surface: normal n, tangents t1, t2.
V3f finiteDifferenceNormal(const Deformer& d, const Deformer::State& st, const V3f& p, const V3f& n) {
  V3f t1 = std::abs(n.x) < 0.9f ? n.cross(V3f(1, 0, 0)) : n.cross(V3f(0, 1, 0));
  t1.normalize();
  const V3f t2 = n.cross(t1);
  const float h = 1e-3f;
  Mat3 J;
  const V3f a = (d.apply(st, p + t1 * h, J) - d.apply(st, p - t1 * h, J)) / (2 * h);
  const V3f b = (d.apply(st, p + t2 * h, J) - d.apply(st, p - t2 * h, J)) / (2 * h);
  return a.cross(b).normalized();
}

void checkNormals(const Deformer& d, float time) {
  const Deformer::State st = d.at(time);
  const gt::geom::TriangleMesh sphere = gt::geom::makeSphere(0.8f, 16);
  std::vector<V3f> p, n;
  gt::geom::deform({d}, time, sphere.positions, sphere.normals, p, n);
  for (std::size_t i = 0; i < sphere.positions.size(); i += 7) {
    const V3f fd = finiteDifferenceNormal(d, st, sphere.positions[i], sphere.normals[i]);
    // Central differences with h = 1e-3 in float: error ~ h^2 curvature + eps/h ~ 1e-3.
    EXPECT_GT(fd.dot(n[i]), 1.0f - 2e-3f) << "vertex " << i << " type " << int(d.type);
  }
}

}  // namespace

TEST(Deformers, TwistFormulaAndRange) {
  Deformer d;
  d.type = DeformerType::Twist;
  d.axis = V3f(0, 0, 1);
  d.angleValue = kPi / 2;  // 90 degrees per unit length
  d.lo = -1.0f;
  d.hi = 1.0f;
  Mat3 J;
  const V3f p = d.apply(d.at(0), V3f(1, 0, 0.5f), J);  // 45 degrees about z
  EXPECT_NEAR(p.x, std::cos(kPi / 4), 1e-6f);
  EXPECT_NEAR(p.y, std::sin(kPi / 4), 1e-6f);
  EXPECT_FLOAT_EQ(p.z, 0.5f);
  const V3f q = d.apply(d.at(0), V3f(1, 0, 3.0f), J);  // clamped at h = 1: 90 degrees
  EXPECT_NEAR(q.x, 0.0f, 1e-6f);
  EXPECT_NEAR(q.y, 1.0f, 1e-6f);
  checkNormals(d, 0);
}

TEST(Deformers, BendFormula) {
  Deformer d;
  d.type = DeformerType::Bend;
  d.axis = V3f(0, 1, 0);
  d.direction = V3f(1, 0, 0);
  d.angleValue = kPi / 2;  // curvature pi/2: radius 2/pi, a quarter circle per unit length
  Mat3 J;
  // The axis point at height 1 goes a quarter turn round the centre (2/pi, 0, 0).
  const float R = 2.0f / kPi;
  const V3f p = d.apply(d.at(0), V3f(0, 1, 0), J);
  EXPECT_NEAR(p.x, R, 1e-6f);
  EXPECT_NEAR(p.y, R, 1e-6f);
  // A point on the axis keeps its arc length: at height h it lies on the circle.
  const V3f q = d.apply(d.at(0), V3f(0, 0.3f, 0.2f), J);
  EXPECT_NEAR((V3f(q.x, q.y, 0) - V3f(R, 0, 0)).length(), R, 1e-6f);
  EXPECT_FLOAT_EQ(q.z, 0.2f);
  // Tiny curvature: no 1/k blow-up, nearly the identity.
  d.angleValue = 1e-9f;
  const V3f r = d.apply(d.at(0), V3f(0.1f, 0.7f, 0.0f), J);
  EXPECT_NEAR((r - V3f(0.1f, 0.7f, 0.0f)).length(), 0.0f, 1e-6f);
  d.angleValue = 1.2f;
  d.lo = -0.5f;
  d.hi = 0.5f;
  checkNormals(d, 0);
}

TEST(Deformers, WaveFormulaMovesWithTime) {
  Deformer d;
  d.type = DeformerType::Wave;
  d.axis = V3f(1, 0, 0);
  d.direction = V3f(0, 0, 1);
  d.amplitudeValue = 0.2f;
  d.wavelengthValue = 2.0f;
  d.speedValue = 1.0f;
  Mat3 J;
  const V3f p = d.apply(d.at(0.0f), V3f(0.5f, 0.3f, 0.0f), J);  // phase 2 pi 0.5 / 2 = pi/2
  EXPECT_NEAR(p.z, 0.2f, 1e-6f);
  EXPECT_FLOAT_EQ(p.x, 0.5f);
  const V3f q = d.apply(d.at(0.5f), V3f(1.0f, 0.3f, 0.0f), J);  // the crest moved by speed * t
  EXPECT_NEAR(q.z, 0.2f, 1e-6f);
  checkNormals(d, 0.3f);
}

TEST(Deformers, ChainedNormalsMatchFiniteDifferences) {
  Deformer twist, wave;
  twist.type = DeformerType::Twist;
  twist.angleValue = 1.0f;
  wave.type = DeformerType::Wave;
  wave.axis = V3f(0, 1, 0);
  wave.direction = V3f(1, 0, 0);
  wave.amplitudeValue = 0.1f;
  wave.wavelengthValue = 1.0f;
  const gt::geom::TriangleMesh sphere = gt::geom::makeSphere(0.8f, 16);
  std::vector<V3f> p, n, p1, n1;
  gt::geom::deform({twist, wave}, 0.0f, sphere.positions, sphere.normals, p, n);
  for (std::size_t i = 0; i < sphere.positions.size(); i += 5) {
    V3f t1 = std::abs(sphere.normals[i].x) < 0.9f ? sphere.normals[i].cross(V3f(1, 0, 0)) : sphere.normals[i].cross(V3f(0, 1, 0));
    t1.normalize();
    const V3f t2 = sphere.normals[i].cross(t1);
    const float h = 1e-3f;
    std::vector<V3f> pts = {sphere.positions[i] + t1 * h, sphere.positions[i] - t1 * h, sphere.positions[i] + t2 * h,
                            sphere.positions[i] - t2 * h};
    gt::geom::deform({twist, wave}, 0.0f, pts, {}, p1, n1);
    const V3f fd = ((p1[0] - p1[1]).cross(p1[2] - p1[3])).normalized();
    EXPECT_GT(fd.dot(n[i]), 1.0f - 2e-3f) << "vertex " << i;
  }
}

// ---- glTF morph targets and animations --------------------------------------------

namespace {
std::string morphSheet() { return std::string(GT_SOURCE_DIR) + "/scenes/meshes/morph_sheet.gltf"; }
}  // namespace

TEST(GltfAnimation, MorphWeightsTranslationStepAndCubicRotation) {
  // scenes/meshes/make_morph_gltf.py documents the file's numbers.
  Scene s = loadScene(morphSheet());
  ASSERT_TRUE(s.animation.present);
  EXPECT_EQ(s.animation.firstFrame, 0);
  EXPECT_EQ(s.animation.lastFrame, 48);  // 2 s at the default 24 fps
  ASSERT_GE(s.shapes.size(), 1u);  // the sheet (plus the default ground loadScene adds)
  const auto& mesh = s.meshes[s.shapes[0].mesh];
  ASSERT_TRUE(mesh.deforming());
  const std::vector<V3f> rest = mesh.restPositions;
  for (float t : {0.0f, 0.5f, 1.0f, 1.75f}) {
    applyFrame(s, t);
    const float w = t <= 1.0f ? t : 2.0f - t;  // LINEAR 0 -> 1 -> 0
    for (std::size_t i = 0; i < rest.size(); ++i) {
      EXPECT_NEAR(mesh.positions[i].z - rest[i].z, w * 0.1f * (rest[i].x + 1.0f), 1e-6f) << "t " << t;
      EXPECT_EQ(mesh.positions[i].x, rest[i].x);
    }
    // STEP translation: 0 before t = 1, then (0.5, 0, 0). CUBICSPLINE rotation read as
    // a slerp between its values: 45 degrees * t about z.
    const float angle = 0.25f * kPi * t;
    const V3f p = apply(s.shapes[0].objectToWorld, V3f(1, 0, 0));
    const float tx = t < 1.0f ? 0.0f : 0.5f;
    EXPECT_NEAR(p.x, tx + std::cos(angle), 1e-5f) << "t " << t;
    EXPECT_NEAR(p.y, std::sin(angle), 1e-5f) << "t " << t;
  }
  EXPECT_EQ(mesh.restPositions, rest);
}

TEST(GltfAnimation, InAJsonSceneWithPlacementAndFrames) {
  // A gltf shape's "transform" places the animated node; the JSON "frames" wins over
  // the file's duration; a JSON track can target the glTF shape by its name.
  const std::string text = R"({"shapes": [{"type": "gltf", "name": "g", "file": ")" + morphSheet() +
                           R"(", "transform": [{"translate": [0, 0, 5]}]}],
      "animation": {"fps": 10, "frames": [0, 4], "tracks": [
        {"type": "wave", "shape": "g/sheet", "axis": [1, 0, 0], "direction": [0, 0, 1], "amplitude": 0.01}]}})";
  Scene s = parseJsonScene(text, "x.json", "");
  EXPECT_EQ(s.animation.lastFrame, 4);
  applyFrame(s, 1.0f);
  const V3f p = apply(s.shapes[0].objectToWorld, V3f(1, 0, 0));
  EXPECT_NEAR(p.x, 0.5f + std::cos(0.25f * kPi), 1e-5f);
  EXPECT_NEAR(p.z, 5.0f, 1e-5f);
  // Morph (weight 1 at t = 1) then the wave: z = 0.1 (x + 1) + 0.01 sin(2 pi x).
  const auto& mesh = s.meshes[s.shapes[0].mesh];
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const float x = mesh.restPositions[i].x;
    EXPECT_NEAR(mesh.positions[i].z, 0.1f * (x + 1.0f) + 0.01f * std::sin(2 * kPi * x), 1e-5f);
  }
  // Without "frames": from the file's duration at the JSON fps.
  const std::string noFrames = R"({"shapes": [{"type": "gltf", "file": ")" + morphSheet() + R"("}], "animation": {"fps": 10}})";
  EXPECT_EQ(parseJsonScene(noFrames, "x.json", "").animation.lastFrame, 20);
}

TEST(GltfAnimation, EveryPlacementOfAFileAnimates) {
  // morph_sheet.gltf placed twice: each placement gets the node channels under its own
  // transform and its own morph weights, so relative to its placement each moves alike.
  const std::string text = R"({"shapes": [
      {"type": "gltf", "name": "a", "file": ")" + morphSheet() + R"(", "transform": [{"translate": [3, 0, 0]}]},
      {"type": "gltf", "name": "b", "file": ")" + morphSheet() + R"(", "transform": [{"translate": [0, -2, 4]}]}]})";
  Scene s = parseJsonScene(text, "x.json", "");
  ASSERT_EQ(s.shapes.size(), 2u);
  ASSERT_NE(s.shapes[0].mesh, s.shapes[1].mesh);  // each placement deforms its own copy
  const V3f offset[2] = {V3f(3, 0, 0), V3f(0, -2, 4)};
  auto relative = [&](int k) {
    std::vector<V3f> out;
    for (const V3f& p : s.meshes[s.shapes[k].mesh].positions) out.push_back(apply(s.shapes[k].objectToWorld, p) - offset[k]);
    return out;
  };
  const std::vector<V3f> rest = s.meshes[s.shapes[0].mesh].restPositions;
  std::vector<V3f> previous;
  for (float t : {0.5f, 1.5f}) {
    applyFrame(s, t);
    const std::vector<V3f> a = relative(0), b = relative(1);
    ASSERT_EQ(a.size(), rest.size());
    ASSERT_EQ(b.size(), rest.size());
    // The file's pose (make_morph_gltf.py): lift w 0.1 (x + 1), rotate 45 degrees * t
    // about z, then the STEP translation. Tolerance: float rounding of values ~5.
    const float w = t <= 1.0f ? t : 2.0f - t, angle = 0.25f * kPi * t, tx = t < 1.0f ? 0.0f : 0.5f;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      const V3f expected(tx + rest[i].x * std::cos(angle) - rest[i].y * std::sin(angle),
                         rest[i].x * std::sin(angle) + rest[i].y * std::cos(angle), w * 0.1f * (rest[i].x + 1.0f));
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a[i][c], b[i][c], 1e-5f) << "t " << t << " vertex " << i;
        EXPECT_NEAR(a[i][c], expected[c], 1e-5f) << "t " << t << " vertex " << i;
      }
    }
    if (!previous.empty()) {
      float moved = 0.0f;
      for (std::size_t i = 0; i < a.size(); ++i) moved = std::max(moved, (a[i] - previous[i]).length());
      EXPECT_GT(moved, 0.5f);  // 45 degrees more turn on a unit-sized sheet
    }
    previous = a;
  }
}

TEST(GltfAnimation, EachNodeOfASharedMeshPosesItsOwnWeights) {
  // morph_sheet.gltf with its mesh on more nodes: "ramp" with its own weights channel
  // (weight = t, the weight sampler's times as values), "still" with node weights 0.5,
  // "rest" and "rest2" with the mesh's default weights (0): the two share one mesh.
  std::ifstream in(morphSheet());
  nlohmann::json g = nlohmann::json::parse(in);
  g["nodes"].push_back({{"name", "ramp"}, {"mesh", 0}, {"translation", {0, 0, 3}}});
  g["nodes"].push_back({{"name", "still"}, {"mesh", 0}, {"weights", {0.5}}});
  g["nodes"].push_back({{"name", "rest"}, {"mesh", 0}});
  g["nodes"].push_back({{"name", "rest2"}, {"mesh", 0}});
  g["scenes"][0]["nodes"] = {0, 1, 2, 3, 4};
  nlohmann::json& anim = g["animations"][0];
  const int times = anim["samplers"][0]["input"].get<int>();
  anim["samplers"].push_back({{"input", times}, {"output", times}, {"interpolation", "LINEAR"}});
  anim["channels"].push_back({{"sampler", 3}, {"target", {{"node", 1}, {"path", "weights"}}}});
  const std::string path = testing::TempDir() + "/morph_nodes.gltf";
  std::ofstream(path) << g.dump();
  std::vector<std::string> warnings;
  Scene s = loadScene(path, &warnings);
  for (const auto& w : warnings) EXPECT_EQ(w.find("already animated"), std::string::npos) << w;
  auto shape = [&](const std::string& name) -> const Shape& {
    for (const Shape& sh : s.shapes)
      if (sh.name == name) return sh;
    ADD_FAILURE() << "no shape " << name;
    return s.shapes[0];
  };
  EXPECT_EQ(shape("rest").mesh, shape("rest2").mesh);  // same static pose: still instanced
  const std::set<int> meshes = {shape("sheet").mesh, shape("ramp").mesh, shape("still").mesh, shape("rest").mesh};
  EXPECT_EQ(meshes.size(), 4u);
  for (float t : {0.5f, 1.5f}) {
    applyFrame(s, t);
    const struct {
      const char* name;
      float weight;
    } expected[] = {{"sheet", t <= 1.0f ? t : 2.0f - t}, {"ramp", t}, {"still", 0.5f}, {"rest", 0.0f}};
    for (const auto& e : expected) {
      const auto& mesh = s.meshes[shape(e.name).mesh];
      for (const V3f& p : mesh.positions)  // the sheet's rest z is 0: z is the lift alone
        EXPECT_NEAR(p.z, e.weight * 0.1f * (p.x + 1.0f), 1e-6f) << e.name << " t " << t;
    }
  }
}

TEST(GltfAnimation, BadSamplersNameTheirPointer) {
  // Broken copies of morph_sheet.gltf: each error names the file and the glTF element.
  std::ifstream in(morphSheet());
  const nlohmann::json base = nlohmann::json::parse(in);
  const std::string dir = testing::TempDir();
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string message;
  } cases[] = {
      {[](nlohmann::json& g) { g["animations"][0]["samplers"][2]["interpolation"] = "BOGUS"; },
       "/animations/0/samplers/2/interpolation: unknown interpolation 'BOGUS'"},
      // The translation sampler reading the (scalar) weights accessor.
      {[](nlohmann::json& g) { g["animations"][0]["samplers"][1]["output"] = g["animations"][0]["samplers"][0]["output"]; },
       "/animations/0/samplers/1/output must have 3 components"},
      // The rotation keys (2 times) with the 3-key weight times: count mismatch.
      {[](nlohmann::json& g) { g["animations"][0]["samplers"][2]["input"] = g["animations"][0]["samplers"][0]["input"]; },
       "/animations/0/samplers/2/output: has 6 elements, expected 9"},
      {[](nlohmann::json& g) { g["animations"][0]["channels"][0]["sampler"] = 7; },
       "/animations/0/channels/0/sampler: sampler 7 does not exist"},
  };
  int k = 0;
  for (const Case& c : cases) {
    nlohmann::json g = base;
    c.edit(g);
    const std::string path = dir + "/bad_morph_" + std::to_string(k++) + ".gltf";
    std::ofstream(path) << g.dump();
    try {
      loadScene(path);
      ADD_FAILURE() << "no error for case " << k;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

// glTF skins and animation clips: linear-blend skinning against hand-computed poses,
// weights renormalised with one warning, bad joints refused by pointer, one clip
// playing (chosen by name or index, unknown ones listed), JSON gltf shapes choosing
// their clip, and the automatic camera and ground fitted over a frame range.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "geometry/deformers.h"
#include "scene/animation.h"
#include "scene/gltf_loader.h"
#include "scene/scene_loader.h"
#include "skinned_strip.h"

namespace fs = std::filesystem;
using namespace gt::scene;

namespace {

constexpr float kPi = 3.14159265358979323846f;

class Skin : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gt_skin_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string save(const gt::test::StripOptions& o = {}, const std::string& name = "strip.gltf") {
    const std::string path = (dir_ / name).string();
    tinygltf::TinyGLTF writer;
    const tinygltf::Model m = gt::test::skinnedStrip(o);
    EXPECT_TRUE(writer.WriteGltfSceneToFile(&m, path, true, true, true, false));
    return path;
  }
  fs::path dir_;
};

V3f apply(const M44f& m, const V3f& p) {
  V3f r;
  m.multVecMatrix(p, r);
  return r;
}

// Joint 1's weight of a strip vertex (skinned_strip.h).
float tipWeight(const V3f& rest) { return rest.x < 0.99f ? 0.0f : rest.x > 1.01f ? 1.0f : 0.5f; }

// Clip "bend" at time t, by hand: joint 1 turns by a = -90 deg * t about +y through its
// origin (1, 0, 0); p' = (1 - w) p + w (c + R_y(a) (p - c)).
V3f bent(const V3f& p, float t) {
  const float a = -0.5f * kPi * std::clamp(t, 0.0f, 1.0f), c = std::cos(a), s = std::sin(a);
  const V3f q = p - V3f(1, 0, 0);
  const V3f r = V3f(1, 0, 0) + V3f(c * q.x + s * q.z, q.y, -s * q.x + c * q.z);
  const float w = tipWeight(p);
  return p * (1.0f - w) + r * w;
}

int countContaining(const std::vector<std::string>& v, const std::string& part) {
  return int(std::count_if(v.begin(), v.end(), [&](const std::string& s) { return s.find(part) != std::string::npos; }));
}

}  // namespace

TEST_F(Skin, PositionsAndNormalsAreLinearBlendSkinned) {
  std::vector<std::string> warnings;
  Scene s = loadScene(save(), &warnings);
  ASSERT_TRUE(s.animation.present);
  const Shape& strip = s.shapes[0];
  EXPECT_EQ(strip.objectToWorld, M44f()) << "the skinned node's own translation (5, 0, 0) must be ignored";
  const auto& mesh = s.meshes[strip.mesh];
  ASSERT_TRUE(mesh.deforming());
  ASSERT_EQ(mesh.restPositions.size(), 10u);
  const std::vector<V3f> rest = mesh.restPositions;
  EXPECT_EQ(rest[9], V3f(2.0f, 0.1f, 0.0f));  // the file's bind pose, what rest-space noise reads
  for (float t : {0.0f, 0.25f, 1.0f}) {
    applyFrame(s, t);
    const float a = -0.5f * kPi * t;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      const V3f want = bent(rest[i], t), got = apply(s.shapes[0].objectToWorld, mesh.positions[i]);
      EXPECT_NEAR((got - want).length(), 0.0f, 1e-5f) << "vertex " << i << " t " << t;
      // Normals: +z turned with the joint; at the half-weighted seam (I + R)/2 =
      // cos(a/2) R(a/2), whose inverse transpose turns +z by a/2.
      const float w = tipWeight(rest[i]), turn = w == 1.0f ? a : w == 0.5f ? 0.5f * a : 0.0f;
      EXPECT_NEAR((mesh.normals[i] - V3f(std::sin(turn), 0, std::cos(turn))).length(), 0.0f, 1e-5f) << "vertex " << i;
    }
  }
  EXPECT_EQ(mesh.restPositions, rest);
  EXPECT_NEAR(mesh.positions[9].z, 1.0f, 1e-5f);  // the tip lifted by the bend's full 90 degrees
  EXPECT_EQ(countContaining(warnings, "already animated"), 0);
}

TEST_F(Skin, WithoutAnimationsTheBindPoseIsBakedAndStill) {
  gt::test::StripOptions o;
  o.animations = false;
  Scene s = loadScene(save(o));
  EXPECT_FALSE(s.animation.present);
  const auto& mesh = s.meshes[s.shapes[0].mesh];
  EXPECT_FALSE(mesh.deforming());
  EXPECT_NEAR((mesh.positions[9] - V3f(2.0f, 0.1f, 0.0f)).length(), 0.0f, 1e-6f);  // joints at bind: identity
}

TEST_F(Skin, WeightsThatDoNotSumToOneAreRenormalisedWithOneWarning) {
  gt::test::StripOptions o;
  o.byteWeights = true;  // 100/255 + 100/255 at the seam: renormalised to 1/2 + 1/2
  std::vector<std::string> warnings;
  Scene s = loadScene(save(o), &warnings);
  EXPECT_EQ(countContaining(warnings, "renormalised"), 1);
  applyFrame(s, 1.0f);
  const auto& mesh = s.meshes[s.shapes[0].mesh];
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    EXPECT_NEAR((mesh.positions[i] - bent(mesh.restPositions[i], 1.0f)).length(), 0.0f, 1e-5f) << "vertex " << i;
}

TEST_F(Skin, AJointOutsideTheSkinNamesTheAccessor) {
  gt::test::StripOptions o;
  o.badJoint = 7;
  const std::string path = save(o);
  try {
    loadScene(path);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": /meshes/0/primitives/0/attributes/JOINTS_0: vertex 0 names joint 7 of a skin with 2 joints");
  }
}

TEST_F(Skin, MalformedSkinsNameTheirPointer) {
  auto expectError = [&](tinygltf::Model m, const std::string& name, const std::string& message) {
    const std::string path = (dir_ / name).string();
    tinygltf::TinyGLTF writer;
    ASSERT_TRUE(writer.WriteGltfSceneToFile(&m, path, true, true, true, false));
    try {
      loadScene(path);
      ADD_FAILURE() << "no error for " << name;
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": " + message);
    }
  };
  tinygltf::Model m = gt::test::skinnedStrip();
  m.skins[0].joints = {0, 9};
  expectError(m, "joint.gltf", "/skins/0/joints/1: node 9 does not exist");
  m = gt::test::skinnedStrip();
  m.accessors[size_t(m.skins[0].inverseBindMatrices)].count = 1;
  expectError(m, "ibm.gltf", "/skins/0/inverseBindMatrices: has 1 matrices for 2 joints");
  m = gt::test::skinnedStrip();
  m.nodes[2].skin = 3;
  expectError(m, "skin.gltf", "/nodes/2/skin: skin 3 does not exist");
  m = gt::test::skinnedStrip();
  m.accessors[size_t(m.meshes[0].primitives[0].attributes["JOINTS_0"])].normalized = true;
  expectError(m, "normalized.gltf", "/meshes/0/primitives/0/attributes/JOINTS_0: joints must not be normalized");
}

TEST_F(Skin, OneClipPlaysChosenByNameOrIndex) {
  const std::string path = save();
  std::vector<std::string> warnings;
  Scene first = loadScene(path, &warnings);
  EXPECT_EQ(first.animation.lastFrame, 24);  // "bend" alone: 1 s at 24 fps
  EXPECT_EQ(countContaining(warnings, "already animated"), 0);
  EXPECT_EQ(countContaining(warnings, "only the first plays"), 1);

  for (const char* choice : {"lift", "1"}) {
    LoadOptions o;
    o.animation = choice;
    std::vector<std::string> w;
    Scene s = loadScene(path, &w, o);
    EXPECT_EQ(s.animation.lastFrame, 48) << choice;  // "lift": 2 s
    EXPECT_EQ(countContaining(w, "animations"), 0) << choice;
    applyFrame(s, 2.0f);
    // root down by 2; tip turned 90 degrees about +z at (1, 0, 0): (2, 0.1) -> (0.9, 1).
    const auto& mesh = s.meshes[s.shapes[0].mesh];
    EXPECT_NEAR((mesh.positions[0] - V3f(0.0f, -2.1f, 0.0f)).length(), 0.0f, 1e-5f) << choice;
    EXPECT_NEAR((mesh.positions[9] - V3f(0.9f, -1.0f, 0.0f)).length(), 0.0f, 1e-5f) << choice;
  }
  for (const char* bad : {"jump", "2"}) {
    LoadOptions o;
    o.animation = bad;
    try {
      loadScene(path, nullptr, o);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": /animations: no animation named or numbered '" + bad +
                                           "'; the file's animations are: 0 'bend', 1 'lift'");
    }
  }
}

TEST_F(Skin, JsonGltfShapesChooseTheirClip) {
  const std::string path = save();
  const std::string text = R"({"shapes": [
      {"type": "gltf", "name": "a", "file": ")" + path + R"(", "animation": "lift"},
      {"type": "gltf", "name": "b", "file": ")" + path + R"(", "transform": [{"translate": [0, 0, 5]}]},
      {"type": "gltf", "name": "c", "file": ")" + path + R"(", "animation": 0, "transform": [{"translate": [0, 0, 10]}]},
      {"type": "gltf", "name": "d", "file": ")" + path + R"(", "animation": "lift", "transform": [{"translate": [0, 0, -5]}]}]})";
  Scene s = parseJsonScene(text, "x.json", "");
  EXPECT_EQ(s.animation.lastFrame, 48);  // the longest clip playing
  applyFrame(s, 1.0f);
  auto tip = [&](int shape) { return apply(s.shapes[shape].objectToWorld, s.meshes[s.shapes[shape].mesh].positions[9]); };
  EXPECT_NEAR((tip(0) - V3f(0.9f, 0.0f, 0.0f)).length(), 0.0f, 1e-5f);  // lift at t = 1: down by 1
  EXPECT_NEAR((tip(1) - V3f(1.0f, 0.1f, 6.0f)).length(), 0.0f, 1e-5f);  // bend, placed at z + 5
  EXPECT_NEAR((tip(2) - V3f(1.0f, 0.1f, 11.0f)).length(), 0.0f, 1e-5f);  // bend, chosen by index
  EXPECT_NEAR((tip(3) - V3f(0.9f, 0.0f, -5.0f)).length(), 0.0f, 1e-5f);  // a second placement of "a": its own rig copy

  LoadOptions o;
  o.animation = "lift";  // --animation: the default of shapes without their own
  Scene d = parseJsonScene(R"({"shapes": [{"type": "gltf", "file": ")" + path + R"("}]})", "x.json", "", nullptr, o);
  EXPECT_EQ(d.animation.lastFrame, 48);
  try {
    parseJsonScene(R"({"shapes": [{"type": "gltf", "file": ")" + path + R"(", "animation": "jump"}]})", "x.json", "");
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("x.json: /shapes/0/animation: " + path + ": /animations: no animation", 0), 0u) << e.what();
  }
}

TEST_F(Skin, AutomaticCameraAndGroundFitEveryFrameRendered) {
  const std::string path = save();
  LoadOptions still, range;
  still.animation = range.animation = "lift";
  range.fitFirst = 0;
  range.fitLast = 48;
  Scene a = loadScene(path, nullptr, still), b = loadScene(path, nullptr, range);
  // The ground (added last) sits under the lowest pose: y = -0.1 at frame 0, -2.1 at 48.
  const float groundStill = apply(a.shapes.back().objectToWorld, V3f(0, 0, 0)).y;
  const float groundRange = apply(b.shapes.back().objectToWorld, V3f(0, 0, 0)).y;
  EXPECT_NEAR(groundStill, -0.1f, 0.01f);
  EXPECT_NEAR(groundRange, -2.1f, 0.01f);
  // Every vertex of every frame projects inside the frame of the range's camera; the
  // first-frame camera loses the strip by the last frame.
  auto outside = [](const Scene& s, Scene& posed, int frame) {
    applyFrame(posed, posed.animation.timeOfFrame(float(frame)));
    const M44f toCamera = s.camera.cameraToWorld.inverse();
    const float tanV = std::tan(0.5f * s.camera.fovY * kPi / 180.0f);
    const float tanH = tanV * float(s.settings.width) / float(s.settings.height);
    const auto& mesh = posed.meshes[posed.shapes[0].mesh];
    int count = 0;
    for (const V3f& p : mesh.positions) {
      const V3f c = apply(toCamera, apply(posed.shapes[0].objectToWorld, p));
      count += !(-c.z > 0.0f && std::abs(c.x) <= tanH * -c.z && std::abs(c.y) <= tanV * -c.z);
    }
    return count;
  };
  Scene pose = loadScene(path, nullptr, still);
  for (int f : {0, 12, 24, 36, 48}) EXPECT_EQ(outside(b, pose, f), 0) << "frame " << f;
  EXPECT_GT(outside(a, pose, 48), 0);
}

TEST(LinearBlendSkin, NormalsByInverseTransposeTangentsByTheMatrixMirrorsFlipHandedness) {
  // Joint 0 stretches x by 2 (normals and tangents then differ), joint 1 mirrors x.
  M44f stretch, mirror;
  stretch.setScale(V3f(2, 1, 1));
  mirror.setScale(V3f(-1, 1, 1));
  const std::vector<uint16_t> joints = {0, 1, 1, 0, 0, 1};
  const std::vector<float> weights = {1, 0, 1, 0, 0.5f, 0.5f};
  const float r = std::sqrt(0.5f);
  const std::vector<V3f> rest = {{1, 1, 1}, {1, 0, 0}, {2, 0, 0}};
  const std::vector<V3f> normals = {{r, r, 0}, {1, 0, 0}, {0, 0, 1}};
  const std::vector<Imath::V4f> tangents = {{r, -r, 0, 1}, {0, 1, 0, 1}, {1, 0, 0, 1}};
  std::vector<V3f> p, n;
  std::vector<Imath::V4f> t;
  gt::geom::linearBlendSkin({stretch, mirror}, 2, joints, weights, rest, normals, tangents, p, n, t);
  EXPECT_EQ(p[0], V3f(2, 1, 1));
  EXPECT_NEAR((n[0] - V3f(0.5f, 1, 0).normalized()).length(), 0.0f, 1e-6f);  // diag(1/2, 1, 1) n
  EXPECT_NEAR((V3f(t[0].x, t[0].y, t[0].z) - V3f(2, -1, 0).normalized()).length(), 0.0f, 1e-6f);  // diag(2, 1, 1) t
  EXPECT_EQ(t[0].w, 1.0f);
  EXPECT_EQ(p[1], V3f(-1, 0, 0));
  EXPECT_NEAR((n[1] - V3f(-1, 0, 0)).length(), 0.0f, 1e-6f);
  EXPECT_EQ(t[1].w, -1.0f);  // bitangent = w n x t keeps pointing the mirrored way
  EXPECT_EQ(p[2], V3f(1, 0, 0));  // (diag(2,1,1) + diag(-1,1,1)) / 2 = diag(1/2, 1, 1)
}


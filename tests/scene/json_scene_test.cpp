#include <gtest/gtest.h>

#include "test_env.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <OpenImageIO/imageio.h>

#include "scene/scene_loader.h"

namespace fs = std::filesystem;
using namespace gt::scene;

namespace {

V3f apply(const M44f& m, const V3f& p) {
  V3f r;
  m.multVecMatrix(p, r);
  return r;
}
V3f applyDir(const M44f& m, const V3f& d) {
  V3f r;
  m.multDirMatrix(d, r);
  return r;
}

// Parses `text` and expects a SceneError whose message is exactly `expected`.
void expectError(const std::string& text, const std::string& expected) {
  try {
    parseJsonScene(text, "x.json", "");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), expected) << "for: " << text;
  }
}

void expectErrorContains(const std::string& text, const std::string& part) {
  try {
    parseJsonScene(text, "x.json", "");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

class SceneOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gt_scene_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
  fs::path dir_;
};

}  // namespace

TEST(JsonScene, DefaultSceneHasNoiseSpheresLightAndGround) {
  const Scene s = defaultScene();
  EXPECT_EQ(s.settings.width, 640);
  EXPECT_EQ(s.settings.height, 480);
  EXPECT_EQ(s.shapes.size(), 7u);
  // The five spheres share one mesh (instancing by parameters), plus ground and light.
  EXPECT_EQ(s.meshes.size(), 3u);
  int emissive = 0;
  std::set<MaterialType> types;
  for (const Shape& sh : s.shapes) {
    const Material& m = s.materials.at(sh.material);
    types.insert(m.type);
    if (m.emission.x > 0) {
      ++emissive;
      // The light faces down: its +Z normal maps to -Y.
      EXPECT_NEAR((applyDir(sh.objectToWorld, V3f(0, 0, 1)) - V3f(0, -1, 0)).length(), 0.0f, 1e-6f);
    }
    if (sh.name == "ground") {
      EXPECT_NEAR((applyDir(sh.objectToWorld, V3f(0, 0, 1)) - V3f(0, 1, 0)).length(), 0.0f, 1e-6f);
    }
  }
  EXPECT_EQ(emissive, 1);
  EXPECT_EQ(types.size(), 3u);  // diffuse (ground, light), conductor (brushed), plastic
  // The first render shows the product: every sphere and the ground wear filtered Gabor
  // noise, with each band type (anisotropic, isotropic, sector) and both domains.
  std::set<gabor::BandType> bands;
  std::set<gt::tex::NoiseDomain> domains;
  for (const Shape& sh : s.shapes) {
    const Material& m = s.materials.at(sh.material);
    if (m.emission.x > 0) continue;
    EXPECT_FALSE(m.slots.empty()) << sh.name;
    for (const auto& [param, slot] : m.slots) {
      const gt::tex::ProceduralTextureDesc& d = s.textureSlots.at(slot);
      EXPECT_TRUE(d.noise.filter) << slot;
      domains.insert(d.noise.domain);
      for (const gabor::LayerParams& L : d.noise.noise.layers) bands.insert(L.band.type);
    }
  }
  EXPECT_EQ(bands.size(), 3u);
  EXPECT_EQ(domains.size(), 2u);
  // The camera at (0, 2.6, 8) looks down -Z towards the spheres.
  EXPECT_NEAR((apply(s.camera.cameraToWorld, V3f(0)) - V3f(0, 2.6f, 8.0f)).length(), 0.0f, 1e-5f);
  EXPECT_LT(applyDir(s.camera.cameraToWorld, V3f(0, 0, -1)).z, -0.9f);
  EXPECT_FLOAT_EQ(s.camera.fovY, 34.0f);
}

TEST(JsonScene, TransformsApplyInListedOrder) {
  const Scene s = parseJsonScene(R"({"shapes": [
      {"type": "sphere", "transform": [{"scale": 2}, {"rotate": {"angle": 90, "axis": [0, 0, 1]}}, {"translate": [1, 0, 0]}]},
      {"type": "sphere", "transform": [{"translate": [1, 0, 0]}, {"rotate": {"angle": 90, "axis": [0, 0, 1]}}]},
      {"type": "sphere", "transform": [{"matrix": [1,0,0,5, 0,1,0,6, 0,0,1,7, 0,0,0,1]}]}]})",
                                 "t.json", "");
  ASSERT_EQ(s.shapes.size(), 3u);
  // (1,0,0) -> scale (2,0,0) -> rotate +90 about Z (counter-clockwise) (0,2,0) -> translate (1,2,0)
  EXPECT_NEAR((apply(s.shapes[0].objectToWorld, V3f(1, 0, 0)) - V3f(1, 2, 0)).length(), 0.0f, 1e-5f);
  // (0,0,0) -> translate (1,0,0) -> rotate (0,1,0)
  EXPECT_NEAR((apply(s.shapes[1].objectToWorld, V3f(0)) - V3f(0, 1, 0)).length(), 0.0f, 1e-5f);
  // Matrices are written row by row acting on column vectors: translation last column.
  EXPECT_NEAR((apply(s.shapes[2].objectToWorld, V3f(1, 1, 1)) - V3f(6, 7, 8)).length(), 0.0f, 1e-5f);
  // No camera given: one frames the shapes, looking at their centre.
  const V3f eye = apply(s.camera.cameraToWorld, V3f(0));
  EXPECT_GT((eye - V3f(0)).length(), 3.0f);
}

TEST(JsonScene, CameraSettingsLightsAndSlots) {
  const Scene s = parseJsonScene(R"({
      "render": {"resolution": [320, 200], "spp": 4, "max_depth": 3, "seed": 9, "tile_size": 8, "exposure": -1.5, "pixel_sigma": 0.5},
      "camera": {"look_at": {"from": [0, 0, 10], "to": [0, 0, 0]}, "focal_length": 50, "aperture_radius": 0.1},
      "noises": {"marble": {"noise": {"type": "isotropic", "F0": 4, "a": 2}, "domain": "solid", "colormap": "marble"}},
      "materials": {"m": {"type": "pbr", "color": [0.5, 0.5, 0.5], "metallic": 0.2, "slots": {"color": "marble"}}},
      "environment": {"color": 0.5, "scale": 2, "rotation": 90},
      "lights": [
        {"type": "point", "position": [1, 2, 3], "intensity": [10, 20, 30]},
        {"type": "spot", "position": [0, 5, 0], "to": [0, 0, 0], "intensity": 100, "angle": 20, "falloff": 4},
        {"type": "directional", "direction": [0, -2, 0], "irradiance": 3}],
      "shapes": [{"type": "disk", "material": "m"}]})",
                                 "t.json", "");
  EXPECT_EQ(s.settings.width, 320);
  EXPECT_EQ(s.settings.spp, 4);
  EXPECT_EQ(s.settings.maxDepth, 3);
  EXPECT_EQ(s.settings.seed, 9u);
  EXPECT_EQ(s.settings.tileSize, 8);
  EXPECT_FLOAT_EQ(s.settings.exposure, -1.5f);
  EXPECT_FLOAT_EQ(s.settings.pixelSigma, 0.5f);
  // 50 mm on a 24 mm sensor: 2 atan(12/50) = 26.99 degrees.
  EXPECT_NEAR(s.camera.fovY, 2.0 * std::atan(12.0 / 50.0) * 180.0 / M_PI, 1e-4);
  EXPECT_FLOAT_EQ(s.camera.lensRadius, 0.1f);
  EXPECT_FLOAT_EQ(s.camera.focusDistance, 10.0f);  // defaults to the look-at distance
  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[0].intensity, C3f(10, 20, 30));
  EXPECT_EQ(s.lights[1].direction, V3f(0, -1, 0));
  EXPECT_FLOAT_EQ(s.lights[1].spotAngle, 20.0f);
  EXPECT_EQ(s.lights[2].direction, V3f(0, -1, 0));
  EXPECT_EQ(s.lights[2].intensity, C3f(3.0f));
  EXPECT_EQ(s.environment.color, C3f(0.5f));
  // rotation 90 about +Y: the map's +X axis is world -Z, so world -Z maps to map +X.
  EXPECT_NEAR((applyDir(s.environment.rotation, V3f(0, 0, -1)) - V3f(1, 0, 0)).length(), 0.0f, 1e-6f);
  ASSERT_EQ(s.textureSlots.count("marble"), 1u);
  EXPECT_EQ(s.textureSlots.at("marble").noise.domain, gt::tex::NoiseDomain::Solid);
  EXPECT_FLOAT_EQ(s.textureSlots.at("marble").noise.noise.layers[0].band.F0min, 4.0f);
  EXPECT_EQ(s.materials.at(0).slots.at("baseColor"), "marble");
  EXPECT_EQ(s.materials.at(0).type, MaterialType::PbrMetalRough);
}

TEST(JsonScene, OrthographicCameraFromAMatrix) {
  const Scene s = parseJsonScene(R"({"camera": {"type": "orthographic", "height": 4,
      "matrix": [2,0,0,1, 0,2,0,2, 0,0,2,3, 0,0,0,1]}})",
                                 "t.json", "");
  EXPECT_EQ(s.camera.type, CameraType::Orthographic);
  EXPECT_FLOAT_EQ(s.camera.orthoHeight, 4.0f);
  // The translation column is the eye; the uniform scale 2 is removed from the frame.
  EXPECT_NEAR((apply(s.camera.cameraToWorld, V3f(0)) - V3f(1, 2, 3)).length(), 0.0f, 1e-5f);
  EXPECT_NEAR(applyDir(s.camera.cameraToWorld, V3f(1, 0, 0)).length(), 1.0f, 1e-5f);
  expectError(R"({"camera": {"type": "orthographic", "fov": 30, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}})",
              "x.json: /camera/fov: unknown key 'fov' (allowed: type, look_at, matrix, height)");
}

TEST(JsonScene, ErrorsNameFileAndJsonPointer) {
  expectError("{\"shapes\": [{\"type\": \"sphere\", \"radius\": -1}]}",
              "x.json: /shapes/0/radius: value -1 is out of range [1e-06, 1e+06]");
  expectError("{\"shapes\": [{\"type\": \"sphere\"}, {\"type\": \"cone\"}]}",
              "x.json: /shapes/1/type: unknown shape type 'cone' (sphere, quad, box, disk, mesh, gltf, implicit, points)");
  expectError("{\"shapes\": [{\"type\": \"sphere\", \"radius\": \"big\"}]}",
              "x.json: /shapes/0/radius: expected a number, got string");
  expectError("{\"shapes\": [{\"type\": \"sphere\", \"colour\": 1}]}",
              "x.json: /shapes/0/colour: unknown key 'colour' (allowed: type, name, material, transform, radius, segments)");
  expectError("{\"shapes\": [{\"type\": \"mesh\", \"file\": \"bunny.ply\"}]}",
              "x.json: /shapes/0/file: cannot open 'bunny.ply'");
  expectError("{\"shapes\": [{\"type\": \"box\", \"material\": \"gold\"}]}",
              "x.json: /shapes/0/material: no material named 'gold'");
  expectError("{\"shapes\": [{\"type\": \"box\", \"transform\": [{\"rotate\": {\"angle\": 10, \"axis\": [0, 0, 0]}}]}]}",
              "x.json: /shapes/0/transform/0/rotate/axis: direction must not be zero");
  expectError("{\"shapes\": [{\"type\": \"box\", \"transform\": [{\"matrix\": [1, 2]}]}]}",
              "x.json: /shapes/0/transform/0/matrix: expected an array of 16 numbers, got an array of 2");
  expectError("{\"materials\": {\"a/b\": {\"type\": \"diffuse\", \"ior\": 1.5}}}",
              "x.json: /materials/a~1b/ior: unknown key 'ior' for a diffuse material (allowed: color, texture, type, emission, slots)");
  expectError("{\"materials\": {\"m\": {\"type\": \"glass\", \"ior\": 0.5}}}",
              "x.json: /materials/m/ior: value 0.5 is out of range [1, 4]");
  expectError("{\"materials\": {\"m\": {\"type\": \"diffuse\", \"color\": [1, 0.5]}}}",
              "x.json: /materials/m/color: expected an array of 3 numbers, got an array of 2");
  expectError("{\"materials\": {\"m\": {\"type\": \"diffuse\", \"slots\": {\"color\": \"nope\"}}}}",
              "x.json: /materials/m/slots/color: no texture or noise named 'nope'");
  expectError("{\"render\": {\"spp\": 0}}", "x.json: /render/spp: value 0 is out of range [1, 1048576]");
  expectError("{\"render\": {\"spp\": 2.5}}", "x.json: /render/spp: expected an integer, got number");
  expectError("{\"render\": {\"resolution\": [0, 10]}}", "x.json: /render/resolution/0: width must be in [1, 16384]");
  expectError("{\"camera\": {\"fov\": 40}}", "x.json: /camera: a camera needs exactly one of 'look_at' or 'matrix'");
  expectError("{\"camera\": {\"look_at\": {\"from\": [0, 0, 1], \"to\": [0, 0, 1]}}}",
              "x.json: /camera/look_at/to: 'to' must differ from 'from'");
  expectError("{\"camera\": {\"look_at\": {\"from\": [0, 1, 0], \"to\": [0, 0, 0]}}}",
              "x.json: /camera/look_at/up: 'up' must not be parallel to the viewing direction");
  expectError("{\"lights\": [{\"type\": \"point\", \"position\": [0, 0, 0]}]}",
              "x.json: /lights/0: missing required key 'intensity'");
  expectError("{\"lights\": [{\"type\": \"area\"}]}",
              "x.json: /lights/0/type: unknown light type 'area' (point, spot, directional; area lights are shapes with an emissive material)");
  expectError("{\"environment\": {\"map\": \"sky.exr\"}}", "x.json: /environment/map: cannot open 'sky.exr'");
  expectError("{\"rendr\": {}}",
              "x.json: /rendr: unknown key 'rendr' (allowed: $schema, description, render, camera, environment, materials, textures, noises, lights, shapes, animation)");
  expectError("[1, 2]", "x.json: /: expected an object, got array");
  expectError("{\"materials\": {\"m\": {\"type\": \"diffuse\"}, \"m\": {\"type\": \"mirror\"}}}",
              "x.json: /materials/m: duplicate key 'm'");
  expectError("{\"shapes\": [{\"type\": \"box\"}, {\"type\": \"sphere\", \"radius\": 1, \"radius\": 2}]}",
              "x.json: /shapes/1/radius: duplicate key 'radius'");
  // NaN cannot be written in JSON; a literal beyond double range is refused by the parser,
  // one beyond float range by the range check.
  expectError("{\"shapes\": [{\"type\": \"box\", \"transform\": [{\"translate\": [1e999, 0, 0]}]}]}",
              "x.json: JSON error: number overflow parsing '1e999'");
  expectError("{\"shapes\": [{\"type\": \"box\", \"transform\": [{\"translate\": [1e300, 0, 0]}]}]}",
              "x.json: /shapes/0/transform/0/translate/0: number must be finite");
}

TEST(JsonScene, SyntaxErrorsGiveLineAndColumn) {
  expectErrorContains("{\n  \"render\": {\n    \"spp\": 4,\n  }\n}", "x.json:4:");
  expectErrorContains("{\n  \"render\": {\n    \"spp\": 4,\n  }\n}", "JSON syntax error");
  expectErrorContains("", "x.json:1:");
}

TEST_F(SceneOnDisk, MeshFilesResolveRelativeToTheSceneAndAreInstanced) {
  write("meshes/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string scene = write("scene.json", R"({
      "materials": {"m": {"type": "diffuse"}},
      "shapes": [
        {"type": "mesh", "file": "meshes/tri.obj", "material": "m"},
        {"type": "mesh", "file": "meshes/tri.obj", "faceted": true, "transform": [{"translate": [0, 0, 2]}]}]})");
  const Scene s = loadScene(scene);
  ASSERT_EQ(s.shapes.size(), 2u);
  EXPECT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.shapes[0].mesh, s.shapes[1].mesh);
  EXPECT_FALSE(s.shapes[0].faceted);
  EXPECT_TRUE(s.shapes[1].faceted);
  EXPECT_EQ(s.materials.at(s.shapes[1].material).name, "default");
  EXPECT_EQ(s.source, scene);

  // A broken mesh: the error names the scene, the field and the mesh file's problem.
  write("meshes/bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  const std::string bad = write("bad.json", R"({"shapes": [{"type": "sphere"}, {"type": "mesh", "file": "meshes/bad.obj"}]})");
  try {
    loadScene(bad);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(bad + ": /shapes/1/file: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("bad.obj:4: face 1 references vertex 9"), std::string::npos) << msg;
  }
  const std::string syntax = write("syntax.json", "{\"shapes\": [}");
  EXPECT_THROW(loadScene(syntax), SceneError);
  EXPECT_THROW(loadScene((dir_ / "missing.json").string()), SceneError);
  EXPECT_THROW(loadScene(write("scene.txt", "{}")), SceneError);
}

TEST_F(SceneOnDisk, MeshFileAsAWholeScene) {
  const std::string obj = write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Scene s = loadScene(obj);
  ASSERT_EQ(s.shapes.size(), 2u);  // the model and the default ground
  EXPECT_EQ(s.shapes[1].name, "default-ground");
  EXPECT_FALSE(s.lights.empty());  // default lighting
  EXPECT_GT(s.environment.color.x, 0.0f);
  // The default camera looks at the centre of the bounds.
  const V3f eye = apply(s.camera.cameraToWorld, V3f(0));
  const V3f forward = applyDir(s.camera.cameraToWorld, V3f(0, 0, -1));
  const V3f toCenter = (V3f(0.5f, 0.5f, 0.0f) - eye).normalized();
  EXPECT_GT(forward.dot(toCenter), 0.9999f);
  // Every corner of the model's box is inside the frame (and not absurdly small in it).
  const M44f worldToCamera = s.camera.cameraToWorld.inverse();
  const float tanV = std::tan(0.5f * s.camera.fovY * float(M_PI) / 180.0f);
  const float tanH = tanV * float(s.settings.width) / float(s.settings.height);
  float largest = 0;
  for (const V3f& corner : {V3f(0, 0, 0), V3f(1, 0, 0), V3f(0, 1, 0)}) {
    const V3f c = apply(worldToCamera, corner);
    ASSERT_LT(c.z, 0.0f);
    EXPECT_LE(std::abs(c.x / c.z), tanH);
    EXPECT_LE(std::abs(c.y / c.z), tanV);
    largest = std::max({largest, std::abs(c.x / c.z) / tanH, std::abs(c.y / c.z) / tanV});
  }
  EXPECT_GT(largest, 0.5f);
}

TEST(SceneFiles, ExampleScenesLoad) {
  const char* root = testEnv("GABORTRACE_SOURCE_DIR");
  const fs::path dir = fs::path(root ? root : GT_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    std::vector<std::string> warnings;
    const Scene s = loadScene(entry.path().string(), &warnings);
    EXPECT_FALSE(s.shapes.empty());
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ++count;
  }
  EXPECT_GE(count, 3);
}

TEST_F(SceneOnDisk, ImageFilesForEnvironmentAndMaterialTextures) {
  // A 4x2 float EXR environment (linear, kept as is) and a 2x1 8-bit PNG base colour
  // (sRGB-decoded: 188 -> 0.5029).
  const std::string exr = (dir_ / "sky.exr").string();
  const std::string png = (dir_ / "wood.png").string();
  {
    std::vector<float> sky(4 * 2 * 3);
    for (size_t i = 0; i < sky.size(); ++i) sky[i] = 0.25f * float(i);
    auto out = OIIO::ImageOutput::create(exr);
    ASSERT_TRUE(out && out->open(exr, OIIO::ImageSpec(4, 2, 3, OIIO::TypeDesc::FLOAT)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, sky.data()));
    out->close();
    const unsigned char wood[6] = {188, 188, 188, 0, 255, 0};
    auto pout = OIIO::ImageOutput::create(png);
    ASSERT_TRUE(pout && pout->open(png, OIIO::ImageSpec(2, 1, 3, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(pout->write_image(OIIO::TypeDesc::UINT8, wood));
    pout->close();
  }
  const std::string scene = write("scene.json", R"({
      "environment": {"map": "sky.exr", "scale": 2},
      "materials": {"wood": {"type": "plastic", "texture": "wood.png"}},
      "shapes": [{"type": "sphere", "material": "wood"}]})");
  const Scene s = loadScene(scene);
  ASSERT_TRUE(s.environment.map);
  EXPECT_EQ(s.environment.map->width, 4);
  EXPECT_EQ(s.environment.map->height, 2);
  EXPECT_FLOAT_EQ(s.environment.map->pixels[5], 1.25f);
  EXPECT_FLOAT_EQ(s.environment.scale, 2.0f);
  const Material& m = s.materials.at(s.shapes[0].material);
  ASSERT_EQ(m.baseColorMap.texture, 0);
  const Texture& t = s.textures.at(0);
  EXPECT_NEAR(t.pixels[0], 0.5029f, 1e-3f);
  EXPECT_FLOAT_EQ(t.pixels[4], 1.0f);

  // A PNG cut short is refused before OIIO reads it (its reader leaks on a short read).
  {
    std::ifstream in(png, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream((dir_ / "cut.png").string(), std::ios::binary) << bytes.substr(0, bytes.size() - 5);
  }
  const std::string cut = write("cut.json", R"({"materials": {"m": {"type": "plastic", "texture": "cut.png"}},
      "shapes": [{"type": "sphere", "material": "m"}]})");
  try {
    loadScene(cut);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.png: truncated PNG"), std::string::npos) << e.what();
  }

  const std::string broken = write("broken.json", R"({"environment": {"map": "scene.json"}})");
  try {
    loadScene(broken);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(broken + ": /environment/map: ", 0), 0u) << e.what();
  }
}

TEST(SceneFiles, TorusMeshHasOutwardSmoothNormals) {
  const char* root = testEnv("GABORTRACE_SOURCE_DIR");
  const fs::path file = fs::path(root ? root : GT_SOURCE_DIR) / "scenes/meshes/torus.obj";
  const Scene s = loadScene(file.string());
  ASSERT_EQ(s.meshes.size(), 2u);  // the torus and the default ground
  const gt::geom::TriangleMesh& m = s.meshes[s.shapes[0].mesh];
  EXPECT_EQ(m.triangleCount(), 48u * 24u * 2u);  // every quad split in two
  ASSERT_EQ(m.normals.size(), m.positions.size());
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  // The exact normal of a torus (ring radius 1 in the XZ plane) points from the
  // nearest point of the ring circle to the surface point; the computed vertex normals
  // of the 48x24 mesh agree to within the facet angle (7.5 degrees: cos > 0.99).
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const V3f& p = m.positions[i];
    const V3f ring = V3f(p.x, 0, p.z).normalized();
    const V3f exact = (p - ring).normalized();
    EXPECT_GT(m.normals[i].dot(exact), 0.99f) << "vertex " << i;
  }
}

TEST(JsonScene, TextureSlotErrorsNameFileAndPointer) {
  try {
    parseJsonScene(R"({"textures": {"stone": {"noise": {"layers": [{"a": -1}]}}}})", "t.json", "");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("t.json: /textures/stone/noise/layers/0/a: "), std::string::npos) << e.what();
  }
  try {
    parseJsonScene(R"({"noises": {"n": {"noise": {}, "colormap": "plaid"}}})", "t.json", "");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("t.json: /noises/n/colormap: "), std::string::npos) << e.what();
  }
}

TEST(JsonScene, PixelSigmaOutOfRangeIsAnError) {
  try {
    parseJsonScene(R"({"render": {"pixel_sigma": -1}})", "p.json", "");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("p.json: /render/pixel_sigma"), std::string::npos) << e.what();
  }
}

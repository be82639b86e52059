// glTF extensions and primitive modes beyond plain triangles: extensionsRequired refused
// by name, KHR_draco_mesh_compression decoded (against a file made by Draco's own
// transcoder, tests/scene/data/make_draco_globe.sh), malformed Draco data refused
// cleanly, and points primitives (mode 0) read as point clouds.
#include <draco/compression/encode.h>
#include <draco/point_cloud/point_cloud_builder.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include "test_env.h"
#include "scene/gltf_loader.h"
#include "scene/scene_loader.h"

namespace fs = std::filesystem;
using namespace gt::scene;

namespace {

std::string sourceDir() { return testEnv("GABORTRACE_SOURCE_DIR"); }
std::string globeGltf() { return sourceDir() + "/scenes/meshes/checker_globe.gltf"; }
std::string globeDraco() { return sourceDir() + "/tests/scene/data/checker_globe_draco.glb"; }

std::vector<unsigned char> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// A GLB split into its JSON and BIN chunk, and joined again (for editing fixtures).
struct Glb {
  nlohmann::json json;
  std::vector<unsigned char> bin;
  explicit Glb(const std::vector<unsigned char>& b) {
    uint32_t jsonLength, binLength;
    std::memcpy(&jsonLength, &b[12], 4);
    json = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + jsonLength);
    std::memcpy(&binLength, &b[20 + jsonLength], 4);
    bin.assign(b.begin() + 28 + jsonLength, b.begin() + 28 + jsonLength + binLength);
  }
  std::vector<unsigned char> bytes() const {
    std::string j = json.dump();
    while (j.size() % 4) j.push_back(' ');
    std::vector<unsigned char> out(12);
    auto u32 = [&](uint32_t v) {
      const size_t at = out.size();
      out.resize(at + 4);
      std::memcpy(&out[at], &v, 4);
    };
    std::memcpy(out.data(), "glTF", 4);
    const uint32_t version = 2, total = uint32_t(12 + 8 + j.size() + 8 + bin.size());
    std::memcpy(&out[4], &version, 4);
    std::memcpy(&out[8], &total, 4);
    u32(uint32_t(j.size()));
    u32(0x4E4F534Au);  // "JSON"
    out.insert(out.end(), j.begin(), j.end());
    u32(uint32_t(bin.size()));
    u32(0x004E4942u);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
  }
};

class GltfExtensions : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gt_gltfext_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  // The load's error message, or "" when it loads.
  static std::string loadError(const std::string& path, std::vector<std::string>* warnings = nullptr) {
    Scene s;
    try {
      appendGltf(s, path, M44f(), true, warnings);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

Imath::Box3f objectBounds(const gt::geom::TriangleMesh& m) {
  Imath::Box3f b;
  for (const V3f& p : m.positions) b.extendBy(p);
  return b;
}

int countContaining(const std::vector<std::string>& v, const std::string& what) {
  int n = 0;
  for (const auto& s : v) n += s.find(what) != std::string::npos;
  return n;
}

}  // namespace

TEST_F(GltfExtensions, DracoGlobeMatchesTheUncompressedOriginal) {
  Scene plain, draco;
  std::vector<std::string> warnings;
  const GltfImport a = appendGltf(plain, globeGltf());
  const GltfImport b = appendGltf(draco, globeDraco(), M44f(), true, &warnings);
  EXPECT_EQ(countContaining(warnings, "KHR_draco_mesh_compression"), 0) << "Draco is supported, not ignored";
  ASSERT_EQ(a.shapeCount, b.shapeCount);
  ASSERT_EQ(plain.shapes.size(), draco.shapes.size());
  for (size_t i = 0; i < plain.shapes.size(); ++i) {
    SCOPED_TRACE(plain.shapes[i].name);
    EXPECT_EQ(plain.shapes[i].name, draco.shapes[i].name);
    const auto& pm = plain.meshes[plain.shapes[i].mesh];
    const auto& dm = draco.meshes[draco.shapes[i].mesh];
    EXPECT_EQ(pm.triangleCount(), dm.triangleCount());
    EXPECT_EQ(pm.normals.empty(), dm.normals.empty());
    EXPECT_EQ(pm.uvs.empty(), dm.uvs.empty());
    EXPECT_EQ(pm.tangents.empty(), dm.tangents.empty());
    // The transcoder quantises positions to 11 bits over the mesh's largest extent L:
    // a decoded coordinate is within half a step, L / (2^11 - 1) / 2, of the original
    // (plus float rounding).
    const Imath::Box3f pb = objectBounds(pm), db = objectBounds(dm);
    const V3f size = pb.size();
    const float tol = 0.5f * std::max({size.x, size.y, size.z}) / 2047.0f + 1e-6f;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(pb.min[k], db.min[k], tol);
      EXPECT_NEAR(pb.max[k], db.max[k], tol);
    }
    // Every decoded vertex lies within that of an original one (the transcoder may merge
    // or reorder vertices, so compare as sets).
    float worst = 0.0f;
    for (const V3f& q : dm.positions) {
      float best = 1e30f;
      for (const V3f& p : pm.positions) best = std::min(best, (p - q).length());
      worst = std::max(worst, best);
    }
    EXPECT_LE(worst, std::sqrt(3.0f) * tol);
  }
  // Placed by the same node transforms: the world bounds agree to the quantisation
  // error times the largest node scale (the plinth's 2.5).
  const float worldTol = 2.5f * 0.5f * 2.0f / 2047.0f + 1e-5f;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a.worldBounds.min[k], b.worldBounds.min[k], worldTol);
    EXPECT_NEAR(a.worldBounds.max[k], b.worldBounds.max[k], worldTol);
  }
}

TEST_F(GltfExtensions, RequiredExtensionsAreRefusedByName) {
  // Before tinygltf reads the file: this one would otherwise fail on the Draco indices
  // accessor having no bufferView, not on the extension.
  Glb glb(readBytes(globeDraco()));
  glb.json["extensionsRequired"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression"};
  writeBytes(file("meshopt.glb"), glb.bytes());
  const std::string e = loadError(file("meshopt.glb"));
  EXPECT_NE(e.find(file("meshopt.glb") + ": /extensionsRequired: required extension EXT_meshopt_compression is not supported"),
            std::string::npos)
      << e;
  // Draco itself, required, loads.
  glb.json["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  writeBytes(file("draco.glb"), glb.bytes());
  EXPECT_EQ(loadError(file("draco.glb")), "");

  // A .gltf text file too, and a used-but-not-required unknown extension is a warning,
  // once by name even when listed twice.
  nlohmann::json j = nlohmann::json::parse(std::ifstream(globeGltf()));
  j["extensionsUsed"] = {"EXT_unknown_thing", "EXT_unknown_thing"};
  std::ofstream(file("used.gltf")) << j.dump();
  std::vector<std::string> warnings;
  EXPECT_EQ(loadError(file("used.gltf"), &warnings), "");
  EXPECT_EQ(countContaining(warnings, "extension EXT_unknown_thing is ignored"), 1);
  j["extensionsRequired"] = {"EXT_unknown_thing"};
  std::ofstream(file("required.gltf")) << j.dump();
  EXPECT_NE(loadError(file("required.gltf")).find("required extension EXT_unknown_thing is not supported"), std::string::npos);
}

TEST_F(GltfExtensions, MalformedDracoDataIsACleanError) {
  const Glb original(readBytes(globeDraco()));
  const nlohmann::json& view0 = original.json["bufferViews"][0];
  const size_t offset = view0.value("byteOffset", 0), length = view0["byteLength"];
  auto expectError = [&](const Glb& glb, const std::string& name, const std::string& what) {
    const std::string path = file(name);
    writeBytes(path, glb.bytes());
    const std::string e = loadError(path);
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  {
    Glb g = original;  // the stream zeroed
    std::fill(g.bin.begin() + offset, g.bin.begin() + offset + length, 0);
    expectError(g, "zeros.glb", "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression: cannot decode the Draco data");
  }
  {
    Glb g = original;  // the stream cut in half
    g.json["bufferViews"][0]["byteLength"] = length / 2;
    expectError(g, "half.glb", "cannot decode the Draco data in bufferView 0");
  }
  {
    Glb g = original;  // the view past the end of the buffer
    g.json["bufferViews"][0]["byteLength"] = g.bin.size() + 4;
    expectError(g, "past.glb", "/bufferViews/0");
  }
  {
    Glb g = original;  // an accessor claiming more points than the stream holds
    const int pos = g.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
    g.json["accessors"][pos]["count"] = 560;
    expectError(g, "count.glb", "/accessors/" + std::to_string(pos) + ": claims 560 elements, the Draco data decodes to 559");
  }
  {
    Glb g = original;  // an absurd claim, refused before decoding
    const int idx = g.json["meshes"][0]["primitives"][0]["indices"];
    g.json["accessors"][idx]["count"] = 1LL << 40;
    expectError(g, "absurd.glb", "elements of Draco-compressed data; at most");
  }
  {
    Glb g = original;  // an attribute id the stream does not have
    g.json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] = 9;
    expectError(g, "id.glb", "/attributes/NORMAL: Draco attribute id 9 is not in the Draco data");
  }
  {
    Glb g = original;  // the bufferView not an index
    g.json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = "zero";
    expectError(g, "view.glb", "KHR_draco_mesh_compression/bufferView: must be a bufferView index");
  }
  // Random byte changes in the stream: each file loads or is refused with a message
  // naming it; never a crash (this suite also runs under ASan/UBSan in CI).
  std::mt19937 rng(7);
  int refused = 0;
  const int kTrials = 150;
  for (int t = 0; t < kTrials; ++t) {
    Glb g = original;
    const int changes = 1 + int(rng() % 8);
    for (int c = 0; c < changes; ++c) g.bin[offset + rng() % length] = static_cast<unsigned char>(rng());
    const std::string path = file("mutant.glb");
    writeBytes(path, g.bytes());
    const std::string e = loadError(path);
    if (!e.empty()) {
      ++refused;
      EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
    }
  }
  EXPECT_GT(refused, 0);  // some mutants are malformed, so the refusal path ran
}

namespace {

// A glTF with one mesh of `primitives` points primitives (mode 0): n points of the unit
// sphere (a Fibonacci lattice), with normals when `normals`.
tinygltf::Model pointsModel(size_t n, bool normals, int primitives = 1) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  std::vector<float> pos, nrm;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    const float p[3] = {float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)};
    pos.insert(pos.end(), p, p + 3);
    nrm.insert(nrm.end(), p, p + 3);
  }
  tinygltf::Buffer b;
  b.data.resize((pos.size() + nrm.size()) * 4);
  std::memcpy(b.data.data(), pos.data(), pos.size() * 4);
  std::memcpy(b.data.data() + pos.size() * 4, nrm.data(), nrm.size() * 4);
  m.buffers.push_back(b);
  for (int k = 0; k < 2; ++k) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = k * pos.size() * 4;
    v.byteLength = pos.size() * 4;
    m.bufferViews.push_back(v);
    tinygltf::Accessor a;
    a.bufferView = k;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = n;
    a.minValues = {-1, -1, -1};
    a.maxValues = {1, 1, 1};
    m.accessors.push_back(a);
  }
  tinygltf::Mesh mesh;
  mesh.name = "dots";
  for (int k = 0; k < primitives; ++k) {
    tinygltf::Primitive p;
    p.mode = TINYGLTF_MODE_POINTS;
    p.attributes["POSITION"] = 0;
    if (normals) p.attributes["NORMAL"] = 1;
    mesh.primitives.push_back(p);
  }
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.translation = {0, 2, 0};
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

std::string savePoints(const tinygltf::Model& m, const std::string& path) {
  tinygltf::TinyGLTF writer;
  EXPECT_TRUE(writer.WriteGltfSceneToFile(&m, path, true, true, true, true));
  return path;
}

}  // namespace

TEST_F(GltfExtensions, PointsPrimitivesBecomePointClouds) {
  for (bool normals : {false, true}) {
    SCOPED_TRACE(normals ? "file normals" : "estimated normals");
    const std::string path = savePoints(pointsModel(2000, normals, 2), file(normals ? "n.glb" : "p.glb"));
    Scene s;
    std::vector<std::string> warnings;
    const GltfImport imp = appendGltf(s, path, M44f(), true, &warnings);
    ASSERT_EQ(imp.shapeCount, 2u);
    ASSERT_EQ(s.pointClouds.size(), 2u);
    EXPECT_EQ(s.shapes[0].kind, ShapeKind::Points);
    EXPECT_EQ(s.shapes[0].points, 0);
    EXPECT_TRUE(s.meshes.empty());
    // One warning for the file, saying what happened and where the normals came from.
    EXPECT_EQ(countContaining(warnings, "rendered as a point cloud"), 1);
    EXPECT_EQ(countContaining(warnings, normals ? "the file's normals" : "normals estimated"), 1);
    const gt::geom::PointCloud& c = s.pointClouds[0];
    ASSERT_EQ(c.size(), 2000u);
    ASSERT_EQ(c.normals.size(), c.size());
    ASSERT_EQ(c.radii.size(), c.size());
    EXPECT_EQ(c.normalsEstimated, !normals);
    EXPECT_TRUE(c.radiiEstimated);
    // On a unit sphere the normal is the position: estimated ones (Hoppe, oriented
    // outwards) within a few degrees, as point_cloud_test measures for the estimator.
    double worstCos = 1.0;
    for (size_t i = 0; i < c.size(); ++i) worstCos = std::min(worstCos, double(c.normals[i].dot(c.positions[i].normalized())));
    EXPECT_GT(worstCos, std::cos(10.0 * M_PI / 180.0));
    // Radii: 2000 points over area 4 pi are ~0.079 apart; coverage 4 with k = 8 gives
    // r = sqrt(4/8) d_8 with d_8 ~ sqrt(8 / (pi rho)) = 0.127, so r ~ 0.09; allow 2x.
    for (float r : c.radii) {
      EXPECT_GT(r, 0.045f);
      EXPECT_LT(r, 0.18f);
    }
    // Placed by the node: the bounds include the translation.
    EXPECT_NEAR(imp.worldBounds.center().y, 2.0f, 0.01f);
    EXPECT_NEAR(sceneBounds(s).max.y, 3.0f, 0.01f);
  }
}

TEST_F(GltfExtensions, BadPointsPrimitivesAreCleanErrors) {
  {
    tinygltf::Model m = pointsModel(2, false);  // too few points to estimate from
    const std::string path = savePoints(m, file("two.glb"));
    const std::string e = loadError(path);
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
    EXPECT_NE(e.find("/meshes/0/primitives/0"), std::string::npos) << e;
  }
  {
    tinygltf::Model m = pointsModel(100, true);
    std::memset(m.buffers[0].data.data() + 100 * 12, 0, 12);  // a zero normal
    const std::string path = savePoints(m, file("zero.glb"));
    EXPECT_NE(loadError(path).find("/meshes/0/primitives/0/attributes/NORMAL: zero or non-finite normal at element 0"),
              std::string::npos);
  }
}

TEST_F(GltfExtensions, DracoPointCloudPrimitiveDecodes) {
  // A points primitive whose positions and normals are a Draco point-cloud stream made
  // by libdraco's encoder (positions quantised to 14 bits over the extent 2).
  const size_t n = 1000;
  const tinygltf::Model plain = pointsModel(n, true);
  std::vector<float> pos(3 * n), nrm(3 * n);
  std::memcpy(pos.data(), plain.buffers[0].data.data(), pos.size() * 4);
  std::memcpy(nrm.data(), plain.buffers[0].data.data() + pos.size() * 4, nrm.size() * 4);
  draco::PointCloudBuilder builder;
  builder.Start(uint32_t(n));
  const int pa = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int na = builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
  builder.SetAttributeValuesForAllPoints(pa, pos.data(), 0);
  builder.SetAttributeValuesForAllPoints(na, nrm.data(), 0);
  std::unique_ptr<draco::PointCloud> pc = builder.Finalize(false);
  ASSERT_TRUE(pc);
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 14);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
  draco::EncoderBuffer encoded;
  ASSERT_TRUE(encoder.EncodePointCloudToBuffer(*pc, &encoded).ok());

  tinygltf::Model m = plain;
  m.buffers[0].data.assign(encoded.data(), encoded.data() + encoded.size());
  m.bufferViews.resize(1);
  m.bufferViews[0].byteOffset = 0;
  m.bufferViews[0].byteLength = encoded.size();
  for (auto& a : m.accessors) a.bufferView = -1;  // Draco accessors have no bufferView
  tinygltf::Value::Object attributes{{"POSITION", tinygltf::Value(int(pc->attribute(pa)->unique_id()))},
                                     {"NORMAL", tinygltf::Value(int(pc->attribute(na)->unique_id()))}};
  m.meshes[0].primitives[0].extensions["KHR_draco_mesh_compression"] =
      tinygltf::Value(tinygltf::Value::Object{{"bufferView", tinygltf::Value(0)}, {"attributes", tinygltf::Value(attributes)}});
  m.extensionsUsed = m.extensionsRequired = {"KHR_draco_mesh_compression"};
  const std::string path = savePoints(m, file("dots_draco.glb"));

  Scene s;
  std::vector<std::string> warnings;
  appendGltf(s, path, M44f(), true, &warnings);
  ASSERT_EQ(s.pointClouds.size(), 1u);
  const gt::geom::PointCloud& c = s.pointClouds[0];
  ASSERT_EQ(c.size(), n);
  EXPECT_FALSE(c.normalsEstimated);  // the stream's normals
  EXPECT_EQ(countContaining(warnings, "oriented by the file's normals"), 1);
  // The encoder may reorder points: each decoded point is within half a quantisation
  // step per axis, sqrt(3) * 0.5 * 2 / (2^14 - 1), of an original one.
  const float tol = std::sqrt(3.0f) * 0.5f * 2.0f / 16383.0f + 1e-6f;
  float worst = 0.0f;
  for (const V3f& q : c.positions) {
    float best = 1e30f;
    for (size_t i = 0; i < n; ++i) best = std::min(best, (V3f(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]) - q).length());
    worst = std::max(worst, best);
  }
  EXPECT_LE(worst, tol);
  // Normals of a unit sphere are the positions; 10-bit octahedral normals are good to
  // well under a degree.
  for (size_t i = 0; i < n; ++i) EXPECT_GT(c.normals[i].dot(c.positions[i].normalized()), std::cos(1.0 * M_PI / 180.0));
}

#include "scene/gltf_loader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "scene/scene_loader.h"
#include "scene/texture_image.h"

namespace fs = std::filesystem;
using namespace gt::scene;

namespace {

template <class T>
void append(std::vector<unsigned char>& buf, const std::vector<T>& values) {
  const size_t at = buf.size();
  buf.resize(at + values.size() * sizeof(T));
  std::memcpy(buf.data() + at, values.data(), values.size() * sizeof(T));
  while (buf.size() % 4) buf.push_back(0);  // keep every view 4-byte aligned
}

int addView(tinygltf::Model& m, size_t offset, size_t length, size_t stride = 0) {
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = offset;
  v.byteLength = length;
  v.byteStride = stride;
  m.bufferViews.push_back(v);
  return int(m.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& m, int view, size_t offset, int componentType, int type, size_t count,
                std::vector<double> minv = {}, std::vector<double> maxv = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = offset;
  a.componentType = componentType;
  a.type = type;
  a.count = count;
  a.minValues = minv;
  a.maxValues = maxv;
  m.accessors.push_back(a);
  return int(m.accessors.size()) - 1;
}

// A model exercising what the loader must handle:
//  mesh 0, primitive 0: an indexed (uint16) unit quad in z = 0 with normals, uvs, tangents
//  mesh 0, primitive 1: a non-indexed triangle read from an interleaved (strided) view
//  node 0 "parent": translation (10, 0, 0), children [1, 2]
//  node 1 "child": rotation 90 deg about +Z, scale 2, mesh 0
//  node 2 "camera": matrix translating to (0, 0, 5), camera 0 (perspective, yfov 0.5)
//  node 3 "second": matrix translation (0, 3, 0), mesh 0 again (instancing)
//  material 0: base colour (0.5, 0.25, 1), metallic 0.3, roughness 0.6, emissive (1, 2, 3),
//  base colour texture: a 2x1 PNG (sRGB 188 and 255).
tinygltf::Model makeModel() {
  tinygltf::Model m;
  m.asset.version = "2.0";
  std::vector<unsigned char> buf;
  const std::vector<float> pos = {-0.5f, -0.5f, 0, 0.5f, -0.5f, 0, 0.5f, 0.5f, 0, -0.5f, 0.5f, 0};
  const std::vector<float> nrm = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0};
  const std::vector<float> tan = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
  const std::vector<uint16_t> idx = {0, 1, 2, 0, 2, 3};
  // Interleaved: position (12 bytes) + 4 bytes padding per vertex, stride 16.
  const std::vector<float> inter = {0, 0, 1, 99, 1, 0, 1, 99, 0, 1, 1, 99};
  size_t o = 0;
  append(buf, pos);
  const int vPos = addView(m, o, 48); o = buf.size();
  append(buf, nrm);
  const int vNrm = addView(m, o, 48); o = buf.size();
  append(buf, uv);
  const int vUv = addView(m, o, 32); o = buf.size();
  append(buf, tan);
  const int vTan = addView(m, o, 64); o = buf.size();
  append(buf, idx);
  const int vIdx = addView(m, o, 12); o = buf.size();
  append(buf, inter);
  const int vInter = addView(m, o, 48, 16); o = buf.size();
  tinygltf::Buffer b;
  b.data = buf;
  m.buffers.push_back(b);

  const int aPos = addAccessor(m, vPos, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 4, {-0.5, -0.5, 0}, {0.5, 0.5, 0});
  const int aNrm = addAccessor(m, vNrm, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 4);
  const int aUv = addAccessor(m, vUv, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, 4);
  const int aTan = addAccessor(m, vTan, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4);
  const int aIdx = addAccessor(m, vIdx, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 6);
  const int aInter = addAccessor(m, vInter, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3, {0, 0, 1}, {1, 1, 1});

  tinygltf::Primitive p0;
  p0.attributes = {{"POSITION", aPos}, {"NORMAL", aNrm}, {"TEXCOORD_0", aUv}, {"TANGENT", aTan}};
  p0.indices = aIdx;
  p0.material = 0;
  p0.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Primitive p1;
  p1.attributes = {{"POSITION", aInter}};
  p1.mode = TINYGLTF_MODE_TRIANGLES;  // no material: the glTF default material
  tinygltf::Mesh mesh;
  mesh.name = "quad";
  mesh.primitives = {p0, p1};
  m.meshes.push_back(mesh);

  tinygltf::Image img;
  img.name = "tex";
  img.width = 2;
  img.height = 1;
  img.component = 3;
  img.bits = 8;
  img.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  img.image = {188, 188, 188, 255, 0, 0};
  img.mimeType = "image/png";
  m.images.push_back(img);
  tinygltf::Texture tex;
  tex.source = 0;
  m.textures.push_back(tex);

  tinygltf::Material mat;
  mat.name = "painted";
  mat.pbrMetallicRoughness.baseColorFactor = {0.5, 0.25, 1.0, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.3;
  mat.pbrMetallicRoughness.roughnessFactor = 0.6;
  mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  mat.emissiveFactor = {1, 2, 3};
  m.materials.push_back(mat);

  tinygltf::Camera cam;
  cam.type = "perspective";
  cam.perspective.yfov = 0.5;
  cam.perspective.znear = 0.1;
  cam.perspective.aspectRatio = 1.5;
  m.cameras.push_back(cam);

  tinygltf::Node parent, child, camNode, second;
  parent.name = "parent";
  parent.translation = {10, 0, 0};
  parent.children = {1, 2};
  child.name = "child";
  const double s = std::sqrt(0.5);
  child.rotation = {0, 0, s, s};  // x, y, z, w: 90 degrees about +Z
  child.scale = {2, 2, 2};
  child.mesh = 0;
  camNode.name = "camera";
  camNode.matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1};  // column-major
  camNode.camera = 0;
  second.name = "second";
  second.matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 3, 0, 1};
  second.mesh = 0;
  m.nodes = {parent, child, camNode, second};
  tinygltf::Scene scene;
  scene.nodes = {0, 3};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

V3f apply(const M44f& m, const V3f& p) {
  V3f r;
  m.multVecMatrix(p, r);
  return r;
}

class Gltf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gt_gltf_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string save(const tinygltf::Model& model, const std::string& name, bool binary) {
    const std::string path = (dir_ / name).string();
    tinygltf::TinyGLTF writer;
    EXPECT_TRUE(writer.WriteGltfSceneToFile(&model, path, true, true, true, binary));
    return path;
  }
  fs::path dir_;
};

void checkImported(const Scene& s, const GltfImport& imp) {
  // node "child" and node "second" each instance both primitives.
  ASSERT_EQ(imp.shapeCount, 4u);
  ASSERT_EQ(s.shapes.size(), 4u);
  EXPECT_EQ(s.meshes.size(), 2u);  // shared by the two instances
  EXPECT_EQ(s.shapes[0].mesh, s.shapes[2].mesh);
  EXPECT_EQ(s.shapes[0].name, "child/0");

  const gt::geom::TriangleMesh& quad = s.meshes[s.shapes[0].mesh];
  EXPECT_EQ(quad.positions.size(), 4u);
  EXPECT_EQ(quad.triangleCount(), 2u);
  ASSERT_EQ(quad.normals.size(), 4u);
  ASSERT_EQ(quad.uvs.size(), 4u);
  ASSERT_EQ(quad.tangents.size(), 4u);
  EXPECT_EQ(quad.uvs[0], V2f(0, 1));  // glTF uvs are kept as they are
  EXPECT_EQ(quad.tangents[0], Imath::V4f(1, 0, 0, 1));
  const gt::geom::TriangleMesh& tri = s.meshes[s.shapes[1].mesh];
  ASSERT_EQ(tri.positions.size(), 3u);  // strided: the padding float (99) is skipped
  EXPECT_EQ(tri.positions[1], V3f(1, 0, 1));
  EXPECT_EQ(tri.indices, (std::vector<uint32_t>{0, 1, 2}));

  // Hierarchy: child = parent.T(10,0,0) * R(90 about Z) * S(2): (0.5,0,0) -> (1,0,0)
  // -> (0,1,0) -> (10,1,0).
  EXPECT_NEAR((apply(s.shapes[0].objectToWorld, V3f(0.5f, 0, 0)) - V3f(10, 1, 0)).length(), 0.0f, 1e-5f);
  EXPECT_NEAR((apply(s.shapes[2].objectToWorld, V3f(0.5f, 0, 0)) - V3f(0.5f, 3, 0)).length(), 0.0f, 1e-5f);

  // Camera: node matrix translation (0,0,5) under the parent's (10,0,0).
  EXPECT_TRUE(imp.cameraSet);
  EXPECT_NEAR((apply(s.camera.cameraToWorld, V3f(0)) - V3f(10, 0, 5)).length(), 0.0f, 1e-5f);
  EXPECT_NEAR(s.camera.fovY, 0.5 * 180.0 / M_PI, 1e-4);

  const Material& mat = s.materials.at(s.shapes[0].material);
  EXPECT_EQ(mat.type, MaterialType::PbrMetalRough);
  EXPECT_EQ(mat.name, "painted");
  EXPECT_EQ(mat.baseColor, C3f(0.5f, 0.25f, 1.0f));
  EXPECT_FLOAT_EQ(mat.metallic, 0.3f);
  EXPECT_FLOAT_EQ(mat.roughness, 0.6f);
  EXPECT_EQ(mat.emission, C3f(1, 2, 3));
  ASSERT_GE(mat.baseColorMap.texture, 0);
  const Texture& t = s.textures.at(mat.baseColorMap.texture);
  EXPECT_EQ(t.width, 2);
  EXPECT_EQ(t.height, 1);
  EXPECT_EQ(t.channels, 3);
  // sRGB 188/255 is linear 0.5 to within the 8-bit quantisation (0.5029).
  EXPECT_NEAR(t.pixels[0], 0.5f, 0.005f);
  EXPECT_FLOAT_EQ(t.pixels[3], 1.0f);
  EXPECT_FLOAT_EQ(t.pixels[4], 0.0f);
  const Material& def = s.materials.at(s.shapes[1].material);
  EXPECT_EQ(def.baseColorMap.texture, -1);
  EXPECT_FLOAT_EQ(def.metallic, 1.0f);  // glTF default material

  // Bounds cover the placed quads: the child's spans x in [9, 11], y in [-1, 1].
  EXPECT_NEAR(imp.worldBounds.max.x, 11.0f, 1e-5f);
  EXPECT_NEAR(imp.worldBounds.min.y, -1.0f, 1e-5f);
}

}  // namespace

TEST_F(Gltf, AsciiWithEmbeddedBuffersRoundTrips) {
  Scene s;
  const GltfImport imp = appendGltf(s, save(makeModel(), "model.gltf", false));
  checkImported(s, imp);
}

TEST_F(Gltf, BinaryRoundTrips) {
  Scene s;
  const GltfImport imp = appendGltf(s, save(makeModel(), "model.glb", true));
  checkImported(s, imp);
}

TEST_F(Gltf, PlacementFollowsNodeTransforms) {
  Scene s;
  M44f place;
  place.setTranslation(V3f(0, 0, -100));
  appendGltf(s, save(makeModel(), "model.glb", true), place, false);
  EXPECT_NEAR((apply(s.shapes[0].objectToWorld, V3f(0.5f, 0, 0)) - V3f(10, 1, -100)).length(), 0.0f, 1e-4f);
  EXPECT_NEAR((apply(s.camera.cameraToWorld, V3f(0)) - V3f(0)).length(), 0.0f, 1e-6f);  // camera not taken
}

TEST_F(Gltf, WholeSceneFileGetsItsCameraAndDefaultLights) {
  const std::string path = save(makeModel(), "model.glb", true);
  const Scene s = loadScene(path);
  EXPECT_EQ(s.shapes.size(), 5u);  // and the default ground
  EXPECT_FALSE(s.lights.empty());
  EXPECT_NEAR((apply(s.camera.cameraToWorld, V3f(0)) - V3f(10, 0, 5)).length(), 0.0f, 1e-5f);

  // Without a camera the default one frames the model.
  tinygltf::Model m = makeModel();
  m.nodes[2].camera = -1;
  const Scene framed = loadScene(save(m, "nocam.glb", true));
  const V3f eye = apply(framed.camera.cameraToWorld, V3f(0));
  EXPECT_GT((eye - sceneBounds(framed).center()).length(), 2.0f);

  // Placed inside a JSON scene, twice: the file is read once, its shapes instanced.
  std::ofstream(dir_ / "scene.json") << R"({"shapes": [
      {"type": "gltf", "file": "model.glb"},
      {"type": "gltf", "file": "model.glb", "transform": [{"translate": [0, 0, 7]}], "camera": true}]})";
  const Scene placed = loadScene((dir_ / "scene.json").string());
  EXPECT_EQ(placed.shapes.size(), 8u);
  EXPECT_EQ(placed.meshes.size(), 2u);  // read once, instanced
  EXPECT_NEAR((apply(placed.shapes[4].objectToWorld, V3f(0.5f, 0, 0)) - V3f(10, 1, 7)).length(), 0.0f, 1e-5f);
  EXPECT_NEAR((apply(placed.camera.cameraToWorld, V3f(0)) - V3f(10, 0, 12)).length(), 0.0f, 1e-5f);

  // A material override replaces every material of the file.
  std::ofstream(dir_ / "override.json") << R"({"materials": {"chrome": {"type": "mirror"}},
      "shapes": [{"type": "gltf", "file": "model.glb", "material": "chrome"}]})";
  const Scene over = loadScene((dir_ / "override.json").string());
  ASSERT_EQ(over.shapes.size(), 4u);
  for (const Shape& sh : over.shapes) EXPECT_EQ(over.materials.at(sh.material).name, "chrome");
}

TEST_F(Gltf, MalformedFilesAreErrors) {
  auto expectError = [&](const tinygltf::Model& m, const std::string& name, const std::string& part) {
    const std::string path = save(m, name, true);
    try {
      Scene s;
      appendGltf(s, path);
      ADD_FAILURE() << name << ": no error";
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(part), std::string::npos) << msg;
    }
  };
  {
    tinygltf::Model m = makeModel();
    m.accessors[4].count = 60;  // indices past the end of their view
    expectError(m, "longidx.glb", "/accessors/4: 60 elements do not fit in bufferView 4");
  }
  {
    tinygltf::Model m = makeModel();
    m.buffers[0].data[m.bufferViews[4].byteOffset] = 77;  // index 77 of 4 vertices
    expectError(m, "badidx.glb", "/meshes/0/primitives/0 ('quad'): triangle 0 references vertex 77");
  }
  {
    tinygltf::Model m = makeModel();
    const float nan = std::nanf("");
    std::memcpy(&m.buffers[0].data[4], &nan, 4);  // vertex 0's y
    expectError(m, "nan.glb", "vertex 0 has a non-finite coordinate");
  }
  {
    tinygltf::Model m = makeModel();
    m.nodes[1].children = {0};  // cycle parent -> child -> parent
    expectError(m, "cycle.glb", "cycle");
  }
  {
    tinygltf::Model m = makeModel();
    m.meshes[0].primitives[0].attributes.erase("POSITION");
    expectError(m, "nopos.glb", "/meshes/0/primitives/0: primitive has no POSITION attribute");
  }
  // Truncated, garbage and missing files.
  const std::string good = save(makeModel(), "good.glb", true);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream((dir_ / "cut.glb").string(), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream((dir_ / "junk.gltf").string()) << "{ not json";
  for (const char* name : {"cut.glb", "junk.gltf", "missing.glb"}) {
    Scene s;
    EXPECT_THROW(appendGltf(s, (dir_ / name).string()), SceneError) << name;
    EXPECT_TRUE(s.shapes.empty());  // a failed import leaves the scene untouched
  }
}

TEST(TextureImage, SrgbDecodingMatchesTheStandard) {
  EXPECT_FLOAT_EQ(srgbToLinear(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(srgbToLinear(1.0f), 1.0f);
  EXPECT_NEAR(srgbToLinear(0.04045f), 0.04045f / 12.92f, 1e-7f);  // the linear segment's end
  EXPECT_NEAR(srgbToLinear(0.5f), 0.21404f, 1e-5f);
  const unsigned char grey[2] = {255, 0};
  const Texture t = textureFromPixels("t", 2, 1, 1, 8, grey, 2, true);
  EXPECT_EQ(t.channels, 3);
  EXPECT_EQ(t.pixels, (std::vector<float>{1, 1, 1, 0, 0, 0}));
  EXPECT_THROW(textureFromPixels("t", 2, 1, 1, 8, grey, 1, true), SceneError);  // too little data
}

// Truncations and byte flips of a valid file: either it loads or it is a SceneError,
// never a crash. Deterministic seed so a failure reproduces.
TEST_F(Gltf, TruncatedAndCorruptFilesNeverCrash) {
  for (bool binary : {true, false}) {
    const std::string name = binary ? "fuzz.glb" : "fuzz.gltf";
    const std::string valid_path = save(makeModel(), binary ? "valid.glb" : "valid.gltf", binary);
    std::string valid;
    {
      std::ifstream in(valid_path, std::ios::binary);
      valid.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string path = (dir_ / name).string();
    auto attempt = [&](const std::string& bytes) {
      std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
      Scene s;
      try {
        appendGltf(s, path);
      } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
      }
    };
    for (size_t n = 0; n < valid.size(); n += 1 + n / 8) attempt(valid.substr(0, n));
    std::mt19937 rng(777);
    for (int k = 0; k < 300; ++k) {
      std::string bad = valid;
      bad[rng() % bad.size()] = char(rng() & 0xff);
      attempt(bad);
    }
  }
}

// tinygltf does not write sparse accessors, so add one to the written JSON by hand:
// primitive 1's positions get element 1 replaced by (7, 8, 9).
TEST_F(Gltf, SparseAccessorsSubstituteElements) {
  const std::string path = save(makeModel(), "sparse.gltf", false);
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(path));
  std::string bytes(16, '\0');
  const uint16_t index = 1;
  const float value[3] = {7, 8, 9};
  std::memcpy(&bytes[0], &index, 2);
  std::memcpy(&bytes[4], value, 12);
  const std::string b64 = [&] {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
      uint32_t n = uint8_t(bytes[i]) << 16;
      if (i + 1 < bytes.size()) n |= uint8_t(bytes[i + 1]) << 8;
      if (i + 2 < bytes.size()) n |= uint8_t(bytes[i + 2]);
      out += t[(n >> 18) & 63];
      out += t[(n >> 12) & 63];
      out += i + 1 < bytes.size() ? t[(n >> 6) & 63] : '=';
      out += i + 2 < bytes.size() ? t[n & 63] : '=';
    }
    return out;
  }();
  doc["buffers"].push_back({{"byteLength", 16}, {"uri", "data:application/octet-stream;base64," + b64}});
  const int views = int(doc["bufferViews"].size());
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 2}});
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 4}, {"byteLength", 12}});
  const int acc = doc["meshes"][0]["primitives"][1]["attributes"]["POSITION"].get<int>();
  doc["accessors"][acc]["sparse"] = {{"count", 1},
                                     {"indices", {{"bufferView", views}, {"componentType", 5123}}},
                                     {"values", {{"bufferView", views + 1}}}};
  std::ofstream(path) << doc.dump();
  Scene s;
  appendGltf(s, path);
  const gt::geom::TriangleMesh& tri = s.meshes[s.shapes[1].mesh];
  ASSERT_EQ(tri.positions.size(), 3u);
  EXPECT_EQ(tri.positions[0], V3f(0, 0, 1));
  EXPECT_EQ(tri.positions[1], V3f(7, 8, 9));
  EXPECT_EQ(tri.positions[2], V3f(0, 1, 1));

  doc["accessors"][acc]["sparse"]["count"] = 5;  // more substitutions than elements
  std::ofstream(path) << doc.dump();
  Scene bad;
  EXPECT_THROW(appendGltf(bad, path), SceneError);
}

namespace {

// A PNG of just a signature, an IHDR claiming width x height (RGBA, `bits` per channel)
// and IEND: a header that promises far more than the file holds.
std::string lyingPng(uint32_t width, uint32_t height, uint8_t bits) {
  auto crc32 = [](const std::string& s) {
    uint32_t c = 0xFFFFFFFFu;
    for (unsigned char b : s) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
  };
  auto be32 = [](uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(uint32_t(data.size())) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{char(bits), 6, 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", "") + chunk("IEND", "");
}

}  // namespace

// Issue 14: sizes a file claims are checked before anything is allocated for them, and
// every file tinygltf opens must be a regular file. Each case names the file and the
// element, and none reaches the user as a raw C++ exception (std::bad_alloc).
TEST_F(Gltf, ClaimedSizesAreCheckedBeforeAllocating) {
  const std::string path = save(makeModel(), "claims.gltf", false);
  const nlohmann::json good = nlohmann::json::parse(std::ifstream(path));
  auto expectError = [&](const nlohmann::json& doc, const std::string& part) {
    std::ofstream(path, std::ios::trunc) << doc.dump();
    try {
      Scene s;
      appendGltf(s, path);
      ADD_FAILURE() << part << ": no error";
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(part), std::string::npos) << msg;
      EXPECT_EQ(msg.find("std::"), std::string::npos) << msg;
    }
  };
  // 16-bit RGBA 16384^2: 2^28 texels pass the per-image limit, but w*h*comp in int
  // overflowed in tinygltf's own decoder (the 2^63-byte request); 2 GiB from ~60 bytes.
  std::ofstream((dir_ / "lying16.png").string(), std::ios::binary) << lyingPng(16384, 16384, 16);
  nlohmann::json doc = good;
  doc["images"][0] = {{"uri", "lying16.png"}};
  expectError(doc, "/images/0: image 0: its header claims 16384x16384 texels (2048 MiB decoded) from ");
  // Beyond the per-image limit whatever the file size.
  std::ofstream((dir_ / "huge.png").string(), std::ios::binary) << lyingPng(200000, 200000, 8);
  doc["images"][0] = {{"uri", "huge.png"}};
  expectError(doc, "/images/0: image 0: unsupported image size 200000x200000");
  // A PNG cut short (found by fuzzing: OIIO's in-memory reader leaked on the short read).
  {
    const std::string whole = lyingPng(4, 4, 8);
    std::ofstream((dir_ / "cut.png").string(), std::ios::binary) << whole.substr(0, whole.size() - 6);
  }
  doc["images"][0] = {{"uri", "cut.png"}};
  expectError(doc, "/images/0: image 0: truncated PNG");
  // Not an image at all.
  std::ofstream((dir_ / "text.png").string()) << "hello";
  doc["images"][0] = {{"uri", "text.png"}};
  expectError(doc, "/images/0: image 0: not a PNG or JPEG image");
  // Devices behind symlinks: an image and a buffer pointing at /dev/zero.
  fs::create_symlink("/dev/zero", dir_ / "zero.png");
  doc["images"][0] = {{"uri", "zero.png"}};
  expectError(doc, "zero.png: is not a regular file");
  fs::create_symlink("/dev/zero", dir_ / "zero.bin");
  doc = good;
  doc["buffers"][0]["uri"] = "zero.bin";
  expectError(doc, "zero.bin: is not a regular file");
  // An image read from a bufferView that runs past its buffer: tinygltf passes the bytes
  // on unchecked (found by fuzzing: an ASan read past the end).
  doc = good;
  const int views = int(doc["bufferViews"].size());
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 1000000}});
  doc["images"][0] = {{"bufferView", views}, {"mimeType", "image/png"}};
  expectError(doc, "/bufferViews/" + std::to_string(views) + ": extends past the end of buffer 0");
  // An accessor with no bufferView claiming 2^40 zero elements.
  doc = good;
  const int acc = doc["meshes"][0]["primitives"][1]["attributes"]["POSITION"].get<int>();
  doc["accessors"][acc].erase("bufferView");
  doc["accessors"][acc].erase("byteOffset");
  doc["accessors"][acc]["count"] = 1ull << 40;
  expectError(doc, "/accessors/" + std::to_string(acc) + ": has no bufferView and claims 1099511627776 elements");
  // The same count with a bufferView is refused by the view's bounds, before allocating.
  doc = good;
  doc["accessors"][acc]["count"] = 1ull << 40;
  expectError(doc, "1099511627776 elements do not fit in bufferView");
}

// A file's images share one texture budget: two images whose headers pass one by one
// but not together are refused at the second (checked without the PNGs' real pixels:
// the encoded-size check is what stops each one here, so use a real small PNG for the
// first and check the budget arithmetic through decodeImageBytes directly).
TEST(TextureImage, DecodeRefusesWhatIsLeftOfTheBudget) {
  const std::string png = lyingPng(64, 64, 8);
  try {
    decodeImageBytes("img", reinterpret_cast<const unsigned char*>(png.data()), png.size(), 1000);
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("img: image of 64x64 texels exceeds what is left of the texture budget (1000 texels)"),
              std::string::npos)
        << e.what();
  }
}

// Every material feature of glTF 2.0 that gabortrace reads, on makeModel's quad:
// textures with their samplers and KHR_texture_transform, alpha mode and sidedness,
// COLOR_0, and tangents generated for a normal map when the file has none.
TEST_F(Gltf, MaterialTexturesSamplersAndAlphaAreRead) {
  tinygltf::Model m = makeModel();
  // An RGBA image (alpha kept), a sampler, and textures using them.
  tinygltf::Image rgba;
  rgba.name = "rgba";
  rgba.width = 1;
  rgba.height = 1;
  rgba.component = 4;
  rgba.bits = 8;
  rgba.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  rgba.image = {255, 128, 0, 64};
  rgba.mimeType = "image/png";
  m.images.push_back(rgba);
  tinygltf::Sampler smp;
  smp.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
  smp.wrapT = TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
  smp.magFilter = TINYGLTF_TEXTURE_FILTER_NEAREST;
  m.samplers.push_back(smp);
  tinygltf::Texture t1;
  t1.source = 1;
  t1.sampler = 0;
  m.textures.push_back(t1);  // texture 1
  tinygltf::Material& mat = m.materials[0];
  mat.pbrMetallicRoughness.baseColorFactor = {0.5, 0.25, 1.0, 0.8};
  mat.pbrMetallicRoughness.baseColorTexture.index = 1;
  mat.pbrMetallicRoughness.metallicRoughnessTexture.index = 0;
  mat.emissiveTexture.index = 0;
  tinygltf::Value::Object xf;
  xf["offset"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(0.25), tinygltf::Value(0.5)});
  xf["rotation"] = tinygltf::Value(0.5);
  xf["scale"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(2.0), tinygltf::Value(3.0)});
  mat.emissiveTexture.extensions["KHR_texture_transform"] = tinygltf::Value(xf);
  m.extensionsUsed.push_back("KHR_texture_transform");
  mat.normalTexture.index = 0;
  mat.normalTexture.scale = 0.7;
  mat.occlusionTexture.index = 0;
  mat.alphaMode = "MASK";
  mat.alphaCutoff = 0.3;
  mat.doubleSided = true;
  // COLOR_0 as normalized unsigned bytes (VEC4), and no TANGENT: generated for the map.
  tinygltf::Primitive& p0 = m.meshes[0].primitives[0];
  p0.attributes.erase("TANGENT");
  std::vector<unsigned char>& buf = m.buffers[0].data;
  const size_t at = buf.size();
  append(buf, std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 0});
  p0.attributes["COLOR_0"] = addAccessor(m, addView(m, at, 16), 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                         TINYGLTF_TYPE_VEC4, 4);
  m.accessors.back().normalized = true;

  Scene s;
  std::vector<std::string> warnings;
  appendGltf(s, save(m, "materials.glb", true), M44f(), true, &warnings);
  const Material& got = s.materials.at(s.shapes[0].material);
  EXPECT_FLOAT_EQ(got.alpha, 0.8f);
  EXPECT_EQ(got.alphaMode, AlphaMode::Mask);
  EXPECT_FLOAT_EQ(got.alphaCutoff, 0.3f);
  EXPECT_TRUE(got.doubleSided);
  EXPECT_FALSE(s.materials.at(s.shapes[1].material).doubleSided);  // the default material
  // Base colour: texture 1 with the sampler, 4 channels, sRGB colour and linear alpha.
  ASSERT_TRUE(got.baseColorMap.present());
  EXPECT_EQ(got.baseColorMap.wrapS, TextureWrap::ClampToEdge);
  EXPECT_EQ(got.baseColorMap.wrapT, TextureWrap::MirroredRepeat);
  EXPECT_TRUE(got.baseColorMap.nearest);
  const Texture& bc = s.textures.at(got.baseColorMap.texture);
  ASSERT_EQ(bc.channels, 4);
  EXPECT_NEAR(bc.pixels[1], srgbToLinear(128 / 255.0f), 1e-6f);
  EXPECT_NEAR(bc.pixels[3], 64 / 255.0f, 1e-6f);
  // Image 0 serves as colour (emissive: sRGB) and as data (linear): two textures.
  ASSERT_TRUE(got.metallicRoughnessMap.present() && got.emissiveMap.present() && got.normalMap.present());
  EXPECT_NE(got.metallicRoughnessMap.texture, got.emissiveMap.texture);
  EXPECT_EQ(got.metallicRoughnessMap.texture, got.normalMap.texture);
  EXPECT_NEAR(s.textures.at(got.metallicRoughnessMap.texture).pixels[0], 188 / 255.0f, 1e-6f);
  EXPECT_NEAR(s.textures.at(got.emissiveMap.texture).pixels[0], srgbToLinear(188 / 255.0f), 1e-6f);
  EXPECT_EQ(got.emissiveMap.offset, V2f(0.25f, 0.5f));
  EXPECT_EQ(got.emissiveMap.scale, V2f(2.0f, 3.0f));
  EXPECT_FLOAT_EQ(got.emissiveMap.rotation, 0.5f);
  EXPECT_FALSE(got.emissiveMap.nearest);  // texture 0 has no sampler: repeat, linear
  EXPECT_FLOAT_EQ(got.normalScale, 0.7f);
  // occlusionTexture is ignored, with one warning naming it; no warning for the
  // transform extension, which is read.
  int occlusion = 0;
  for (const auto& w : warnings) {
    occlusion += w.find("occlusionTexture") != std::string::npos;
    EXPECT_EQ(w.find("KHR_texture_transform"), std::string::npos) << w;
  }
  EXPECT_EQ(occlusion, 1);
  // COLOR_0 (normalized bytes) and the generated tangents: unit, orthogonal to the
  // normal, along +u (the quad's uvs run with +x), handedness +1.
  const gt::geom::TriangleMesh& quad = s.meshes.at(s.shapes[0].mesh);
  ASSERT_EQ(quad.colors.size(), quad.positions.size());
  EXPECT_EQ(quad.colors[0], Imath::V4f(1, 0, 0, 1));
  EXPECT_EQ(quad.colors[3], Imath::V4f(1, 1, 1, 0));
  ASSERT_EQ(quad.tangents.size(), quad.positions.size());
  for (size_t i = 0; i < quad.tangents.size(); ++i) {
    const V3f t(quad.tangents[i].x, quad.tangents[i].y, quad.tangents[i].z);
    EXPECT_NEAR((t - V3f(1, 0, 0)).length(), 0.0f, 1e-5f) << i;
    EXPECT_EQ(quad.tangents[i].w, 1.0f);
  }

  // Refused with the JSON pointer: an unknown alpha mode, an alpha outside [0, 1].
  auto expectError = [&](tinygltf::Model bad, const std::string& part) {
    try {
      Scene x;
      appendGltf(x, save(bad, "bad.glb", true));
      ADD_FAILURE() << "no error for " << part;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  tinygltf::Model bad = m;
  bad.materials[0].alphaMode = "CUTOUT";
  expectError(bad, "/materials/0/alphaMode: unknown alphaMode 'CUTOUT'");
  bad = m;
  bad.materials[0].pbrMetallicRoughness.baseColorFactor[3] = 1.5;
  expectError(bad, "/materials/0/pbrMetallicRoughness/baseColorFactor: alpha must be in [0, 1]");
}

// OBJ files with MTL materials placed by a JSON scene or given directly: one shape per
// material with Kd as the base colour and map_Kd as its texture, a JSON `material`
// overriding them, and missing files as warnings.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scene/scene_loader.h"

namespace fs = std::filesystem;
using namespace gt::scene;

namespace {

class MeshMtl : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gt_mesh_mtl_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "mats" / "img");
    // Two unit quads side by side: the left one red, the right one textured (a 2x1 PNG).
    write("quads.obj",
          "mtllib mats/two.mtl\n"
          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
          "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
          "usemtl red\nf 1/1 2/2 3/3 4/4\n"
          "usemtl wood\nf 2/1 5/2 6/3 3/4\n");
    write("mats/two.mtl", "newmtl red\nKd 0.9 0.1 0.1\nNs 20\nnewmtl wood\nKd 1 1 1\nmap_Kd img/wood.png\n");
    const std::string png = (dir_ / "mats" / "img" / "wood.png").string();
    const unsigned char wood[6] = {188, 188, 188, 0, 255, 0};
    auto out = OIIO::ImageOutput::create(png);
    ASSERT_TRUE(out && out->open(png, OIIO::ImageSpec(2, 1, 3, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, wood));
    out->close();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  const Shape* shape(const Scene& s, const std::string& name) {
    for (const Shape& sh : s.shapes)
      if (sh.name == name) return &sh;
    ADD_FAILURE() << "no shape " << name;
    return nullptr;
  }
  static bool mentions(const std::vector<std::string>& w, const std::string& part) {
    return std::any_of(w.begin(), w.end(), [&](const std::string& s) { return s.find(part) != std::string::npos; });
  }
  fs::path dir_;
};

TEST_F(MeshMtl, JsonMeshShapeGetsOneShapePerMaterial) {
  const std::string scene = write("scene.json", R"({"shapes": [{"type": "mesh", "name": "q", "file": "quads.obj"}]})");
  std::vector<std::string> warnings;
  const Scene s = loadScene(scene, &warnings);
  ASSERT_EQ(s.shapes.size(), 2u);
  const Shape* red = shape(s, "q/red");
  const Shape* wood = shape(s, "q/wood");
  ASSERT_TRUE(red && wood);
  const Material& mr = s.materials[red->material];
  EXPECT_FLOAT_EQ(mr.baseColor.x, 0.9f);
  EXPECT_FLOAT_EQ(mr.baseColor.y, 0.1f);
  EXPECT_FALSE(mr.baseColorMap.present());
  const Material& mw = s.materials[wood->material];
  ASSERT_TRUE(mw.baseColorMap.present());
  const Texture& t = s.textures[mw.baseColorMap.texture];
  EXPECT_EQ(t.width, 2);
  EXPECT_EQ(s.meshes[red->mesh].triangleCount(), 2u);
  EXPECT_EQ(s.meshes[wood->mesh].triangleCount(), 2u);
  // The right quad's mesh holds only x >= 1.
  for (const auto& p : s.meshes[wood->mesh].positions) EXPECT_GE(p.x, 1.0f);
  // Ks/Ns ignored, by name, once; the MTL and the image are scene inputs.
  EXPECT_TRUE(mentions(warnings, "ignored MTL statements: Ns")) << (warnings.empty() ? "" : warnings[0]);
  EXPECT_EQ(std::count_if(s.inputFiles.begin(), s.inputFiles.end(),
                          [](const std::string& f) { return f.find("two.mtl") != std::string::npos ||
                                                            f.find("wood.png") != std::string::npos; }),
            2);
}

TEST_F(MeshMtl, JsonMaterialOverridesTheMtl) {
  const std::string scene = write("scene.json", R"({
      "materials": {"blue": {"type": "diffuse", "color": [0, 0, 1]}},
      "shapes": [{"type": "mesh", "name": "q", "file": "quads.obj", "material": "blue"}]})");
  const Scene s = loadScene(scene);
  ASSERT_EQ(s.shapes.size(), 1u);
  EXPECT_EQ(s.shapes[0].name, "q");
  EXPECT_EQ(s.materials[s.shapes[0].material].name, "blue");
  EXPECT_EQ(s.meshes[s.shapes[0].mesh].triangleCount(), 4u);

  // Both kinds of placement in one scene, each instanced: the whole mesh and the split.
  const std::string both = write("both.json", R"({
      "materials": {"blue": {"type": "diffuse", "color": [0, 0, 1]}},
      "shapes": [{"type": "mesh", "name": "a", "file": "quads.obj", "material": "blue"},
                 {"type": "mesh", "name": "b", "file": "quads.obj"},
                 {"type": "mesh", "name": "c", "file": "quads.obj", "material": "blue"},
                 {"type": "mesh", "name": "d", "file": "quads.obj"}]})");
  const Scene t = loadScene(both);
  EXPECT_EQ(t.shapes.size(), 6u);  // a, b/red, b/wood, c, d/red, d/wood
  EXPECT_EQ(t.meshes.size(), 3u);  // whole, red part, wood part
  EXPECT_EQ(shape(t, "a")->mesh, shape(t, "c")->mesh);
  EXPECT_EQ(shape(t, "b/wood")->mesh, shape(t, "d/wood")->mesh);
}

TEST_F(MeshMtl, DirectRenderUsesTheMtlMaterials) {
  const Scene s = loadScene((dir_ / "quads.obj").string());
  const Shape* red = shape(s, "quads.obj/red");
  ASSERT_TRUE(red);
  EXPECT_FLOAT_EQ(s.materials[red->material].baseColor.x, 0.9f);
  EXPECT_TRUE(shape(s, "quads.obj/wood"));
}

TEST_F(MeshMtl, MissingMtlOrTextureWarnsAndUsesTheDefault) {
  fs::remove(dir_ / "mats" / "img" / "wood.png");
  std::vector<std::string> warnings;
  Scene s = loadScene((dir_ / "quads.obj").string(), &warnings);
  EXPECT_TRUE(mentions(warnings, "two.mtl:6: map_Kd")) << (warnings.empty() ? "" : warnings[0]);
  EXPECT_FALSE(s.materials[shape(s, "quads.obj/wood")->material].baseColorMap.present());

  fs::remove(dir_ / "mats" / "two.mtl");
  warnings.clear();
  s = loadScene((dir_ / "quads.obj").string(), &warnings);
  EXPECT_TRUE(mentions(warnings, "quads.obj:1: mtllib: cannot read")) << (warnings.empty() ? "" : warnings[0]);
  ASSERT_EQ(s.shapes.size(), 2u);  // the model and the default ground
  EXPECT_EQ(s.materials[s.shapes[0].material].name, "default");
}

TEST_F(MeshMtl, MalformedKdIsAnErrorNamingTheMtlLine) {
  write("mats/two.mtl", "newmtl red\nKd red\n");
  const std::string scene = write("scene.json", R"({"shapes": [{"type": "mesh", "file": "quads.obj"}]})");
  try {
    loadScene(scene);
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("two.mtl:2: Kd"), std::string::npos) << e.what();
  }
}

}  // namespace

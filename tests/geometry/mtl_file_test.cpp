// MTL materials of OBJ files: parsing (Kd, map_Kd paths and options, d / Tr, ignored
// statements) and which triangles get which material after triangulation.
#include "geometry/mtl_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_split.h"

namespace fs = std::filesystem;
using namespace gt::geom;

namespace {

class MtlFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gt_mtl_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "sub");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  size_t countContaining(const std::vector<std::string>& w, const std::string& part) {
    size_t n = 0;
    for (const auto& s : w) n += s.find(part) != std::string::npos;
    return n;
  }
  fs::path dir_;
};

TEST_F(MtlFile, ParsesKdMapKdAndDissolve) {
  const std::string path = write("sub/a.mtl",
                                 "# comment\n"
                                 "newmtl red\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 10\nillum 2\n"
                                 "newmtl tex\nKd 0.5\nmap_Kd -s 2 2 -o 0.1 -bm 1 img dir/my tex.png\nd 0.25\nTr 0.9\n"
                                 "newmtl glass\nTr 0.75\nmap_Bump n.png\nKs 1 1 1\n");
  std::vector<std::string> warnings;
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto mats = parseMtl(path, text, &warnings);
  ASSERT_EQ(mats.size(), 3u);
  EXPECT_EQ(mats[0].name, "red");
  EXPECT_EQ(mats[0].kd, Imath::V3f(1, 0, 0));
  EXPECT_TRUE(mats[0].mapKd.empty());
  EXPECT_EQ(mats[1].kd, Imath::V3f(0.5f));  // one value = grey
  // Relative to the MTL file's folder, spaces kept, options skipped.
  EXPECT_EQ(mats[1].mapKd, (fs::absolute(dir_) / "sub" / "img dir" / "my tex.png").lexically_normal().string());
  EXPECT_NE(mats[1].source.find("a.mtl:9"), std::string::npos) << mats[1].source;
  EXPECT_FLOAT_EQ(mats[1].dissolve, 0.25f);  // d wins over Tr
  EXPECT_FLOAT_EQ(mats[2].dissolve, 0.25f);  // Tr = 1 - d
  // One warning for all ignored statements, naming each once; one for the options.
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(countContaining(warnings, "ignored MTL statements: Ks, Ns, illum, map_Bump"), 1u) << warnings[0];
  EXPECT_EQ(countContaining(warnings, "ignored map_Kd options: -bm, -o, -s"), 1u) << warnings[1];
}

TEST_F(MtlFile, MalformedKdNamesFileAndLine) {
  try {
    parseMtl("x.mtl", "newmtl a\n\nKd 1 zero 0\n", nullptr);
    ADD_FAILURE() << "no error";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("x.mtl:3: Kd"), std::string::npos) << e.what();
  }
}

// Faces before usemtl get none (-1); polygons keep their material through triangulation;
// a degenerate face (OpenMesh drops it) does not shift the faces after it.
TEST_F(MtlFile, FacesGetTheirUsemtlThroughTriangulation) {
  write("sub/my mats.mtl", "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n");
  const std::string obj = write("sub/m.obj",
                                "mtllib my mats.mtl\n"
                                "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                                "f 1 2 3\n"          // no material yet
                                "usemtl green\nf 2 5 6 3\n"  // quad: two triangles
                                "f 1 1 2\n"          // degenerate: dropped
                                "usemtl red\nf -6 -4 -3\n");
  std::vector<std::string> warnings;
  const MeshFile f = loadMeshFile(obj, {}, &warnings);
  ASSERT_EQ(f.materials.size(), 2u);
  EXPECT_EQ(f.materials[1].kd, Imath::V3f(0, 1, 0));
  ASSERT_EQ(f.mesh.triangleCount(), 4u);
  ASSERT_EQ(f.triangleMaterial.size(), 4u);
  // Triangulation appends the quad's second triangle at the end, so triangles are
  // checked by where they are: the quad (x > 1) green, the first face (below the left
  // square's diagonal) none, the last one (above it) red.
  for (size_t t = 0; t < 4; ++t) {
    Imath::V3f c(0.0f);
    for (int k = 0; k < 3; ++k) c += f.mesh.positions[f.mesh.indices[3 * t + k]] / 3.0f;
    EXPECT_EQ(f.triangleMaterial[t], c.x > 1.0f ? 1 : c.y < c.x ? -1 : 0) << "triangle " << t;
  }
  ASSERT_EQ(f.materialFiles.size(), 1u);
  // The split: one mesh per group, vertices compacted.
  const auto parts = splitByTriangleGroup(f.mesh, f.triangleMaterial);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].first, -1);
  EXPECT_EQ(parts[1].second.triangleCount(), 1u);
  EXPECT_EQ(parts[2].second.triangleCount(), 2u);
  EXPECT_LE(parts[2].second.positions.size(), 4u);
  // loadMesh is unchanged: the whole mesh.
  EXPECT_EQ(loadMesh(obj).triangleCount(), 4u);
}

TEST_F(MtlFile, MissingMtlAndUnknownUsemtlWarnWithObjLine) {
  write("sub/b.mtl", "newmtl b\nKd 0 0 1\n");
  const std::string obj = write("m.obj",
                                "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                "mtllib nowhere.mtl sub/b.mtl\n"
                                "usemtl zzz\nf 1 2 3\nusemtl b\nf 3 2 1\n");
  std::vector<std::string> warnings;
  const MeshFile f = loadMeshFile(obj, {}, &warnings);
  EXPECT_EQ(countContaining(warnings, "m.obj:4: mtllib: cannot read"), 1u);
  EXPECT_EQ(countContaining(warnings, "nowhere.mtl"), 1u);
  EXPECT_EQ(countContaining(warnings, "m.obj:5: usemtl 'zzz'"), 1u);
  EXPECT_EQ(f.triangleMaterial, (std::vector<int>{-1, 0}));
}

}  // namespace

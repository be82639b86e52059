// A PLY with vertices and no faces, given where a mesh file is expected (a file handed
// to `gabortrace render`, a scene's "mesh" shape), is drawn as the point cloud it is.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "geometry/point_cloud_ply.h"
#include "scene/scene_loader.h"

namespace fs = std::filesystem;
using namespace gt::scene;

namespace {

class MeshFilePoints : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gt_meshpoints_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // An ASCII PLY of n points of the unit sphere (Fibonacci lattice), no normals, and the
  // `extra` header lines (other elements) after the vertex element.
  std::string spherePly(const std::string& name, size_t n, const std::string& extra = "", const std::string& eol = "\n") const {
    std::string s = "ply" + eol + "format ascii 1.0" + eol + "comment points only" + eol + "element vertex " +
                    std::to_string(n) + eol + "property float x" + eol + "property float y" + eol + "property float z" + eol +
                    extra + "end_header" + eol;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (size_t i = 0; i < n; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
      s += std::to_string(r * std::cos(golden * i)) + " " + std::to_string(r * std::sin(golden * i)) + " " + std::to_string(z) + eol;
    }
    return write(name, s);
  }
  fs::path dir_;
};

int countContaining(const std::vector<std::string>& v, const std::string& what) {
  int n = 0;
  for (const auto& s : v) n += s.find(what) != std::string::npos;
  return n;
}

}  // namespace

TEST_F(MeshFilePoints, OnlyFacelessPlyFilesArePointClouds) {
  EXPECT_TRUE(gt::geom::plyIsPointCloud(spherePly("a.ply", 10)));
  EXPECT_TRUE(gt::geom::plyIsPointCloud(spherePly("b.PLY", 10, "", "\r\n")));  // CRLF, any case
  EXPECT_TRUE(gt::geom::plyIsPointCloud(spherePly("c.ply", 10, "element face 0\nproperty list uchar int vertex_indices\n")));
  EXPECT_FALSE(gt::geom::plyIsPointCloud(spherePly("d.ply", 10, "element face 1\nproperty list uchar int vertex_indices\n")));
  EXPECT_FALSE(gt::geom::plyIsPointCloud(spherePly("e.ply", 10, "element tristrips 1\nproperty list int int vertex_indices\n")));
  EXPECT_FALSE(gt::geom::plyIsPointCloud(spherePly("f.ply", 0)));  // nothing at all: the mesh loader says so
  EXPECT_FALSE(gt::geom::plyIsPointCloud(write("g.ply", "not a ply\n")));
  EXPECT_FALSE(gt::geom::plyIsPointCloud(fs::copy_file(dir_ / "a.ply", dir_ / "a.obj") ? (dir_ / "a.obj").string() : ""));
  EXPECT_FALSE(gt::geom::plyIsPointCloud((dir_ / "missing.ply").string()));
}

TEST_F(MeshFilePoints, FacelessPlyGivenAsASceneBecomesAPointCloud) {
  const std::string path = spherePly("cloud.ply", 1500);
  std::vector<std::string> warnings;
  const Scene s = loadScene(path, &warnings);
  ASSERT_EQ(s.pointClouds.size(), 1u);
  ASSERT_GE(s.shapes.size(), 1u);  // the cloud, then the default ground
  EXPECT_EQ(s.shapes[0].kind, ShapeKind::Points);
  EXPECT_EQ(s.shapes[0].points, 0);
  EXPECT_EQ(s.pointClouds[0].size(), 1500u);
  EXPECT_EQ(s.pointClouds[0].normals.size(), 1500u);
  EXPECT_EQ(s.pointClouds[0].radii.size(), 1500u);
  EXPECT_TRUE(s.pointClouds[0].normalsEstimated);
  EXPECT_EQ(countContaining(warnings, "has vertices and no faces, so it is rendered as a point cloud"), 1);
  EXPECT_EQ(countContaining(warnings, "normals estimated from the points"), 1);
  // The camera is fitted to the cloud: it looks at the sphere's centre.
  const Imath::Box3f b = sceneBounds(s);
  EXPECT_NEAR(b.center().x, 0.0f, 0.05f);
  EXPECT_GT(b.size().x, 1.0f);
}

TEST_F(MeshFilePoints, FacelessPlyAsAMeshShapeBecomesAPointCloud) {
  spherePly("cloud.ply", 500);
  const std::string scene = write("scene.json", R"({"shapes": [
      {"type": "mesh", "file": "cloud.ply"},
      {"type": "mesh", "file": "cloud.ply", "transform": [{"translate": [3, 0, 0]}]}]})");
  std::vector<std::string> warnings;
  const Scene s = loadScene(scene, &warnings);
  ASSERT_EQ(s.shapes.size(), 2u);
  EXPECT_EQ(s.pointClouds.size(), 1u);  // one cloud, instanced twice
  for (const Shape& shape : s.shapes) {
    EXPECT_EQ(shape.kind, ShapeKind::Points);
    EXPECT_EQ(shape.points, 0);
  }
  EXPECT_EQ(countContaining(warnings, "/shapes/0/file: "), 1);
  EXPECT_EQ(countContaining(warnings, "rendered as a point cloud"), 1);
}

TEST_F(MeshFilePoints, BadFacelessPlyIsACleanError) {
  const std::string path = spherePly("two.ply", 2);  // too few points for normals
  try {
    loadScene(path);
    FAIL() << "two points loaded";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
}

// End-to-end `gabortrace render` of files that are not plain triangle meshes: a PLY of
// vertices only, a glTF points primitive (both drawn as point clouds) and a
// Draco-compressed glTF (against its uncompressed original).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "../imageio/test_dir.h"
#include "run_gabortrace.h"
#include "imageio/image.h"
#include "test_env.h"

namespace {


using Result = gt::test::RunResult;

Result render(const gt::test::ScratchDir& dir, const std::string& args) {
  return gt::test::runGabortrace(dir, "render " + args + " --quiet");
}

// n points of the unit sphere (Fibonacci lattice).
std::vector<float> spherePoints(size_t n) {
  std::vector<float> p;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
    p.insert(p.end(), {float(r * std::cos(golden * i)), float(r * std::sin(golden * i)), float(z)});
  }
  return p;
}

// The camera is fitted to the cloud, so the image centre looks at the sphere's centre:
// a window there around a quarter of the sphere's image must all be cloud (albedo =
// the material's colour, beauty lit), with no holes between the discs.
void expectCloudAtTheCentre(const gt::io::Image& img, float albedo) {
  const gt::io::Image a = gt::io::withChannels(img, {"albedo.R", "albedo.G", "albedo.B"});
  const gt::io::Image rgb = gt::io::withChannels(img, {"R", "G", "B"});
  const int cx = img.width / 2, cy = img.height / 2, half = img.height / 12;
  int cloud = 0, lit = 0, total = 0;
  for (int y = cy - half; y <= cy + half; ++y)
    for (int x = cx - half; x <= cx + half; ++x) {
      ++total;
      cloud += std::abs(a.at(x, y, 0) - albedo) < 0.02f;
      lit += rgb.at(x, y, 0) + rgb.at(x, y, 1) + rgb.at(x, y, 2) > 0.01f;
    }
  EXPECT_EQ(cloud, total) << "pixels of the centre window not on the cloud";
  EXPECT_EQ(lit, total) << "black pixels in the centre window";
}

}  // namespace

TEST(PointFilesRender, FacelessPlyRendersAsAPointCloud) {
  gt::test::ScratchDir dir;
  const std::vector<float> p = spherePoints(4000);
  std::ofstream ply(dir.file("cloud.ply"));
  ply << "ply\nformat ascii 1.0\nelement vertex " << p.size() / 3 << "\nproperty float x\nproperty float y\n"
      << "property float z\nend_header\n";
  for (size_t i = 0; i < p.size(); i += 3) ply << p[i] << " " << p[i + 1] << " " << p[i + 2] << "\n";
  ply.close();
  const Result r = render(dir, "'" + dir.file("cloud.ply") + "' -o '" + dir.file("cloud.exr") + "' --res 96x72 --spp 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("has vertices and no faces, so it is rendered as a point cloud"), std::string::npos) << r.err;
  expectCloudAtTheCentre(gt::io::readImage(dir.file("cloud.exr")), 0.7f);  // the default material's grey
}

TEST(PointFilesRender, GltfPointsPrimitiveRendersAsAPointCloud) {
  gt::test::ScratchDir dir;
  const std::vector<float> p = spherePoints(4000);
  tinygltf::Model m;
  m.asset.version = "2.0";
  tinygltf::Buffer b;
  b.data.resize(p.size() * 4);
  std::memcpy(b.data.data(), p.data(), b.data.size());
  m.buffers.push_back(b);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteLength = b.data.size();
  m.bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = p.size() / 3;
  a.minValues = {-1, -1, -1};
  a.maxValues = {1, 1, 1};
  m.accessors.push_back(a);
  tinygltf::Material mat;
  mat.pbrMetallicRoughness.baseColorFactor = {0.6, 0.6, 0.6, 1};
  mat.pbrMetallicRoughness.metallicFactor = 0;
  m.materials.push_back(mat);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_POINTS;
  prim.attributes["POSITION"] = 0;
  prim.material = 0;
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  m.scenes.push_back(scene);
  tinygltf::TinyGLTF writer;
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&m, dir.file("dots.glb"), true, true, true, true));
  const Result r = render(dir, "'" + dir.file("dots.glb") + "' -o '" + dir.file("dots.exr") + "' --res 96x72 --spp 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("points primitive (mode 0) rendered as a point cloud"), std::string::npos) << r.err;
  expectCloudAtTheCentre(gt::io::readImage(dir.file("dots.exr")), 0.6f);
}

TEST(PointFilesRender, DracoGlobeRendersLikeItsOriginal) {
  // The same camera and lights over the plain and the Draco file: the images differ only
  // where 11-bit quantisation moves a silhouette or a texel boundary by a fraction of a
  // pixel.
  gt::test::ScratchDir dir;
  const std::string src = testEnv("GABORTRACE_SOURCE_DIR");
  gt::io::Image images[2];
  const std::string files[2] = {src + "/scenes/meshes/checker_globe.gltf", src + "/tests/scene/data/checker_globe_draco.glb"};
  for (int k = 0; k < 2; ++k) {
    std::ofstream(dir.file("scene.json"))
        << R"({"camera": {"look_at": {"from": [0, 3.2, 8.5], "to": [0, 0.9, 0]}, "fov": 30},
               "environment": {"color": [0.45, 0.5, 0.62]},
               "lights": [{"type": "directional", "direction": [-0.3, -1, -0.5], "irradiance": [2.5, 2.4, 2.2]}],
               "shapes": [{"type": "gltf", "file": ")"
        << files[k] << R"(", "camera": false}]})";
    const Result r = render(dir, "'" + dir.file("scene.json") + "' -o '" + dir.file("globe.exr") + "' --res 96x64 --spp 4");
    ASSERT_EQ(r.code, 0) << r.err;
    images[k] = gt::io::withChannels(gt::io::readImage(dir.file("globe.exr")), {"albedo.R", "albedo.G", "albedo.B"});
  }
  int object = 0, differ = 0;
  for (int y = 0; y < images[0].height; ++y)
    for (int x = 0; x < images[0].width; ++x) {
      object += images[0].at(x, y, 0) > 0.0f;
      float d = 0.0f;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(images[0].at(x, y, c) - images[1].at(x, y, c)));
      differ += d > 0.05f;
    }
  EXPECT_GT(object, images[0].width * images[0].height / 10) << "the globe is in view";
  // Silhouette and checker-edge pixels only: a few percent of the object's pixels.
  EXPECT_LT(differ, object / 20) << differ << " of " << object << " object pixels differ";
}

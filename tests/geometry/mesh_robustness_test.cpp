// Every prefix of a valid mesh file is a "truncated file": the loader must either
// read it or throw MeshError, never crash or hang; and flipping bytes must not crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "geometry/mesh_loader.h"

namespace fs = std::filesystem;
using gt::geom::loadMesh;
using gt::geom::MeshError;

namespace {

// Loads `content` as `name`; returns true when it loaded, false on MeshError. Any
// other exception (or a crash) fails the test.
bool tryLoad(const fs::path& dir, const std::string& name, const std::string& content) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << content;
  try {
    const gt::geom::TriangleMesh m = loadMesh(p.string());
    EXPECT_GT(m.triangleCount(), 0u);
    return true;
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    return false;
  }
}

void checkPrefixesAndFlips(const std::string& name, const std::string& valid) {
  const fs::path dir = fs::temp_directory_path() / ("gt_mesh_robust_" + name);
  fs::create_directories(dir);
  ASSERT_TRUE(tryLoad(dir, name, valid));
  size_t failures = 0;
  for (size_t n = 0; n < valid.size(); ++n) failures += !tryLoad(dir, name, valid.substr(0, n));
  EXPECT_GT(failures, 0u);  // at least the empty file is refused
  // Random single-byte corruption, deterministic seed so a failure reproduces.
  std::mt19937 rng(12345);
  for (int k = 0; k < 200; ++k) {
    std::string bad = valid;
    bad[rng() % bad.size()] = char(rng() & 0xff);
    tryLoad(dir, name, bad);
  }
  fs::remove_all(dir);
}

}  // namespace

TEST(MeshRobustness, TruncatedAndCorruptObj) {
  checkPrefixesAndFlips("m.obj",
                        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "vn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
}

TEST(MeshRobustness, TruncatedAndCorruptOff) {
  checkPrefixesAndFlips("m.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
}

TEST(MeshRobustness, TruncatedAndCorruptPly) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  ply.append(reinterpret_cast<const char*>(v), sizeof v);
  const int32_t f[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& t : f) {
    ply.push_back(char(3));
    ply.append(reinterpret_cast<const char*>(t), sizeof t);
  }
  checkPrefixesAndFlips("m.ply", ply);
  checkPrefixesAndFlips("a.ply",
                        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
}

TEST(MeshRobustness, TruncatedAndCorruptStl) {
  std::string bin(80, ' ');
  const uint32_t n = 2;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  const float facets[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const auto& fct : facets) {
    bin.append(reinterpret_cast<const char*>(fct), sizeof fct);
    bin.append(2, '\0');
  }
  checkPrefixesAndFlips("m.stl", bin);
  checkPrefixesAndFlips("a.stl",
                        "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                        "endloop\nendfacet\nendsolid s\n");
}

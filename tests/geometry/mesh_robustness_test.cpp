// Every prefix of a valid mesh file is a "truncated file": the loader must either
// read it or throw MeshError, never crash or hang; and flipping bytes must not crash.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <future>
#include <random>
#include <string>
#include <thread>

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

// The exporter variants the normalisation rewrites (mesh_normalise.h, the PLY canonical
// copy): their prefixes and corruptions must load or fail cleanly too.
TEST(MeshRobustness, TruncatedAndCorruptVariants) {
  std::string utf16 = "\xFF\xFE";
  for (char c : std::string("# x\nv 0 0 \\\n0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 \\\n 3\n"))
    utf16 += std::string(1, c) + '\0';
  checkPrefixesAndFlips("u.obj", utf16);
  checkPrefixesAndFlips("w.off", "# c\nNOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1 # x\n1 1 0 0 0 1\n0 1 0 0 0 1\n3 0 1\n2 9 9 9\n3 0 2 3\n");
  checkPrefixesAndFlips("s.ply",
                        "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\n"
                        "property float z\r\nproperty list uchar float w\r\nelement tristrips 1\r\n"
                        "property list int int vertex_indices\r\nend_header\r\n"
                        "0 0 0 0\r\n1 0 0 1 5\r\n0 1 0 0\r\n1 1 0 0 7\r\n6 0 1 2 3 -1 2\r\n");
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

namespace {

// A valid one-triangle PLY's header lines and body, in either format.
struct PlyParts {
  std::string header, body;
};
PlyParts triangle(bool binary) {
  PlyParts p;
  p.header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\n";
  if (!binary) {
    p.body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    return p;
  }
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  p.body.append(reinterpret_cast<const char*>(v), sizeof v);
  const int32_t f[3] = {0, 1, 2};
  p.body.push_back(char(3));
  p.body.append(reinterpret_cast<const char*>(f), sizeof f);
  return p;
}

std::string ply(bool binary, const std::string& headerLines, const std::string& body) {
  return std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") + " 1.0\n" + headerLines +
         "end_header\n" + body;
}

// Loads `content` as dir/name on a detached thread and returns the MeshError message;
// fails the test if it loads, throws anything else, or has not finished after a
// watchdog time. The watchdog catches hangs (the bug these tests guard against was a
// loop of billions of empty iterations); it is far above the milliseconds such files
// take, so it is no speed assertion. A hung thread cannot be stopped: it is left
// detached, owning copies of its inputs, and dies with the process.
std::string loadError(const fs::path& dir, const std::string& name, const std::string& content) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << content;
  std::packaged_task<std::string(std::string)> task([](std::string path) -> std::string {
    try {
      loadMesh(path);
      return "<loaded>";
    } catch (const MeshError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("<unexpected exception> ") + e.what();
    }
  });
  std::future<std::string> result = task.get_future();
  std::thread(std::move(task), p.string()).detach();
  if (result.wait_for(std::chrono::seconds(30)) != std::future_status::ready) {
    ADD_FAILURE() << name << ": loader still running after 30 s (hang)";
    return "";
  }
  const std::string msg = result.get();
  EXPECT_NE(msg.find(p.string()), std::string::npos) << name << ": " << msg;
  return msg;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / name) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

// An element without properties occupies no bytes, so its count cannot be bounded by
// the file size; it used to make the pre-scan loop billions of times. Refused, naming
// the element and its header line, in both formats, alone or after real geometry.
TEST(MeshRobustness, PlyElementWithoutPropertiesIsRefused) {
  TempDir dir("gt_mesh_robust_noprops");
  for (const bool binary : {false, true})
    for (const bool withGeometry : {false, true})
      for (const char* count : {"4000000000", "9223372036854775807", "5"}) {
        const PlyParts t = triangle(binary);
        const std::string header = (withGeometry ? t.header : "") + "element junk " + count + "\n";
        const std::string name = std::string(binary ? "b" : "a") + (withGeometry ? "g" : "") + "_" + count + ".ply";
        const std::string msg = loadError(dir.path, name, ply(binary, header, withGeometry ? t.body : ""));
        EXPECT_NE(msg.find("'junk'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("no properties"), std::string::npos) << msg;
        // The element line: after "ply" and "format", plus the 6 triangle header lines.
        const std::string line = ":" + std::to_string(withGeometry ? 9 : 3) + ":";
        EXPECT_NE(msg.find(name + line), std::string::npos) << msg;
      }
}

// ...but an empty one (count 0) carries nothing and the file still loads, so the check
// does not refuse headers that merely declare an unused element.
TEST(MeshRobustness, PlyEmptyElementWithoutPropertiesLoads) {
  TempDir dir("gt_mesh_robust_emptyelem");
  for (const bool binary : {false, true}) {
    const PlyParts t = triangle(binary);
    const fs::path p = dir.path / (binary ? "b.ply" : "a.ply");
    std::ofstream(p, std::ios::binary) << ply(binary, t.header + "element junk 0\n", t.body);
    EXPECT_EQ(loadMesh(p.string()).triangleCount(), 1u) << p;
  }
}

// Counts larger than the file could hold fail before any loop over them, whichever
// element declares them, including counts whose byte size overflows 64 bits.
TEST(MeshRobustness, PlyCountsBeyondFileSizeFailFast) {
  TempDir dir("gt_mesh_robust_counts");
  for (const bool binary : {false, true}) {
    const PlyParts t = triangle(binary);
    const std::string b = binary ? "b" : "a";
    // Huge vertex count with real properties.
    std::string header = t.header;
    header.replace(header.find("vertex 3"), 8, "vertex 4000000000");
    // "bytes of data": refused by the header check, not by running out of data in a loop.
    std::string msg = loadError(dir.path, b + "_vertices.ply", ply(binary, header, t.body));
    EXPECT_NE(msg.find("4000000000 'vertex' item(s)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bytes of data"), std::string::npos) << msg;
    // A trailing element with properties and a count near 2^63.
    msg = loadError(dir.path, b + "_trailing.ply",
                    ply(binary, t.header + "element junk 9223372036854775807\nproperty double w\n", t.body));
    EXPECT_NE(msg.find("'junk' item(s)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bytes of data"), std::string::npos) << msg;
    // A junk element that alone fits the body (binary 49 bytes: 20 x 1; ASCII 24 chars:
    // 10 x "0 ") but not after the triangle's 41 bytes (binary) / 20 chars (ASCII).
    const std::string junk = std::string("element junk ") + (binary ? "20" : "10") + "\nproperty uchar w\n";
    msg = loadError(dir.path, b + "_sum.ply", ply(binary, t.header + junk, t.body));
    EXPECT_NE(msg.find("'junk' item(s)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bytes of data"), std::string::npos) << msg;
    // A list count of 200 with only 12 bytes (binary) / 3 tokens (ASCII) left.
    std::string body = t.body;
    body[binary ? 36 : body.rfind('3')] = binary ? char(200) : '9';
    msg = loadError(dir.path, b + "_list.ply", ply(binary, t.header, body));
    EXPECT_NE(msg.find("face 0"), std::string::npos) << msg;
  }
}

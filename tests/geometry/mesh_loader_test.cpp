#include "geometry/mesh_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/mesh_validate.h"

namespace fs = std::filesystem;
using gt::geom::loadMesh;
using gt::geom::MeshError;
using gt::geom::MeshLoadOptions;
using gt::geom::TriangleMesh;
using Imath::V3f;

namespace {

class MeshLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gt_mesh_loader_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& content) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }

  // Expects loadMesh to throw a MeshError whose message contains the file name and `part`.
  void expectError(const std::string& path, const std::string& part) {
    try {
      loadMesh(path);
      ADD_FAILURE() << path << ": no error, expected one containing '" << part << "'";
    } catch (const MeshError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(fs::path(path).filename().string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nexpected: " << part;
    }
  }

  fs::path dir_;
};

// A unit square in z = 0 as one polygon with uvs: the loader triangulates it.
const char* kQuadObj =
    "# unit square\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "f 1/1 2/2 3/3 4/4\n";

double area(const TriangleMesh& m) {
  double a = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const V3f& p0 = m.positions[m.indices[3 * t]];
    a += 0.5 * (m.positions[m.indices[3 * t + 1]] - p0).cross(m.positions[m.indices[3 * t + 2]] - p0).length();
  }
  return a;
}

// Positions and uvs must agree corner by corner: the files store uv = xy (OpenGL
// style, v up), the loader flips v to the renderer's top-left origin.
void expectUvEqualsXy(const TriangleMesh& m) {
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_FLOAT_EQ(m.uvs[i].x, m.positions[i].x);
    EXPECT_FLOAT_EQ(m.uvs[i].y, 1.0f - m.positions[i].y);
  }
}

}  // namespace

TEST_F(MeshLoader, ObjPolygonIsTriangulatedWithUvsAndComputedNormals) {
  std::vector<std::string> warnings;
  const TriangleMesh m = loadMesh(write("quad.obj", kQuadObj), {}, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_NEAR(area(m), 1.0, 1e-6);
  expectUvEqualsXy(m);
  ASSERT_EQ(m.normals.size(), 4u);  // computed: the plane's normal, no split along the diagonal
  for (const V3f& n : m.normals) EXPECT_NEAR((n - V3f(0, 0, 1)).length(), 0.0f, 1e-6f);
}

TEST_F(MeshLoader, ObjKeepsItsOwnNormals) {
  // Deliberately not the face normal, so a recomputation would show.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0.6 0.8\nvn 0 0.6 0.8\nvn 0 0.6 0.8\nf 1//1 2//2 3//3\n";
  const TriangleMesh m = loadMesh(write("n.obj", obj));
  ASSERT_EQ(m.normals.size(), 3u);
  for (const V3f& n : m.normals) EXPECT_NEAR((n - V3f(0, 0.6f, 0.8f)).length(), 0.0f, 1e-6f);
  const TriangleMesh flat = loadMesh(write("n2.obj", obj), MeshLoadOptions{true});
  EXPECT_TRUE(flat.normals.empty());
}

TEST_F(MeshLoader, SmoothNormalsAverageAdjacentFacesWithinTheCreaseAngle) {
  // Two triangles folded 90 degrees along the x axis. Past the default crease angle
  // (30 degrees) the edge stays sharp: the shared vertices are split, every corner
  // keeps its face's normal.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\n";
  const TriangleMesh sharp = loadMesh(write("fold.obj", obj));
  ASSERT_EQ(sharp.positions.size(), 6u);
  for (size_t c = 0; c < 6; ++c)
    EXPECT_EQ(sharp.normals[sharp.indices[c]], c < 3 ? V3f(0, 0, 1) : V3f(0, 1, 0)) << "corner " << c;
  // With crease_angle 180 the shared edge's vertices get the normalised sum of the two
  // face normals (equal corner angles, so equal weights), the others their face's.
  MeshLoadOptions smooth;
  smooth.creaseAngle = 180.0f;
  const TriangleMesh m = loadMesh(write("fold.obj", obj), smooth);
  ASSERT_EQ(m.positions.size(), 4u);
  const float s = std::sqrt(0.5f);
  for (size_t i = 0; i < 4; ++i) {
    const V3f& p = m.positions[i];
    V3f expected = p.y > 0 ? V3f(0, 0, 1) : p.z > 0 ? V3f(0, 1, 0) : V3f(0, s, s);
    EXPECT_NEAR((m.normals[i] - expected).length(), 0.0f, 1e-5f) << "vertex at " << p;
  }
}

TEST_F(MeshLoader, ObjUvSeamsSplitVertices) {
  // Two triangles share the edge (1,0)-(0,1) in position but not in uv: the shared
  // vertices must be duplicated so each corner keeps its uv.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\nvt 0.25 0.75\nvt 1 1\n"
      "f 1/1 2/2 3/3\nf 2/4 4/6 3/5\n";
  const TriangleMesh m = loadMesh(write("seam.obj", obj));
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_EQ(m.positions.size(), 6u);
  ASSERT_EQ(m.uvs.size(), 6u);
  const uint32_t* second = &m.indices[3];
  EXPECT_EQ(m.uvs[second[0]], Imath::V2f(0.5f, 0.5f));
  EXPECT_EQ(m.uvs[second[1]], Imath::V2f(1.0f, 0.0f));  // vt 1 1, flipped
  EXPECT_EQ(m.positions[second[0]], V3f(1, 0, 0));
}

TEST_F(MeshLoader, PlyAsciiWithNormalsAndUvs) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property float u\nproperty float v\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 1 0 0\n1 0 0 0 0 1 1 0\n1 1 0 0 0 1 1 1\n0 1 0 0 0 1 0 1\n4 0 1 2 3\n";
  const TriangleMesh m = loadMesh(write("quad.ply", ply));
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_NEAR(area(m), 1.0, 1e-6);
  expectUvEqualsXy(m);
  ASSERT_EQ(m.normals.size(), 4u);
}

TEST_F(MeshLoader, PlyBinaryLittleEndian) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 2, 0, 0, 0, 2, 0};
  ply.append(reinterpret_cast<const char*>(v), sizeof v);
  const uint8_t k = 3;
  const int32_t idx[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(&k), 1);
  ply.append(reinterpret_cast<const char*>(idx), sizeof idx);
  const TriangleMesh m = loadMesh(write("tri.ply", ply));
  EXPECT_EQ(m.triangleCount(), 1u);
  EXPECT_NEAR(area(m), 2.0, 1e-6);
}

TEST_F(MeshLoader, OffTetrahedron) {
  const std::string off =
      "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const TriangleMesh m = loadMesh(write("tet.off", off));
  EXPECT_EQ(m.positions.size(), 12u);  // edges sharper than 30 degrees: corners split
  EXPECT_EQ(m.triangleCount(), 4u);
  EXPECT_NEAR(area(m), 1.5 + 0.5 * std::sqrt(3.0), 1e-5);
  // Outward winding: each computed normal points away from the centroid.
  for (size_t i = 0; i < m.positions.size(); ++i)
    EXPECT_LT(m.normals[i].dot(V3f(0.25f) - m.positions[i]), 0.0f);
}

TEST_F(MeshLoader, StlAsciiAndBinaryWeldVertices) {
  const std::string ascii =
      "solid sq\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "endsolid sq\n";
  const TriangleMesh a = loadMesh(write("sq.stl", ascii));
  EXPECT_EQ(a.triangleCount(), 2u);
  EXPECT_EQ(a.positions.size(), 4u);  // OpenMesh welds the shared corners
  EXPECT_NEAR(area(a), 1.0, 1e-6);
  ASSERT_EQ(a.normals.size(), 4u);

  std::string bin(80, ' ');
  const uint32_t n = 2;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  const float facets[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const auto& f : facets) {
    bin.append(reinterpret_cast<const char*>(f), sizeof f);
    bin.append(2, '\0');
  }
  const TriangleMesh b = loadMesh(write("sqb.stl", bin));
  EXPECT_EQ(b.triangleCount(), 2u);
  EXPECT_EQ(b.positions.size(), 4u);
  EXPECT_NEAR(area(b), 1.0, 1e-6);

  bin.resize(bin.size() - 10);
  expectError(write("cut.stl", bin), "truncated");
}

TEST_F(MeshLoader, DegenerateTrianglesAreDroppedWithAWarning) {
  // Face 2 repeats a vertex, face 3 is collinear (zero area).
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\nf 1 2 4\n";
  std::vector<std::string> warnings;
  const TriangleMesh m = loadMesh(write("degen.obj", obj), {}, &warnings);
  EXPECT_EQ(m.triangleCount(), 1u);
  ASSERT_FALSE(warnings.empty());
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_NE(all.find("repeat a vertex"), std::string::npos) << all;
  EXPECT_NE(all.find("degenerate"), std::string::npos) << all;
}

TEST_F(MeshLoader, MalformedInputsNameFileAndElement) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expectError(write("badidx.obj", tri + "f 1 2 7\n"), "face 1 references vertex 7 but only 3");
  expectError(write("zero.obj", tri + "f 0 1 2\n"), "references vertex 0");
  expectError(write("neg.obj", tri + "f -1 -2 -4\n"), "references vertex -4");
  expectError(write("badvt.obj", tri + "vt 0 0\nf 1/1 2/2 3/1\n"), "texture coordinate 2");
  expectError(write("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), ":2: vertex 2 has a non-finite coordinate");
  expectError(write("inf.obj", "v 0 0 0\nv 1 1e999 0\nv 0 1 0\nf 1 2 3\n"), "vertex 2 has a non-finite");
  expectError(write("text.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n"), "cannot parse 'abc'");
  expectError(write("short.obj", "v 0 0\n"), "vertex 1 has 2 coordinates");
  expectError(write("twoidx.obj", tri + "f 1 2\n"), "fewer than 3 vertices");
  expectError(write("cut.obj", tri + "f 1 2 3 4"), "references vertex 4");
  expectError(write("empty.obj", ""), "empty mesh");
  expectError(write("points.obj", tri), "no triangles");

  expectError(write("cut.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n"), "truncated: header declares 4 vertices");
  expectError(write("cutf.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "declares 2 faces");
  expectError(write("badidx.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"), "face 0 references vertex 9");
  expectError(write("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), "vertex 1 has a non-finite");
  expectError(write("notoff.off", "hello\n"), "not an OFF file");
  // Counts on the keyword line: OpenMesh reads them from the next line and left its
  // counters uninitialised (std::bad_alloc in Release, a hang under ASan). The second
  // input is the fuzzer's (build-fuzz/findings/mesh/timeout-faf5c095..., format byte
  // dropped; also in fuzz/corpus/mesh/).
  expectError(write("samel.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "must be on the line after 'OFF'");
  expectError(write("one.off", "OFF 0 0 0"), "must be on the line after 'OFF'");
  const unsigned char fuzzed[] = {
      0x4f, 0x46, 0x46, 0x0b, 0x30, 0x20, 0x30, 0x20, 0x20, 0x41, 0x20, 0x30, 0x20, 0x00, 0x00, 0x5c, 0x5c, 0x5c, 0x5c,
      0x5c, 0x5c, 0x5c, 0x02, 0x46, 0x46, 0xc0, 0xc8, 0x20, 0x30, 0xe1, 0xe3, 0xe1, 0xe1, 0x5c, 0x5b, 0x5c, 0x5c, 0x5c,
      0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c,
      0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x3f, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0xe1,
      0xe1, 0xe1, 0xe1, 0x16, 0xe1, 0xe1, 0x30, 0x20, 0x30, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0x5c, 0xf6};
  expectError(write("fuzzed.off", std::string(reinterpret_cast<const char*>(fuzzed), sizeof fuzzed)), "fuzzed.off");
  // NUL bytes in a text format: OpenMesh stops a line at one, the prescan did not, and
  // the two counted different vertices; under ASan OpenMesh's OBJ reader overflowed its
  // texcoord array (fuzz_mesh, fuzz/corpus/mesh/regression-obj-nul-bytes.0).
  expectError(write("nul.obj", std::string("v 0 0 0\nv 0\0\0 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n", 47)), "nul.obj:2: a NUL byte");
  expectError(write("nul.off", std::string("OFF\n3 1 0\n0 0\0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 37)), "nul.off:3: a NUL byte");
  expectError(write("nul.stl", std::string("solid s\nfacet normal 0 0 1\n\0\n", 29)), "nul.stl:3: a NUL byte");
  // A coordinate beyond float range: OpenMesh's float read fails and drops the vertex,
  // faces then index past its arrays (fuzz/corpus/mesh/regression-obj-float-overflow.0).
  expectError(write("big.obj", "v 0 0 0\nv 0 3e68 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n"), "big.obj:2: vertex 2 has a coordinate beyond float range");

  const std::string plyHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expectError(write("cut.ply", plyHead + "0 0 0\n1 0 0\n"), "cut.ply");
  expectError(write("badidx.ply", plyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"), "face 0 references vertex 5 but only 3");
  expectError(write("nan.ply", plyHead + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), "vertex 1 has a non-finite coordinate");
  expectError(write("cutbody.ply", plyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n"), "truncated: file ends in face 0");
  expectError(write("version.ply", "ply\nformat ascii 2.0\nend_header\n"), "version.ply:2: malformed format line");
  expectError(write("orphan.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n"), "property before any element");
  expectError(write("noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
              "lacks x, y, z");
  expectError(write("nohead.ply", "ply\nformat ascii 1.0\n"), "no end_header");

  expectError(write("cut.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"), "truncated ASCII STL");
  expectError(write("nan.stl",
                    "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\nvertex 0 1 0\n"
                    "endloop\nendfacet\nendsolid x\n"),
              "facet 0 vertex 1 has a non-finite");

  expectError((dir_ / "missing.obj").string(), "cannot open");
  expectError(write("mesh.xyz", "1 2 3\n"), "unknown mesh file extension '.xyz'");
  fs::create_directories(dir_ / "dir.obj");
  expectError((dir_ / "dir.obj").string(), "is a directory");
}

TEST(ValidateMesh, CatchesBrokenInMemoryMeshes) {
  TriangleMesh m;
  m.name = "mem";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 3};
  EXPECT_THROW(gt::geom::validateMesh(m), MeshError);
  m.indices = {0, 1};
  EXPECT_THROW(gt::geom::validateMesh(m), MeshError);
  m.indices = {0, 1, 2};
  m.normals = {{0, 0, 1}};
  EXPECT_THROW(gt::geom::validateMesh(m), MeshError);  // wrong attribute count
  m.normals = {{0, 0, 2}, {0, 0, 0}, {0, 0, NAN}};
  EXPECT_THROW(gt::geom::validateMesh(m), MeshError);
  m.normals = {{0, 0, 2}, {0, 0, 0}, {0, 0, 1}};
  std::vector<std::string> warnings;
  gt::geom::validateMesh(m, &warnings);
  EXPECT_EQ(m.normals[0], V3f(0, 0, 1));  // renormalised
  EXPECT_EQ(m.normals[1], V3f(0, 0, 1));  // replaced by the face normal
  EXPECT_EQ(warnings.size(), 1u);
  m.positions[2].x = INFINITY;
  try {
    gt::geom::validateMesh(m);
    ADD_FAILURE();
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "mem: vertex 2 has a non-finite coordinate");
  }
}

TEST_F(MeshLoader, VertexColoursBecomeLinearColours) {
  // PLY uchar red/green/blue and OBJ's `v x y z r g b` (0..1): 8-bit sRGB decoded to
  // linear (sRGB 188/255 -> 0.503), alpha 1; the render multiplies the albedo by them.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0 255 0 0\n1 0 0 0 188 0\n0 1 0 0 0 255\n3 0 1 2\n";
  const TriangleMesh m = loadMesh(write("c.ply", ply));
  ASSERT_EQ(m.colors.size(), m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Imath::V4f expect = m.positions[i].x > 0.5f   ? Imath::V4f(0, 0.5029f, 0, 1)
                              : m.positions[i].y > 0.5f ? Imath::V4f(0, 0, 1, 1)
                                                        : Imath::V4f(1, 0, 0, 1);
    EXPECT_NEAR((m.colors[i] - expect).length(), 0.0f, 1e-3f) << i;
  }
  const TriangleMesh o = loadMesh(write("c.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n"));
  ASSERT_EQ(o.colors.size(), o.positions.size());
  for (size_t i = 0; i < o.positions.size(); ++i) EXPECT_NEAR(o.colors[i].x + o.colors[i].y + o.colors[i].z, 1.0f, 1e-3f);
  // Without colours in the file there are none.
  EXPECT_TRUE(loadMesh(write("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).colors.empty());
}

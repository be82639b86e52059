// Mesh file variants that exporters write and OpenMesh alone cannot read: each loads
// with the expected counts, or its refusal names the construct and the line.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/mesh_loader.h"

namespace fs = std::filesystem;
using gt::geom::loadMesh;
using gt::geom::MeshError;
using gt::geom::TriangleMesh;
using Imath::V3f;

namespace {

class MeshVariants : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gt_mesh_variants_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& content) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  // Loads and returns the mesh; `warnings` receives the loader's warnings joined by '\n'.
  TriangleMesh load(const std::string& name, const std::string& content, std::string* warnings = nullptr) {
    std::vector<std::string> w;
    TriangleMesh m = loadMesh(write(name, content), {}, &w);
    if (warnings) {
      warnings->clear();
      for (const auto& s : w) *warnings += s + "\n";
    }
    return m;
  }
  // The MeshError message for `content`, or a failure if it loads.
  std::string error(const std::string& name, const std::string& content) {
    try {
      loadMesh(write(name, content));
      ADD_FAILURE() << name << " loaded, expected an error";
    } catch (const MeshError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Every triangle's geometric normal points to +z: a strip or wrapped face converted with
// a wrong winding would flip some of them.
void expectAllFacingUp(const TriangleMesh& m) {
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const V3f& a = m.positions[m.indices[3 * t]];
    const V3f n = (m.positions[m.indices[3 * t + 1]] - a).cross(m.positions[m.indices[3 * t + 2]] - a);
    EXPECT_GT(n.z, 0.0f) << "triangle " << t;
  }
}

bool hasPosition(const TriangleMesh& m, const V3f& p) {
  for (const V3f& q : m.positions)
    if (q == p) return true;
  return false;
}

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

std::string utf16(const std::string& ascii, bool bigEndian) {
  std::string out = bigEndian ? "\xFE\xFF" : "\xFF\xFE";
  for (char c : ascii) {
    out += bigEndian ? '\0' : c;
    out += bigEndian ? c : '\0';
  }
  return out;
}

const char* kPlyVertices3 =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

}  // namespace

// --- OBJ -------------------------------------------------------------------------------

// OpenMesh reports texture coordinates as soon as a file has `vt` lines and leaves the
// corners of faces that do not index them uninitialised ("vertex 0 has a non-finite uv").
TEST_F(MeshVariants, ObjTexcoordsNoFaceUsesAreIgnored) {
  const TriangleMesh m = load("unused_vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nf 1 2 3\n");
  EXPECT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.triangleCount(), 1u);
  EXPECT_TRUE(m.uvs.empty());
}

TEST_F(MeshVariants, ObjFacesWithoutUvsBesideFacesWithUvsGetUvZero) {
  std::string warnings;
  const TriangleMesh m = load("mixed_vt.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                              "f 1/1 2/2 3/3\nf 2//1 4 3\n",  // the second face: no uvs (one without normal too)
                              &warnings);
  EXPECT_EQ(m.triangleCount(), 2u);
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  // The second triangle's corners all have uv (0, 0), (0, 1) after the flip to v down.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m.uvs[m.indices[3 + k]], Imath::V2f(0.0f, 1.0f));
  EXPECT_EQ(m.uvs[m.indices[0]], Imath::V2f(0.5f, 0.5f));
  EXPECT_TRUE(contains(warnings, "mixed_vt.obj:10: 1 face(s) have no texture coordinates")) << warnings;
}

// Found by mutating the fixture above: a vertical tab before "v" made OpenMesh skip the
// line while the pre-scan counted it, and uvs were then written past OpenMesh's arrays
// (an assertion in a build without NDEBUG). Hexadecimal numbers, which OpenMesh's stream
// reads as 0, are refused.
TEST_F(MeshVariants, ObjWhitespaceAndNumbersAgreeWithOpenMesh) {
  const TriangleMesh m = load("vtab.obj", "\vv 0 0 0\nv 1 0 0\fv\n\fv 0 1 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 2 4 3\n");
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  const std::string msg = error("hex.obj", "v 0 0 0\nv 0x10 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(contains(msg, "hex.obj:2: vertex 2: cannot parse '0x10'")) << msg;
}

TEST_F(MeshVariants, ObjFaceWithUvsOnSomeCornersIsRefusedWithItsLine) {
  const std::string msg = error("partial_vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3/1\n");
  EXPECT_TRUE(contains(msg, "partial_vt.obj:5: face 1 gives texture coordinates for 2 of its 3 corners")) << msg;
}

TEST_F(MeshVariants, ObjLineContinuations) {
  const TriangleMesh m = load("cont.obj",
                              "# a comment ending in a backslash does not continue \\\n"
                              "v 0 0 \\\n  0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\\n3\nf 2 4 3 \\\n");
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  expectAllFacingUp(m);
  // Line numbers stay the file's: the bad coordinate is on physical line 4.
  const std::string msg = error("cont_bad.obj", "v 0 0 \\\n0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n");
  EXPECT_TRUE(contains(msg, "cont_bad.obj:4: vertex 3 has a non-finite coordinate")) << msg;
}

TEST_F(MeshVariants, Utf16WithByteOrderMarkAndUtf8Bom) {
  for (const bool be : {false, true}) {
    const TriangleMesh m = load(be ? "be.obj" : "le.obj", utf16(std::string("# caf\xE9\n") + kTriangleObj, be));
    EXPECT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.triangleCount(), 1u);
    const std::string msg = error(be ? "be_bad.obj" : "le_bad.obj", utf16("v 0 0 0\nv 1 0 0\nv 0 x 0\n", be));
    EXPECT_TRUE(contains(msg, ":3: vertex 3: cannot parse 'x'")) << msg;
  }
  EXPECT_EQ(load("utf8bom.obj", std::string("\xEF\xBB\xBF") + kTriangleObj).positions.size(), 3u);
  EXPECT_EQ(load("be.off", utf16("# c\nOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", true)).triangleCount(), 1u);
  // A high surrogate must be followed by a low one; an odd byte count cuts a character.
  std::string bad = utf16("v 0 0 0\n# ", false);
  bad += std::string("\x00\xD8\x41\x00", 4);
  EXPECT_TRUE(contains(error("surrogate.obj", bad), "surrogate.obj:2: UTF-16 file (little endian): a high surrogate"));
  EXPECT_TRUE(contains(error("odd.obj", utf16(kTriangleObj, false) + "v"), "odd number of bytes"));
  // Without a byte-order mark the NULs are refused, with a hint.
  const std::string noBom = utf16(kTriangleObj, false).substr(2);
  EXPECT_TRUE(contains(error("nobom.obj", noBom), "nobom.obj:1: NUL bytes between the characters: UTF-16"));
}

// --- OFF -------------------------------------------------------------------------------

TEST_F(MeshVariants, OffCommentsWholeLineAndTrailing) {
  const TriangleMesh m = load("comments.off",
                              "# made by a tool\nOFF # keyword\n# counts next\n4 2 0 # v f e\n"
                              "0 0 0\n1 0 0 # second\n1 1 0\n#\n0 1 0\n3 0 1 2 # first face\n3 0 2 3\n");
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  const std::string msg = error("comments_bad.off", "OFF\n# c\n3 1 0\n0 0 0\n1 0 0\n0 1 0 # x\n3 0 1 7 # bad\n");
  EXPECT_TRUE(contains(msg, "comments_bad.off:7: face 0 references vertex 7")) << msg;
}

TEST_F(MeshVariants, OffFaceRecordsWrappedOverLines) {
  // A quad and a triangle, both wrapped; the triangle's colour follows its last index.
  const TriangleMesh m = load("wrapped.off",
                              "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n"
                              "4\n0 1\n2 3\n3 1 4\n2 255 0 0\n");
  EXPECT_EQ(m.positions.size(), 5u);
  EXPECT_EQ(m.triangleCount(), 3u);
  expectAllFacingUp(m);
  // An error in a wrapped record names the line where the record starts.
  const std::string msg = error("wrapped_bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0\n1 9\n");
  EXPECT_TRUE(contains(msg, "wrapped_bad.off:6: face 0 references vertex 9")) << msg;
}

// OpenMesh's OFF reader read a face colour after a plain OFF's face as the next face's
// vertex count ("-11" read unsigned: billions of push_backs, out of memory under ASan;
// found by mutating the wrapped-face fixture). OFF now reaches OpenMesh as PLY.
TEST_F(MeshVariants, OffFaceColoursWithAndWithoutCInTheKeyword) {
  const std::string body = "4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2 -11 2\n3 0 2 3 255 0 0\n";
  EXPECT_EQ(load("colour.off", "OFF\n" + body).triangleCount(), 2u);
  const std::string coloured = "4 2 0\n0 0 0 1 1 1\n1 0 0 1 1 1\n1 1 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2 255 0 0\n3 0 2\n3 0 255 0\n";
  EXPECT_EQ(load("colour_c.off", "COFF\n" + coloured).triangleCount(), 2u);
}

// OpenMesh's OFF reader keeps the keyword's flags from the last file it opened: reading
// text from memory after a NOFF file read a plain OFF as NOFF (std::bad_alloc). Normals
// and uvs of NOFF / STOFF are kept; 4OFF is refused by name.
TEST_F(MeshVariants, OffKeywordFlagsAreReadPerFile) {
  const std::string verts = "0 0 0 0 0.6 0.8\n1 0 0 0 0.6 0.8\n0 1 0 0 0.6 0.8\n";
  const TriangleMesh n = load("n.off", "NOFF\n3 1 0\n" + verts + "3 0 1 2\n");
  ASSERT_EQ(n.normals.size(), 3u);
  EXPECT_NEAR((n.normals[0] - V3f(0, 0.6f, 0.8f)).length(), 0.0f, 1e-6f);
  const TriangleMesh plain = load("plain.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(plain.triangleCount(), 1u);
  const TriangleMesh st = load("st.off", "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n");
  ASSERT_EQ(st.uvs.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(st.uvs[i], Imath::V2f(st.positions[i].x, 1.0f - st.positions[i].y));
  std::string msg = error("short.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0\n0 1 0 0 0 1\n3 0 1 2\n");
  EXPECT_TRUE(contains(msg, "short.off:4: vertex 1 has 3 values, 'NOFF' needs 6")) << msg;
  msg = error("four.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
  EXPECT_TRUE(contains(msg, "four.off:1: '4OFF': homogeneous")) << msg;
}

// Binary OFF bypasses the text normalisation: OpenMesh reads it from the file.
TEST_F(MeshVariants, OffBinaryIsStillRead) {
  std::string off = "OFF BINARY\n";
  for (int32_t c : {3, 1, 0}) off.append(reinterpret_cast<const char*>(&c), 4);
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  off.append(reinterpret_cast<const char*>(v), sizeof v);
  for (int32_t c : {3, 0, 1, 2, 0}) off.append(reinterpret_cast<const char*>(&c), 4);
  const TriangleMesh m = load("bin.off", off);
  EXPECT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.triangleCount(), 1u);
  // Counts are checked against the file size before OpenMesh loops over them: a face
  // count of ~10^9 in this short file made it loop that often (found by mutation).
  std::string huge = off;
  const uint32_t many = 876000000;
  std::memcpy(&huge[11 + 4], &many, 4);
  EXPECT_TRUE(contains(error("huge.off", huge), "huge.off: binary OFF: header declares 876000000 faces"));
  std::string badIndex = off;
  const uint32_t nine = 9;
  std::memcpy(&badIndex[11 + 12 + 36 + 12], &nine, 4);  // the face's last index
  EXPECT_TRUE(contains(error("badidx.off", badIndex), "face 0 references vertex 9 but only 3"));
  EXPECT_TRUE(contains(error("cut.off", off.substr(0, off.size() - 6)), "1 faces of at least 16 bytes, but only 14"));
  EXPECT_TRUE(contains(error("coff.off", "C" + off), "'COFF' is not supported"));
}

// --- PLY -------------------------------------------------------------------------------

namespace {

// A 3 x 2 grid of vertices (0 1 2 along y = 0, 3 4 5 along y = 1) as two strips of two
// triangles, split by a restart (-1); the second ends in a repeated index, a degenerate
// triangle that is skipped. Both wind counter-clockwise seen from +z.
const char* kStripIndices = "3 0 4 1 -1 4 1 5 2 2";
const int32_t kStrip[] = {3, 0, 4, 1, -1, 4, 1, 5, 2, 2};
const float kGrid[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0};

template <class T>
void append(std::string& s, T v, bool bigEndian) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if (bigEndian)
    for (size_t i = 0; i < sizeof v / 2; ++i) std::swap(b[i], b[sizeof v - 1 - i]);
  s.append(b, sizeof v);
}

}  // namespace

TEST_F(MeshVariants, PlyTristripsBecomeTriangles) {
  const std::string head =
      "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  std::string ascii = std::string("ply\nformat ascii 1.0\n") + head;
  for (size_t i = 0; i < 6; ++i)
    ascii += std::to_string(int(kGrid[3 * i])) + " " + std::to_string(int(kGrid[3 * i + 1])) + " 0\n";
  ascii += "10 " + std::string(kStripIndices) + "\n";
  const TriangleMesh a = load("strips.ply", ascii);
  EXPECT_EQ(a.positions.size(), 6u);
  EXPECT_EQ(a.triangleCount(), 4u);
  expectAllFacingUp(a);  // the strip winds counter-clockwise seen from +z

  for (const bool be : {false, true}) {
    std::string bin = std::string("ply\nformat ") + (be ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" +
                      "comment an empty face element beside the strips\nelement face 0\n"
                      "property list uchar int vertex_indices\n" + head;
    for (float f : kGrid) append(bin, f, be);
    append(bin, int32_t(10), be);
    for (int32_t i : kStrip) append(bin, i, be);
    const TriangleMesh b = load(be ? "strips_be.ply" : "strips_le.ply", bin);
    EXPECT_EQ(b.triangleCount(), 4u);
    expectAllFacingUp(b);
  }

  std::string big = ascii;
  big.replace(big.find("\n1 0 0\n"), 7, "\n1e39 0 0\n");  // vertex 1, line 11
  std::string msg = error("strips_big.ply", big);
  EXPECT_TRUE(contains(msg, "strips_big.ply:11: vertex 1 has a coordinate beyond float range")) << msg;
  std::string bad = ascii;
  bad.replace(bad.rfind("5 2 2"), 1, "9");
  msg = error("strips_bad.ply", bad);
  EXPECT_TRUE(contains(msg, "strips_bad.ply:16: tristrips 0 references vertex 9 but only 6")) << msg;
  // Faces and strips together: refused, naming the strips' element line.
  std::string both = ascii;
  both.replace(both.find("end_header"), 0, "element face 1\nproperty list uchar int vertex_indices\n");
  both += "3 0 1 3\n";
  msg = error("both.ply", both);
  EXPECT_TRUE(contains(msg, "both.ply:7: both 'face' and 'tristrips'")) << msg;
}

// OpenMesh finds a binary body by counting bytes after "end_header" from the end of the
// previous token, which goes wrong after a trailing space, a comment line or mixed line
// ends; the loader hands it a canonical header instead.
TEST_F(MeshVariants, PlyBinaryBodyAfterCrlfHeader) {
  std::string body;
  for (float f : {0.f, 0.f, 0.f, 2.f, 0.f, 0.f, 0.f, 2.f, 0.f}) append(body, f, false);
  body += char(3);
  for (int32_t i : {0, 1, 2}) append(body, i, false);
  const std::string props = "element vertex 3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
                            "element face 1\r\nproperty list uchar int vertex_indices";
  const std::string variants[] = {
      props + "\r\nend_header\r\n",             // all CRLF
      props + " \r\nend_header\r\n",            // trailing space
      props + "\r\ncomment x\r\nend_header\r\n",  // a comment last
      props + "\nend_header\r\n",               // mixed line ends
  };
  int k = 0;
  for (const std::string& header : variants) {
    const std::string name = "crlf" + std::to_string(k++) + ".ply";
    const TriangleMesh m = load(name, "ply\r\nformat binary_little_endian 1.0\r\n" + header + body);
    ASSERT_EQ(m.positions.size(), 3u) << name;
    EXPECT_EQ(m.triangleCount(), 1u) << name;
    EXPECT_TRUE(hasPosition(m, V3f(2, 0, 0)) && hasPosition(m, V3f(0, 2, 0))) << name;
  }
}

TEST_F(MeshVariants, PlyVertexListPropertiesAreDroppedWithAWarning) {
  const std::string head = std::string(kPlyVertices3) +
                           "property list uchar float weights\nproperty float confidence\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string warnings;
  const TriangleMesh a = load("vlist.ply",
                              "ply\nformat ascii 1.0\n" + head +
                                  "0 0 0 2 0.5 0.5 1\n1 0 0 0 1\n0 1 0 1 7 1\n3 0 1 2\n",
                              &warnings);
  EXPECT_EQ(a.triangleCount(), 1u);
  EXPECT_TRUE(hasPosition(a, V3f(1, 0, 0)) && hasPosition(a, V3f(0, 1, 0)));
  EXPECT_TRUE(contains(warnings, "vlist.ply:7: ignored list property 'weights' of element 'vertex'")) << warnings;

  std::string bin = "ply\nformat binary_little_endian 1.0\n" + head;
  const std::vector<std::vector<float>> weights = {{0.5f, 0.5f}, {}, {7.f}};
  for (int v = 0; v < 3; ++v) {
    for (int c = 0; c < 3; ++c) append(bin, float(v == c + 1), false);
    bin += char(weights[v].size());
    for (float w : weights[v]) append(bin, w, false);
    append(bin, 1.0f, false);
  }
  bin += char(3);
  for (int32_t i : {0, 1, 2}) append(bin, i, false);
  const TriangleMesh b = load("vlist_bin.ply", bin);
  EXPECT_EQ(b.triangleCount(), 1u);
  EXPECT_TRUE(hasPosition(b, V3f(1, 0, 0)) && hasPosition(b, V3f(0, 1, 0)));
}

// OpenMesh knows only uint8, uint16, uchar and int as list counts; the canonical copy
// writes `list int int`, so other integer types (here uint32 / ushort) load.
TEST_F(MeshVariants, PlyIndexListsOfOtherIntegerTypes) {
  const std::string head = std::string("ply\nformat ascii 1.0\n") + kPlyVertices3 + "element face 1\n";
  EXPECT_EQ(load("u32.ply", head + "property list uint32 uint32 vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
                .triangleCount(),
            1u);
  EXPECT_EQ(load("u16.ply", head + "property list ushort short vertex_index\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
                .triangleCount(),
            1u);
}

// ASCII PLY puts one item per line: values on a face's line beyond its declared
// properties (an undeclared colour, or more indices than the count) are ignored with a
// warning naming the first such line.
TEST_F(MeshVariants, PlyFaceLinesWithMoreValuesThanDeclared) {
  const std::string head = std::string("ply\nformat ascii 1.0\n") +
                           "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  std::string warnings;
  const TriangleMesh m = load("extra.ply", head + "3 0 1 2 255 0 0\n3 0 2 3 3\n", &warnings);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  expectAllFacingUp(m);
  EXPECT_TRUE(contains(warnings, "extra.ply:14: 2 'face' item(s) have more values on their line")) << warnings;
  // Two faces on one line are not PLY: the second is taken as extra values and the file
  // ends early; the message says why.
  const std::string msg = error("oneline.ply", head + "3 0 1 2 3 0 2 3\n");
  EXPECT_TRUE(contains(msg, "truncated: file ends in face 1")) << msg;
  EXPECT_TRUE(contains(msg, "PLY wants one item per line")) << msg;
}

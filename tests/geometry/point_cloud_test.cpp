// Point clouds: PLY reading and writing (and rejecting bad files with a message naming
// the file), disc radii from neighbour spacing, PCA normals with MST orientation, and
// stratified sampling from meshes.
#include <gtest/gtest.h>

#include <nanoflann.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "geometry/point_cloud_estimate.h"
#include "geometry/point_cloud_loader.h"
#include "geometry/point_cloud_ply.h"
#include "geometry/point_cloud_sample.h"
#include "geometry/shapes.h"

namespace gt::geom {
namespace {

namespace fs = std::filesystem;
using Imath::V3f;
constexpr float kPi = 3.14159265358979f;

std::string tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "gt_point_cloud_test";
  fs::create_directories(dir);
  return (dir / name).string();
}
std::string writeText(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}
// The message of the MeshError `f` throws ("" if none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

// Uniform points on the unit sphere (Marsaglia via normalised Gaussians).
std::vector<V3f> randomSphere(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  std::vector<V3f> p(n);
  for (auto& q : p) {
    do q = V3f(g(rng), g(rng), g(rng));
    while (q.length2() < 1e-6f);
    q.normalize();
  }
  return p;
}

// nanoflann's dataset interface, for the coverage check.
struct PositionSet {
  const std::vector<V3f>& p;
  size_t kdtree_get_point_count() const { return p.size(); }
  float kdtree_get_pt(size_t i, size_t d) const { return p[i][int(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};

const char* kAsciiHeader = "ply\nformat ascii 1.0\n";

TEST(PointCloudPly, WriteReadRoundTrip) {
  PointCloud c;
  c.name = "round trip";
  for (int i = 0; i < 50; ++i) {
    c.positions.emplace_back(float(i), 0.5f * float(i), -float(i) / 7.0f);
    c.normals.push_back(V3f(1.0f, float(i), 2.0f).normalized());
    c.radii.push_back(0.01f * float(i + 1));
    c.colors.emplace_back(float(i) / 49.0f, 0.5f, 1.0f - float(i) / 49.0f);
  }
  const std::string path = tempPath("round_trip.ply");
  writePointCloudPly(c, path);
  const PointCloud r = readPointCloudPly(path);
  ASSERT_EQ(r.size(), c.size());
  ASSERT_EQ(r.normals.size(), c.size());
  ASSERT_EQ(r.radii.size(), c.size());
  ASSERT_EQ(r.colors.size(), c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(r.positions[i], c.positions[i]);  // float, written bit-exactly
    EXPECT_NEAR((r.normals[i] - c.normals[i]).length(), 0.0f, 1e-6f);
    EXPECT_EQ(r.radii[i], c.radii[i]);
    // 8-bit sRGB: a step of 1/255 in sRGB is at most ~1/255 * 2.4 ... in linear near 1,
    // and far less in the dark: 0.006 bounds the quantisation round trip.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.colors[i][k], c.colors[i][k], 0.006f) << i;
  }
  EXPECT_EQ(r.name, path);
}

TEST(PointCloudPly, ReadsAsciiWithColoursAndIgnoresFaces) {
  const std::string path = writeText("ascii.ply", std::string(kAsciiHeader) +
                                                      "element vertex 3\nproperty float x\nproperty float y\n"
                                                      "property float z\nproperty uchar red\nproperty uchar green\n"
                                                      "property uchar blue\nproperty float nx\nproperty float ny\n"
                                                      "property float nz\nelement face 1\n"
                                                      "property list uchar int vertex_indices\nend_header\n"
                                                      "0 0 0 255 0 128 0 0 2\n1 0 0 0 255 0 0 0 1\n0 1 0 0 0 0 0 0 1\n"
                                                      "3 0 1 2\n");
  std::vector<std::string> warnings;
  const PointCloud c = readPointCloudPly(path, &warnings);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.positions[1], V3f(1, 0, 0));
  EXPECT_NEAR((c.normals[0] - V3f(0, 0, 1)).length(), 0.0f, 1e-6f);  // normalised
  EXPECT_TRUE(c.radii.empty());
  ASSERT_TRUE(c.hasColors());
  EXPECT_FLOAT_EQ(c.colors[0].x, 1.0f);
  EXPECT_NEAR(c.colors[0].z, 0.2158f, 1e-3f);  // sRGB 128/255 -> linear 0.2158
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("face"), std::string::npos);
}

TEST(PointCloudPly, ReadsBigEndianBinary) {
  std::string text =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty double radius\nend_header\n";
  auto putBig = [&](auto v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (size_t i = 0; i < sizeof v; ++i) text.push_back(char(b[sizeof v - 1 - i]));
  };
  for (int i = 0; i < 2; ++i) putBig(1.5f + float(i)), putBig(-2.0f), putBig(0.25f), putBig(0.125 * (i + 1));
  const PointCloud c = readPointCloudPly(writeText("big_endian.ply", text));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[1], V3f(2.5f, -2.0f, 0.25f));
  ASSERT_EQ(c.radii.size(), 2u);
  EXPECT_EQ(c.radii[1], 0.25f);
  EXPECT_TRUE(c.normals.empty());
}

TEST(PointCloudPly, BadFilesFailWithTheFileName) {
  auto expectError = [](const std::string& path, const std::string& fragment) {
    const std::string e = errorOf([&] { readPointCloudPly(path); });
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << e;
  };
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  expectError(tempPath("does_not_exist.ply"), "cannot open");
  expectError(writeText("not_ply.ply", "hello\n"), "not a PLY file");
  expectError(writeText("nan.ply", std::string(kAsciiHeader) + "element vertex 2\n" + xyz + "end_header\n0 0 0\nnan 1 2\n"),
              "non-finite");
  expectError(writeText("zero_normal.ply", std::string(kAsciiHeader) + "element vertex 1\n" + xyz +
                                               "property float nx\nproperty float ny\nproperty float nz\n"
                                               "end_header\n0 0 0 0 0 0\n"),
              "normal is zero");
  expectError(writeText("partial_normal.ply", std::string(kAsciiHeader) + "element vertex 1\n" + xyz +
                                                  "property float nx\nend_header\n0 0 0 1\n"),
              "not all of nx");
  expectError(writeText("bad_radius.ply", std::string(kAsciiHeader) + "element vertex 1\n" + xyz +
                                              "property float radius\nend_header\n0 0 0 -1\n"),
              "radius");
  expectError(writeText("bad_colour.ply", std::string(kAsciiHeader) + "element vertex 1\n" + xyz +
                                              "property float red\nproperty float green\nproperty float blue\n"
                                              "end_header\n0 0 0 2 0 0\n"),
              "outside 0..1");
  expectError(writeText("empty.ply", std::string(kAsciiHeader) + "element vertex 0\n" + xyz + "end_header\n"),
              "no points");
  expectError(writeText("ascii_truncated.ply", std::string(kAsciiHeader) + "element vertex 3\n" + xyz +
                                                   "end_header\n0 0 0\n1 1\n"),
              "truncated");
  // A billion points declared in a 100-byte file, and an element with no properties: the
  // "declares" messages come from the header check, before anything loops over the items
  // (so they fail at once; speed itself is not asserted here).
  expectError(writeText("absurd.ply", std::string(kAsciiHeader) + "element vertex 1000000000\n" + xyz + "end_header\n0 0 0\n"),
              "declares 1000000000");
  expectError(writeText("absurd_empty_element.ply", std::string(kAsciiHeader) + "element vertex 1\n" + xyz +
                                                        "element junk 1000000000000\nend_header\n0 0 0\n"),
              "declares 1000000000000");

  // Binary: a valid file cut short.
  PointCloud c;
  c.name = "cut";
  for (int i = 0; i < 100; ++i) c.positions.emplace_back(float(i), 0.0f, 0.0f);
  const std::string full = tempPath("full.ply");
  writePointCloudPly(c, full);
  const auto size = fs::file_size(full);
  const std::string cut = tempPath("binary_truncated.ply");
  fs::copy_file(full, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size - 7);
  expectError(cut, "truncated");
}

TEST(PointCloudLoader, SourcesOfNormalsAndRadii) {
  PointCloud c;
  c.name = "positions only";
  for (const V3f& p : randomSphere(500, 3)) c.positions.push_back(p);
  const std::string path = tempPath("positions_only.ply");
  writePointCloudPly(c, path);
  PointCloudOptions o;
  o.normals = NormalSource::File;
  EXPECT_NE(errorOf([&] { loadPointCloud(path, o); }).find("has no normals"), std::string::npos);
  o.normals = NormalSource::Auto;
  o.radii = RadiusSource::File;
  EXPECT_NE(errorOf([&] { loadPointCloud(path, o); }).find("no per-point radius"), std::string::npos);
  o.radii = RadiusSource::Fixed;
  o.fixedRadius = 0.05f;
  o.radiusScale = 2.0f;
  std::vector<std::string> warnings;
  const PointCloud r = loadPointCloud(path, o, &warnings);
  EXPECT_TRUE(r.normalsEstimated);
  EXPECT_FALSE(r.radiiEstimated);
  ASSERT_EQ(r.radii.size(), 500u);
  EXPECT_FLOAT_EQ(r.radii[17], 0.1f);
  EXPECT_EQ(warnings.size(), 1u);  // normals estimated under "auto"
}

// For points spread uniformly (a Poisson process of density rho per unit area), pi rho
// d_k^2 follows a Gamma(k, 1) law of mean k, so the estimator's pi rho r^2 =
// (coverage / k) pi rho d_k^2 has mean `coverage` and per-point spread 1/sqrt(k).
TEST(PointCloudEstimate, RadiiMatchTheDensity) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  PointCloud c;
  c.name = "plane";
  const int n = 20000;
  for (int i = 0; i < n; ++i) c.positions.emplace_back(u(rng), u(rng), 0.0f);
  estimateRadii(c);
  ASSERT_TRUE(c.radiiEstimated);
  const RadiusEstimate defaults;
  double sum = 0.0;
  int inner = 0;
  for (int i = 0; i < n; ++i) {
    // Away from the border, whose missing neighbours inflate d_k.
    if (c.positions[i].x < 0.05f || c.positions[i].x > 0.95f || c.positions[i].y < 0.05f || c.positions[i].y > 0.95f)
      continue;
    sum += kPi * double(n) * double(c.radii[i]) * double(c.radii[i]);
    ++inner;
  }
  // ~16000 points of relative spread 1/sqrt(8) (correlated through shared neighbours,
  // a few times at most): the mean is good to ~1%; 4% leaves room.
  EXPECT_NEAR(sum / inner, defaults.coverage, 0.04 * defaults.coverage);
}

// Every point of the surface lies inside some disc: on a sphere sampled by the mesh
// sampler and completed with estimated radii, 200000 random surface points are each
// within the radius of a disc (measured in that disc's plane).
TEST(PointCloudEstimate, SampledSphereDiscsLeaveNoHoles) {
  const TriangleMesh sphere = makeSphere(1.0f, 128);
  PointCloud c = samplePointCloud(sphere, 20000, 1);
  estimateRadii(c);
  const PositionSet set{c.positions};
  nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PositionSet>, PositionSet, 3, uint32_t> tree(3, set);
  tree.buildIndex();
  const float rmax = *std::max_element(c.radii.begin(), c.radii.end());
  size_t uncovered = 0;
  const auto probes = randomSphere(200000, 11);
  for (const V3f& q0 : probes) {
    // On the tessellated sphere, like the samples (the chord error is ~ (pi/128)^2/8).
    const V3f q = q0;
    const float query[3] = {q.x, q.y, q.z};
    std::vector<std::pair<uint32_t, float>> hits;
    tree.radiusSearch(query, rmax * rmax * 1.01f, hits, nanoflann::SearchParams());
    bool covered = false;
    for (const auto& h : hits) {
      const V3f d = q - c.positions[h.first];
      const V3f inPlane = d - c.normals[h.first] * d.dot(c.normals[h.first]);
      covered = covered || inPlane.length() <= c.radii[h.first];
    }
    uncovered += covered ? 0 : 1;
  }
  EXPECT_EQ(uncovered, 0u) << "of " << probes.size();
}

TEST(PointCloudEstimate, NormalsOnASphereAreAccurateAndOutward) {
  PointCloud c;
  c.name = "sphere";
  c.positions = randomSphere(20000, 5);
  estimateNormals(c);
  ASSERT_TRUE(c.normalsEstimated);
  double worst = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    const double cosAngle = double(c.normals[i].dot(c.positions[i]));  // true normal = position
    ASSERT_GT(cosAngle, 0.0) << "point " << i << " oriented inwards";
    worst = std::max(worst, std::acos(std::min(1.0, cosAngle)));
  }
  // PCA over 17 points of a sphere of radius 1 sampled at ~0.014 spacing: the fitted
  // plane tilts by the neighbourhood's asymmetry (random points) times its extent over
  // R, ~0.03 / 1 rad at worst: 3 degrees bound.
  EXPECT_LT(worst * 180.0 / kPi, 3.0);
}

// A torus has saddle regions and two kinds of curvature: orientation must propagate
// across them without flips (outward = away from the tube's core circle).
TEST(PointCloudEstimate, NormalsOnATorusAreOrientedConsistently) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 2.0f * kPi);
  PointCloud c;
  c.name = "torus";
  const float R = 1.0f, r = 0.35f;
  std::vector<V3f> truth;
  while (c.size() < 20000) {
    const float a = u(rng), b = u(rng);
    // Area density of the torus is proportional to R + r cos b: rejection-sample it.
    if (std::uniform_real_distribution<float>(0.0f, R + r)(rng) > R + r * std::cos(b)) continue;
    const V3f core(R * std::cos(a), 0.0f, R * std::sin(a));
    const V3f n = V3f(std::cos(b) * std::cos(a), std::sin(b), std::cos(b) * std::sin(a));
    c.positions.push_back(core + n * r);
    truth.push_back(n);
  }
  estimateNormals(c);
  size_t inward = 0;
  double worst = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    const double d = c.normals[i].dot(truth[i]);
    inward += d < 0.0 ? 1 : 0;
    worst = std::max(worst, std::acos(std::min(1.0, std::abs(d))));
  }
  EXPECT_EQ(inward, 0u);
  EXPECT_LT(worst * 180.0 / kPi, 5.0);  // tighter curvature than the sphere (1/r ~ 3)
}

TEST(PointCloudEstimate, DegenerateInputsFail) {
  PointCloud one;
  one.name = "single";
  one.positions.emplace_back(0.0f, 0.0f, 0.0f);
  EXPECT_NE(errorOf([&] { estimateRadii(one); }).find("single"), std::string::npos);
  PointCloud same;
  same.name = "coincident";
  same.positions.assign(10, V3f(1, 2, 3));
  EXPECT_NE(errorOf([&] { estimateRadii(same); }).find("coincide"), std::string::npos);
  PointCloud line;
  line.name = "line";
  for (int i = 0; i < 10; ++i) line.positions.emplace_back(float(i), 0.0f, 0.0f);
  EXPECT_NE(errorOf([&] { estimateNormals(line); }).find("line"), std::string::npos);
}

TEST(PointCloudSample, AreaUniformAndDeterministic) {
  const TriangleMesh sphere = makeSphere(2.0f, 64);
  const PointCloud a = samplePointCloud(sphere, 10000, 42), b = samplePointCloud(sphere, 10000, 42);
  const PointCloud c = samplePointCloud(sphere, 10000, 43);
  ASSERT_EQ(a.size(), 10000u);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_NE(a.positions, c.positions);
  size_t upper = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    // On the tessellation (32 rings of pi/32): inside the sphere by at most
    // R (1 - cos(pi/32)) = 0.0096.
    EXPECT_NEAR(a.positions[i].length(), 2.0f, 0.0097f);
    EXPECT_NEAR(a.normals[i].length(), 1.0f, 1e-5f);
    EXPECT_GT(a.normals[i].dot(a.positions[i]), 0.0f);
    upper += a.positions[i].y > 0.0f ? 1 : 0;
  }
  // Area-uniform: each hemisphere holds half the points. Independent samples would
  // scatter by sqrt(10000 / 4) = 50 (sigma); the stratified candidates hold each half's
  // share to within a point per equatorial triangle (128) and elimination thins both
  // halves alike, so 2 sigma of independent sampling (100) is a fair bound.
  std::printf("upper hemisphere: %zu of 10000\n", upper);
  EXPECT_NEAR(double(upper), 5000.0, 100.0);
  // Blue noise: no two points much closer than the spacing h of a hexagonal packing of
  // the area (measured 0.70 h; independent samples: the closest of 10000 at ~0.005 h).
  const double area = 4.0 * kPi * 4.0, h = std::sqrt(2.0 * area / (std::sqrt(3.0) * 10000.0));
  const std::vector<float> nearest = kthNeighbourDistances(a.positions, 1);
  const double closest = *std::min_element(nearest.begin(), nearest.end());
  std::printf("closest pair %.3f h\n", closest / h);
  EXPECT_GT(closest, 0.4 * h);
  EXPECT_NE(errorOf([&] { samplePointCloud(sphere, 0); }), "");
}

}  // namespace
}  // namespace gt::geom

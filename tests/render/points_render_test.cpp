// Point clouds in the renderer: a cloud sampled from a shape renders like the shape --
// same silhouette without holes, same setup-free surface noise (Lagae et al. 2009,
// Sec. 5.1: the noise needs only a position and a normal, so it works on discs) -- and
// its discs do not shadow themselves; "points" shapes in scene files load and fail
// with the file and JSON pointer.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "geometry/point_cloud_estimate.h"
#include "geometry/point_cloud_ply.h"
#include "geometry/point_cloud_sample.h"
#include "geometry/shapes.h"
#include "imageio/compare.h"
#include "render/renderer.h"
#include "scene/scene_error.h"
#include "scene/scene_loader.h"
#include "test_env.h"

namespace gt::render {
namespace {

constexpr int kSize = 96;

// An emissive shape whose emission is surface noise through a black-to-white map, seen
// alone (black background, max_depth 1): the image is the texture itself, with no
// lighting noise, so mesh and cloud differ only by geometry.
std::string sceneText(const std::string& shape, int noiseSeed, const std::string& material, float scale,
                      const std::string& lights) {
  return R"({
    "render": { "resolution": [96, 96], "spp": 8, "max_depth": 1 },
    "camera": { "look_at": { "from": [0, 0.8, 4], "to": [0, 0, 0] }, "fov": 34 },
    "textures": { "n": { "noise": { "seed": )" + std::to_string(noiseSeed) + R"(, "layers": [
        { "type": "isotropic", "a": 1.0, "F0": 1.0, "impulses": 16 } ] },
      "scale": )" + std::to_string(scale) + R"(, "colormap": { "stops": [ [0, [0, 0, 0]], [1, [1, 1, 1]] ] } } },
    "materials": { "m": )" + material + R"( },
    "lights": [ )" + lights + R"( ],
    "shapes": [ )" + shape + R"( ] })";
}
std::string emissiveScene(const std::string& shape, int noiseSeed) {
  return sceneText(shape, noiseSeed, R"({ "type": "diffuse", "color": 0, "emission": 1, "slots": { "emission": "n" } })",
                   6.0f, "");
}

// The same scene with shape 0 (a mesh) replaced by `count` points sampled from it,
// radii estimated with the defaults.
scene::Scene asPointCloud(scene::Scene s, std::size_t count) {
  scene::Shape& shape = s.shapes.at(0);
  geom::PointCloud cloud = geom::samplePointCloud(s.meshes.at(shape.mesh), count, 7);
  geom::estimateRadii(cloud);
  s.pointClouds.push_back(std::move(cloud));
  shape.kind = scene::ShapeKind::Points;
  shape.points = int(s.pointClouds.size()) - 1;
  shape.mesh = -1;
  return s;
}

RenderOptions options(const scene::Scene& s) {
  RenderOptions o = optionsFromScene(s);
  o.progress = false;
  return o;
}

// Distance to the first hit through each pixel centre (infinity on a miss).
std::vector<float> visibility(const scene::Scene& s, int size) {
  EmbreeScene embree(s);
  Camera camera(s.camera, size, size);
  std::vector<float> d;
  primaryVisibility(embree, camera, PixelWindow{0, size, 0, size}, d);
  return d;
}

// Pixels whose 5x5 neighbourhood (radius 2) all hit: away from the silhouette.
std::vector<bool> interior(const std::vector<float>& hits, int size, int margin) {
  std::vector<bool> in(hits.size(), false);
  for (int y = margin; y < size - margin; ++y)
    for (int x = margin; x < size - margin; ++x) {
      bool all = true;
      for (int dy = -margin; dy <= margin && all; ++dy)
        for (int dx = -margin; dx <= margin && all; ++dx) all = std::isfinite(hits[(y + dy) * size + x + dx]);
      in[y * size + x] = all;
    }
  return in;
}

// RMS difference of the RGB channels over the masked pixels.
double maskedRmse(const io::Image& a, const io::Image& b, const std::vector<bool>& mask, int& count) {
  double sum = 0.0;
  count = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (!mask[y * a.width + x]) continue;
      for (int c = 0; c < 3; ++c) sum += std::pow(double(a.at(x, y, c)) - double(b.at(x, y, c)), 2.0);
      ++count;
    }
  return std::sqrt(sum / (3.0 * std::max(1, count)));
}

double maskedStdDev(const io::Image& a, const std::vector<bool>& mask) {
  double s = 0.0, s2 = 0.0;
  int n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (mask[y * a.width + x]) s += a.at(x, y, 0), s2 += double(a.at(x, y, 0)) * a.at(x, y, 0), ++n;
  return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
}

const char* kSphere = R"({ "type": "sphere", "radius": 1, "segments": 256, "material": "m" })";

// 20000 points on the unit sphere: density rho = 20000 / 4 pi = 1592, disc radius
// r = sqrt(coverage / (pi rho)) = 0.028 (coverage 4).
TEST(PointsRender, SampledSphereHasTheSpheresSilhouetteWithoutHoles) {
  const scene::Scene mesh = scene::parseJsonScene(emissiveScene(kSphere, 1), "sphere.json", "");
  const scene::Scene points = asPointCloud(mesh, 20000);
  // 256 x 256 pixel centres: the sphere's silhouette radius is ~105 pixels, a disc ~3.
  const int size = 256;
  const std::vector<float> m = visibility(mesh, size), p = visibility(points, size);
  const std::vector<bool> inside = interior(m, size, 1);
  int insideCount = 0, holes = 0, overhang = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    insideCount += inside[i];
    holes += inside[i] && !std::isfinite(p[i]);  // the sphere is there, no disc is
    overhang += !std::isfinite(m[i]) && std::isfinite(p[i]);
  }
  ASSERT_GT(insideCount, 30000);
  // No holes: every ray that meets the sphere a pixel inside its outline meets a disc.
  EXPECT_EQ(holes, 0) << "of " << insideCount;
  // Discs are tangent to the sphere, so no disc point lies further than
  // sqrt(R^2 + r^2) ~ R + r^2 / 2R from its centre: the outline grows by a ring
  // 2 pi R_px^2 r^2 / 2R^2 = pi (105 r)^2 ~ 40 pixels for r up to 0.035 (the largest
  // estimated radius). 80 allows for perspective; discs tilted by wrong normals or a
  // sampler that put points off the surface would stand out much further.
  EXPECT_LT(overhang, 80);
  std::printf("sphere silhouette: %d pixels inside, %d holes, %d overhang\n", insideCount, holes, overhang);
}

// Interior pixels of the emissive-noise sphere and of its point cloud. The noise sees
// the disc's plane instead of the sphere: a point at distance d <= r from the disc
// centre lies r^2 / 2R = 4e-4 off the sphere, changing the noise by
// |grad| 4e-4 ~ 2 pi F0 scale sigma 4e-4 = 0.015 sigma; and the disc's normal is off by
// up to r / R = 0.028 rad, which moves the kernels' projections onto the tangent plane
// by their height over it (up to the kernel radius, 0.16 units) times 0.028: at most
// |grad| 0.0045 = 0.17 sigma, ~0.06 sigma RMS over a disc. Through the map
// (t = 0.5 + n / 6 sigma) that is ~0.01 RMS in the image, and the pixel samples are
// the same in both renders (seeded per pixel), so Monte Carlo noise mostly cancels;
// the threshold 0.03 allows three times the estimate. For scale: the noise itself has
// a standard deviation of ~0.15 over the sphere, and the same sphere with another
// noise seed differs by ~0.2.
TEST(PointsRender, SurfaceNoiseOnASampledSphereMatchesTheSphere) {
  const scene::Scene mesh = scene::parseJsonScene(emissiveScene(kSphere, 1), "sphere.json", "");
  const scene::Scene other = scene::parseJsonScene(emissiveScene(kSphere, 2), "sphere.json", "");
  const scene::Scene points = asPointCloud(mesh, 20000);
  const RenderResult a = render(mesh, options(mesh)), b = render(points, options(points));
  const RenderResult c = render(other, options(other));
  const std::vector<bool> mask = interior(visibility(mesh, kSize), kSize, 2);
  int n = 0;
  const double rmse = maskedRmse(a.image, b.image, mask, n);
  const double otherSeed = maskedRmse(a.image, c.image, mask, n);
  ASSERT_GT(n, 3000);
  EXPECT_GT(maskedStdDev(a.image, mask), 0.08);  // there is noise to compare
  std::printf("sphere noise: interior rmse %.4f (other seed %.4f, stddev %.4f), whole rmse %.4f\n", rmse, otherSeed,
              maskedStdDev(a.image, mask), io::compareImages(a.image, b.image).rmse);
  EXPECT_LT(rmse, 0.03);
  EXPECT_GT(otherSeed, 3.0 * 0.03);  // the threshold tells noises apart
  // The whole image, outline included: the outline moves out by r^2 / 2R = 4e-4 units,
  // 0.016 px here, so the ~245 outline pixels change coverage by ~2% at most: the same
  // threshold holds.
  EXPECT_LT(io::compareImages(a.image, b.image).rmse, 0.03);
}

// A lit torus (meshes/torus.obj) with noise as its diffuse colour, direct light only:
// the cloud must shade like the mesh and must not shadow itself. Differences: a disc's
// normal vs the interpolated one at distance d from its centre is off by d / r_tube,
// RMS r / (sqrt 2 r_tube) = 0.021 / (sqrt 2 0.35) = 0.042 rad over a disc, changing
// n.l by about 0.042 sin(angle to the light) / sqrt 2 ~ 0.02, times albedo (0.4 on
// average) x irradiance / pi (0.8): ~0.007 RMS; plus the noise offsets of the sphere
// test (~0.005): ~0.009 expected (0.0094 measured). Threshold 0.016. Self-shadowing
// (a ray leaving a disc starts a hair below its tilted neighbours) shows as dark
// speckles: with the filter in point_geometry.cpp switched off, 21 interior pixels
// were darker by more than 0.1 and the RMSE 0.024; allowed here: 3 such pixels (shadow
// edges on the torus move by up to a disc radius, ~0.5 px).
TEST(PointsRender, LitSurfaceNoiseOnAPointTorusMatchesTheMesh) {
  const std::string dir = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes";
  const std::string text = sceneText(
      R"({ "type": "mesh", "file": "meshes/torus.obj", "material": "m",
           "transform": [ { "scale": 0.75 }, { "rotate": { "angle": 50, "axis": [1, 0, 0] } } ] })",
      1, R"({ "type": "diffuse", "color": 0.8, "slots": { "color": "n" } })", 4.0f,
      R"({ "type": "directional", "direction": [-0.4, -1, -0.5], "irradiance": 2.5 })");
  const scene::Scene mesh = scene::parseJsonScene(text, "torus.json", dir);
  const scene::Scene points = asPointCloud(mesh, 40000);
  const RenderResult a = render(mesh, options(mesh)), b = render(points, options(points));
  const std::vector<bool> mask = interior(visibility(mesh, kSize), kSize, 2);
  int n = 0;
  const double rmse = maskedRmse(a.image, b.image, mask, n);
  ASSERT_GT(n, 1500);
  EXPECT_GT(maskedStdDev(a.image, mask), 0.05);
  int speckles = 0;  // pixels much darker on the cloud: self-shadowing
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      speckles += mask[y * kSize + x] && b.image.at(x, y, 1) < a.image.at(x, y, 1) - 0.1f;
  std::printf("torus lit: interior rmse %.4f (stddev %.4f), %d of %d pixels darker by > 0.1\n", rmse,
              maskedStdDev(a.image, mask), speckles, n);
  EXPECT_LT(rmse, 0.016);
  EXPECT_LE(speckles, 3);
}

TEST(PointsRender, PointsShapeInASceneFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "gt_points_render_test";
  fs::create_directories(dir);
  geom::PointCloud cloud = geom::samplePointCloud(geom::makeSphere(1.0f, 64), 2000, 1);
  cloud.colors.assign(cloud.size(), Imath::V3f(1.0f, 0.0f, 0.0f));
  geom::writePointCloudPly(cloud, (dir / "ball.ply").string());
  const std::string base = R"({ "camera": { "look_at": { "from": [0, 0, 4], "to": [0, 0, 0] } },
    "materials": { "m": { "type": "diffuse", "color": 0.5 } }, "shapes": [ )";
  std::vector<std::string> warnings;
  const scene::Scene s = scene::parseJsonScene(
      base + R"({ "type": "points", "name": "ball", "file": "ball.ply", "radius_scale": 1.5, "material": "m" } ] })",
      "pts.json", dir.string(), &warnings);
  ASSERT_EQ(s.pointClouds.size(), 1u);
  EXPECT_TRUE(s.pointClouds[0].radiiEstimated);
  EXPECT_FALSE(s.pointClouds[0].normalsEstimated);
  EXPECT_TRUE(s.pointClouds[0].hasColors());
  // The point colour multiplies the material's base colour: red x 0.5 grey.
  RenderOptions o = options(s);
  o.width = o.height = 16;
  o.spp = 1;
  const RenderResult r = render(s, o);
  EXPECT_GT(r.image.at(8, 8, 3), 0.45f);   // albedo.R
  EXPECT_LT(r.image.at(8, 8, 4), 0.01f);   // albedo.G

  auto errorOf = [&](const std::string& shape) {
    try {
      scene::parseJsonScene(base + shape + " ] }", "pts.json", dir.string());
    } catch (const scene::SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(errorOf(R"({ "type": "points", "file": "missing.ply" })").find("pts.json: /shapes/0/file: cannot open"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({ "type": "points", "file": "ball.ply", "radius": -1 })").find("/shapes/0/radius"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({ "type": "points", "file": "ball.ply", "normals": "guess" })").find("unknown normals source"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({ "type": "points", "file": "ball.ply", "radius": "file" })").find("no per-point radius"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({ "type": "points", "file": "ball.ply", "colour": 1 })").find("unknown key 'colour'"),
            std::string::npos);
  std::ofstream(dir / "broken.ply") << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n";
  const std::string broken = errorOf(R"({ "type": "points", "file": "broken.ply" })");
  EXPECT_NE(broken.find("/shapes/0/file"), std::string::npos) << broken;
  EXPECT_NE(broken.find("broken.ply"), std::string::npos) << broken;
}

// The hit record of one disc under a non-uniform scale: the hit lies on the world
// ray at t and on the disc's (transformed) plane, ng = ns = the normal transformed by the
// inverse transpose, the frame is orthonormal around it, the colour is the point's.
TEST(PointsRender, DiscHitRecordUnderAScale) {
  scene::Scene s;
  geom::PointCloud c;
  c.name = "one disc";
  c.positions = {V3f(0, 0, 0)};
  c.normals = {normalize(V3f(1, 1, 0))};
  c.radii = {0.5f};
  c.colors = {V3f(0.2f, 0.4f, 0.6f)};
  s.pointClouds.push_back(c);
  scene::Shape shape;
  shape.kind = scene::ShapeKind::Points;
  shape.points = 0;
  shape.objectToWorld.setScale(V3f(2, 1, 1));
  s.shapes.push_back(shape);
  const EmbreeScene embree(s);
  Ray ray;
  ray.o = V3f(0.05f, 3.0f, 0.02f);
  ray.d = V3f(0, -1, 0);
  RayHit h;
  ASSERT_TRUE(embree.intersect(ray, h));
  const SurfaceHit hit = embree.surfaceHit(ray, h);
  // World plane: the object plane x + y = 0 maps to x / 2 + y = 0, normal (1/2, 1, 0).
  const V3f n = normalize(V3f(0.5f, 1.0f, 0.0f));
  EXPECT_NEAR(length(hit.ng - n), 0.0f, 1e-5f);
  EXPECT_NEAR(length(hit.ns - n), 0.0f, 1e-5f);
  EXPECT_NEAR(length(hit.p - (ray.o + ray.d * h.t)), 0.0f, 1e-6f);
  EXPECT_NEAR(dot(hit.p, n), 0.0f, 1e-5f);  // on the plane through the centre
  EXPECT_TRUE(hit.frontFace);
  EXPECT_NEAR(dot(hit.shading.s, hit.shading.t), 0.0f, 1e-5f);
  EXPECT_NEAR(dot(hit.shading.s, n), 0.0f, 1e-5f);
  EXPECT_NEAR(length(hit.dndu) + length(hit.dndv), 0.0f, 0.0f);
  EXPECT_FALSE(hit.hasUv);
  ASSERT_TRUE(hit.hasVertexColor);
  EXPECT_EQ(hit.vertexColor, V3f(0.2f, 0.4f, 0.6f));
  // Outside the (stretched) disc: x = 1.2 is 0.6 object units from the centre along x.
  ray.o.x = 1.2f;
  EXPECT_FALSE(embree.intersect(ray, h));
}

// `gabortrace points sample` writes a cloud the reader reads back (atomically: no file
// on failure), `points info` describes it, and bad arguments fail with a message.
TEST(PointsCommand, SampleInfoAndErrors) {
  namespace fs = std::filesystem;
  const char* bin = testEnv("GABORTRACE_BIN");
  ASSERT_NE(bin, nullptr);
  const fs::path dir = fs::temp_directory_path() / ("gt_points_cmd_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string torus = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/meshes/torus.obj";
  auto run = [&](const std::string& args, std::string& out) {
    const std::string cmd = "'" + std::string(bin) + "' points " + args + " > '" + (dir / "out.txt").string() +
                            "' 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream f(dir / "out.txt");
    out.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string out;
  const std::string cloud = (dir / "t.ply").string();
  ASSERT_EQ(run("sample '" + torus + "' -n 3000 --seed 4 -o '" + cloud + "'", out), 0) << out;
  const geom::PointCloud c = geom::readPointCloudPly(cloud);
  EXPECT_EQ(c.size(), 3000u);
  EXPECT_EQ(c.normals.size(), 3000u);
  ASSERT_EQ(c.radii.size(), 3000u);
  EXPECT_GT(c.radii[0], 0.0f);
  ASSERT_EQ(run("info '" + cloud + "'", out), 0) << out;
  EXPECT_NE(out.find("points:  3000"), std::string::npos) << out;
  EXPECT_NE(out.find("radii:   from the file"), std::string::npos) << out;

  const std::string bad = (dir / "bad.ply").string();
  EXPECT_EQ(run("sample '" + torus + "' -n 0 -o '" + bad + "'", out), 1);
  EXPECT_NE(out.find("--count"), std::string::npos) << out;
  EXPECT_EQ(run("sample '" + torus + "' --radius big -o '" + bad + "'", out), 1);
  EXPECT_NE(out.find("--radius: 'big'"), std::string::npos) << out;
  EXPECT_EQ(run("sample missing.obj -o '" + bad + "'", out), 1);
  EXPECT_NE(out.find("missing.obj"), std::string::npos) << out;
  EXPECT_EQ(run("sample '" + torus + "' -o '" + (dir / "t.txt").string() + "'", out), 1);
  EXPECT_NE(out.find("must end in .ply"), std::string::npos) << out;
  EXPECT_EQ(run("info '" + cloud + "' --normals maybe", out), 1);
  EXPECT_NE(out.find("--normals"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gt::render

// Shading normals the path tracer can trust: the Cycles-style bend keeps the viewer in
// the shading hemisphere, and an 8-vertex cube without normals (the issue's black
// wedges) renders without dark pixels, with crease-angle normals and even with fully
// averaged ones.
#include "render/shading_normal.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace gt::render {
namespace {

V3f randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  return normalize(V3f(g(rng), g(rng), g(rng)));
}

}  // namespace

TEST(ShadingNormal, BentNormalsReflectAboveTheSurfaceAndKeepValidOnes) {
  // 10^5 random (ng, wo, ns) with wo and ns on ng's side: the result is unit, sees wo
  // from above, its mirror reflection of wo rises at least to the threshold (to float
  // rounding of the quadratic's roots, 1e-3), lies in the plane of ns and ng, and is
  // ns itself whenever ns was already valid.
  std::mt19937 rng(7);
  int bent = 0;
  for (int i = 0; i < 100000; ++i) {
    const V3f ng = randomUnit(rng);
    V3f wo = randomUnit(rng), ns = randomUnit(rng);
    if (dot(wo, ng) < 0.0f) wo = -wo;
    if (dot(ns, ng) < 0.0f) ns = -ns;
    if (dot(wo, ng) < 1e-3f) continue;  // grazing to the true surface: no room to bend
    const V3f n = validReflectionNormal(ng, wo, ns);
    const float h = std::min(0.9f * dot(wo, ng), 0.01f);
    const bool valid = dot(reflect(wo, ns), ng) >= h;
    if (valid) {
      ASSERT_EQ(n, ns);
      continue;
    }
    ++bent;
    ASSERT_NEAR(length(n), 1.0f, 1e-5f);
    ASSERT_GT(dot(wo, n), 0.0f) << i;
    ASSERT_GE(dot(reflect(wo, n), ng), h - 1e-3f) << i;
    ASSERT_NEAR(dot(n, normalize(cross(ns, ng))), 0.0f, 1e-3f) << i;
    // Bent towards ng, never past it.
    ASSERT_GE(dot(n, ng), dot(ns, ng) - 1e-5f) << i;
  }
  EXPECT_GT(bent, 10000);  // random normals: a good share of them needs bending
}

TEST(ShadingNormal, EnsureValidWorksFromTheBackAndFlipsBackfacingNormals) {
  // Seen from below: the normal stays in the hit's convention (on ng's side) and the
  // BSDF flips it, so what must hold is the mirror image of the front-side conditions.
  SurfaceHit hit;
  hit.ng = V3f(0, 0, 1);
  hit.ns = normalize(V3f(0.9f, 0, 0.1f));  // steeply tilted
  hit.shading.s = V3f(0, 1, 0);
  const V3f wo = normalize(V3f(-1, 0, -0.3f));
  ASSERT_GT(dot(reflect(wo, hit.ns), hit.ng), 0.0f);  // reflects through the surface
  ensureValidShadingNormal(hit, wo);
  EXPECT_GT(dot(hit.ns, hit.ng), 0.0f);
  EXPECT_LT(dot(wo, hit.ns), 0.0f);
  EXPECT_LE(dot(reflect(wo, hit.ns), hit.ng), -0.01f + 1e-3f);
  EXPECT_NEAR(dot(hit.shading.n, hit.shading.s), 0.0f, 1e-6f);
  EXPECT_NEAR(length(cross(hit.shading.n, hit.shading.s) - hit.shading.t), 0.0f, 1e-6f);

  // A shading normal on the far side of ng, seen from above: flipped to ng's side first.
  SurfaceHit back;
  back.ng = V3f(0, 0, 1);
  back.ns = normalize(V3f(0.3f, 0, -0.95f));
  back.shading.s = V3f(0, 1, 0);
  ensureValidShadingNormal(back, normalize(V3f(0.2f, 0.1f, 1.0f)));
  EXPECT_GT(dot(back.ns, back.ng), 0.9f);
}

// The issue's case: an 8-vertex cube written like a typical OBJ export, with no
// normals, rendered lit by a constant environment (0.5) and a sun. A convex diffuse
// cube sees the whole sky from every face, so every pixel of it gets at least
// 0.8 x 0.5 = 0.4 from the environment alone, minus Monte Carlo noise (8 spp); a
// pixel below 0.2 is a black wedge. Before the fixes 6.5 % of the cube's pixels were
// that dark with averaged normals (crease_angle 180).
TEST(ShadingNormal, CubeWithoutNormalsHasNoDarkPixels) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "gt_shading_normal_cube";
  fs::create_directories(dir);
  std::ofstream(dir / "cube.obj") << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\n"
                                     "v 1 1 1\nv -1 1 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\n"
                                     "f 1 5 8 4\nf 2 3 7 6\n";
  for (const char* crease : {"30", "180"}) {
    const std::string text = std::string(R"({
      "render": { "resolution": [120, 90], "spp": 8, "max_depth": 4 },
      "camera": { "look_at": { "from": [3.2, 2.6, 4.0], "to": [0, 0, 0] }, "fov": 40 },
      "environment": { "color": [0.5, 0.5, 0.5] },
      "materials": { "white": { "type": "diffuse", "color": [0.8, 0.8, 0.8] } },
      "lights": [ { "type": "directional", "direction": [-0.3, -1, -0.5], "irradiance": [2, 2, 2] } ],
      "shapes": [ { "type": "mesh", "file": "cube.obj", "crease_angle": )") + crease + R"(, "material": "white" } ] })";
    const scene::Scene s = scene::parseJsonScene(text, (dir / "cube.json").string(), dir.string());
    RenderOptions o = optionsFromScene(s);
    o.progress = false;
    const io::Image img = render(s, o).image;
    int cube = 0, dark = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        if (std::abs(img.at(x, y, 3) - 0.8f) > 1e-5f) continue;  // every sample hit the cube
        ++cube;
        const float v = (img.at(x, y, 0) + img.at(x, y, 1) + img.at(x, y, 2)) / 3.0f;
        dark += v < 0.2f;
      }
    std::printf("crease_angle %s: %d cube pixels, %d dark\n", crease, cube, dark);
    EXPECT_GT(cube, 2000);
    EXPECT_EQ(dark, 0) << "crease_angle " << crease;
  }
  fs::remove_all(dir);
}

}  // namespace gt::render

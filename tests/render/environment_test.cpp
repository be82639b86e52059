// The environment light: an equirectangular map is importance-sampled by luminance x
// sin(theta); the sampling must agree with its own pdf and with uniform integration.
// A constant map must behave exactly like a constant environment (white furnace).
#include <gtest/gtest.h>

#include <cmath>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "imageio/image.h"
#include "render/lights.h"
#include "render/sampler.h"
#include "test_scenes.h"

namespace gt::render::test {
namespace {

std::shared_ptr<scene::Texture> makeMap(int w, int h, bool hotSpot) {
  auto t = std::make_shared<scene::Texture>();
  t->name = "test-map";
  t->width = w;
  t->height = h;
  t->channels = 3;
  t->pixels.assign(std::size_t(w) * h * 3, 1.0f);
  if (hotSpot)
    for (int y = h / 4; y < h / 4 + 2; ++y)
      for (int x = w / 3; x < w / 3 + 3; ++x)
        for (int c = 0; c < 3; ++c) t->pixels[(std::size_t(y) * w + x) * 3 + c] = 200.0f;
  return t;
}

TEST(Environment, MapSamplingAgreesWithItsPdfAndWithUniformIntegration) {
  scene::Scene s;
  s.environment.map = makeMap(64, 32, true);
  EmbreeScene embree(s);
  LightSet lights(s, embree);
  ASSERT_TRUE(lights.hasEnvironment());
  const V3f n = normalize(V3f(0.3f, 0.8f, -0.2f));
  Pcg32 rng(11, 12);
  const int N = 200000;
  double sampled = 0, sampled2 = 0, uniform = 0, uniform2 = 0;
  for (int i = 0; i < N; ++i) {
    LightSample ls;
    float uSel = rng.uniform();
    V2f u = rng.uniform2();
    if (lights.sample(V3f(0, 0, 0), uSel, u, ls)) {
      EXPECT_NEAR(ls.pdf, lights.environmentPdf(ls.wi), 1e-3f * ls.pdf + 1e-6f) << ls.wi.x << " " << ls.wi.y << " " << ls.wi.z << " u " << u.x << " " << u.y;
      double v = ls.Li.x * std::max(0.0f, dot(ls.wi, n)) / ls.pdf;
      sampled += v;
      sampled2 += v * v;
    }
    V2f uu = rng.uniform2();
    float z = 1 - 2 * uu.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * uu.y;
    V3f d(r * std::cos(phi), r * std::sin(phi), z);
    double v = lights.environment(d).x * std::max(0.0f, dot(d, n)) * 4 * kPi;
    uniform += v;
    uniform2 += v * v;
  }
  double ms = sampled / N, mu = uniform / N;
  double se = std::sqrt((sampled2 / N - ms * ms) / N + (uniform2 / N - mu * mu) / N);
  // Two unbiased estimates of the irradiance: within 5 combined standard errors.
  EXPECT_NEAR(ms, mu, 5 * se);
  // Importance sampling must beat uniform sampling on a map with a hot spot.
  EXPECT_LT(sampled2 / N - ms * ms, uniform2 / N - mu * mu);
}

TEST(Environment, ConstantMapIsAWhiteFurnace) {
  const float rho = 0.7f;
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(rho), 0.5f, C3f(0.0f));
  s.environment.map = makeMap(32, 16, false);
  RenderResult r = render(s, smallOptions(24, 24, 32, 3));
  SphereStats st = sphereStats(r.image, rho);
  ASSERT_GT(st.pixels, 100);
  // Constant radiance through the map path (bilinear lookups of equal texels, pdf from
  // the sin-weighted distribution): as exact as the constant environment.
  EXPECT_NEAR(st.mean, rho, st.tolerance());
  EXPECT_FLOAT_EQ(r.image.at(0, 0, 0), 1.0f);  // background: the map
}

}  // namespace
}  // namespace gt::render::test

namespace gt::render::test {
namespace {

TEST(Environment, MapFileIsReadAndAMissingOneIsNamed) {
  std::string path = (std::filesystem::temp_directory_path() / ("gt_env_" + std::to_string(::getpid()) + ".exr")).string();
  io::Image img(16, 8, {"R", "G", "B"});
  for (float& v : img.pixels) v = 0.5f;
  io::writeImage(path, img);
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(1.0f), 0.5f, C3f(0.0f));
  s.environment.mapPath = path;
  s.environment.scale = 2.0f;  // 0.5 x 2 = radiance 1
  RenderResult r = render(s, smallOptions(24, 24, 32, 2));
  SphereStats st = sphereStats(r.image, 1.0f);
  ASSERT_GT(st.pixels, 100);
  EXPECT_NEAR(st.mean, 1.0, st.tolerance());  // albedo-1 sphere in a radiance-1 furnace
  EXPECT_FLOAT_EQ(r.image.at(0, 0, 0), 1.0f);
  std::filesystem::remove(path);
  s.environment.mapPath = path + ".missing.exr";
  try {
    render(s, smallOptions(8, 8, 1));
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(".missing.exr"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gt::render::test

// White furnace tests: a convex sphere under a uniform environment of radiance 1 sees
// only the environment, so its radiance is exactly its directional albedo (rho for a
// Lambertian surface). With albedo 1 no material may return more than it receives.
#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.h"

namespace gt::render::test {
namespace {

TEST(Furnace, DiffuseSphereReturnsItsAlbedoEverywhere) {
  const float rho = 0.6f;
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(rho), 0.5f);
  RenderResult r = render(s, smallOptions(48, 48, 64, 4));
  SphereStats st = sphereStats(r.image, rho);
  ASSERT_GT(st.pixels, 600);
  // The mean of n independent pixels has standard error stddev/sqrt(n): 5 of them make
  // a false failure practically impossible while a 1% bias is still caught.
  EXPECT_NEAR(st.mean, rho, 5.0 * st.stddev / std::sqrt(st.pixels) + 1e-4);
  // Every pixel: within 6 per-pixel standard deviations (none escape by bias).
  EXPECT_GT(st.minValue, rho - 6.0 * st.stddev - 1e-4);
  EXPECT_LT(st.maxValue, rho + 6.0 * st.stddev + 1e-4);
  // The background is the environment itself.
  EXPECT_FLOAT_EQ(r.image.at(0, 0, 0), 1.0f);
  EXPECT_EQ(r.nonFiniteSamples, 0u);
}

struct MaterialCase {
  const char* name;
  scene::MaterialType type;
  float roughness;
  float metallic;
  bool lossless;     // conserves energy exactly (no single-scattering microfacet loss)
  double lowerBound; // the least plausible albedo (microfacet models lose energy)
};
// gtest prints parameters in test listings: the name, not the struct's bytes.
inline void PrintTo(const MaterialCase& c, std::ostream* os) { *os << c.name; }

class FurnaceEnergy : public ::testing::TestWithParam<MaterialCase> {};

TEST_P(FurnaceEnergy, AlbedoOneReturnsAtMostTheEnvironment) {
  const MaterialCase& c = GetParam();
  scene::Scene s = furnaceScene(c.type, C3f(1.0f), c.roughness);
  s.materials[0].metallic = c.metallic;
  RenderResult r = render(s, smallOptions(32, 32, 64, 256));
  SphereStats st = sphereStats(r.image, 1.0f);
  ASSERT_GT(st.pixels, 250);
  double tol = 5.0 * st.stddev / std::sqrt(st.pixels) + 1e-4;
  EXPECT_LE(st.mean, 1.0 + tol) << c.name;
  EXPECT_GE(st.mean, c.lowerBound) << c.name;
  if (c.lossless) {
    EXPECT_NEAR(st.mean, 1.0, tol) << c.name;
  }
  EXPECT_EQ(r.nonFiniteSamples, 0u);
}

// Depth 256: light can circle inside a faceted glass sphere by total internal reflection
// for dozens of bounces (RR never stops it, the throughput stays ~1); at depth 48 the
// truncation alone cost 0.7%.
// Lower bounds: single-scattering GGX loses what reflects off steep microfacets into
// the surface: at alpha = 0.64 (roughness 0.8) about 29% of the facets seen at normal
// incidence (GGX slope CDF: P(tan^2 < 1) = 1/(1+alpha^2)) send light below the horizon,
// so the conductor's albedo there is ~0.56 (sampling_test prints it). The plastic's base
// also loses what the coat reflects internally (not modelled). A broken (absorbing or
// NaN-ing) lobe falls far below these.
INSTANTIATE_TEST_SUITE_P(
    Materials, FurnaceEnergy,
    ::testing::Values(MaterialCase{"diffuse", scene::MaterialType::Diffuse, 0.5f, 0, true, 0.99},
                      MaterialCase{"mirror", scene::MaterialType::Mirror, 0.0f, 0, true, 0.99},
                      MaterialCase{"glass", scene::MaterialType::Glass, 0.0f, 0, true, 0.97},
                      MaterialCase{"conductor_smooth", scene::MaterialType::Conductor, 0.1f, 0, false, 0.95},
                      MaterialCase{"conductor_rough", scene::MaterialType::Conductor, 0.8f, 0, false, 0.5},
                      MaterialCase{"plastic", scene::MaterialType::Plastic, 0.4f, 0, false, 0.75},
                      MaterialCase{"dielectric_rough", scene::MaterialType::Dielectric, 0.4f, 0, false, 0.8},
                      MaterialCase{"pbr_metal", scene::MaterialType::PbrMetalRough, 0.5f, 1.0f, false, 0.8},
                      MaterialCase{"pbr_mixed", scene::MaterialType::PbrMetalRough, 0.5f, 0.5f, false, 0.75}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace gt::render::test

// BSDF sampling consistency: for each material, the importance-sampled estimate of the
// directional albedo, E[f cos / pdf], must agree with a brute-force uniform-sphere
// estimate of the integral of f cos; the pdf must integrate to at most 1; and the
// albedo must not exceed 1 (energy conservation of the lobe itself).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "render/bsdf.h"
#include "render/distribution.h"
#include "render/sampler.h"

namespace gt::render {
namespace {

SurfaceHit flatHit() {
  SurfaceHit h;
  h.ng = h.ns = V3f(0, 0, 1);
  h.shading = Frame{};  // s = x, t = y, n = z
  return h;
}

V3f uniformSphere(const V2f& u) {
  float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

struct Estimate {
  double mean = 0, stderr_ = 0;
};
template <class F>
Estimate monteCarlo(int n, F sample) {
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    double v = sample(i);
    sum += v;
    sum2 += v * v;
  }
  Estimate e;
  e.mean = sum / n;
  e.stderr_ = std::sqrt(std::max(0.0, sum2 / n - e.mean * e.mean) / n);
  return e;
}

struct Case {
  const char* name;
  scene::MaterialType type;
  float roughness;
  float metallic;
  float cosTheta;  // of wo
};
// gtest prints parameters in test listings: the name, not the struct's bytes.
inline void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class BsdfSampling : public ::testing::TestWithParam<Case> {};

TEST_P(BsdfSampling, ImportanceSamplingMatchesTheIntegral) {
  const Case& c = GetParam();
  MaterialParams p;
  p.type = c.type;
  p.baseColor = C3f(1.0f);
  p.roughness = c.roughness;
  p.metallic = c.metallic;
  p.ior = 1.5f;
  SurfaceHit hit = flatHit();
  const float sinT = std::sqrt(1 - c.cosTheta * c.cosTheta);
  const V3f wo(sinT, 0, c.cosTheta);
  Bsdf bsdf(p, hit, wo);
  const int n = 400000;

  Pcg32 rngU(1, 2);
  Estimate uniform = monteCarlo(n, [&](int) {
    V3f wi = uniformSphere(rngU.uniform2());
    return double(bsdf.eval(wo, wi).x) * std::abs(wi.z) * 4 * kPi;
  });
  Pcg32 rngP(3, 4);
  Estimate pdfIntegral = monteCarlo(n, [&](int) {
    V3f wi = uniformSphere(rngP.uniform2());
    return double(bsdf.pdf(wo, wi)) * 4 * kPi;
  });
  Pcg32 rngS(5, 6);
  Estimate sampled = monteCarlo(n, [&](int) {
    BsdfSample s;
    float uLobe = rngS.uniform();
    V2f u = rngS.uniform2();
    if (!bsdf.sample(wo, uLobe, u, s)) return 0.0;
    // The sample's f and pdf must be what eval/pdf say for that direction.
    EXPECT_NEAR(s.pdf, bsdf.pdf(wo, s.wi), 1e-3f * s.pdf);
    return double(s.f.x) * std::abs(s.wi.z) / s.pdf;
  });
  // Two independent estimates of one integral: their difference has standard error
  // sqrt(se1^2 + se2^2); 5 of those is a false-failure rate far below 1e-5. Uniform
  // sampling of a narrow lobe is noisy, which widens the bound but keeps it honest.
  double se = std::sqrt(sqr(uniform.stderr_) + sqr(sampled.stderr_));
  EXPECT_NEAR(sampled.mean, uniform.mean, 5 * se + 1e-4) << c.name;
  // Radiance transport scales transmission from inside out by eta^2 (radiance is
  // compressed into the smaller solid angle outside), so only outside it is bounded by 1.
  double bound = c.cosTheta > 0 ? 1.0 : sqr(p.ior);
  EXPECT_LE(sampled.mean, bound + 5 * sampled.stderr_ + 1e-4) << c.name;
  std::printf("%s: albedo %.4f +- %.4f (uniform %.4f)\n", c.name, sampled.mean, sampled.stderr_, uniform.mean);
  EXPECT_LE(pdfIntegral.mean, 1.0 + 5 * pdfIntegral.stderr_ + 1e-3) << c.name;
  EXPECT_GT(sampled.mean, 0.3) << c.name;  // every lobe reflects something at these angles
}

// reflectsNothing lets the integrator skip a surface's lights and end its path: it must
// hold only where eval and sample give exactly zero. Black materials other than diffuse
// keep a Fresnel or specular part (over random directions some value is non-zero).
TEST(Bsdf, ReflectsNothingOnlyWhereEveryValueIsZero) {
  const scene::MaterialType types[] = {scene::MaterialType::Diffuse, scene::MaterialType::Conductor,
                                       scene::MaterialType::Plastic, scene::MaterialType::PbrMetalRough,
                                       scene::MaterialType::Dielectric};
  for (const scene::MaterialType type : types)
    for (const float colour : {0.0f, 0.5f}) {
      MaterialParams p;
      p.type = type;
      p.baseColor = C3f(colour);
      p.roughness = 0.4f;
      p.metallic = 0.5f;
      p.ior = 1.5f;
      const V3f wo = normalize(V3f(0.3f, 0.1f, 0.9f));
      const Bsdf bsdf(p, flatHit(), wo);
      Pcg32 rng(7, 8);
      bool anyValue = false;
      for (int i = 0; i < 2000; ++i) {
        const V3f wi = uniformSphere(rng.uniform2());
        BsdfSample s;
        const float uLobe = rng.uniform();
        const V2f u = rng.uniform2();
        anyValue |= !isBlack(bsdf.eval(wo, wi)) || (bsdf.sample(wo, uLobe, u, s) && !isBlack(s.f));
      }
      EXPECT_EQ(bsdf.reflectsNothing(), !anyValue) << int(type) << " colour " << colour;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Materials, BsdfSampling,
    ::testing::Values(Case{"diffuse", scene::MaterialType::Diffuse, 0.5f, 0, 0.7f},
                      Case{"conductor_r03_normal", scene::MaterialType::Conductor, 0.3f, 0, 0.95f},
                      Case{"conductor_r08_normal", scene::MaterialType::Conductor, 0.8f, 0, 0.95f},
                      Case{"conductor_r08_grazing", scene::MaterialType::Conductor, 0.8f, 0, 0.2f},
                      Case{"plastic_r04", scene::MaterialType::Plastic, 0.4f, 0, 0.6f},
                      Case{"dielectric_r05_outside", scene::MaterialType::Dielectric, 0.5f, 0, 0.7f},
                      Case{"dielectric_r05_inside", scene::MaterialType::Dielectric, 0.5f, 0, -0.9f},
                      Case{"pbr_half_metal", scene::MaterialType::PbrMetalRough, 0.6f, 0.5f, 0.5f}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PixelSampler, DimensionsAreStratifiedOverThePixelsSamples) {
  const int spp = 16;
  std::vector<int> strata1(spp, 0), cellsX(4, 0), cellsY(4, 0);
  for (int s = 0; s < spp; ++s) {
    PixelSampler a(5, 7, s, spp, 3), b(5, 7, s, spp, 3);
    float u = a.uniform();
    V2f v = a.uniform2();
    // Deterministic: the same (pixel, sample, seed) gives the same values.
    EXPECT_EQ(u, b.uniform());
    EXPECT_EQ(v, b.uniform2());
    ++strata1[int(u * spp)];
    ++cellsX[int(v.x * 4)];
    ++cellsY[int(v.y * 4)];
  }
  // One sample per 1D stratum; 2D (CMJ, 4 x 4): four samples in each column and row.
  for (int c : strata1) EXPECT_EQ(c, 1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(cellsX[i], 4);
    EXPECT_EQ(cellsY[i], 4);
  }
}

TEST(PixelSampler, ValuesAreUniformOverPixelsForAnySampleCount) {
  // Uniform marginals for sample counts that are not m x n products (the padded CMJ
  // grid): the mean of u and of u^2 over many pixels is 1/2 and 1/3.
  for (int spp : {3, 7, 17}) {
    double m1 = 0, m2 = 0, v1 = 0, v2 = 0;
    int n = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        for (int s = 0; s < spp; ++s) {
          PixelSampler ps(x, y, s, spp, 0);
          ps.uniform2();  // skip the film dimension
          V2f v = ps.uniform2();
          m1 += v.y, m2 += v.y * v.y, v1 += v.x, v2 += v.x * v.x;
          ++n;
        }
    // Standard error of a mean of n uniforms: 0.29 / sqrt(n) < 0.001 here; 5 of them.
    const double tol = 5 * 0.29 / std::sqrt(double(n));
    EXPECT_NEAR(m1 / n, 0.5, tol) << spp;
    EXPECT_NEAR(v1 / n, 0.5, tol) << spp;
    EXPECT_NEAR(m2 / n, 1.0 / 3.0, tol) << spp;
    EXPECT_NEAR(v2 / n, 1.0 / 3.0, tol) << spp;
  }
}

TEST(Distribution, SamplesFollowTheWeights) {
  Distribution1D d({1.0f, 0.0f, 3.0f});
  EXPECT_FLOAT_EQ(d.discreteProbability(0), 0.25f);
  EXPECT_FLOAT_EQ(d.discreteProbability(1), 0.0f);
  EXPECT_FLOAT_EQ(d.discreteProbability(2), 0.75f);
  int counts[3] = {0, 0, 0};
  Pcg32 rng(7, 8);
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++counts[d.sampleDiscrete(rng.uniform())];
  EXPECT_EQ(counts[1], 0);
  // Binomial standard deviation sqrt(n p (1-p)) ~ 137; allow 5 of them.
  EXPECT_NEAR(counts[2], 0.75 * n, 5 * std::sqrt(n * 0.75 * 0.25));
}

TEST(Distribution, TwoDimensionalPdfIntegratesToOne) {
  std::vector<float> w = {0, 1, 2, 3, 4, 5, 0, 0, 1, 1, 1, 1};  // 4 x 3
  Distribution2D d(w, 4, 3);
  Pcg32 rng(9, 10);
  double sum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    float pdf;
    V2f uv = d.sample(rng.uniform2(), &pdf);
    ASSERT_GT(pdf, 0.0f);
    EXPECT_NEAR(pdf, d.pdf(uv), 1e-4f * pdf);
    sum += 1.0 / pdf;  // E[1/pdf] = area of the support = (weighted cells) / 12
  }
  EXPECT_NEAR(sum / n, 9.0 / 12.0, 0.01);
}

}  // namespace
}  // namespace gt::render

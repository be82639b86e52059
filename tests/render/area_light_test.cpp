// Direct lighting against closed forms: the radiance of a Lambertian plane (albedo rho)
// is rho/pi times its irradiance E. For a polygonal emitter of radiance L, Lambert's
// contour formula gives E exactly: E = L/2 * sum_i angle(a_i, a_i+1) * N.unit(a_i x a_i+1),
// a_i the unit vectors to the polygon's corners. For a point light E = I cos / d^2.
#include <gtest/gtest.h>

#include <cmath>

#include <cstring>
#include <random>

#include "noise/impulse_cache.h"
#include "render/camera.h"
#include "render/lights.h"
#include "render/procedural_materials.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace gt::render::test {
namespace {

double lambertIrradiance(const std::vector<V3f>& corners, const V3f& x, const V3f& n, double L) {
  double sum = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    V3f a = normalize(corners[i] - x), b = normalize(corners[(i + 1) % corners.size()] - x);
    double angle = std::acos(std::clamp(double(dot(a, b)), -1.0, 1.0));
    sum += angle * dot(n, normalize(cross(a, b)));
  }
  return 0.5 * L * std::abs(sum);
}

// A large diffuse floor (z = 0) seen by an orthographic camera at 45 degrees, looking
// past the emitter above the origin so the view rays never cross it.
scene::Scene floorScene(float rho, float orthoHeight) {
  scene::Scene s;
  s.camera.type = scene::CameraType::Orthographic;
  s.camera.orthoHeight = orthoHeight;
  s.camera.cameraToWorld = lookAt(V3f(0, -3, 3), V3f(0, 0, 0));
  int floor = addMaterial(s, scene::MaterialType::Diffuse, C3f(rho));
  addShape(s, geom::makeQuad(20, 20), floor, Imath::M44f());
  return s;
}

V3f floorPoint(const Camera& cam, int x, int y) {
  RayDifferential r = cam.generateRay(V2f(x + 0.5f, y + 0.5f), V2f(0.5f, 0.5f));
  return r.o + r.d * (-r.o.z / r.d.z);
}

TEST(AreaLight, IrradianceOnAPlaneMatchesLambertsFormula) {
  const float rho = 0.5f, L = 4.0f, h = 1.0f;
  scene::Scene s = floorScene(rho, 0.4f);
  int emitter = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.0f), 0.5f, 1.5f, C3f(L));
  // makeQuad faces +Z; rotate it to face the floor.
  Imath::M44f toWorld = rotateX(kPi) * translate(V3f(0, 0, h));
  addShape(s, geom::makeQuad(0.3f, 0.2f), emitter, toWorld);
  std::vector<V3f> corners;
  for (V3f c : {V3f(-0.15f, -0.1f, 0), V3f(0.15f, -0.1f, 0), V3f(0.15f, 0.1f, 0), V3f(-0.15f, 0.1f, 0)}) {
    V3f w;
    toWorld.multVecMatrix(c, w);
    corners.push_back(w);
  }
  const int W = 24, H = 16;
  RenderResult r = render(s, smallOptions(W, H, 64, 3));
  Camera cam(s.camera, W, H);
  double sumRel = 0, sumRel2 = 0;
  int n = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double expected = rho / kPi * lambertIrradiance(corners, floorPoint(cam, x, y), V3f(0, 0, 1), L);
      double rel = r.image.at(x, y, 0) / expected - 1.0;
      sumRel += rel;
      sumRel2 += rel * rel;
      ++n;
    }
  double mean = sumRel / n, sd = std::sqrt(sumRel2 / n - mean * mean);
  // Unbiased estimator: the mean relative error is within 5 standard errors of 0. The
  // 1e-3 allows for the pixel footprint (E is evaluated at the pixel centre while the
  // samples cover the pixel: a second-order effect of size (pixel / h)^2 ~ 3e-4).
  EXPECT_NEAR(mean, 0.0, 5 * sd / std::sqrt(n) + 1e-3);
  // Light sampling of a small, distant emitter has little variance.
  EXPECT_LT(sd, 0.05);
}

TEST(PointLight, IrradianceIsIntensityTimesCosineOverDistanceSquared) {
  const float rho = 0.8f, I = 3.0f;
  // A 0.04-unit window: the pixel jitter then moves E by < 0.1% within a pixel.
  scene::Scene s = floorScene(rho, 0.04f);
  scene::Light light;
  light.type = scene::LightType::Point;
  light.position = V3f(0.2f, 0.1f, 0.7f);
  light.intensity = C3f(I);
  s.lights.push_back(light);
  const int W = 24, H = 16;
  RenderResult r = render(s, smallOptions(W, H, 16, 1));
  Camera cam(s.camera, W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      V3f p = floorPoint(cam, x, y), d = light.position - p;
      double expected = rho / kPi * I * (d.z / length(d)) / dot(d, d);
      // Deterministic (delta light, direct lighting only) up to the pixel jitter.
      EXPECT_NEAR(r.image.at(x, y, 0), expected, 1e-3 * expected) << x << "," << y;
    }
}

}  // namespace
}  // namespace gt::render::test

namespace gt::render::test {
namespace {

TEST(DeltaLights, SpotConeFalloffAndDirectionalIrradiance) {
  scene::Scene s;
  scene::Light spot;
  spot.type = scene::LightType::Spot;
  spot.position = V3f(0, 4, 0);
  spot.direction = V3f(0, -1, 0);
  spot.intensity = C3f(8.0f);
  spot.spotAngle = 30.0f;
  spot.spotFalloff = 10.0f;
  s.lights.push_back(spot);
  scene::Light sun;
  sun.type = scene::LightType::Directional;
  sun.direction = normalize(V3f(1, -2, 0));
  sun.intensity = C3f(3.0f);
  s.lights.push_back(sun);
  EmbreeScene embree(s);
  LightSet lights(s, embree);
  ASSERT_EQ(lights.deltaLightCount(), 2);
  auto spotAt = [&](float degrees) {
    V3f p(4 * std::tan(degrees * kPi / 180), 0, 0);
    LightSample ls;
    return lights.sampleDeltaLight(0, p, ls) ? double(ls.Li.x) * dot(spot.position - p, spot.position - p) : 0.0;
  };
  EXPECT_NEAR(spotAt(0), 8.0, 1e-4);      // intensity x 1/d^2 undone
  EXPECT_NEAR(spotAt(19.5), 8.0, 1e-4);   // inside the inner cone (30 - 10 degrees)
  EXPECT_EQ(spotAt(30.5), 0.0);           // outside the cone
  double mid = spotAt(25.0);              // in the falloff band: strictly between
  EXPECT_GT(mid, 0.5);
  EXPECT_LT(mid, 7.5);
  LightSample ls;
  ASSERT_TRUE(lights.sampleDeltaLight(1, V3f(0, 0, 0), ls));
  EXPECT_TRUE(ls.delta);
  EXPECT_TRUE(std::isinf(ls.distance));
  EXPECT_NEAR(dot(ls.wi, -sun.direction), 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(ls.Li.x, 3.0f);
}

// An area light with a procedural emission slot (Gabor surface noise) sampled with its
// textures deferred: no noise is evaluated until applyTextures, which then gives the bits
// the immediate sample gives (Li, pdf, direction, distance), and a sample that the
// immediate path drops (its textured radiance black) is dropped by applyTextures.
TEST(AreaLight, DeferredEmissionTexturesGiveTheImmediateSample) {
  const scene::Scene s = scene::parseJsonScene(R"({
    "camera": { "look_at": { "from": [0, 3, 3], "to": [0, 0, 0] } },
    "textures": { "glow": { "noise": { "layers": [ { "type": "isotropic", "F0": 0.5, "a": 0.3, "impulses": 8 } ] },
                            "domain": "surface", "scale": 4, "range": 1.0,
                            "colormap": { "stops": [[0, [0, 0, 0]], [0.5, [0, 0, 0]], [1, [1, 0.8, 0.6]]] } } },
    "materials": { "lamp": { "type": "diffuse", "color": 0, "emission": 2, "slots": { "emission": "glow" } } },
    "shapes": [ { "type": "quad", "size": [4, 4], "material": "lamp",
                  "transform": [ { "rotate": { "angle": 90, "axis": [1, 0, 0] } }, { "translate": [0, 2, 0] } ] } ]
  })", "deferred.json", ".");
  EmbreeScene embree(s);
  ProceduralMaterials procedural(s);
  LightSet lights(s, embree, &procedural);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  int contributing = 0, dropped = 0;
  for (int i = 0; i < 2000; ++i) {
    const V3f p(4 * uni(rng) - 2, 0, 4 * uni(rng) - 2);
    const float uSel = uni(rng);
    const V2f u(uni(rng), uni(rng));
    LightSample now, later;
    const bool okNow = lights.sample(p, uSel, u, now);
    const uint64_t before = gabor::detail::threadCellCache().hits() + gabor::detail::threadCellCache().misses();
    const bool okLater = lights.sample(p, uSel, u, later, true);
    EXPECT_EQ(gabor::detail::threadCellCache().hits() + gabor::detail::threadCellCache().misses(), before)
        << "a deferred sample evaluated its emission texture";
    if (!okLater) {
      EXPECT_FALSE(okNow);
      continue;
    }
    EXPECT_TRUE(later.pendingTextures);
    const bool lit = lights.applyTextures(later);
    ASSERT_EQ(lit, okNow) << "sample " << i;
    if (!lit) {
      ++dropped;
      continue;
    }
    ++contributing;
    EXPECT_EQ(std::memcmp(&now.Li, &later.Li, sizeof now.Li), 0) << "sample " << i;
    EXPECT_EQ(now.pdf, later.pdf);
    EXPECT_EQ(now.distance, later.distance);
    EXPECT_EQ(std::memcmp(&now.wi, &later.wi, sizeof now.wi), 0);
  }
  // The map is black below 0.5: both kinds of sample occur.
  EXPECT_GT(contributing, 100);
  EXPECT_GT(dropped, 100);
}

}  // namespace
}  // namespace gt::render::test

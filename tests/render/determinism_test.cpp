// Determinism: every pixel's samples are seeded by the pixel's own coordinates, so the
// image is bit-identical whatever the thread count, tile size or crop window.
#include <gtest/gtest.h>

#include <cstring>

#include "test_scenes.h"

namespace gt::render::test {
namespace {

// Everything the path tracer does: area light, glass, rough metal, plastic, a spot light
// and a constant environment, so every code path draws random numbers.
scene::Scene mixedScene() {
  scene::Scene s;
  s.camera.cameraToWorld = lookAt(V3f(0, 1.5f, 4), V3f(0, 0.3f, 0));
  s.camera.fovY = 40;
  int floor = addMaterial(s, scene::MaterialType::Plastic, C3f(0.6f, 0.5f, 0.4f), 0.3f);
  addShape(s, geom::makeQuad(8, 8), floor, rotateX(-kPi / 2));
  int glass = addMaterial(s, scene::MaterialType::Glass, C3f(1.0f), 0.0f, 1.5f);
  addShape(s, geom::makeSphere(0.5f, 32), glass, translate(V3f(-0.6f, 0.5f, 0)));
  int metal = addMaterial(s, scene::MaterialType::Conductor, C3f(0.9f, 0.6f, 0.3f), 0.3f);
  addShape(s, geom::makeBox(0.6f, 0.6f, 0.6f), metal, translate(V3f(0.7f, 0.3f, 0)));
  int lamp = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.0f), 0.5f, 1.5f, C3f(8.0f));
  addShape(s, geom::makeQuad(1, 1), lamp, rotateX(kPi / 2) * translate(V3f(0, 2.5f, 0)));
  scene::Light spot;
  spot.type = scene::LightType::Spot;
  spot.position = V3f(2, 2, 2);
  spot.direction = normalize(V3f(-1, -1, -1));
  spot.intensity = C3f(5.0f);
  s.lights.push_back(spot);
  s.environment.color = C3f(0.1f, 0.15f, 0.2f);
  return s;
}

bool identical(const io::Image& a, const io::Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

TEST(Determinism, ThreadCountsAndTileSizesGiveIdenticalPixels) {
  scene::Scene s = mixedScene();
  RenderOptions o = smallOptions(40, 30, 4, 6);
  o.threads = 1;
  o.tileSize = 16;
  RenderResult one = render(s, o);
  o.threads = 2;
  o.tileSize = 7;  // tiles that do not divide the image, scheduled in another order
  RenderResult two = render(s, o);
  EXPECT_TRUE(identical(one.image, two.image));
  // Not a degenerate image: something was lit.
  double sum = 0;
  for (int i = 0; i < one.image.width * one.image.height; ++i) sum += one.image.pixels[i * one.image.channels];
  EXPECT_GT(sum, 0.0);
  // A different seed changes the noise.
  o.seed = 1;
  EXPECT_FALSE(identical(one.image, render(s, o).image));
}

TEST(Determinism, CropEqualsTheSameWindowOfTheFullRender) {
  scene::Scene s = mixedScene();
  RenderOptions o = smallOptions(40, 30, 4, 6);
  RenderResult full = render(s, o);
  o.crop = PixelWindow{13, 31, 5, 22};
  RenderResult crop = render(s, o);
  ASSERT_EQ(crop.image.width, 18);
  ASSERT_EQ(crop.image.height, 17);
  for (int y = 0; y < crop.image.height; ++y)
    for (int x = 0; x < crop.image.width; ++x)
      for (int c = 0; c < crop.image.channels; ++c)
        ASSERT_EQ(crop.image.at(x, y, c), full.image.at(x + 13, y + 5, c)) << x << "," << y << "," << c;
}

}  // namespace
}  // namespace gt::render::test

namespace gt::render::test {

// The pixel filter: an emissive quad whose edge lies on a pixel boundary, seen by an
// orthographic camera. With the box filter the pixels next to the edge are exactly lit
// or dark; with a Gaussian of sigma 0.5 px a pixel whose centre is 0.5 px inside the edge
// receives 1 - Phi(1) = 0.159 of its samples from across it.
TEST(PixelFilter, GaussianSpreadsAnEdgeBoxDoesNot) {
  scene::Scene s;
  const int m = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.0f), 0.5f, 1.5f, C3f(1.0f));
  addShape(s, geom::makeQuad(4, 4), m, translate(V3f(-2, 0, -1)));  // covers x in [-4, 0]
  s.camera.type = scene::CameraType::Orthographic;
  s.camera.orthoHeight = 2.0f;
  RenderOptions o;
  o.width = 16, o.height = 16, o.spp = 256, o.maxDepth = 0, o.progress = false;
  const RenderResult box = render(s, o);
  EXPECT_EQ(box.image.at(7, 8, 0), 1.0f);  // left of the edge (x = 0 is the boundary of pixels 7 and 8)
  EXPECT_EQ(box.image.at(8, 8, 0), 0.0f);
  o.pixelFilterSigma = 0.5f;
  const RenderResult gauss = render(s, o);
  // 256 stratified samples: binomial sd sqrt(0.16 0.84 / 256) = 0.023 at most; 0.05.
  EXPECT_NEAR(gauss.image.at(7, 8, 0), 0.841f, 0.05f);
  EXPECT_NEAR(gauss.image.at(8, 8, 0), 0.159f, 0.05f);
  EXPECT_NEAR(gauss.image.at(2, 8, 0), 1.0f, 1e-6f);  // far from the edge: unchanged
}

}  // namespace gt::render::test

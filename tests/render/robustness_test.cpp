// Bad values never reach the film, and textures are looked up as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/texture.h"
#include "test_scenes.h"

namespace gt::render::test {
namespace {

TEST(Film, NonFiniteSamplesAreDroppedAndCounted) {
  // A NaN albedo poisons every path that hits the sphere.
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(std::numeric_limits<float>::quiet_NaN()), 0.5f);
  const int W = 16, H = 16, spp = 4;
  RenderResult r = render(s, smallOptions(W, H, spp, 2));
  EXPECT_GT(r.nonFiniteSamples, 0u);
  EXPECT_LT(r.nonFiniteSamples, uint64_t(W) * H * spp);  // the background is fine
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(r.image.at(x, y, c))) << x << "," << y;
}

TEST(Renderer, RejectsInvalidOptions) {
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(0.5f), 0.5f);
  RenderOptions o = smallOptions(8, 8, 1);
  o.spp = 0;
  EXPECT_THROW(render(s, o), RenderError);
  o = smallOptions(8, 8, 1);
  o.crop = PixelWindow{0, 9, 0, 8};
  EXPECT_THROW(render(s, o), RenderError);
  o = smallOptions(0, 8, 1);
  EXPECT_THROW(render(s, o), RenderError);
}

TEST(Renderer, RejectsOutOfRangeIndices) {
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(0.5f), 0.5f);
  s.meshes[0].indices[5] = 1u << 30;
  try {
    render(s, smallOptions(8, 8, 1));
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

TEST(Texture, BilinearLookupWithRepeatWrap) {
  scene::Texture t;
  t.width = 2;
  t.height = 2;
  t.channels = 3;
  // Top row: black, white; bottom row: red, green.
  t.pixels = {0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 1, 0};
  // Texel centres return the texel; uv (0,0) is the top-left corner.
  EXPECT_FLOAT_EQ(sampleBilinear(t, V2f(0.25f, 0.25f)).x, 0.0f);
  EXPECT_FLOAT_EQ(sampleBilinear(t, V2f(0.75f, 0.25f)).x, 1.0f);
  EXPECT_FLOAT_EQ(sampleBilinear(t, V2f(0.25f, 0.75f)).x, 1.0f);
  EXPECT_FLOAT_EQ(sampleBilinear(t, V2f(0.75f, 0.75f)).y, 1.0f);
  // Half way between the two top texels.
  EXPECT_FLOAT_EQ(sampleBilinear(t, V2f(0.5f, 0.25f)).x, 0.5f);
  // Repeat: one period further is the same value; the seam blends across the wrap.
  EXPECT_FLOAT_EQ(sampleBilinear(t, V2f(1.25f, -0.75f)).x, 0.0f);
  EXPECT_FLOAT_EQ(sampleBilinear(t, V2f(0.0f, 0.25f)).x, 0.5f);
}

TEST(Materials, BaseColourTextureModulatesTheAlbedo) {
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(0.5f), 0.5f);
  scene::Texture t;
  t.width = t.height = 1;
  t.channels = 3;
  t.pixels = {0.2f, 0.4f, 0.8f};
  s.textures.push_back(t);
  s.materials[0].baseColorMap.texture = 0;
  RenderResult r = render(s, smallOptions(16, 16, 1, 1));
  // Centre pixel: albedo AOV = factor x texel.
  EXPECT_FLOAT_EQ(r.image.at(8, 8, 3), 0.1f);
  EXPECT_FLOAT_EQ(r.image.at(8, 8, 4), 0.2f);
  EXPECT_FLOAT_EQ(r.image.at(8, 8, 5), 0.4f);
}

}  // namespace
}  // namespace gt::render::test

namespace gt::render::test {
namespace {

TEST(Renderer, RejectsSingularAndProjectiveTransforms) {
  scene::Scene s = furnaceScene(scene::MaterialType::Diffuse, C3f(0.5f), 0.5f);
  s.shapes[0].name = "flat";
  s.shapes[0].objectToWorld = scale(V3f(1, 0, 1));
  EXPECT_THROW(render(s, smallOptions(8, 8, 1)), RenderError);
  s.shapes[0].objectToWorld = Imath::M44f();
  s.shapes[0].objectToWorld[0][3] = 0.5f;  // projective
  try {
    render(s, smallOptions(8, 8, 1));
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gt::render::test

// Image textures filtered through OpenImageIO's TextureSystem (render/filtered_textures.h):
// large footprints average, tiny ones equal the bilinear lookup, the filter follows the
// footprint's direction, wrap modes and KHR_texture_transform hold, NEAREST stays nearest,
// and renders stay bit-identical across thread counts.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "render/filtered_textures.h"
#include "render/texture.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace gt::render {
namespace {

// An n x n single-channel texture of value f(x, y) (texel indices).
template <class F>
scene::Texture grey(int n, F f) {
  scene::Texture t;
  t.name = "test";
  t.width = t.height = n;
  t.channels = 1;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) t.pixels.push_back(float(f(x, y)));
  return t;
}

scene::Scene withTexture(scene::Texture t) {
  scene::Scene s;
  s.textures.push_back(std::move(t));
  return s;
}

scene::TextureRef ref0() {
  scene::TextureRef r;
  r.texture = 0;
  return r;
}

// A texel-sized checkerboard of 0 and 1 (64 x 64).
scene::Scene checkerboard() { return withTexture(grey(64, [](int x, int y) { return (x + y) & 1; })); }

}  // namespace

TEST(FilteredTextures, LargeFootprintAveragesWhereBilinearAliases) {
  const scene::Scene s = checkerboard();
  const FilteredTextures ft(s);
  const scene::TextureRef r = ref0();
  // A footprint of 16 x 16 texels: the filter reads MIP level 4 or so, where the 2x2-box
  // pyramid of a texel checkerboard is exactly 0.5; OIIO's float weights leave ~1e-6.
  const UvFootprint big{0.25f, 0.0f, 0.0f, 0.25f};
  for (float u : {0.1f, 0.37f, 0.5f, 0.83f}) {
    const V2f uv(u, 0.6f);
    EXPECT_NEAR(sampleTexture(s, r, uv, big, &ft).x, 0.5f, 1e-4f) << u;
    // At a texel centre the bilinear lookup is that texel: 0 or 1.
    const V2f centre((std::floor(u * 64) + 0.5f) / 64, (std::floor(0.6f * 64) + 0.5f) / 64);
    const float b = sampleTexture(s, r, centre).x;
    EXPECT_TRUE(b == 0.0f || b == 1.0f) << b;
    EXPECT_NEAR(sampleTexture(s, r, centre, big, &ft).x, 0.5f, 1e-4f);
  }
  // Without the filter object the same call is the bilinear lookup.
  const V2f c(10.5f / 64, 20.5f / 64);
  EXPECT_EQ(sampleTexture(s, r, c, big, nullptr).x, sampleTexture(s, r, c).x);
}

TEST(FilteredTextures, TinyFootprintEqualsBilinear) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  scene::Texture t;
  t.name = "noise";
  t.width = 37, t.height = 29, t.channels = 4;  // odd sizes: odd MIP levels too
  for (int i = 0; i < t.width * t.height * 4; ++i) t.pixels.push_back(U(rng));
  const scene::Scene s = withTexture(t);
  const FilteredTextures ft(s);
  const scene::TextureRef r = ref0();
  // 1e-4 of a texel: OIIO stays on level 0 with one bilinear probe. Both interpolate the
  // same 4 texels; they differ only in float rounding of the texel coordinate (OIIO in
  // float, ours in double): at u ~ 1, 37 texels, ~4e-6 of a texel, so 1e-4 in value
  // (texel differences are at most 1) is a safe bound that a wrong texel or weight breaks.
  const UvFootprint tiny{1e-4f / 37, 0.0f, 0.0f, 1e-4f / 29};
  float worst = 0;
  for (int i = 0; i < 500; ++i) {
    const V2f uv(U(rng), U(rng));
    const Imath::V4f a = sampleTexture(s, r, uv, tiny, &ft), b = sampleTexture(s, r, uv);
    for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(a[c] - b[c]));
  }
  EXPECT_LT(worst, 1e-4f);
}

TEST(FilteredTextures, AnisotropicFootprintBlursOnlyAlongItsLongAxis) {
  // Stripes 8 texels wide that vary with u only (0 0 ... 1 1 ... across 16 texels).
  const scene::Scene s = withTexture(grey(64, [](int x, int) { return (x / 8) & 1; }));
  const FilteredTextures ft(s);
  const scene::TextureRef r = ref0();
  const V2f uv(12.0f / 64, 0.5f);  // the middle of a 1-stripe (texels 8..15)
  // 16 texels long along the stripes, a quarter texel across: a MIP-mapped isotropic
  // filter would read a level where the stripes are gone (0.5); the anisotropic one
  // keeps the stripe.
  EXPECT_GT(sampleTexture(s, r, uv, {0.25f / 64, 0.0f, 0.0f, 16.0f / 64}, &ft).x, 0.9f);
  // The same footprint across the stripes spans one period: near the mean (0.4 measured:
  // OIIO weighs its probes along the axis by a truncated Gaussian, not a box over
  // exactly one period, so not 0.5 exactly).
  EXPECT_NEAR(sampleTexture(s, r, uv, {16.0f / 64, 0.0f, 0.0f, 0.25f / 64}, &ft).x, 0.5f, 0.15f);
  // Rotating the texture 90 degrees (KHR_texture_transform) turns the footprint with it:
  // the derivatives get the transform's linear part, so the long-along-v footprint now
  // crosses the stripes.
  scene::TextureRef rot = r;
  rot.rotation = float(kPi / 2);
  const UvFootprint alongV{0.25f / 64, 0.0f, 0.0f, 16.0f / 64};
  const UvFootprint turned = transformFootprint(rot, alongV);
  EXPECT_NEAR(std::abs(turned.dudy), 16.0f / 64, 1e-6f);
  EXPECT_NEAR(turned.dvdy, 0.0f, 1e-6f);
  // uv that the rotation maps to the stripe's middle: R(90) (x, y) = (-y, x).
  const V2f pre(0.5f, -12.0f / 64);
  ASSERT_NEAR(transformUv(rot, pre).x, 12.0f / 64, 1e-6f);
  EXPECT_NEAR(sampleTexture(s, rot, pre, alongV, &ft).x, 0.5f, 0.15f);
  // ... and a footprint long along u before the rotation runs along the stripes after it.
  EXPECT_GT(sampleTexture(s, rot, pre, {16.0f / 64, 0.0f, 0.0f, 0.25f / 64}, &ft).x, 0.9f);
  // Scaling (KHR_texture_transform scale 8) widens the footprint eightfold: 2 texels of
  // a texel checkerboard after the transform average towards 0.5, before it 1/4 texel.
  const scene::Scene cb = checkerboard();
  const FilteredTextures fcb(cb);
  scene::TextureRef scaled = r;
  scaled.scale = V2f(8, 8);
  const V2f centre(10.5f / 64 / 8, 20.5f / 64 / 8);
  const float sharp = sampleTexture(cb, scaled, centre, {0.25f / 64 / 64, 0, 0, 0.25f / 64 / 64}, &fcb).x;
  EXPECT_TRUE(sharp < 0.05f || sharp > 0.95f) << sharp;
  const UvFootprint twoTexels{2.0f / 64 / 8, 0.0f, 0.0f, 2.0f / 64 / 8};
  EXPECT_NEAR(sampleTexture(cb, scaled, centre, twoTexels, &fcb).x, 0.5f, 0.15f);
}

TEST(FilteredTextures, WrapModesHold) {
  // A horizontal ramp 0 .. 1 over 16 texels; every row alike.
  const scene::Scene s = withTexture(grey(16, [](int x, int) { return x / 15.0; }));
  const FilteredTextures ft(s);
  const UvFootprint tiny{1e-5f, 0.0f, 0.0f, 1e-5f};
  for (auto mode : {scene::TextureWrap::Repeat, scene::TextureWrap::ClampToEdge, scene::TextureWrap::MirroredRepeat}) {
    scene::TextureRef r = ref0();
    r.wrapS = r.wrapT = mode;
    for (float u : {-2.3f, -0.7f, -0.01f, 0.4f, 1.03f, 1.6f, 2.45f, 7.77f, 1234.56f}) {
      const V2f uv(u, 0.5f);
      EXPECT_NEAR(sampleTexture(s, r, uv, tiny, &ft).x, sampleTexture(s, r, uv).x, 1e-3f)
          << "mode " << int(mode) << " u " << u;
    }
  }
  // A 1.6-texel footprint at the left edge: repeating mixes in the bright right end
  // (texel 15 = 1), clamping only the dark left texels.
  scene::TextureRef clamp = ref0(), repeat = ref0();
  clamp.wrapS = clamp.wrapT = scene::TextureWrap::ClampToEdge;
  const UvFootprint edge{0.1f, 0, 0, 0.1f};
  EXPECT_LT(sampleTexture(s, clamp, V2f(0.02f, 0.5f), edge, &ft).x + 0.1f,
            sampleTexture(s, repeat, V2f(0.02f, 0.5f), edge, &ft).x);
  // Mirrored repeat: u and 2 - u are the same point, also when filtered.
  scene::TextureRef mirror = ref0();
  mirror.wrapS = scene::TextureWrap::MirroredRepeat;
  const UvFootprint mid{0.1f, 0, 0, 0.1f};
  EXPECT_NEAR(sampleTexture(s, mirror, V2f(0.7f, 0.5f), mid, &ft).x, sampleTexture(s, mirror, V2f(1.3f, 0.5f), mid, &ft).x,
              1e-4f);
}

TEST(FilteredTextures, NearestSamplersStayNearest) {
  const scene::Scene s = checkerboard();
  const FilteredTextures ft(s);
  scene::TextureRef r = ref0();
  r.nearest = true;
  for (float u : {0.1f, 0.3f, 0.77f}) {
    const float v = sampleTexture(s, r, V2f(u, 0.4f), {0.25f, 0, 0, 0.25f}, &ft).x;
    EXPECT_TRUE(v == 0.0f || v == 1.0f) << v;
  }
}

namespace {

// A grazing textured floor: a checkerboard base colour under a distant light, seen by a
// low camera, so footprints vary and stretch across the image.
scene::Scene grazingFloor(scene::TextureFilter filter) {
  scene::Scene s;
  s.settings.textureFilter = filter;
  s.camera.cameraToWorld = test::lookAt(V3f(0, 0.4f, 3), V3f(0, 0, -2));
  s.camera.fovY = 40;
  s.textures.push_back(grey(64, [](int x, int y) { return ((x / 2 + y / 2) & 1) ? 0.9 : 0.1; }));
  const int m = test::addMaterial(s, scene::MaterialType::Diffuse, C3f(1.0f));
  s.materials[m].baseColorMap.texture = 0;
  s.materials[m].baseColorMap.scale = V2f(8, 8);
  test::addShape(s, geom::makeQuad(12, 12), m, test::rotateX(-kPi / 2));
  scene::Light sun;
  sun.type = scene::LightType::Directional;
  sun.direction = normalize(V3f(0.3f, -1, -0.2f));
  sun.intensity = C3f(2.0f);
  s.lights.push_back(sun);
  s.environment.color = C3f(0.2f);
  return s;
}

bool identical(const io::Image& a, const io::Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

}  // namespace

TEST(FilteredTextures, RendersAreIdenticalAcrossThreadsAndDifferFromBilinear) {
  const scene::Scene s = grazingFloor(scene::TextureFilter::Anisotropic);
  RenderOptions o = test::smallOptions(48, 32, 2, 3);
  o.threads = 1;
  o.tileSize = 16;
  const RenderResult one = render(s, o);
  o.threads = 2;
  o.tileSize = 5;  // another tiling, scheduled in another order
  const RenderResult two = render(s, o);
  EXPECT_TRUE(identical(one.image, two.image));
  // The setting switches the filter: the bilinear render differs (so this test sees
  // the filtered path).
  const RenderResult bilinear = render(grazingFloor(scene::TextureFilter::Bilinear), o);
  EXPECT_FALSE(identical(one.image, bilinear.image));
}

}  // namespace gt::render

namespace gt::render {

TEST(FilteredTextures, TheSceneSettingParsesAndBadValuesNameThePointer) {
  EXPECT_EQ(scene::parseJsonScene("{}", "a.json", "").settings.textureFilter, scene::TextureFilter::Anisotropic);
  EXPECT_EQ(scene::parseJsonScene(R"({"render": {"texture_filter": "bilinear"}})", "a.json", "").settings.textureFilter,
            scene::TextureFilter::Bilinear);
  try {
    scene::parseJsonScene(R"({"render": {"texture_filter": "ewa"}})", "b.json", "");
    ADD_FAILURE() << "accepted an unknown filter";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: /render/texture_filter: expected \"anisotropic\" or \"bilinear\""),
              std::string::npos)
        << e.what();
  }
}

}  // namespace gt::render

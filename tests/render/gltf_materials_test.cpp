// glTF 2.0 materials in the renderer: texture samplers and KHR_texture_transform,
// metallic-roughness, emissive and normal textures, vertex colours, alpha MASK and
// BLEND, and single-sided culling. Scenes are built in code so each test sees one
// feature; tests/scene/gltf_materials_loader_test.cpp checks the files' side.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "render/bsdf.h"
#include "render/texture.h"
#include "scene/scene_loader.h"
#include "test_env.h"
#include "test_scenes.h"

namespace gt::render {
namespace {

using test::addMaterial;
using test::addShape;
using test::Tracer;

// A w x 1 texture of the given RGBA texels.
scene::Texture strip(const std::vector<Imath::V4f>& texels) {
  scene::Texture t;
  t.name = "strip";
  t.width = int(texels.size());
  t.height = 1;
  t.channels = 4;
  for (const auto& c : texels) t.pixels.insert(t.pixels.end(), {c.x, c.y, c.z, c.w});
  return t;
}

scene::Scene quadScene(scene::Material m) {
  scene::Scene s;
  s.camera.cameraToWorld = test::lookAt(V3f(0, 0, 3), V3f(0, 0, 0));
  s.camera.fovY = 30.0f;
  s.materials.push_back(std::move(m));
  addShape(s, geom::makeQuad(2.0f, 2.0f), 0, Imath::M44f());
  return s;
}

// A hit on the quad at (x, y) seen along -z, as the integrator makes it.
SurfaceHit hitAt(const Tracer& t, float x, float y) {
  SurfaceHit h;
  EXPECT_TRUE(t.trace(V3f(x, y, 3), V3f(0, 0, -1), h)) << x << "," << y;
  return h;
}

}  // namespace

TEST(GltfMaterials, SamplerWrapModesAndTextureTransform) {
  scene::Scene s;
  s.textures.push_back(strip({{0, 0, 0, 1}, {1, 1, 1, 1}, {2, 2, 2, 1}, {3, 3, 3, 1}}));
  scene::TextureRef r;
  r.texture = 0;
  r.nearest = true;
  auto at = [&](float u) { return sampleTexture(s, r, V2f(u, 0.5f)).x; };
  // u = 1.3 is texel 5.2 -> 5 of a 4-texel image.
  EXPECT_EQ(at(1.3f), 1.0f);  // repeat: 5 mod 4
  r.wrapS = scene::TextureWrap::ClampToEdge;
  EXPECT_EQ(at(1.3f), 3.0f);
  EXPECT_EQ(at(-0.7f), 0.0f);
  r.wrapS = scene::TextureWrap::MirroredRepeat;
  EXPECT_EQ(at(1.3f), 2.0f);   // 5 in the mirrored period of 8 is texel 2
  EXPECT_EQ(at(-0.1f), 0.0f);  // -1 mirrors to 0
  // Bilinear between texel centres 1.5 and 2.5 (u = 0.5 is the edge between 1 and 2).
  r.nearest = false;
  r.wrapS = scene::TextureWrap::Repeat;
  EXPECT_NEAR(at(0.5f), 1.5f, 1e-6f);
  // KHR_texture_transform: offset then rotation then scale, as its README's GLSL.
  r.offset = V2f(0.25f, 0.5f);
  r.scale = V2f(2.0f, 3.0f);
  r.rotation = 0.0f;
  EXPECT_NEAR(transformUv(r, V2f(0.1f, 0.1f)).x, 0.45f, 1e-6f);
  EXPECT_NEAR(transformUv(r, V2f(0.1f, 0.1f)).y, 0.8f, 1e-6f);
  r.offset = V2f(0, 0);
  r.scale = V2f(1, 1);
  r.rotation = float(M_PI) / 2.0f;  // (1, 0) -> (cos, sin) = (0, 1)
  EXPECT_NEAR(transformUv(r, V2f(1, 0)).x, 0.0f, 1e-6f);
  EXPECT_NEAR(transformUv(r, V2f(1, 0)).y, 1.0f, 1e-6f);
}

TEST(GltfMaterials, MetallicRoughnessTextureAndVertexColours) {
  scene::Material m;
  m.type = scene::MaterialType::PbrMetalRough;
  m.baseColor = C3f(0.5f, 1.0f, 1.0f);
  m.metallic = 1.0f;
  m.roughness = 0.8f;
  m.metallicRoughnessMap.texture = 0;
  m.metallicRoughnessMap.nearest = true;
  scene::Scene s = quadScene(m);
  s.textures.push_back(strip({{0, 0.25f, 1.0f, 1}, {0, 1.0f, 0.5f, 1}}));  // G roughness, B metallic
  auto& quad = s.meshes[0];
  quad.colors.assign(quad.positions.size(), Imath::V4f(0.5f, 0.25f, 1.0f, 1.0f));
  Tracer t(s, 64, 64);
  const MaterialParams left = resolveMaterial(s, hitAt(t, -0.5f, 0.0f));
  EXPECT_NEAR(left.roughness, 0.8f * 0.25f, 1e-6f);
  EXPECT_NEAR(left.metallic, 1.0f, 1e-6f);
  const MaterialParams right = resolveMaterial(s, hitAt(t, 0.5f, 0.0f));
  EXPECT_NEAR(right.roughness, 0.8f, 1e-6f);
  EXPECT_NEAR(right.metallic, 0.5f, 1e-6f);
  // COLOR_0 multiplies the base colour factor.
  EXPECT_NEAR(left.baseColor.x, 0.25f, 1e-6f);
  EXPECT_NEAR(left.baseColor.y, 0.25f, 1e-6f);
  EXPECT_NEAR(left.baseColor.z, 1.0f, 1e-6f);
}

TEST(GltfMaterials, NormalMapTiltsTheShadingNormalInTheTangentFrame) {
  // Texels encode the tangent-space normals (0.6, 0, 0.8) and (0, 0.6, 0.8). The quad's
  // tangent is +x and its bitangent (towards decreasing v) +y, so the shading normals
  // become 0.6 x + 0.8 z and 0.6 y + 0.8 z; normalTexture.scale 0.5 halves xy first.
  scene::Material m;
  m.normalMap.texture = 0;
  m.normalMap.nearest = true;
  scene::Scene s = quadScene(m);
  s.textures.push_back(strip({{0.8f, 0.5f, 0.9f, 1}, {0.5f, 0.8f, 0.9f, 1}}));
  for (bool fileTangents : {true, false}) {
    if (!fileTangents) s.meshes[0].tangents.clear();  // from dp/du and the sign of -dp/dv
    Tracer t(s, 64, 64);
    SurfaceHit a = hitAt(t, -0.5f, 0.0f), b = hitAt(t, 0.5f, 0.0f);
    resolveMaterial(s, nullptr, a);
    resolveMaterial(s, nullptr, b);
    EXPECT_NEAR(length(a.ns - V3f(0.6f, 0, 0.8f)), 0.0f, 1e-5f) << a.ns << " file tangents " << fileTangents;
    EXPECT_NEAR(length(b.ns - V3f(0, 0.6f, 0.8f)), 0.0f, 1e-5f) << b.ns << " file tangents " << fileTangents;
    EXPECT_NEAR(dot(a.shading.n, a.shading.s), 0.0f, 1e-6f);
  }
  s.materials[0].normalScale = 0.5f;
  Tracer t(s, 64, 64);
  SurfaceHit a = hitAt(t, -0.5f, 0.0f);
  resolveMaterial(s, nullptr, a);
  EXPECT_NEAR(length(a.ns - normalize(V3f(0.3f, 0, 0.8f))), 0.0f, 1e-5f);
}

TEST(GltfMaterials, AlphaMaskCutsAndBlendPassesRaysInProportion) {
  scene::Material m;
  m.alphaMode = scene::AlphaMode::Mask;
  m.alphaCutoff = 0.5f;
  m.baseColorMap.texture = 0;
  m.baseColorMap.nearest = true;
  scene::Scene s = quadScene(m);
  s.textures.push_back(strip({{1, 1, 1, 0.2f}, {1, 1, 1, 0.7f}}));
  {
    Tracer t(s, 64, 64);
    SurfaceHit h;
    EXPECT_FALSE(t.trace(V3f(-0.5f, 0, 3), V3f(0, 0, -1), h));
    EXPECT_TRUE(t.trace(V3f(0.5f, 0, 3), V3f(0, 0, -1), h));
    EXPECT_FALSE(t.embree.occluded(V3f(-0.5f, 0, 3), V3f(0, 0, -1), 10.0f));
    EXPECT_TRUE(t.embree.occluded(V3f(0.5f, 0, 3), V3f(0, 0, -1), 10.0f));
  }
  // Blend with a constant alpha 0.25 (factor 0.5 x texel 0.5): of N rays through
  // random points, a binomial(N, 0.25) number hit; 5 standard deviations of the
  // fraction, sqrt(0.25 x 0.75 / N), bound the test's chance of a false failure.
  s.materials[0].alphaMode = scene::AlphaMode::Blend;
  s.materials[0].alpha = 0.5f;
  s.textures[0] = strip({{1, 1, 1, 0.5f}});
  Tracer t(s, 64, 64);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.9f, 0.9f);
  const int n = 20000;
  int hits = 0, blocked = 0;
  for (int i = 0; i < n; ++i) {
    const V3f o(u(rng), u(rng), 3.0f);
    SurfaceHit h;
    hits += t.trace(o, V3f(0, 0, -1), h);
    blocked += t.embree.occluded(o, V3f(0, 0, -1), 10.0f);
  }
  const double tol = 5.0 * std::sqrt(0.25 * 0.75 / n);
  EXPECT_NEAR(double(hits) / n, 0.25, tol);
  EXPECT_NEAR(double(blocked) / n, 0.25, tol);
  // The same ray makes the same choice: renders stay deterministic.
  SurfaceHit h1, h2;
  EXPECT_EQ(t.trace(V3f(0.1f, 0.2f, 3), V3f(0, 0, -1), h1), t.trace(V3f(0.1f, 0.2f, 3), V3f(0, 0, -1), h2));
}

TEST(GltfMaterials, SingleSidedSurfacesAreInvisibleFromBehindWhateverTheTransform) {
  scene::Material m;
  m.doubleSided = false;
  for (bool turned : {false, true}) {
    scene::Scene s = quadScene(m);
    // Turned half round about y: its front (counter-clockwise side) now faces -z.
    if (turned) s.shapes[0].objectToWorld = test::rotateX(float(M_PI)) * test::translate(V3f(0, 0, 0.5f));
    Tracer t(s, 64, 64);
    const float front = turned ? -3.0f : 3.0f;
    SurfaceHit h;
    EXPECT_TRUE(t.trace(V3f(0.1f, 0.1f, front), V3f(0, 0, -front), h)) << "turned " << turned;
    EXPECT_FALSE(t.trace(V3f(0.1f, 0.1f, -front), V3f(0, 0, front), h)) << "turned " << turned;
    EXPECT_TRUE(t.embree.occluded(V3f(0.1f, 0.1f, front), V3f(0, 0, -front / 3), 10.0f));
    EXPECT_FALSE(t.embree.occluded(V3f(0.1f, 0.1f, -front), V3f(0, 0, front / 3), 10.0f));
  }
}

TEST(GltfMaterials, EmissiveTextureEmitsOnlyWhereItIsBright) {
  // A quad with emissiveFactor 1 and an emissive texture black on the left, white on
  // the right, seen by the camera and lighting a white floor below it. Before, the
  // factor lit the whole quad (the "white blob"). Direct view: the left half must be
  // black and the right half 1. Floor: lit by half the emitting area, so its
  // brightness is half of what a fully white texture gives (to Monte Carlo noise).
  auto render1 = [](bool halfBlack) {
    scene::Scene s;
    s.camera.cameraToWorld = test::lookAt(V3f(0, 0.2f, 4), V3f(0, 0, 0));
    s.camera.fovY = 40.0f;
    scene::Material e;
    e.type = scene::MaterialType::Diffuse;
    e.baseColor = C3f(0.0f);
    e.emission = C3f(1.0f);
    e.emissiveMap.texture = 0;
    e.emissiveMap.nearest = true;
    s.materials.push_back(e);
    s.textures.push_back(strip({halfBlack ? Imath::V4f(0, 0, 0, 1) : Imath::V4f(1), Imath::V4f(1)}));
    addShape(s, geom::makeQuad(1.0f, 1.0f), 0, test::translate(V3f(0, 0.6f, 0)));
    const int floor = addMaterial(s, scene::MaterialType::Diffuse, C3f(0.8f));
    // Floor at y = -0.6 facing up, seen from in front.
    addShape(s, geom::makeQuad(3.0f, 3.0f), floor, test::rotateX(-float(M_PI) / 2) * test::translate(V3f(0, -0.6f, 0)));
    return render(s, test::smallOptions(64, 64, 64, 2)).image;
  };
  const io::Image half = render1(true), full = render1(false);
  double left = 0, right = 0, floorHalf = 0, floorFull = 0;
  int nl = 0, nr = 0, nf = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      // Albedo 0 and every sample at the emitter's depth (~4): wholly on the emitter.
      const bool onQuad = half.at(x, y, 3) == 0.0f && std::abs(half.at(x, y, 9) - 4.0f) < 0.05f;
      if (onQuad && x < 28) left += half.at(x, y, 0), ++nl;
      if (onQuad && x > 36) right += half.at(x, y, 0), ++nr;
      if (std::abs(half.at(x, y, 3) - 0.8f) < 1e-5f) floorHalf += half.at(x, y, 0), floorFull += full.at(x, y, 0), ++nf;
    }
  ASSERT_GT(nl, 20);
  ASSERT_GT(nr, 20);
  ASSERT_GT(nf, 200);
  EXPECT_LT(left / nl, 1e-6);
  EXPECT_NEAR(right / nr, 1.0, 1e-4);
  const double ratio = floorHalf / floorFull;
  std::printf("floor under a half-black emitter: %.3f of the fully white one\n", ratio);
  EXPECT_NEAR(ratio, 0.5, 0.05);
}

}  // namespace gt::render

namespace gt::render {

// scenes/gltf_materials.json renders scenes/meshes/material_tiles.gltf (six tiles, one
// material feature each; see make_material_tiles.py). Each pixel wholly on a tile is
// found from the position AOV (z = 0 on the tile plane), and its tile-local (u, v)
// from x and y; the features are then measured on the EXR's channels.
TEST(GltfMaterials, MaterialTilesFileShowsEachFeature) {
  std::vector<std::string> warnings;
  const scene::Scene s =
      scene::loadScene(std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/gltf_materials.json", &warnings);
  RenderOptions o = optionsFromScene(s);
  o.width = 320;
  o.height = 160;
  o.spp = 8;
  o.progress = false;
  const io::Image img = render(s, o).image;
  struct Sample {
    float u, v, lum, albedoR, albedoG, albedoB;
  };
  // Every sample hit the plane z = 0 (a miss leaves position 0 and depth 0).
  auto onTilePlane = [&](int x, int y) { return std::abs(img.at(x, y, 12)) < 1e-4f && img.at(x, y, 9) > 0.0f; };
  std::vector<Sample> tile[6];
  int minX[6], maxX[6], minY[6], maxY[6];
  for (int i = 0; i < 6; ++i) minX[i] = minY[i] = 1 << 20, maxX[i] = maxY[i] = -1;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float px = img.at(x, y, 10), py = img.at(x, y, 11);
      if (!onTilePlane(x, y)) continue;
      const int i = int(std::lround((px + 3.75f) / 1.5f));
      if (i < 0 || i > 5) continue;
      const float u = px - (-3.75f + 1.5f * i) + 0.5f, v = 1.1f - py;
      if (u < 0.0f || u > 1.0f || v < 0.0f || v > 1.0f) continue;
      minX[i] = std::min(minX[i], x), maxX[i] = std::max(maxX[i], x);
      minY[i] = std::min(minY[i], y), maxY[i] = std::max(maxY[i], y);
      const float lum = (img.at(x, y, 0) + img.at(x, y, 1) + img.at(x, y, 2)) / 3.0f;
      tile[i].push_back({u, v, lum, img.at(x, y, 3), img.at(x, y, 4), img.at(x, y, 5)});
    }
  // (The blended tile, 5, is never wholly hit: 60 % of its samples pass through.)
  for (int i = 0; i < 5; ++i) ASSERT_GT(tile[i].size(), 200u) << "tile " << i;

  // Emissive: radiance 3 (strength 3 x white texel) on the right half, none on the
  // left, whose dark base (0.05) reflects little: before, the factor lit all of it.
  double dark = 0, bright = 0;
  int nd = 0, nb = 0;
  for (const Sample& p : tile[0]) {
    if (p.u < 0.4f) dark += p.lum, ++nd;
    if (p.u > 0.6f) bright += p.lum, ++nb;
  }
  EXPECT_LT(dark / nd, 0.3);
  EXPECT_GT(bright / nb, 2.9);

  // Normal map: four ridges across u light and shade the flat tile. The tangent-space
  // normal's x is -0.8 cos(2 pi 4 u) (normalised) and the sun shines from -x, so the
  // luminance follows +cos(2 pi 4 u) (a correlation of 1 would be perfect; Monte Carlo
  // noise and the constant sky light lower it).
  double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (const Sample& p : tile[1]) {
    const double a = std::cos(2 * M_PI * 4 * p.u), b = p.lum;
    sx += a, sy += b, sxx += a * a, syy += b * b, sxy += a * b;
  }
  const double n1 = double(tile[1].size());
  const double corr = (sxy - sx * sy / n1) / std::sqrt((sxx - sx * sx / n1) * (syy - sy * sy / n1));
  std::printf("normal-mapped tile: correlation of luminance with the ridges' slope %.3f\n", corr);
  EXPECT_GT(corr, 0.4);  // measured 0.56 at 8 spp; a flipped tangent frame gives -0.56, no map ~0

  // Alpha mask: 4 x 4 round holes of radius 0.075 (texture transform scale 2 on a
  // 2 x 2 pattern), 28.3 % of the tile. Pixels of the tile's screen rectangle (2 pixels
  // inside its edges) that do not hit it are the holes; partly covered pixels at the
  // holes' rims count as holes, hence the one-sided allowance.
  int inside = 0, holes = 0;
  for (int y = minY[2] + 2; y <= maxY[2] - 2; ++y)
    for (int x = minX[2] + 2; x <= maxX[2] - 2; ++x) {
      ++inside;
      holes += !onTilePlane(x, y);
    }
  const double holeFraction = double(holes) / inside;
  std::printf("alpha-masked tile: %.3f of its pixels see through (holes cover 0.283)\n", holeFraction);
  EXPECT_GT(holeFraction, 0.22);
  EXPECT_LT(holeFraction, 0.40);

  // COLOR_0: the albedo AOV near the bottom-left corner (red) is red, near the
  // bottom-right (green) green.
  for (const Sample& p : tile[4]) {
    if (p.u < 0.12f && p.v > 0.88f) {
      EXPECT_GT(p.albedoR, 3.0f * p.albedoG) << p.u << "," << p.v;
    }
    if (p.u > 0.88f && p.v > 0.88f) {
      EXPECT_GT(p.albedoG, 3.0f * p.albedoR) << p.u << "," << p.v;
    }
  }
}

}  // namespace gt::render

// Procedural textures: filtered noise on a tilted plane seen by a pinhole camera against
// a supersampled unfiltered reference (Sec. 5.2), colour-map prefiltering, bumps, object
// space, and the JSON slot format.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "config/texture_json.h"
#include "texture/procedural_texture.h"

using namespace gt::tex;
using gabor::Vec3;

namespace {

// A pinhole camera at the origin looking down -z (image 64 x 64, 40 degree fov) at the
// plane through (0, -1, 0) tilted 75 degrees from facing: far pixels see it at grazing
// angles, so the footprint grows and stretches across the image.
struct TiltedPlane {
  int size = 64;
  float tanHalf = std::tan(20.0f * float(M_PI) / 180.0f);
  Vec3 n = gabor::normalize(Vec3{0.0f, std::cos(1.309f), std::sin(1.309f)});
  Vec3 p0{0.0f, -1.0f, -3.0f};
  Vec3 ray(float px, float py) const {
    return gabor::normalize(Vec3{(2 * px / size - 1) * tanHalf, (1 - 2 * py / size) * tanHalf, -1.0f});
  }
  // Hit point of the ray through image position (px, py); false if it misses.
  bool hit(float px, float py, Vec3& p) const {
    const Vec3 d = ray(px, py);
    const float denom = gabor::dot(d, n);
    if (std::abs(denom) < 1e-6f) return false;
    const float t = gabor::dot(p0, n) / denom;
    if (!(t > 0.0f) || t > 500.0f) return false;
    p = t * d;
    return true;
  }
  ShadingPoint point(float px, float py) const {
    ShadingPoint s;
    hit(px, py, s.p);
    Vec3 px1, py1;
    hit(px + 1, py, px1);
    hit(px, py + 1, py1);
    s.n = s.nObject = n;
    s.pObject = s.p;
    s.dpdx = s.dpdxObject = px1 - s.p;  // one pixel step: exact for a plane
    s.dpdy = s.dpdyObject = py1 - s.p;
    return s;
  }
};

NoiseTextureDesc isoNoise(float scale) {
  NoiseTextureDesc d;
  d.noise.layers[0].band = gabor::Band::isotropic(0.0625f);
  d.scale = scale;
  return d;
}

}  // namespace

// The filtered 1-spp image against a supersampled reference: each reference pixel
// integrates the unfiltered noise under the same Gaussian pixel filter (sigma = 0.5 px,
// 24 x 24 samples over +-3 sigma). Filtering must bring the error far below the error of
// an unfiltered 1-spp image.
TEST(ProceduralTexture, FilteredNoiseMatchesSupersampledReference) {
  const TiltedPlane cam;
  NoiseTextureDesc filtered = isoNoise(150.0f);  // 9.4 cycles per unit: 0.3 cycles/px near, aliased far
  NoiseTextureDesc plain = filtered;
  plain.filter = false;
  const NoiseTexture tf(filtered), tu(plain);
  const float sigma = filtered.filterWidth;
  double errFiltered = 0, errPlain = 0, power = 0;
  int pixels = 0;
  for (int j = 30; j < 64; j += 2)  // the plane's part of the image, near and far
    for (int i = 0; i < 64; i += 2) {
      Vec3 centre;
      if (!cam.hit(i + 0.5f, j + 0.5f, centre)) continue;
      double ref = 0, wsum = 0;
      const int n = 24;
      for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
          const float ox = (a + 0.5f) / n * 6 * sigma - 3 * sigma, oy = (b + 0.5f) / n * 6 * sigma - 3 * sigma;
          const double w = std::exp(-(ox * ox + oy * oy) / (2 * sigma * sigma));
          ShadingPoint s = cam.point(i + 0.5f + ox, j + 0.5f + oy);
          ref += w * tu.sample(s, false, false).value;
          wsum += w;
        }
      ref /= wsum;
      const ShadingPoint s = cam.point(i + 0.5f, j + 0.5f);
      const double f = tf.sample(s, false, false).value, u = tu.sample(s, false, false).value;
      errFiltered += (f - ref) * (f - ref);
      errPlain += (u - ref) * (u - ref);
      power += ref * ref;
      ++pixels;
    }
  ASSERT_GT(pixels, 200);
  const double rmseF = std::sqrt(errFiltered / pixels), rmseU = std::sqrt(errPlain / pixels);
  const double sigmaNoise = tf.sigma();
  RecordProperty("rmse_filtered_over_sigma", std::to_string(rmseF / sigmaNoise));
  RecordProperty("rmse_unfiltered_over_sigma", std::to_string(rmseU / sigmaNoise));
  // Eq. 23's isotropic approximation of the filtered kernel and the kernels' truncation
  // at r leave a residual: measured 0.033 sigma against 0.44 sigma unfiltered. Threshold
  // 0.1 sigma, and at most a quarter of the unfiltered error.
  EXPECT_LT(rmseF, 0.1 * sigmaNoise);
  EXPECT_LT(rmseF, 0.25 * rmseU);
}

// Prefiltering the colour map (Hart et al. 1999): where filtering removes most of the
// variance, the colour must approach the map's average over the noise distribution, not
// the map's value at the (near zero) filtered noise.
TEST(ProceduralTexture, PrefilteredColourApproachesTheAverageColour) {
  ProceduralTextureDesc d;
  d.noise = isoNoise(1.0f);
  d.stops = {{0.0f, {0, 0, 0}}, {0.45f, {0, 0, 0}}, {0.55f, {1, 1, 1}}, {1.0f, {1, 1, 1}}};  // a sharp step
  ProceduralTextureDesc naive = d;
  naive.prefilter = false;
  const ProceduralTexture pre(d), raw(naive);
  // A footprint 50 units across, far larger than the kernels (r ~ 20): the filtered
  // noise is ~0; the true pixel colour is the average of a black/white step over the
  // noise, 0.5 by symmetry.
  ShadingPoint s;
  s.p = s.pObject = {3, 4, 0};
  s.n = s.nObject = {0, 0, 1};
  s.dpdx = s.dpdxObject = {50, 0, 0};
  s.dpdy = s.dpdyObject = {0, 50, 0};
  EXPECT_NEAR(pre.color(s).r, 0.5f, 0.02f);
  // The naive lookup sits on the step's ramp around 0.5 too here, so move the step off
  // centre: the average is then far from the map at t = 0.5.
  d.stops = {{0.0f, {0, 0, 0}}, {0.6f, {0, 0, 0}}, {0.65f, {1, 1, 1}}, {1.0f, {1, 1, 1}}};
  naive.stops = d.stops;
  const ProceduralTexture pre2(d), raw2(naive);
  // P(t > 0.625) with t = 0.5 + n / (6 sigma): P(n > 0.75 sigma) = 0.227.
  EXPECT_NEAR(pre2.color(s).r, 0.227f, 0.03f);
  EXPECT_NEAR(raw2.color(s).r, 0.0f, 1e-3f);  // what the unprefiltered map gives: black
  // No footprint: both agree (nothing was removed).
  s.dpdx = s.dpdxObject = {0, 0, 0};
  s.dpdy = s.dpdyObject = {0, 0, 0};
  EXPECT_FLOAT_EQ(pre2.color(s).r, raw2.color(s).r);
}

TEST(ProceduralTexture, BumpTiltsTheNormalAndObjectSpaceFollowsTheObject) {
  ProceduralTextureDesc d;
  d.noise = isoNoise(1.0f);
  d.noise.space = NoiseSpace::Object;
  d.stops = {{0, {0, 0, 0}}, {1, {1, 1, 1}}};
  d.bump = 0.5f;
  const ProceduralTexture tex(d);
  ShadingPoint s;
  s.pObject = {10, 20, 0};
  s.nObject = s.n = {0, 0, 1};
  s.p = {110, -5, 3};  // the object moved: object-space noise does not care
  ShadingPoint moved = s;
  moved.p = {-40, 7, 1};
  EXPECT_EQ(tex.color(s).r, tex.color(moved).r);
  const Vec3 b = tex.bumpedNormal(s);
  EXPECT_NEAR(gabor::length(b), 1.0f, 1e-5f);
  EXPECT_LT(b.z, 1.0f - 1e-6f);  // tilted
  d.bump = 0.0f;
  const ProceduralTexture flat(d);
  EXPECT_EQ(flat.bumpedNormal(s).z, 1.0f);
  // Garbage in, finite colour out.
  ShadingPoint bad = s;
  bad.pObject = {std::nanf(""), 0, 0};
  EXPECT_TRUE(std::isfinite(tex.color(bad).r));
}

TEST(TextureJson, ParsesAndNamesBadFields) {
  using gt::config::ConfigError;
  using gt::config::parseTextureSlot;
  const auto ok = nlohmann::json::parse(R"({
    "noise": {"type": "isotropic", "F0": 0.5, "a": 0.4},
    "domain": "solid", "space": "object", "scale": 2, "direction": "tangent",
    "filter_width": 0.7, "colormap": "marble", "range": 2.5, "bump": 0.01 })");
  const auto d = parseTextureSlot(ok, "/textures/marble");
  EXPECT_EQ(d.noise.domain, NoiseDomain::Solid);
  EXPECT_EQ(d.noise.space, NoiseSpace::Object);
  EXPECT_EQ(d.noise.field, DirectionField::MeshTangent);
  EXPECT_FLOAT_EQ(d.noise.scale, 2.0f);
  EXPECT_FLOAT_EQ(d.noise.filterWidth, 0.7f);
  EXPECT_FLOAT_EQ(d.range, 2.5f);
  EXPECT_EQ(d.stops.size(), ColorMap::builtin("marble").stops().size());
  auto pointerOf = [](const char* text) {
    try {
      parseTextureSlot(nlohmann::json::parse(text), "/textures/t");
    } catch (const ConfigError& e) {
      return e.pointer();
    }
    return std::string("no error");
  };
  EXPECT_EQ(pointerOf(R"({"noise": {}, "colour": 1})"), "/textures/t/colour");
  EXPECT_EQ(pointerOf(R"({"colormap": "gray"})"), "/textures/t/noise");
  EXPECT_EQ(pointerOf(R"({"noise": {"a": -1}})"), "/textures/t/noise/a");
  EXPECT_EQ(pointerOf(R"({"noise": {}, "domain": "volume"})"), "/textures/t/domain");
  EXPECT_EQ(pointerOf(R"({"noise": {}, "space": "skin"})"), "/textures/t/space");
  EXPECT_EQ(parseTextureSlot(nlohmann::json::parse(R"({"noise": {}, "space": "rest"})"), "/t").noise.space,
            NoiseSpace::Rest);
  EXPECT_EQ(pointerOf(R"({"noise": {}, "colormap": "plaid"})"), "/textures/t/colormap");
  EXPECT_EQ(pointerOf(R"({"noise": {}, "colormap": {"stops": [[0, [1,1,1]], [0.5, [0,0,0]]]}})"), "/textures/t/colormap/stops");
  EXPECT_EQ(pointerOf(R"({"noise": {}, "direction": [0, 0, 0]})"), "/textures/t/direction");
  EXPECT_EQ(pointerOf(R"({"noise": {}, "filter_width": -1})"), "/textures/t/filter_width");
}

// Phasor outputs in slots: a filtered phase is refused (pointer and the way out), as are
// bumps of non-value outputs and a range where the output fills the map exactly.
TEST(TextureJson, PhasorOutputsAndWhatTheyRefuse) {
  using gt::config::ConfigError;
  using gt::config::parseTextureSlot;
  auto error = [](const char* text) {
    try {
      parseTextureSlot(nlohmann::json::parse(text), "/textures/t");
    } catch (const ConfigError& e) {
      return std::make_pair(e.pointer(), std::string(e.what()));
    }
    return std::make_pair(std::string("no error"), std::string());
  };
  const auto phase = error(R"({"noise": {"output": "phase"}})");
  EXPECT_EQ(phase.first, "/textures/t/noise/output");
  EXPECT_NE(phase.second.find("\"filter\": false"), std::string::npos) << phase.second;
  EXPECT_NE(phase.second.find("\"profile\": \"saw\""), std::string::npos) << phase.second;
  EXPECT_EQ(error(R"({"noise": {"output": "phase"}, "filter": false})").first, "no error");
  EXPECT_EQ(error(R"({"noise": {"output": "phasor"}, "bump": 0.1})").first, "/textures/t/bump");
  EXPECT_EQ(error(R"({"noise": {"output": "phasor"}, "range": 2})").first, "/textures/t/range");
  EXPECT_EQ(error(R"({"noise": {"output": "intensity"}, "range": 2})").first, "no error");
  EXPECT_EQ(error(R"({"noise": {"type": "perlin", "output": "phase"}})").first, "/textures/t/noise/output");
  // The library refuses the same without the parser.
  NoiseTextureDesc d;
  d.noise.output = gabor::NoiseOutput::Phase;
  EXPECT_THROW(NoiseTexture{d}, gabor::ParamError);
  d.filter = false;
  EXPECT_NO_THROW(NoiseTexture{d});
}

// The slot maps each output onto the colour map: phase (-pi, pi] -> [0, 1), a phasor
// profile [-1, 1] -> [0, 1], intensity [0, range sigma] -> [0, 1]. A black-to-white map
// therefore shows the outputs themselves; the square profile gives only black and white
// (and the 0 of sign(0)), unfiltered.
TEST(ProceduralTexture, OutputsLandOnTheMap) {
  TiltedPlane cam;
  auto texture = [](gabor::NoiseOutput o, gabor::PhasorProfile p, bool filter) {
    ProceduralTextureDesc d;
    d.noise.noise.layers[0].band = gabor::Band::isotropic(60.0f);
    d.noise.noise.layers[0].a = 45.0f;
    d.noise.noise.output = o;
    d.noise.noise.profile = p;
    d.noise.filter = filter;
    d.stops = {{0.0f, {0, 0, 0}}, {1.0f, {1, 1, 1}}};
    return ProceduralTexture(d);
  };
  const ProceduralTexture square = texture(gabor::NoiseOutput::Phasor, gabor::PhasorProfile::Square, false);
  const ProceduralTexture phase = texture(gabor::NoiseOutput::Phase, gabor::PhasorProfile::Sine, false);
  const ProceduralTexture squareF = texture(gabor::NoiseOutput::Phasor, gabor::PhasorProfile::Square, true);
  int extreme = 0, total = 0, greyFar = 0, far = 0;
  for (int j = 0; j < cam.size; ++j)
    for (int i = 0; i < cam.size; ++i) {
      Vec3 p;
      if (!cam.hit(i + 0.5f, j + 0.5f, p)) continue;
      const ShadingPoint s = cam.point(i + 0.5f, j + 0.5f);
      const float v = square.color(s).r;
      extreme += v == 0.0f || v == 1.0f || v == 0.5f;
      ++total;
      // Phase: t = phi / (2 pi) + 0.5 with the unfiltered phasor's phase.
      const float t = phase.color(s).r;
      EXPECT_GE(t, 0.0f);
      EXPECT_LE(t, 1.0f);
      // Where the footprint's std (0.5 px) spans half a period or more (F0 = 60), a plane
      // wave is damped by exp(-2 pi^2 / 4) < 1e-2: the filtered square fades to the middle.
      if (0.5f * std::max(gabor::length(s.dpdx), gabor::length(s.dpdy)) > 0.5f / 60.0f) {
        ++far;
        greyFar += std::abs(squareF.color(s).r - 0.5f) < 0.25f;
      }
    }
  EXPECT_EQ(extreme, total);
  ASSERT_GT(far, 0);
  EXPECT_GT(greyFar, 0.8 * far) << greyFar << " of " << far;
}

// Rest space reads the undeformed surface only: moving the world and object fields (the
// surface deforming) leaves the value unchanged, and a rest-space texture given rest
// fields equal to another point's object fields matches the object-space texture there.
// The bump gradient goes back to world space through restGradientToWorld.
TEST(ProceduralTexture, RestSpaceIgnoresTheDeformedPose) {
  ProceduralTextureDesc d;
  d.noise = isoNoise(1.0f);
  d.noise.space = NoiseSpace::Rest;
  d.stops = {{0, {0, 0, 0}}, {1, {1, 1, 1}}};
  d.bump = 0.5f;
  const ProceduralTexture rest(d);
  d.noise.space = NoiseSpace::Object;
  const ProceduralTexture object(d);

  ShadingPoint s;
  s.pRest = {10, 20, 0};
  s.nRest = {0, 0, 1};
  s.dpdxRest = {0.3f, 0, 0};
  s.dpdyRest = {0, 0.3f, 0};
  s.p = s.pObject = {1, 2, 3};
  s.n = s.nObject = gabor::normalize(Vec3{1, 1, 0});
  ShadingPoint deformed = s;
  deformed.p = deformed.pObject = {-7, 4, 9};
  deformed.n = deformed.nObject = {0, 1, 0};
  EXPECT_EQ(rest.color(s).r, rest.color(deformed).r);

  ShadingPoint asObject;
  asObject.p = {50, 50, 50};
  asObject.pObject = s.pRest;
  asObject.n = asObject.nObject = s.nRest;
  asObject.dpdxObject = s.dpdxRest;
  asObject.dpdyObject = s.dpdyRest;
  EXPECT_EQ(rest.color(s).r, object.color(asObject).r);
  EXPECT_NE(rest.color(s).r, object.color(s).r);  // object space reads the deformed pose

  // A world frame rotated 90 degrees about z from the rest frame (world x = rest y):
  // the bump's tilt rotates with it.
  ShadingPoint rotated = s;
  rotated.n = {0, 0, 1};
  const float M[9] = {0, 1, 0, -1, 0, 0, 0, 0, 1};  // rest-to-world gradient map (transpose of world-to-rest)
  std::copy(M, M + 9, rotated.restGradientToWorld);
  ShadingPoint identity = s;
  identity.n = {0, 0, 1};
  const Vec3 a = rest.bumpedNormal(identity), b = rest.bumpedNormal(rotated);
  EXPECT_LT(a.z, 1.0f - 1e-6f);
  EXPECT_NEAR(b.x, a.y, 1e-5f);
  EXPECT_NEAR(b.y, -a.x, 1e-5f);
  EXPECT_NEAR(b.z, a.z, 1e-5f);
}

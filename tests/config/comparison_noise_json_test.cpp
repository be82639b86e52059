// Comparison-noise specs ({"type": "perlin"}, "sparse_convolution", "wavelet"): parsing,
// canonical form, and errors that name the JSON pointer, alone and inside texture slots;
// Gabor-only callers refuse them.
#include "config/comparison_noise_json.h"

#include <gtest/gtest.h>

#include <cmath>

#include "config/texture_json.h"

using gt::config::ConfigError;
using nlohmann::json;

namespace {

template <typename Parse>
void expectError(Parse parse, const json& j, const std::string& pointer, const std::string& messagePart) {
  SCOPED_TRACE(j.dump());
  try {
    parse(j);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.pointer(), pointer) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(pointer + ": ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(messagePart), std::string::npos) << e.what();
  }
}

void expectPerlinError(const std::string& text, const std::string& pointer, const std::string& messagePart) {
  expectError([](const json& j) { gt::config::parsePerlinSpec(j); }, json::parse(text), pointer, messagePart);
}

}  // namespace

TEST(PerlinJson, MinimalSpecGivesTheDefaults) {
  const json j = json::parse(R"({"type": "perlin"})");
  EXPECT_TRUE(gt::config::isPerlinSpec(j));
  EXPECT_FALSE(gt::config::isPerlinSpec(json::parse(R"({"type": "isotropic"})")));
  EXPECT_FALSE(gt::config::isPerlinSpec(json::object()));
  const gabor::PerlinParams p = gt::config::parsePerlinSpec(j), d;
  EXPECT_EQ(p.seed, d.seed);
  EXPECT_EQ(p.octaves, d.octaves);
  EXPECT_EQ(p.frequency, d.frequency);
  EXPECT_EQ(p.lacunarity, d.lacunarity);
  EXPECT_EQ(p.gain, d.gain);
  EXPECT_EQ(p.fractal, d.fractal);
}

TEST(PerlinJson, FullSpecRoundTrips) {
  const json j = json::parse(R"({"type": "perlin", "seed": 4000000000, "frequency": 0.35, "octaves": 5,
                                 "lacunarity": 2.5, "gain": 0.6, "fractal": "turbulence", "comment": "x"})");
  const gabor::PerlinParams p = gt::config::parsePerlinSpec(j);
  EXPECT_EQ(p.seed, 4000000000u);
  EXPECT_EQ(p.frequency, 0.35f);
  EXPECT_EQ(p.octaves, 5);
  EXPECT_EQ(p.lacunarity, 2.5f);
  EXPECT_EQ(p.gain, 0.6f);
  EXPECT_EQ(p.fractal, gabor::PerlinFractal::Turbulence);
  const json canonical = gt::config::toJson(p);
  EXPECT_EQ(canonical["frequency"].dump(), "0.35");  // shortest decimal, not 0.3499999940395355
  const gabor::PerlinParams q = gt::config::parsePerlinSpec(canonical);
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.frequency, p.frequency);
  EXPECT_EQ(q.lacunarity, p.lacunarity);
  EXPECT_EQ(q.gain, p.gain);
  EXPECT_EQ(q.octaves, p.octaves);
  EXPECT_EQ(q.fractal, p.fractal);
}

TEST(PerlinJson, ImpossibleValuesNameTheirPointer) {
  expectPerlinError(R"({"type": "perlin", "octaves": -1})", "/octaves", "integer in [1, 32]");
  expectPerlinError(R"({"type": "perlin", "octaves": 0})", "/octaves", "integer in [1, 32]");
  expectPerlinError(R"({"type": "perlin", "octaves": 2.5})", "/octaves", "integer in [1, 32]");
  expectPerlinError(R"({"type": "perlin", "octaves": 18446744073709551615})", "/octaves", "integer in [1, 32]");
  expectPerlinError(R"({"type": "perlin", "octaves": "8"})", "/octaves", "integer");
  expectPerlinError(R"({"type": "perlin", "lacunarity": 1})", "/lacunarity", "(1, 16]");
  expectPerlinError(R"({"type": "perlin", "lacunarity": 0.5})", "/lacunarity", "(1, 16]");
  expectPerlinError(R"({"type": "perlin", "gain": 1})", "/gain", "strictly between 0 and 1");
  expectPerlinError(R"({"type": "perlin", "gain": 0})", "/gain", "strictly between 0 and 1");
  expectPerlinError(R"({"type": "perlin", "gain": -0.5})", "/gain", "strictly between 0 and 1");
  expectPerlinError(R"({"type": "perlin", "frequency": 0})", "/frequency", "positive");
  expectPerlinError(R"({"type": "perlin", "frequency": "high"})", "/frequency", "finite number");
  expectPerlinError(R"({"type": "perlin", "frequency": 1e300})", "/frequency", "32-bit float");
  expectPerlinError(R"({"type": "perlin", "frequency": 100000, "octaves": 32})", "/frequency", "highest octave");
  expectPerlinError(R"({"type": "perlin", "seed": -1})", "/seed", "integer in [0, 4294967295]");
  expectPerlinError(R"({"type": "perlin", "fractal": "ridged"})", "/fractal", R"("fbm" or "turbulence")");
  expectPerlinError(R"({"type": "perlin", "K": 1})", "/K", "unknown key (a perlin spec has: type, seed");
  expectPerlinError(R"({"type": "perlin", "comment": 3})", "/comment", "string");
  // NaN cannot be written in JSON, but a programmatic document can hold one.
  json nan = json::parse(R"({"type": "perlin"})");
  nan["frequency"] = std::nan("");
  expectError([](const json& j) { gt::config::parsePerlinSpec(j, "/spec"); }, nan, "/spec/frequency", "finite");
}

TEST(PerlinJson, GaborOnlyCallersAndLayersRefusePerlin) {
  auto gabor = [](const json& j) { gt::config::parseNoiseSpec(j); };
  expectError(gabor, json::parse(R"({"type": "perlin", "octaves": 3})"), "/type", "only a Gabor spec");
  expectError(gabor, json::parse(R"({"layers": [{"type": "perlin"}]})"), "/layers/0/type", "not a layer");
  expectError(gabor, json::parse(R"({"type": "sparse_convolution"})"), "/type", "only a Gabor spec");
  expectError(gabor, json::parse(R"({"layers": [{"type": "sparse_convolution"}]})"), "/layers/0/type", "not a layer");
  expectError(gabor, json::parse(R"({"type": "simplex"})"), "/type", R"(or "perlin", "sparse_convolution" or "wavelet", got "simplex")");
}

TEST(PerlinJson, TextureSlotsTakePerlinSpecs) {
  const json slot = json::parse(R"({"noise": {"type": "perlin", "octaves": 4, "frequency": 3}, "scale": 2,
                                    "colormap": "viridis", "bump": 0.01})");
  const gt::tex::ProceduralTextureDesc d = gt::config::parseTextureSlot(slot, "/textures/rock");
  EXPECT_EQ(d.noise.kind, gt::tex::NoiseKind::Perlin);
  EXPECT_EQ(d.noise.perlin.octaves, 4);
  EXPECT_EQ(d.noise.perlin.frequency, 3.0f);
  EXPECT_EQ(d.noise.scale, 2.0f);
  const gt::tex::ProceduralTextureDesc g = gt::config::parseTextureSlot(json::parse(R"({"noise": {}})"), "/t");
  EXPECT_EQ(g.noise.kind, gt::tex::NoiseKind::Gabor);

  auto parseSlot = [](const json& j) { gt::config::parseTextureSlot(j, "/textures/rock"); };
  expectError(parseSlot, json::parse(R"({"noise": {"type": "perlin", "octaves": 40}})"), "/textures/rock/noise/octaves",
              "integer in [1, 32]");
  expectError(parseSlot, json::parse(R"({"noise": {"type": "perlin", "lacunarity": 0.9}})"),
              "/textures/rock/noise/lacunarity", "(1, 16]");
  expectError(parseSlot, json::parse(R"({"noise": {"type": "perlin", "a": 0.1}})"), "/textures/rock/noise/a",
              "unknown key");
  expectError(parseSlot, json::parse(R"({"noise": {"type": "worley"}})"), "/textures/rock/noise/type",
              R"("wavelet", got "worley")");
}

TEST(SparseConvolutionJson, ParsesRoundTripsAndNamesBadValues) {
  const json j = json::parse(R"({"type": "sparse_convolution", "seed": 5, "radius": 2.5, "impulses": 12})");
  EXPECT_TRUE(gt::config::isSparseConvolutionSpec(j));
  EXPECT_FALSE(gt::config::isPerlinSpec(j));
  const gabor::SparseConvolutionParams p = gt::config::parseSparseConvolutionSpec(j);
  EXPECT_EQ(p.seed, 5u);
  EXPECT_EQ(p.radius, 2.5f);
  EXPECT_EQ(p.impulses, 12.0f);
  const gabor::SparseConvolutionParams q = gt::config::parseSparseConvolutionSpec(gt::config::toJson(p));
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.radius, p.radius);
  EXPECT_EQ(q.impulses, p.impulses);
  const gabor::SparseConvolutionParams d =
      gt::config::parseSparseConvolutionSpec(json::parse(R"({"type": "sparse_convolution"})"));
  EXPECT_EQ(d.radius, gabor::SparseConvolutionParams{}.radius);

  auto parse = [](const json& spec) { gt::config::parseSparseConvolutionSpec(spec); };
  expectError(parse, json::parse(R"({"type": "sparse_convolution", "radius": 0})"), "/radius", "[1e-6, 1e6]");
  expectError(parse, json::parse(R"({"type": "sparse_convolution", "radius": -3})"), "/radius", "[1e-6, 1e6]");
  expectError(parse, json::parse(R"({"type": "sparse_convolution", "impulses": 5000})"), "/impulses", "(0, 2000]");
  expectError(parse, json::parse(R"({"type": "sparse_convolution", "impulses": "many"})"), "/impulses", "finite");
  expectError(parse, json::parse(R"({"type": "sparse_convolution", "octaves": 2})"), "/octaves",
              "unknown key (a sparse_convolution spec has: type, seed, radius, impulses, comment)");
  auto parseSlot = [](const json& slot) { gt::config::parseTextureSlot(slot, "/noises/grain"); };
  expectError(parseSlot, json::parse(R"({"noise": {"type": "sparse_convolution", "radius": 0}})"),
              "/noises/grain/noise/radius", "[1e-6, 1e6]");
  const gt::tex::ProceduralTextureDesc slot = gt::config::parseTextureSlot(
      json::parse(R"({"noise": {"type": "sparse_convolution", "radius": 0.2}, "values": [0.2, 0.6]})"), "/n");
  EXPECT_EQ(slot.noise.kind, gt::tex::NoiseKind::SparseConvolution);
  EXPECT_EQ(slot.noise.sparse.radius, 0.2f);
}

TEST(WaveletJson, ParsesRoundTripsAndNamesBadValues) {
  const json j = json::parse(R"({"type": "wavelet", "seed": 8, "frequency": 0.5, "bands": 3, "gain": 0.6,
                                 "tile_size": 64, "projected": false})");
  EXPECT_TRUE(gt::config::isWaveletSpec(j));
  EXPECT_TRUE(gt::config::isComparisonNoiseSpec(j));
  EXPECT_FALSE(gt::config::isPerlinSpec(j));
  const gabor::WaveletParams p = gt::config::parseWaveletSpec(j);
  EXPECT_EQ(p.seed, 8u);
  EXPECT_EQ(p.frequency, 0.5f);
  EXPECT_EQ(p.bands, 3);
  EXPECT_EQ(p.gain, 0.6f);
  EXPECT_EQ(p.tileSize, 64);
  EXPECT_FALSE(p.projected);
  const gabor::WaveletParams q = gt::config::parseWaveletSpec(gt::config::toJson(p));
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.frequency, p.frequency);
  EXPECT_EQ(q.bands, p.bands);
  EXPECT_EQ(q.gain, p.gain);
  EXPECT_EQ(q.tileSize, p.tileSize);
  EXPECT_EQ(q.projected, p.projected);
  // Weights set the band count; they round-trip too.
  const gabor::WaveletParams w = gt::config::parseWaveletSpec(json::parse(R"({"type": "wavelet", "weights": [1, 0.5, 0.25]})"));
  EXPECT_EQ(w.bands, 3);
  EXPECT_EQ(gt::config::parseWaveletSpec(gt::config::toJson(w)).weights, w.weights);
  const gabor::WaveletParams d = gt::config::parseWaveletSpec(json::parse(R"({"type": "wavelet"})"));
  EXPECT_EQ(d.tileSize, 128);
  EXPECT_TRUE(d.projected);

  auto parse = [](const json& spec) { gt::config::parseWaveletSpec(spec); };
  expectError(parse, json::parse(R"({"type": "wavelet", "bands": 0})"), "/bands", "integer in [1, 24]");
  expectError(parse, json::parse(R"({"type": "wavelet", "bands": 2.5})"), "/bands", "integer in [1, 24]");
  expectError(parse, json::parse(R"({"type": "wavelet", "tile_size": 33})"), "/tile_size", "even integer in [8, 256]");
  expectError(parse, json::parse(R"({"type": "wavelet", "tile_size": 1024})"), "/tile_size", "even integer in [8, 256]");
  expectError(parse, json::parse(R"({"type": "wavelet", "gain": 0})"), "/gain", "(0, 1]");
  expectError(parse, json::parse(R"({"type": "wavelet", "frequency": -1})"), "/frequency", "positive");
  expectError(parse, json::parse(R"({"type": "wavelet", "projected": 1})"), "/projected", "true or false");
  expectError(parse, json::parse(R"({"type": "wavelet", "weights": []})"), "/weights", "array of 1 to 24");
  expectError(parse, json::parse(R"({"type": "wavelet", "weights": [1, -1]})"), "/weights/1", ">= 0");
  expectError(parse, json::parse(R"({"type": "wavelet", "weights": [1, "x"]})"), "/weights/1", "finite number");
  expectError(parse, json::parse(R"({"type": "wavelet", "weights": [1, 1], "bands": 3})"), "/weights",
              "needs one per band (3)");
  expectError(parse, json::parse(R"({"type": "wavelet", "octaves": 2})"), "/octaves",
              "unknown key (a wavelet spec has: type, seed, frequency, bands, gain, weights, tile_size, projected, comment)");
  auto gabor = [](const json& spec) { gt::config::parseNoiseSpec(spec); };
  expectError(gabor, json::parse(R"({"type": "wavelet"})"), "/type", "only a Gabor spec");
  expectError(gabor, json::parse(R"({"layers": [{"type": "wavelet"}]})"), "/layers/0/type", "not a layer");
  auto parseSlot = [](const json& slot) { gt::config::parseTextureSlot(slot, "/textures/w"); };
  expectError(parseSlot, json::parse(R"({"noise": {"type": "wavelet", "bands": 99}})"), "/textures/w/noise/bands",
              "integer in [1, 24]");
  const gt::tex::ProceduralTextureDesc slot = gt::config::parseTextureSlot(
      json::parse(R"({"noise": {"type": "wavelet", "frequency": 4, "bands": 2}, "colormap": "viridis"})"), "/w");
  EXPECT_EQ(slot.noise.kind, gt::tex::NoiseKind::Wavelet);
  EXPECT_EQ(slot.noise.wavelet.frequency, 4.0f);
  EXPECT_EQ(slot.noise.wavelet.bands, 2);
}

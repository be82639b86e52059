#include "config/noise_json.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using gt::config::ConfigError;
using nlohmann::json;

namespace {

// Parses and expects a ConfigError whose pointer and message are as given.
void expectError(const std::string& text, const std::string& pointer, const std::string& messagePart,
                 const std::string& prefix = "") {
  SCOPED_TRACE(text);
  try {
    gt::config::parseNoiseSpec(json::parse(text), prefix);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.pointer(), pointer) << e.what();
    const std::string shown = pointer.empty() ? "(root)" : pointer;
    EXPECT_EQ(std::string(e.what()).rfind(shown + ": ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(messagePart), std::string::npos) << e.what();
  }
}

bool sameLayer(const gabor::LayerParams& a, const gabor::LayerParams& b) {
  return a.weight == b.weight && a.K == b.K && a.a == b.a && a.impulses == b.impulses && a.band.type == b.band.type &&
         a.band.F0min == b.band.F0min && a.band.F0max == b.band.F0max && a.band.w0min == b.band.w0min &&
         a.band.w0max == b.band.w0max;
}

bool same(const gabor::NoiseParams& a, const gabor::NoiseParams& b) {
  if (a.layers.size() != b.layers.size()) return false;
  for (std::size_t i = 0; i < a.layers.size(); ++i)
    if (!sameLayer(a.layers[i], b.layers[i])) return false;
  return a.mode == b.mode && a.seed == b.seed && a.period == b.period && a.tileSize == b.tileSize &&
         a.cutoff == b.cutoff && a.window == b.window && a.stratified == b.stratified && a.output == b.output &&
         a.profile == b.profile;
}

class TempFile {
 public:
  TempFile(const std::string& name, const std::string& contents)
      : path_((std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "-" + name)).string()) {
    std::ofstream(path_) << contents;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

TEST(NoiseJson, EmptySpecGivesTheDefaults) {
  const gabor::NoiseParams p = gt::config::parseNoiseSpec(json::object());
  EXPECT_TRUE(same(p, gabor::NoiseParams{}));
  // The authors' example (params.h defaults).
  ASSERT_EQ(p.layers.size(), 1u);
  EXPECT_EQ(p.layers[0].K, 1.0f);
  EXPECT_EQ(p.layers[0].a, 0.05f);
  EXPECT_EQ(p.layers[0].band.F0min, 0.0625f);
  EXPECT_NEAR(p.layers[0].band.w0min, M_PI / 4, 1e-7);
  EXPECT_EQ(p.layers[0].impulses, 64.0f);
  EXPECT_EQ(p.mode, gabor::EvalMode::Classic);
}

TEST(NoiseJson, TopLevelLayerEqualsLayersArray) {
  const auto a = gt::config::parseNoiseSpec(json::parse(R"({"type":"isotropic","F0":0.1,"a":0.02,"K":2})"));
  const auto b = gt::config::parseNoiseSpec(json::parse(R"({"layers":[{"type":"isotropic","F0":0.1,"a":0.02,"K":2}]})"));
  EXPECT_TRUE(same(a, b));
  EXPECT_EQ(a.layers[0].band.type, gabor::BandType::Isotropic);
  EXPECT_EQ(a.layers[0].band.w0min, 0.0f);
  EXPECT_NEAR(a.layers[0].band.w0max, 2 * M_PI, 1e-6);
}

TEST(NoiseJson, FullSpecRoundTrips) {
  gabor::NoiseParams p;
  p.mode = gabor::EvalMode::Fast;
  p.seed = 4294967295u;
  p.tileSize = 256.0f;
  p.cutoff = 0.01f;
  p.window = true;
  p.stratified = true;
  p.layers = {gabor::LayerParams{0.7f, 1.3f, 0.031f, 17.0f, gabor::Band::anisotropic(0.1f, -0.3f)},
              gabor::LayerParams{-0.2f, 2.0f, 0.07f, 40.5f, gabor::Band::isotropic(0.03f)},
              gabor::LayerParams{1.0f, 0.5f, 0.05f, 64.0f, gabor::Band::sector(0.02f, 0.08f, 0.1f, 1.7f)}};
  const json j = gt::config::toJson(p);
  const gabor::NoiseParams back = gt::config::parseNoiseSpec(json::parse(j.dump()));
  EXPECT_TRUE(same(p, back)) << j.dump(2);
  // Canonical floats are the shortest decimals: 0.031, not 0.03099999949336052.
  EXPECT_EQ(j["layers"][0]["a"].dump(), "0.031");
  EXPECT_FALSE(j["layers"][1].contains("omega0"));
  EXPECT_EQ(j["layers"][2]["F0"], json::parse("[0.02, 0.08]"));
  // And the canonical form is a fixed point.
  EXPECT_EQ(gt::config::toJson(back), j);
}

TEST(NoiseJson, PeriodRoundTrips) {
  gabor::NoiseParams p;
  p.period = 12;
  EXPECT_EQ(gt::config::parseNoiseSpec(gt::config::toJson(p)).period, 12u);
}

TEST(NoiseJson, UnknownKeysNameTheirPointer) {
  expectError(R"({"colour": 1})", "/colour", "unknown key");
  expectError(R"({"layers":[{"a":0.1},{"colour": 1}]})", "/layers/1/colour", "unknown key");
  expectError(R"({"we/ird~key": 1})", "/we~1ird~0key", "unknown key");  // RFC 6901 escapes
}

TEST(NoiseJson, WrongTypesAreRejected) {
  expectError(R"({"mode": "quick"})", "/mode", R"(must be "classic" or "fast", got "quick")");
  expectError(R"({"mode": 1})", "/mode", "got 1");
  expectError(R"({"seed": "1"})", "/seed", "must be an integer");
  expectError(R"({"seed": 1.5})", "/seed", "must be an integer");
  expectError(R"({"seed": -1})", "/seed", "must be an integer");
  expectError(R"({"seed": 4294967296})", "/seed", "must be an integer");
  expectError(R"({"window": 1})", "/window", "must be true or false");
  expectError(R"({"K": "big"})", "/K", "must be a positive finite number");
  expectError(R"({"layers": {}})", "/layers", "non-empty array");
  expectError(R"({"layers": []})", "/layers", "non-empty array");
  expectError(R"({"layers": [3]})", "/layers/0", "must be an object");
  expectError(R"({"type": "round"})", "/type", R"(got "round")");
  expectError(R"({"comment": 3})", "/comment", "must be a string");
  expectError(R"(7)", "", "must be a JSON object");
}

TEST(NoiseJson, BadValuesNameTheirPointer) {
  expectError(R"({"layers":[{"a":0.1},{"a":-2}]})", "/layers/1/a", "must be a positive finite number, got -2");
  expectError(R"({"a": 0})", "/a", "positive");
  expectError(R"({"impulses": -1})", "/impulses", "positive");
  expectError(R"({"F0": -0.1})", "/F0", "non-negative");
  expectError(R"({"cutoff": 1})", "/cutoff", "strictly between 0 and 1");
  expectError(R"({"cutoff": 0})", "/cutoff", "strictly between 0 and 1");
  expectError(R"({"tile_size": -5})", "/tile_size", "non-negative");
  // Finite doubles that a 32-bit float cannot hold.
  expectError(R"({"K": 1e300})", "/K", "out of range for a 32-bit float");
  expectError(R"({"a": 1e-300})", "/a", "too small for a 32-bit float");
}

TEST(NoiseJson, ValidateErrorsKeepTheUsersPointers) {
  // These come from gabor::validate (field "/layers/0/..."), mapped back onto the user's
  // single-layer spec.
  expectError(R"({"impulses": 1e6})", "/impulses", "at most");
  expectError(R"({"layers":[{"impulses": 1e6}]})", "/layers/0/impulses", "at most");
  expectError(R"({"period": 4, "tile_size": 100})", "/tile_size", "not both");
  // Found by fuzzing (fuzz/corpus/noise_spec/regression-tile-cells.json): a tile of more
  // cells than the grid allows passed the parser and threw later, in the noise's
  // constructor; it is now refused here, naming the layer.
  expectError(R"({"tile_size": 2e6, "layers": [{"a": 0.02}, {"a": 64}]})", "/tile_size",
              "more than 65536 cells per tile side for layer 1");
  expectError(R"({"window": true})", "/window", "fast mode");
  expectError(R"({"type":"sector","F0":[0.2,0.1],"omega0":[0,1]})", "/F0", "range is empty");
}

TEST(NoiseJson, BandShapeDependsOnTheType) {
  expectError(R"({"type":"isotropic","omega0":1})", "/omega0", "not allowed for an isotropic layer");
  expectError(R"({"F0":[0.1,0.2]})", "/F0", "must be a number for an anisotropic layer");
  expectError(R"({"type":"sector","F0":0.1,"omega0":[0,1]})", "/F0", "[min, max]");
  expectError(R"({"type":"sector","F0":[0.1],"omega0":[0,1]})", "/F0", "[min, max]");
  expectError(R"({"type":"sector","F0":[0.1,-1],"omega0":[0,1]})", "/F0/1", "non-negative");
  expectError(R"({"type":"sector","omega0":[0,1]})", "/F0", "required for a sector layer");
  const auto p = gt::config::parseNoiseSpec(json::parse(R"({"type":"sector","F0":[0.05,0.1],"omega0":[0,1.5]})"));
  EXPECT_EQ(p.layers[0].band.type, gabor::BandType::Sector);
  EXPECT_EQ(p.layers[0].band.F0max, 0.1f);
  EXPECT_EQ(p.layers[0].band.w0max, 1.5f);
}

TEST(NoiseJson, LayerKeysAndLayersAreExclusive) {
  expectError(R"({"K": 2, "layers":[{}]})", "/K", "not both");
}

TEST(NoiseJson, PrefixIsPrependedToEveryPointer) {
  expectError(R"({"layers":[{"a":-1}]})", "/objects/2/noise/layers/0/a", "positive", "/objects/2/noise");
  expectError(R"({"impulses": 1e6})", "/objects/2/noise/impulses", "at most", "/objects/2/noise");
  expectError(R"({"x": 1})", "/objects/2/noise/x", "unknown key", "/objects/2/noise");
}

TEST(NoiseJsonText, SyntaxErrorsGiveLineAndColumn) {
  try {
    gt::config::parseJsonText("{\n  \"a\": 0.1,\n  \"K\": tru\n}\n", "noise.json");
    FAIL();
  } catch (const ConfigError& e) {
    // The lexer stops on the character after "tru": line 3, column 11.
    EXPECT_EQ(std::string(e.what()).rfind("noise.json:3:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("syntax error"), std::string::npos) << e.what();
  }
  try {
    gt::config::parseJsonText("", "empty.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("empty.json:1:1: syntax error", 0), 0u) << e.what();
  }
}

TEST(NoiseJsonText, NumberOverflowIsLocated) {
  try {
    gt::config::parseJsonText("{\n \"a\": 1e309}", "big.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("big.json:2:7: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("1e309"), std::string::npos) << e.what();
  }
}

TEST(NoiseJsonText, DuplicateKeysAreErrors) {
  try {
    gt::config::parseJsonText(R"({"layers":[{"a":1},{"K":1,"K":2}]})", "dup.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.pointer(), "/layers/1/K");
    EXPECT_EQ(std::string(e.what()), "dup.json: /layers/1/K: duplicate key");
  }
  // The same key in different objects is fine.
  EXPECT_NO_THROW(gt::config::parseJsonText(R"({"layers":[{"a":1},{"a":2}], "x":{"a":3}})", "ok.json"));
}

TEST(NoiseJsonFile, ErrorsNameTheFile) {
  const TempFile bad("bad-layer.json", "{\n  \"layers\": [ {\"a\": 0.05}, {\"a\": -2} ]\n}\n");
  try {
    gt::config::loadNoiseSpecFile(bad.path());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), bad.path() + ": /layers/1/a: must be a positive finite number, got -2");
  }
  const TempFile syntax("syntax.json", "{\n  \"layers\": [ {\"a\": 0.05} {\"a\": 2} ]\n}\n");
  try {
    gt::config::loadNoiseSpecFile(syntax.path());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(syntax.path() + ":2:27: syntax error: ", 0), 0u) << e.what();
  }
  const std::string missing = (std::filesystem::temp_directory_path() / "no-such-spec.json").string();
  try {
    gt::config::loadNoiseSpecFile(missing);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open '" + missing + "'");
  }
}

TEST(NoiseJsonFile, GoodFileLoads) {
  const TempFile good("good.json", R"({"comment": "stripes", "mode": "fast", "seed": 7, "a": 0.02})");
  const auto p = gt::config::loadNoiseSpecFile(good.path());
  EXPECT_EQ(p.mode, gabor::EvalMode::Fast);
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.layers[0].a, 0.02f);
}

// Phasor outputs (noise/phasor.h): parsed, round-tripped, and refused where meaningless.
TEST(NoiseJson, OutputsAndProfiles) {
  const gabor::NoiseParams p = gt::config::parseNoiseSpec(json::parse(R"({"output": "phasor", "profile": "saw"})"));
  EXPECT_EQ(p.output, gabor::NoiseOutput::Phasor);
  EXPECT_EQ(p.profile, gabor::PhasorProfile::Saw);
  EXPECT_TRUE(same(gt::config::parseNoiseSpec(gt::config::toJson(p)), p));
  for (const char* o : {"value", "phase", "intensity"}) {
    const gabor::NoiseParams q = gt::config::parseNoiseSpec(json{{"output", o}});
    EXPECT_EQ(gabor::toString(q.output), std::string(o));
    EXPECT_TRUE(same(gt::config::parseNoiseSpec(gt::config::toJson(q)), q));
  }
  EXPECT_FALSE(gt::config::toJson(gabor::NoiseParams{}).contains("output"));  // the default stays implicit
  expectError(R"({"output": "real"})", "/output", "must be \"value\", \"phase\", \"intensity\" or \"phasor\"");
  expectError(R"({"output": 1})", "/output", "must be");
  expectError(R"({"output": "phasor", "profile": "triangle"})", "/profile", "\"sine\", \"square\" or \"saw\"");
  expectError(R"({"profile": "square"})", "/profile", "only for \"output\": \"phasor\"");
  expectError(R"({"output": "phase", "profile": "square"})", "/profile", "only for");
}

#include "config/comparison_noise_json.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace gt::config {
namespace {

using nlohmann::json;

const char* const kPerlinKeys[] = {"type", "seed", "frequency", "octaves", "lacunarity", "gain", "fractal", "comment"};
const char* const kSparseKeys[] = {"type", "seed", "radius", "impulses", "comment"};
const char* const kWaveletKeys[] = {"type",      "seed",      "frequency", "bands",  "gain",
                                    "weights",   "tile_size", "projected", "comment"};

template <std::size_t N>
std::string keyList(const char* const (&keys)[N]) {
  std::string s;
  for (const char* k : keys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

bool hasType(const json& spec, const char* type) {
  return spec.is_object() && spec.contains("type") && spec["type"].is_string() && spec["type"] == type;
}

[[noreturn]] void fail(const std::string& pointer, const std::string& what) {
  throw ConfigError(pointer, (pointer.empty() ? std::string("(root)") : pointer) + ": " + what);
}

std::string got(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// A finite number that fits a 32-bit float (range checks are gabor::validate's).
float number(const json& v, const std::string& at) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) fail(at, "must be a finite number, got " + got(v));
  const double d = v.get<double>();
  if (std::fabs(d) > double(FLT_MAX)) fail(at, "out of range for a 32-bit float, got " + got(v));
  if (d != 0.0 && float(d) == 0.0f) fail(at, "too small for a 32-bit float, got " + got(v));
  return float(d);
}

// Unknown keys and a non-string comment.
template <std::size_t N>
void checkKeys(const json& j, const std::string& prefix, const char* const (&keys)[N], const char* what) {
  for (const auto& item : j.items()) {
    bool known = false;
    for (const char* k : keys) known = known || item.key() == k;
    if (!known)
      fail(prefix + "/" + pointerToken(item.key()),
           std::string("unknown key (a ") + what + " spec has: " + keyList(keys) + ")");
  }
  if (j.contains("comment") && !j["comment"].is_string())
    fail(prefix + "/comment", "must be a string, got " + got(j["comment"]));
}

uint32_t seed(const json& v, const std::string& at) {
  const bool integer = v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
  if (!integer || v.get<uint64_t>() > 0xFFFFFFFFull) fail(at, "must be an integer in [0, 4294967295], got " + got(v));
  return uint32_t(v.get<uint64_t>());
}

}  // namespace

bool isPerlinSpec(const json& spec) { return hasType(spec, "perlin"); }
bool isSparseConvolutionSpec(const json& spec) { return hasType(spec, "sparse_convolution"); }
bool isWaveletSpec(const json& spec) { return hasType(spec, "wavelet"); }
bool isComparisonNoiseSpec(const json& spec) {
  return isPerlinSpec(spec) || isSparseConvolutionSpec(spec) || isWaveletSpec(spec);
}

gabor::PerlinParams parsePerlinSpec(const json& j, const std::string& prefix) {
  if (!isPerlinSpec(j)) fail(prefix + "/type", "a Perlin spec needs \"type\": \"perlin\"");
  checkKeys(j, prefix, kPerlinKeys, "perlin");
  gabor::PerlinParams p;
  if (j.contains("seed")) p.seed = seed(j["seed"], prefix + "/seed");
  if (j.contains("octaves")) {
    const json& v = j["octaves"];
    const std::string range = "[1, " + std::to_string(gabor::kMaxPerlinOctaves) + "]";
    if (!v.is_number_integer() || v.get<int64_t>() < 1 || v.get<int64_t>() > gabor::kMaxPerlinOctaves ||
        (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(gabor::kMaxPerlinOctaves)))
      fail(prefix + "/octaves", "must be an integer in " + range + ", got " + got(v));
    p.octaves = int(v.get<int64_t>());
  }
  if (j.contains("frequency")) p.frequency = number(j["frequency"], prefix + "/frequency");
  if (j.contains("lacunarity")) p.lacunarity = number(j["lacunarity"], prefix + "/lacunarity");
  if (j.contains("gain")) p.gain = number(j["gain"], prefix + "/gain");
  if (j.contains("fractal")) {
    const json& v = j["fractal"];
    if (v == "fbm") p.fractal = gabor::PerlinFractal::Fbm;
    else if (v == "turbulence") p.fractal = gabor::PerlinFractal::Turbulence;
    else fail(prefix + "/fractal", "must be \"fbm\" or \"turbulence\", got " + got(v));
  }
  try {
    gabor::validate(p);
  } catch (const gabor::ParamError& e) {
    fail(prefix + e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  return p;
}

json toJson(const gabor::PerlinParams& p) {
  json j;
  j["type"] = "perlin";
  j["seed"] = p.seed;
  j["frequency"] = asDouble(p.frequency);
  j["octaves"] = p.octaves;
  j["lacunarity"] = asDouble(p.lacunarity);
  j["gain"] = asDouble(p.gain);
  j["fractal"] = gabor::toString(p.fractal);
  return j;
}

gabor::SparseConvolutionParams parseSparseConvolutionSpec(const json& j, const std::string& prefix) {
  if (!isSparseConvolutionSpec(j))
    fail(prefix + "/type", "a sparse convolution spec needs \"type\": \"sparse_convolution\"");
  checkKeys(j, prefix, kSparseKeys, "sparse_convolution");
  gabor::SparseConvolutionParams p;
  if (j.contains("seed")) p.seed = seed(j["seed"], prefix + "/seed");
  if (j.contains("radius")) p.radius = number(j["radius"], prefix + "/radius");
  if (j.contains("impulses")) p.impulses = number(j["impulses"], prefix + "/impulses");
  try {
    gabor::validate(p);
  } catch (const gabor::ParamError& e) {
    fail(prefix + e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  return p;
}

json toJson(const gabor::SparseConvolutionParams& p) {
  json j;
  j["type"] = "sparse_convolution";
  j["seed"] = p.seed;
  j["radius"] = asDouble(p.radius);
  j["impulses"] = asDouble(p.impulses);
  return j;
}

namespace {
// An integer in [lo, hi] (JSON integers only: 2.5 and "8" are refused).
int integer(const json& v, const std::string& at, int64_t lo, int64_t hi, const std::string& what) {
  const bool ok = v.is_number_integer() && !(v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(hi)) &&
                  v.get<int64_t>() >= lo && v.get<int64_t>() <= hi;
  if (!ok) fail(at, "must be " + what + ", got " + got(v));
  return int(v.get<int64_t>());
}
}  // namespace

gabor::WaveletParams parseWaveletSpec(const json& j, const std::string& prefix) {
  if (!isWaveletSpec(j)) fail(prefix + "/type", "a wavelet spec needs \"type\": \"wavelet\"");
  checkKeys(j, prefix, kWaveletKeys, "wavelet");
  gabor::WaveletParams p;
  if (j.contains("seed")) p.seed = seed(j["seed"], prefix + "/seed");
  if (j.contains("frequency")) p.frequency = number(j["frequency"], prefix + "/frequency");
  if (j.contains("gain")) p.gain = number(j["gain"], prefix + "/gain");
  if (j.contains("weights")) {
    const json& w = j["weights"];
    if (!w.is_array() || w.empty() || w.size() > std::size_t(gabor::kMaxWaveletBands))
      fail(prefix + "/weights", "must be an array of 1 to " + std::to_string(gabor::kMaxWaveletBands) +
                                    " band weights, got " + got(w));
    for (std::size_t i = 0; i < w.size(); ++i) p.weights.push_back(number(w[i], prefix + "/weights/" + std::to_string(i)));
    p.bands = int(p.weights.size());
  }
  if (j.contains("bands"))
    p.bands = integer(j["bands"], prefix + "/bands", 1, gabor::kMaxWaveletBands,
                      "an integer in [1, " + std::to_string(gabor::kMaxWaveletBands) + "]");
  if (j.contains("tile_size"))
    p.tileSize = integer(j["tile_size"], prefix + "/tile_size", gabor::kMinWaveletTile, gabor::kMaxWaveletTile,
                         "an even integer in [" + std::to_string(gabor::kMinWaveletTile) + ", " +
                             std::to_string(gabor::kMaxWaveletTile) + "]");
  if (j.contains("projected")) {
    if (!j["projected"].is_boolean()) fail(prefix + "/projected", "must be true or false, got " + got(j["projected"]));
    p.projected = j["projected"].get<bool>();
  }
  try {
    gabor::validate(p);
  } catch (const gabor::ParamError& e) {
    fail(prefix + e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  return p;
}

json toJson(const gabor::WaveletParams& p) {
  json j;
  j["type"] = "wavelet";
  j["seed"] = p.seed;
  j["frequency"] = asDouble(p.frequency);
  j["bands"] = p.bands;
  j["gain"] = asDouble(p.gain);
  if (!p.weights.empty()) {
    j["weights"] = json::array();
    for (float w : p.weights) j["weights"].push_back(asDouble(w));
  }
  j["tile_size"] = p.tileSize;
  j["projected"] = p.projected;
  return j;
}

}  // namespace gt::config

#include "config/texture_json.h"

#include "config/comparison_noise_json.h"
#include "noise/phasor.h"

#include <cmath>
#include <stdexcept>

namespace gt::config {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& at, const std::string& what) { throw ConfigError(at, at + ": " + what); }

float number(const json& v, const std::string& at) {
  if (!v.is_number()) fail(at, "must be a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::abs(d) > 3.4e38) fail(at, "must be a finite number, got " + v.dump());
  return float(d);
}

gabor::Vec3 vec3(const json& v, const std::string& at) {
  if (!v.is_array() || v.size() != 3) fail(at, "must be an array of 3 numbers, got " + v.dump());
  return {number(v[0], at + "/0"), number(v[1], at + "/1"), number(v[2], at + "/2")};
}

std::vector<gt::tex::ColorStop> parseStops(const json& j, const std::string& at) {
  if (!j.is_array()) fail(at, "must be an array of [position, [r, g, b]] pairs");
  std::vector<gt::tex::ColorStop> stops;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string si = at + "/" + std::to_string(i);
    const json& s = j[i];
    if (!s.is_array() || s.size() != 2) fail(si, "must be [position, [r, g, b]], got " + s.dump());
    const gabor::Vec3 c = vec3(s[1], si + "/1");
    stops.push_back({number(s[0], si + "/0"), {c.x, c.y, c.z}});
  }
  try {
    gt::tex::ColorMap check(stops);  // validates positions and colours
  } catch (const std::invalid_argument& e) {
    fail(at, e.what());
  }
  return stops;
}

const char* const kKeys[] = {"noise", "domain", "space", "scale", "direction", "filter", "filter_width",
                             "colormap", "values", "range", "prefilter", "bump", "comment"};

}  // namespace

gt::tex::ProceduralTextureDesc parseTextureSlot(const json& j, const std::string& at) {
  using namespace gt::tex;
  if (!j.is_object()) fail(at, "must be an object describing a procedural texture");
  for (const auto& item : j.items()) {
    bool known = false;
    for (const char* k : kKeys) known |= item.key() == k;
    if (!known) fail(at + "/" + pointerToken(item.key()), "unknown key (a texture has: noise, domain, space, scale, "
                                                          "direction, filter, filter_width, colormap, values, range, "
                                                          "prefilter, bump, comment)");
  }
  ProceduralTextureDesc d;
  if (!j.contains("noise")) fail(at + "/noise", "required: a noise spec: Gabor, Perlin, sparse convolution or wavelet (docs/NOISE_FORMAT.md)");
  if (isPerlinSpec(j["noise"])) {
    d.noise.kind = NoiseKind::Perlin;
    d.noise.perlin = parsePerlinSpec(j["noise"], at + "/noise");
  } else if (isSparseConvolutionSpec(j["noise"])) {
    d.noise.kind = NoiseKind::SparseConvolution;
    d.noise.sparse = parseSparseConvolutionSpec(j["noise"], at + "/noise");
  } else if (isWaveletSpec(j["noise"])) {
    d.noise.kind = NoiseKind::Wavelet;
    d.noise.wavelet = parseWaveletSpec(j["noise"], at + "/noise");
  } else {
    d.noise.noise = parseNoiseSpec(j["noise"], at + "/noise", kSceneDefaultMode);
  }
  if (j.contains("domain")) {
    const json& v = j["domain"];
    if (v == "surface") d.noise.domain = NoiseDomain::Surface;
    else if (v == "solid") d.noise.domain = NoiseDomain::Solid;
    else fail(at + "/domain", "must be \"surface\" or \"solid\", got " + v.dump());
  }
  if (j.contains("space")) {
    const json& v = j["space"];
    if (v == "world") d.noise.space = NoiseSpace::World;
    else if (v == "object") d.noise.space = NoiseSpace::Object;
    else if (v == "rest") d.noise.space = NoiseSpace::Rest;
    else fail(at + "/space", "must be \"world\", \"object\" or \"rest\", got " + v.dump());
  }
  if (j.contains("scale")) {
    d.noise.scale = number(j["scale"], at + "/scale");
    if (!(d.noise.scale > 0.0f)) fail(at + "/scale", "must be positive");
  }
  if (j.contains("direction")) {
    const json& v = j["direction"];
    if (v == "tangent") {
      d.noise.field = DirectionField::MeshTangent;
    } else {
      d.noise.field = DirectionField::Global;
      d.noise.direction = vec3(v, at + "/direction");
      if (gabor::length(d.noise.direction) == 0.0f) fail(at + "/direction", "must not be zero");
    }
  }
  if (j.contains("filter")) {
    if (!j["filter"].is_boolean()) fail(at + "/filter", "must be true or false");
    d.noise.filter = j["filter"].get<bool>();
  }
  if (j.contains("filter_width")) {
    d.noise.filterWidth = number(j["filter_width"], at + "/filter_width");
    if (!(d.noise.filterWidth > 0.0f) || d.noise.filterWidth > 16.0f)
      fail(at + "/filter_width", "must lie in (0, 16] pixels");
  }
  if (j.contains("colormap") && j.contains("values")) fail(at + "/values", "give either colormap or values");
  if (j.contains("colormap")) {
    const json& c = j["colormap"];
    if (c.is_string()) {
      try {
        d.stops = ColorMap::builtin(c.get<std::string>()).stops();
      } catch (const std::invalid_argument& e) {
        fail(at + "/colormap", e.what());
      }
    } else if (c.is_object()) {
      for (const auto& item : c.items())
        if (item.key() != "stops") fail(at + "/colormap/" + pointerToken(item.key()), "unknown key (only stops)");
      if (!c.contains("stops")) fail(at + "/colormap/stops", "required");
      d.stops = parseStops(c["stops"], at + "/colormap/stops");
    } else {
      fail(at + "/colormap", "must be a built-in name or {\"stops\": [...]}");
    }
  } else {
    float lo = 0.0f, hi = 1.0f;
    if (j.contains("values")) {
      const json& v = j["values"];
      if (!v.is_array() || v.size() != 2) fail(at + "/values", "must be [lo, hi]");
      lo = number(v[0], at + "/values/0");
      hi = number(v[1], at + "/values/1");
      if (lo < 0.0f || hi < 0.0f) fail(at + "/values", "must not be negative");
    }
    d.stops = {{0.0f, {lo, lo, lo}}, {1.0f, {hi, hi, hi}}};
  }
  if (j.contains("range")) {
    d.range = number(j["range"], at + "/range");
    if (!(d.range > 0.0f)) fail(at + "/range", "must be positive");
  }
  if (j.contains("prefilter")) {
    if (!j["prefilter"].is_boolean()) fail(at + "/prefilter", "must be true or false");
    d.prefilter = j["prefilter"].get<bool>();
  }
  if (j.contains("bump")) d.bump = number(j["bump"], at + "/bump");
  // Phasor outputs (noise/phasor.h): what each can be combined with.
  const gabor::NoiseOutput out = d.noise.noise.output;
  if (out != gabor::NoiseOutput::Value) {
    const std::string name = gabor::toString(out);
    if (d.noise.filter && !gabor::filterable(out)) fail(at + "/noise/output", gabor::phaseFilterRefusal());
    if (d.bump != 0.0f)
      fail(at + "/bump", "needs the noise's value output, not \"" + name + "\" (gradients are computed for the value only)");
    if (j.contains("range") && out != gabor::NoiseOutput::Intensity)
      fail(at + "/range", "does not apply to output \"" + name + "\", which fills the map exactly");
  }
  return d;
}

}  // namespace gt::config

#include "config/noise_json.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace gt::config {

using nlohmann::json;

namespace {

const char* const kGlobalKeys[] = {"mode", "seed", "period", "tile_size", "cutoff", "window", "stratified",
                                   "output", "profile", "layers", "comment"};
const char* const kLayerKeys[] = {"type", "weight", "K", "a", "impulses", "F0", "omega0", "theta0"};

template <std::size_t N>
bool contains(const char* const (&keys)[N], const std::string& k) {
  for (const char* key : keys)
    if (k == key) return true;
  return false;
}

template <std::size_t N>
std::string list(const char* const (&keys)[N]) {
  std::string s;
  for (const char* key : keys) s += (s.empty() ? "" : ", ") + std::string(key);
  return s;
}

[[noreturn]] void fail(const std::string& pointer, const std::string& what) {
  throw ConfigError(pointer, (pointer.empty() ? std::string("(root)") : pointer) + ": " + what);
}

std::string got(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

double number(const json& v, const std::string& at, const char* expectation) {
  if (!v.is_number()) fail(at, std::string("must be ") + expectation + ", got " + got(v));
  return v.get<double>();
}

// Our parameters are 32-bit floats: a finite double beyond FLT_MAX would become inf, and a
// tiny positive one would become 0 and then read as "not positive".
float toFloat(double d, const json& v, const std::string& at, const char* expectation) {
  if (!std::isfinite(d)) fail(at, std::string("must be ") + expectation + ", got " + got(v));
  if (std::fabs(d) > double(FLT_MAX)) fail(at, "out of range for a 32-bit float, got " + got(v));
  const float f = float(d);
  if (d != 0.0 && f == 0.0f) fail(at, "too small for a 32-bit float, got " + got(v));
  return f;
}

float positive(const json& v, const std::string& at) {
  const char* e = "a positive finite number";
  const double d = number(v, at, e);
  if (!(d > 0.0)) fail(at, std::string("must be ") + e + ", got " + got(v));
  return toFloat(d, v, at, e);
}

float nonNegative(const json& v, const std::string& at) {
  const char* e = "a non-negative finite number";
  const double d = number(v, at, e);
  if (!(d >= 0.0)) fail(at, std::string("must be ") + e + ", got " + got(v));
  return toFloat(d, v, at, e);
}

float finite(const json& v, const std::string& at) {
  const char* e = "a finite number";
  return toFloat(number(v, at, e), v, at, e);
}

uint32_t uint32(const json& v, const std::string& at) {
  const bool integer = v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
  if (!integer || v.get<uint64_t>() > 0xFFFFFFFFull)
    fail(at, "must be an integer in [0, 4294967295], got " + got(v));
  return uint32_t(v.get<uint64_t>());
}

bool boolean(const json& v, const std::string& at) {
  if (!v.is_boolean()) fail(at, "must be true or false, got " + got(v));
  return v.get<bool>();
}

// [min, max] of numbers, each checked by `element`.
template <typename Element>
std::pair<float, float> range(const json& v, const std::string& at, const char* typeName, Element element) {
  if (!v.is_array() || v.size() != 2)
    fail(at, std::string("must be a [min, max] array for a ") + typeName + " layer, got " + got(v));
  return {element(v[0], at + "/0"), element(v[1], at + "/1")};
}

gabor::LayerParams parseLayer(const json& j, const std::string& at, bool topLevel) {
  gabor::LayerParams layer;
  if (!topLevel) {
    if (!j.is_object()) fail(at, "must be an object, got " + got(j));
    for (const auto& item : j.items())
      if (!contains(kLayerKeys, item.key()) && item.key() != "comment")
        fail(at + "/" + pointerToken(item.key()), "unknown key (a layer has: " + list(kLayerKeys) + ", comment)");
  }
  auto key = [&](const char* k) { return at + "/" + k; };

  gabor::BandType type = gabor::BandType::Anisotropic;
  if (j.contains("type")) {
    const json& t = j["type"];
    const std::string s = t.is_string() ? t.get<std::string>() : std::string();
    if (s == "anisotropic") type = gabor::BandType::Anisotropic;
    else if (s == "isotropic") type = gabor::BandType::Isotropic;
    else if (s == "sector") type = gabor::BandType::Sector;
    else if (s == "perlin" || s == "sparse_convolution" || s == "wavelet")
      fail(key("type"), got(t) + " is a whole noise spec, not a layer of a Gabor noise: write {\"type\": " + got(t) +
                            ", ...} as the spec itself");
    else if (topLevel)
      fail(key("type"), "must be \"anisotropic\", \"isotropic\" or \"sector\" (Gabor), or \"perlin\", "
                        "\"sparse_convolution\" or \"wavelet\", got " + got(t));
    else fail(key("type"), "must be \"anisotropic\", \"isotropic\" or \"sector\", got " + got(t));
  }
  if (j.contains("weight")) layer.weight = finite(j["weight"], key("weight"));
  if (j.contains("K")) layer.K = positive(j["K"], key("K"));
  if (j.contains("a")) layer.a = positive(j["a"], key("a"));
  if (j.contains("impulses")) layer.impulses = positive(j["impulses"], key("impulses"));

  const gabor::Band defaults;
  switch (type) {
    case gabor::BandType::Anisotropic: {
      float F0 = defaults.F0min, w0 = defaults.w0min;
      if (j.contains("F0")) {
        if (j["F0"].is_array())
          fail(key("F0"), "must be a number for an anisotropic layer ([min, max] is for sector layers), got " +
                              got(j["F0"]));
        F0 = nonNegative(j["F0"], key("F0"));
      }
      if (j.contains("omega0")) {
        if (j["omega0"].is_array())
          fail(key("omega0"),
               "must be a number for an anisotropic layer ([min, max] is for sector layers), got " + got(j["omega0"]));
        w0 = finite(j["omega0"], key("omega0"));
      }
      layer.band = gabor::Band::anisotropic(F0, w0);
      if (j.contains("theta0")) {  // solid noise: polar angle of the direction
        if (j["theta0"].is_array())
          fail(key("theta0"), "must be a number for an anisotropic layer ([min, max] is for sector layers), got " +
                                  got(j["theta0"]));
        layer.band.th0min = layer.band.th0max = finite(j["theta0"], key("theta0"));
      }
      break;
    }
    case gabor::BandType::Isotropic: {
      float F0 = defaults.F0min;
      if (j.contains("F0")) {
        if (j["F0"].is_array())
          fail(key("F0"), "must be a number for an isotropic layer ([min, max] is for sector layers), got " +
                              got(j["F0"]));
        F0 = nonNegative(j["F0"], key("F0"));
      }
      if (j.contains("omega0"))
        fail(key("omega0"), "not allowed for an isotropic layer (its orientations are uniform on [0, 2 pi))");
      if (j.contains("theta0"))
        fail(key("theta0"), "not allowed for an isotropic layer (solid isotropic directions are uniform on the sphere)");
      layer.band = gabor::Band::isotropic(F0);
      break;
    }
    case gabor::BandType::Sector: {
      if (!j.contains("F0")) fail(key("F0"), "required for a sector layer: [min, max] in cycles per unit");
      if (!j.contains("omega0")) fail(key("omega0"), "required for a sector layer: [min, max] in radians");
      const auto F0 = range(j["F0"], key("F0"), "sector", nonNegative);
      const auto w0 = range(j["omega0"], key("omega0"), "sector", finite);
      layer.band = gabor::Band::sector(F0.first, F0.second, w0.first, w0.second);
      if (j.contains("theta0")) {
        const auto th = range(j["theta0"], key("theta0"), "sector", finite);
        layer.band.th0min = th.first, layer.band.th0max = th.second;
      }
      break;
    }
  }
  return layer;
}

std::string shortestDecimal(float f) {
  char buf[40];
  for (int precision = 6; precision <= 9; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, double(f));
    if (std::strtof(buf, nullptr) == f) break;
  }
  return buf;
}

}  // namespace

double asDouble(float f) { return std::strtod(shortestDecimal(f).c_str(), nullptr); }

std::string pointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

gabor::NoiseParams parseNoiseSpec(const json& j, const std::string& prefix, gabor::EvalMode defaultMode) {
  if (!j.is_object()) fail(prefix, "a noise spec must be a JSON object, got " + got(j));
  // Perlin specs (config/comparison_noise_json.h) are whole noises, which callers taking any noise
  // dispatch before they call this.
  if (j.contains("type") && (j["type"] == "perlin" || j["type"] == "sparse_convolution" || j["type"] == "wavelet"))
    fail(prefix + "/type", got(j["type"]) + " is not a Gabor noise, and only a Gabor spec is accepted here (texture "
                           "slots and gabortrace noise take the comparison noises)");
  const bool hasLayers = j.contains("layers");
  for (const auto& item : j.items()) {
    const std::string& k = item.key();
    if (contains(kGlobalKeys, k)) continue;
    if (contains(kLayerKeys, k)) {
      if (hasLayers)
        fail(prefix + "/" + k, "layer keys go inside \"layers\" when \"layers\" is given (not both)");
      continue;
    }
    fail(prefix + "/" + pointerToken(k),
         "unknown key (a noise spec has: " + list(kGlobalKeys) + "; and for one layer: " + list(kLayerKeys) + ")");
  }
  if (j.contains("comment") && !j["comment"].is_string())
    fail(prefix + "/comment", "must be a string, got " + got(j["comment"]));

  gabor::NoiseParams p;
  p.mode = defaultMode;
  if (j.contains("mode")) {
    const json& m = j["mode"];
    const std::string s = m.is_string() ? m.get<std::string>() : std::string();
    if (s == "classic") p.mode = gabor::EvalMode::Classic;
    else if (s == "fast") p.mode = gabor::EvalMode::Fast;
    else fail(prefix + "/mode", "must be \"classic\" or \"fast\", got " + got(m));
  }
  if (j.contains("seed")) p.seed = uint32(j["seed"], prefix + "/seed");
  if (j.contains("period")) p.period = uint32(j["period"], prefix + "/period");
  if (j.contains("tile_size")) p.tileSize = nonNegative(j["tile_size"], prefix + "/tile_size");
  if (j.contains("cutoff")) {
    const std::string at = prefix + "/cutoff";
    const double c = number(j["cutoff"], at, "a number strictly between 0 and 1");
    if (!(c > 0.0 && c < 1.0)) fail(at, "must be a number strictly between 0 and 1, got " + got(j["cutoff"]));
    p.cutoff = toFloat(c, j["cutoff"], at, "a number strictly between 0 and 1");
  }
  if (j.contains("window")) p.window = boolean(j["window"], prefix + "/window");
  if (j.contains("stratified")) p.stratified = boolean(j["stratified"], prefix + "/stratified");
  if (j.contains("output")) {
    const json& o = j["output"];
    const std::string s = o.is_string() ? o.get<std::string>() : std::string();
    if (s == "value") p.output = gabor::NoiseOutput::Value;
    else if (s == "phase") p.output = gabor::NoiseOutput::Phase;
    else if (s == "intensity") p.output = gabor::NoiseOutput::Intensity;
    else if (s == "phasor") p.output = gabor::NoiseOutput::Phasor;
    else fail(prefix + "/output", "must be \"value\", \"phase\", \"intensity\" or \"phasor\", got " + got(o));
  }
  if (j.contains("profile")) {
    const json& o = j["profile"];
    const std::string s = o.is_string() ? o.get<std::string>() : std::string();
    if (s == "sine") p.profile = gabor::PhasorProfile::Sine;
    else if (s == "square") p.profile = gabor::PhasorProfile::Square;
    else if (s == "saw") p.profile = gabor::PhasorProfile::Saw;
    else fail(prefix + "/profile", "must be \"sine\", \"square\" or \"saw\", got " + got(o));
    if (p.output != gabor::NoiseOutput::Phasor)
      fail(prefix + "/profile", "only for \"output\": \"phasor\" (the profile shapes the phasor's phase)");
  }

  if (hasLayers) {
    const json& layers = j["layers"];
    if (!layers.is_array() || layers.empty())
      fail(prefix + "/layers", "must be a non-empty array of layer objects, got " + got(layers));
    p.layers.clear();
    for (std::size_t i = 0; i < layers.size(); ++i)
      p.layers.push_back(parseLayer(layers[i], prefix + "/layers/" + std::to_string(i), false));
  } else {
    p.layers = {parseLayer(j, prefix, true)};
  }

  try {
    gabor::validate(p);
  } catch (const gabor::ParamError& e) {
    std::string field = e.field();
    const std::string what = std::string(e.what()).substr(field.size() + 2);
    // validate() speaks of /layers/0/...; a single-layer spec wrote those keys at the top.
    if (!hasLayers && field.rfind("/layers/0", 0) == 0) field = field.substr(9);
    fail(prefix + field, what);
  }
  return p;
}

json parseJsonText(const std::string& text, const std::string& source) {
  // Duplicate keys: nlohmann keeps the last silently; a strict format must not. The
  // callback sees every key; a stack of frames tracks the JSON pointer to report.
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    long index = -1;
  };
  std::vector<Frame> stack;
  auto pointer = [&] {
    std::string p;
    for (const Frame& f : stack) p += "/" + (f.object ? pointerToken(f.key) : std::to_string(f.index));
    return p;
  };
  auto callback = [&](int, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    if ((event == E::value || event == E::object_start || event == E::array_start) && !stack.empty() &&
        !stack.back().object)
      stack.back().index++;
    switch (event) {
      case E::object_start: stack.push_back({true, {}, {}}); break;
      case E::array_start: stack.push_back({false, {}, {}}); break;
      case E::object_end:
      case E::array_end: stack.pop_back(); break;
      case E::key: {
        const std::string k = parsed.get<std::string>();
        Frame& f = stack.back();
        f.key = k;
        if (!f.keys.insert(k).second) {
          const std::string at = pointer();
          throw ConfigError(at, source + ": " + at + ": duplicate key");
        }
        break;
      }
      case E::value: break;
    }
    return true;
  };
  auto lineColumn = [&](std::size_t offset) {  // offset: 0-based character index
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return std::to_string(line) + ":" + std::to_string(column);
  };
  try {
    return json::parse(text, callback);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based index of the character that broke the parse.
    std::string detail = e.what();
    const std::size_t colon = detail.find(": ", detail.find("parse error"));
    if (colon != std::string::npos) detail = detail.substr(colon + 2);
    if (detail.rfind("syntax error ", 0) == 0) detail = "syntax error: " + detail.substr(13);
    throw ConfigError("", source + ":" + lineColumn(e.byte ? e.byte - 1 : 0) + ": " + detail);
  } catch (const json::out_of_range& e) {
    // Number overflow (1e309): the message quotes the literal, which locates it.
    std::string detail = e.what();
    const std::size_t close = detail.find("] ");
    if (close != std::string::npos) detail = detail.substr(close + 2);
    std::string where;
    const std::size_t q1 = detail.find('\''), q2 = detail.rfind('\'');
    if (q1 != std::string::npos && q2 > q1) {
      const std::size_t at = text.find(detail.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) where = ":" + lineColumn(at);
    }
    throw ConfigError("", source + where + ": " + detail);
  }
}

json readJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("", "cannot open '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError("", "cannot read '" + path + "'");
  return parseJsonText(ss.str(), path);
}

gabor::NoiseParams loadNoiseSpecFile(const std::string& path) {
  const json j = readJsonFile(path);
  try {
    return parseNoiseSpec(j);
  } catch (const ConfigError& e) {
    throw ConfigError(e.pointer(), path + ": " + e.what());
  }
}

json toJson(const gabor::NoiseParams& p) {
  json j;
  j["mode"] = gabor::toString(p.mode);
  j["seed"] = p.seed;
  j["period"] = p.period;
  j["tile_size"] = asDouble(p.tileSize);
  j["cutoff"] = asDouble(p.cutoff);
  j["window"] = p.window;
  j["stratified"] = p.stratified;
  if (p.output != gabor::NoiseOutput::Value) j["output"] = gabor::toString(p.output);
  if (p.output == gabor::NoiseOutput::Phasor) j["profile"] = gabor::toString(p.profile);
  json layers = json::array();
  for (const gabor::LayerParams& l : p.layers) {
    json layer;
    layer["type"] = gabor::toString(l.band.type);
    layer["weight"] = asDouble(l.weight);
    layer["K"] = asDouble(l.K);
    layer["a"] = asDouble(l.a);
    layer["impulses"] = asDouble(l.impulses);
    switch (l.band.type) {
      case gabor::BandType::Anisotropic:
        layer["F0"] = asDouble(l.band.F0min);
        layer["omega0"] = asDouble(l.band.w0min);
        if (l.band.th0min != gabor::Band{}.th0min) layer["theta0"] = asDouble(l.band.th0min);
        break;
      case gabor::BandType::Isotropic:
        layer["F0"] = asDouble(l.band.F0min);
        break;
      case gabor::BandType::Sector:
        layer["F0"] = {asDouble(l.band.F0min), asDouble(l.band.F0max)};
        layer["omega0"] = {asDouble(l.band.w0min), asDouble(l.band.w0max)};
        if (l.band.th0min != gabor::Band{}.th0min || l.band.th0max != gabor::Band{}.th0max)
          layer["theta0"] = {asDouble(l.band.th0min), asDouble(l.band.th0max)};
        break;
    }
    layers.push_back(layer);
  }
  j["layers"] = layers;
  return j;
}

}  // namespace gt::config

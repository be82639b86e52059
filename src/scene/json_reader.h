// Strict access to JSON values for the scene format: every error names the file and the
// JSON pointer of the offending value ("scene.json: /shapes/2/radius: ..."). The scene
// parser and the parsers of its sections (implicit surfaces, point clouds, animation)
// share it so their messages look alike.
#pragma once
#include <Imath/ImathColor.h>
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/texture_json.h"
#include "geometry/input_file.h"
#include "scene/scene_error.h"

namespace gt::scene {

class JsonReader {
 public:
  using json = nlohmann::json;
  using V3f = Imath::V3f;
  using C3f = Imath::C3f;
  using M44f = Imath::M44f;
  static constexpr float kPi = 3.14159265358979323846f;

  // `inputs` (optional) collects every file existingFile() resolves.
  JsonReader(std::string source, std::string baseDir, std::vector<std::string>* warnings,
             std::vector<std::string>* inputs = nullptr)
      : source_(std::move(source)), baseDir_(std::move(baseDir)), warnings_(warnings), inputs_(inputs) {}

  const std::string& source() const { return source_; }


  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const {
    throw SceneError(source_ + ": " + (pointer.empty() ? std::string("/") : pointer) + ": " + what);
  }
  static const char* typeName(const json& j) { return j.type_name(); }

  void requireObject(const json& j, const std::string& ptr) const {
    if (!j.is_object()) fail(ptr, std::string("expected an object, got ") + typeName(j));
  }
  void requireArray(const json& j, const std::string& ptr) const {
    if (!j.is_array()) fail(ptr, std::string("expected an array, got ") + typeName(j));
  }
  void checkKeys(const json& obj, const std::string& ptr, std::initializer_list<const char*> allowed) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(ptr + "/" + config::pointerToken(it.key()), "unknown key '" + it.key() + "' (allowed: " + list + ")");
      }
    }
  }
  static std::string child(const std::string& ptr, const std::string& key) { return ptr + "/" + config::pointerToken(key); }

  float number(const json& j, const std::string& ptr, float lo = -INFINITY, float hi = INFINITY) const {
    if (!j.is_number()) fail(ptr, std::string("expected a number, got ") + typeName(j));
    const double v = j.get<double>();
    if (!std::isfinite(v) || std::abs(v) > 3.0e38) fail(ptr, "number must be finite");
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "value " << v << " is out of range [" << lo << ", " << hi << "]";
      fail(ptr, os.str());
    }
    return float(v);
  }
  float number(const json& obj, const char* key, const std::string& ptr, float def, float lo = -INFINITY,
               float hi = INFINITY) const {
    return obj.contains(key) ? number(obj[key], child(ptr, key), lo, hi) : def;
  }
  int integer(const json& obj, const char* key, const std::string& ptr, int def, long lo, long hi) const {
    if (!obj.contains(key)) return def;
    const json& j = obj[key];
    if (!j.is_number_integer()) fail(child(ptr, key), std::string("expected an integer, got ") + typeName(j));
    const long long v = j.get<long long>();
    if (v < lo || v > hi)
      fail(child(ptr, key), "value " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
    return int(v);
  }
  bool boolean(const json& obj, const char* key, const std::string& ptr, bool def) const {
    if (!obj.contains(key)) return def;
    if (!obj[key].is_boolean()) fail(child(ptr, key), std::string("expected true or false, got ") + typeName(obj[key]));
    return obj[key].get<bool>();
  }
  std::string string(const json& j, const std::string& ptr) const {
    if (!j.is_string()) fail(ptr, std::string("expected a string, got ") + typeName(j));
    const std::string s = j.get<std::string>();
    if (s.empty()) fail(ptr, "must not be empty");
    return s;
  }
  const json& required(const json& obj, const char* key, const std::string& ptr) const {
    if (!obj.contains(key)) fail(ptr, std::string("missing required key '") + key + "'");
    return obj[key];
  }
  std::vector<float> numbers(const json& j, const std::string& ptr, size_t n, float lo = -INFINITY,
                             float hi = INFINITY) const {
    if (!j.is_array() || j.size() != n)
      fail(ptr, "expected an array of " + std::to_string(n) + " numbers, got " +
                    (j.is_array() ? "an array of " + std::to_string(j.size()) : std::string(typeName(j))));
    std::vector<float> v;
    for (size_t i = 0; i < n; ++i) v.push_back(number(j[i], ptr + "/" + std::to_string(i), lo, hi));
    return v;
  }
  V3f vec3(const json& j, const std::string& ptr) const {
    const auto v = numbers(j, ptr, 3);
    return V3f(v[0], v[1], v[2]);
  }
  V3f direction(const json& j, const std::string& ptr) const {
    const V3f d = vec3(j, ptr);
    if (!(d.length() > 1e-12f)) fail(ptr, "direction must not be zero");
    return d.normalized();
  }
  // A colour: [r, g, b] or one number for grey; non-negative.
  C3f color(const json& j, const std::string& ptr, float hi = 1e9f) const {
    if (j.is_number()) return C3f(number(j, ptr, 0.0f, hi));
    const auto v = numbers(j, ptr, 3, 0.0f, hi);
    return C3f(v[0], v[1], v[2]);
  }
  std::string resolvePath(const std::string& file) const {
    const std::filesystem::path p(file);
    return (p.is_absolute() || baseDir_.empty()) ? p.string() : (std::filesystem::path(baseDir_) / p).lexically_normal().string();
  }
  // Resolves a file reference and checks it can be opened.
  std::string existingFile(const json& j, const std::string& ptr) const {
    const std::string file = string(j, ptr);
    const std::string path = resolvePath(file);
    const std::string why = geom::notARegularFile(path);
    std::error_code ec;
    if (!why.empty() && std::filesystem::exists(path, ec)) fail(ptr, "'" + file + "' " + why);
    if (!why.empty() || !std::ifstream(path)) fail(ptr, "cannot open '" + file + "'");
    if (inputs_) inputs_->push_back(path);
    return path;
  }
  void warn(const std::string& w) const {
    if (warnings_) warnings_->push_back(w);
  }

  // A 4x4 matrix written row by row acting on column vectors (translation in the last
  // column) -> Imath's row-vector matrix (its transpose).
  M44f matrix(const json& j, const std::string& ptr) const {
    const auto v = numbers(j, ptr, 16);
    M44f m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[c][r] = v[r * 4 + c];
    if (std::abs(m.determinant()) < 1e-20f) fail(ptr, "matrix is singular");
    return m;
  }

  // "transform": a list of {"translate"}, {"rotate"}, {"scale"}, {"matrix"} applied to
  // the object in the order listed (the first entry acts first).
  M44f transform(const json& j, const std::string& ptr) const {
    requireArray(j, ptr);
    M44f result;
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string p = ptr + "/" + std::to_string(i);
      const json& op = j[i];
      requireObject(op, p);
      if (op.size() != 1) fail(p, "each transform step has exactly one of translate, rotate, scale, matrix");
      checkKeys(op, p, {"translate", "rotate", "scale", "matrix"});
      M44f step;
      if (op.contains("translate")) {
        step.setTranslation(vec3(op["translate"], p + "/translate"));
      } else if (op.contains("rotate")) {
        const json& r = op["rotate"];
        const std::string rp = p + "/rotate";
        requireObject(r, rp);
        checkKeys(r, rp, {"angle", "axis"});
        const float angle = number(required(r, "angle", rp), rp + "/angle");
        const V3f axis = direction(required(r, "axis", rp), rp + "/axis");
        step.setAxisAngle(axis, angle * kPi / 180.0f);
      } else if (op.contains("scale")) {
        const json& s = op["scale"];
        const V3f v = s.is_number() ? V3f(number(s, p + "/scale")) : vec3(s, p + "/scale");
        if (v.x == 0.0f || v.y == 0.0f || v.z == 0.0f) fail(p + "/scale", "scale must not be zero");
        step.setScale(v);
      } else {
        step = matrix(op["matrix"], p + "/matrix");
      }
      result = result * step;  // row vectors: earlier steps act first
    }
    return result;
  }

 protected:
  std::string source_, baseDir_;
  std::vector<std::string>* warnings_;
  std::vector<std::string>* inputs_;
};

}  // namespace gt::scene

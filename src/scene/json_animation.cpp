// The scene's top-level "animation" block: keyframed shape transforms and procedural
// mesh deformers, resolved by shape name (see /work/notes/docs-animation.md).
#include <cmath>
#include <map>

#include "scene/json_keys.h"
#include "scene/json_sections.h"

namespace gt::scene {
namespace {

using nlohmann::json;
using Imath::Quatf;
using Imath::V3f;

constexpr float kDegrees = JsonReader::kPi / 180.0f;

class AnimationParser {
 public:
  AnimationParser(const JsonReader& r, Scene& scene) : r_(r), scene_(scene) {}

  Animation parse(const json& block, const std::string& ptr) {
    r_.requireObject(block, ptr);
    r_.checkKeys(block, ptr, {"fps", "frames", "tracks"});
    Animation a = scene_.animation;  // glTF files loaded by shapes may have added content
    a.present = true;
    a.fps = r_.number(block, "fps", ptr, a.fps, 1e-3f, 1000.0f);
    fps_ = a.fps;
    if (block.contains("frames")) {
      const std::string fp = JsonReader::child(ptr, "frames");
      const json& f = block["frames"];
      if (!f.is_array() || f.size() != 2 || !f[0].is_number_integer() || !f[1].is_number_integer())
        r_.fail(fp, "expected [first, last] as two integers");
      const long long first = f[0].get<long long>(), last = f[1].get<long long>();
      if (first < 0 || last > 1000000) r_.fail(fp, "frames must lie in [0, 1000000]");
      if (first > last) r_.fail(fp, "first frame " + std::to_string(first) + " is after last frame " + std::to_string(last));
      a.firstFrame = int(first);
      a.lastFrame = int(last);
      a.rangeGiven = true;
    }
    scene_.animation = a;  // deformationFor() records into scene.animation
    if (block.contains("tracks")) {
      const std::string tp = JsonReader::child(ptr, "tracks");
      const json& tracks = block["tracks"];
      r_.requireArray(tracks, tp);
      for (std::size_t i = 0; i < tracks.size(); ++i) parseTrack(tracks[i], tp + "/" + std::to_string(i));
    }
    Animation& result = scene_.animation;
    result.duration = std::max(result.duration, maxTime_);
    result.defaultRange();
    // The loaded scene shows its first frame, so every consumer of a still (the render
    // command, tests, camera auto-framing) sees the same pose.
    applyFrame(scene_, result.timeOfFrame(float(result.firstFrame)));
    return result;
  }

 private:
  int shapeByName(const json& obj, const std::string& ptr) {
    const std::string sp = JsonReader::child(ptr, "shape");
    const std::string name = r_.string(r_.required(obj, "shape", ptr), sp);
    int found = -1, count = 0;
    for (std::size_t i = 0; i < scene_.shapes.size(); ++i)
      if (scene_.shapes[i].name == name) {
        found = int(i);
        ++count;
      }
    if (count == 0) r_.fail(sp, "no shape named '" + name + "'");
    if (count > 1) r_.fail(sp, "shape name '" + name + "' is ambiguous (" + std::to_string(count) + " shapes)");
    return found;
  }

  // A key's "frame": finite, strictly after the previous key's; extends the duration.
  float keyTime(const json& j, const std::string& ptr, std::vector<float>& times) {
    const float t = parseKeyFrame(r_, j, ptr, fps_, times);
    maxTime_ = std::max(maxTime_, t);
    return t;
  }

  void parseTrack(const json& j, const std::string& ptr) {
    r_.requireObject(j, ptr);
    const std::string type = r_.string(r_.required(j, "type", ptr), JsonReader::child(ptr, "type"));
    if (type == "transform") {
      parseTransform(j, ptr);
    } else if (type == "twist" || type == "bend" || type == "wave") {
      parseDeformer(j, ptr, type);
    } else {
      r_.fail(JsonReader::child(ptr, "type"), "unknown track type '" + type + "' (transform, twist, bend, wave)");
    }
  }

  void parseTransform(const json& j, const std::string& ptr) {
    r_.checkKeys(j, ptr, {"type", "shape", "interpolation", "keys"});
    TransformTrack track;
    track.shape = shapeByName(j, ptr);
    const geom::Interpolation interp = parseInterpolation(r_, j, ptr);
    track.translation.interpolation = track.rotation.interpolation = track.scale.interpolation = interp;
    const std::string kp = JsonReader::child(ptr, "keys");
    const json& keys = r_.required(j, "keys", ptr);
    r_.requireArray(keys, kp);
    if (keys.empty()) r_.fail(kp, "needs at least one key");
    std::vector<float> times;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string p = kp + "/" + std::to_string(i);
      const json& key = keys[i];
      r_.requireObject(key, p);
      r_.checkKeys(key, p, {"frame", "translate", "rotate", "quaternion", "scale"});
      const float t = keyTime(r_.required(key, "frame", p), JsonReader::child(p, "frame"), times);
      if (key.size() == 1) r_.fail(p, "a key needs at least one of translate, rotate, quaternion, scale");
      if (key.contains("translate")) {
        track.translation.times.push_back(t);
        track.translation.values.push_back(r_.vec3(key["translate"], JsonReader::child(p, "translate")));
      }
      if (key.contains("rotate") && key.contains("quaternion")) r_.fail(p, "give either 'rotate' or 'quaternion', not both");
      if (key.contains("rotate")) {
        const std::string rp = JsonReader::child(p, "rotate");
        const json& rot = key["rotate"];
        r_.requireObject(rot, rp);
        r_.checkKeys(rot, rp, {"angle", "axis"});
        const float angle = r_.number(r_.required(rot, "angle", rp), rp + "/angle");
        const V3f axis = r_.direction(r_.required(rot, "axis", rp), rp + "/axis");
        Quatf q;
        q.setAxisAngle(axis, angle * kDegrees);
        track.rotation.times.push_back(t);
        track.rotation.values.push_back(q);
      }
      if (key.contains("quaternion")) {
        const std::string qp = JsonReader::child(p, "quaternion");
        const auto v = r_.numbers(key["quaternion"], qp, 4);
        Quatf q(v[3], v[0], v[1], v[2]);  // [x, y, z, w] as glTF
        if (!(q.length() > 1e-6f)) r_.fail(qp, "quaternion must not be zero");
        track.rotation.times.push_back(t);
        track.rotation.values.push_back(q.normalized());
      }
      if (key.contains("scale")) {
        const std::string sp = JsonReader::child(p, "scale");
        const json& s = key["scale"];
        const V3f v = s.is_number() ? V3f(r_.number(s, sp)) : r_.vec3(s, sp);
        if (v.x == 0.0f || v.y == 0.0f || v.z == 0.0f) r_.fail(sp, "scale must not be zero");
        track.scale.times.push_back(t);
        track.scale.values.push_back(v);
      }
    }
    scene_.animation.transforms.push_back(std::move(track));
  }

  // A deformer parameter: a number, or {"keys": [[frame, value], ...], "interpolation"}.
  void parameter(const json& obj, const char* key, const std::string& ptr, float scale, float lo, float hi,
                 float& value, geom::Track<float>& track) {
    if (!obj.contains(key)) return;
    const std::string p = JsonReader::child(ptr, key);
    const json& j = obj[key];
    if (j.is_number()) {
      value = r_.number(j, p, lo, hi) * scale;
      return;
    }
    if (!j.is_object()) r_.fail(p, std::string("expected a number or {\"keys\": [[frame, value], ...]}, got ") + j.type_name());
    r_.checkKeys(j, p, {"keys", "interpolation"});
    const geom::Interpolation interp = parseInterpolation(r_, j, p);
    track = parseKeyArray<float>(r_, r_.required(j, "keys", p), p + "/keys", fps_,
                                 [&](const json& v, const std::string& vp) { return r_.number(v, vp, lo, hi) * scale; });
    track.interpolation = interp;
    maxTime_ = std::max(maxTime_, track.times.back());
  }

  void parseDeformer(const json& j, const std::string& ptr, const std::string& type) {
    if (type == "twist") r_.checkKeys(j, ptr, {"type", "shape", "axis", "origin", "range", "angle"});
    else if (type == "bend") r_.checkKeys(j, ptr, {"type", "shape", "axis", "origin", "range", "direction", "angle"});
    else r_.checkKeys(j, ptr, {"type", "shape", "axis", "origin", "range", "direction", "amplitude", "wavelength", "speed", "phase"});
    const int shape = shapeByName(j, ptr);
    if (scene_.shapes[shape].kind != ShapeKind::Mesh)
      r_.fail(JsonReader::child(ptr, "shape"), "shape '" + scene_.shapes[shape].name + "' is not a triangle mesh (deformers need one)");
    geom::Deformer d;
    d.type = type == "twist" ? geom::DeformerType::Twist : type == "bend" ? geom::DeformerType::Bend : geom::DeformerType::Wave;
    if (j.contains("axis")) d.axis = r_.direction(j["axis"], JsonReader::child(ptr, "axis"));
    if (j.contains("origin")) d.origin = r_.vec3(j["origin"], JsonReader::child(ptr, "origin"));
    if (j.contains("range")) {
      const std::string rp = JsonReader::child(ptr, "range");
      const auto v = r_.numbers(j["range"], rp, 2);
      if (!(v[0] < v[1])) r_.fail(rp, "range must be [lo, hi] with lo < hi");
      d.lo = v[0];
      d.hi = v[1];
    }
    // Default direction: perpendicular to the axis (x, or z when the axis is along x).
    V3f dir = std::abs(d.axis.x) > 0.9f ? V3f(0, 0, 1) : V3f(1, 0, 0);
    const std::string dp = JsonReader::child(ptr, "direction");
    if (j.contains("direction")) dir = r_.direction(j["direction"], dp);
    if (d.type == geom::DeformerType::Bend) {
      dir = dir - d.axis * dir.dot(d.axis);  // the bend plane contains the axis
      if (!(dir.length() > 1e-3f)) r_.fail(dp, "direction must not be parallel to the axis");
    }
    d.direction = dir.normalized();
    const float kMaxAngle = 1e5f;  // degrees per unit length; beyond is surely a typo
    if (d.type != geom::DeformerType::Wave) {
      r_.required(j, "angle", ptr);
      parameter(j, "angle", ptr, kDegrees, -kMaxAngle, kMaxAngle, d.angleValue, d.angle);
    } else {
      r_.required(j, "amplitude", ptr);
      parameter(j, "amplitude", ptr, 1.0f, -1e6f, 1e6f, d.amplitudeValue, d.amplitude);
      parameter(j, "wavelength", ptr, 1.0f, 1e-6f, 1e6f, d.wavelengthValue, d.wavelength);
      parameter(j, "speed", ptr, 1.0f, -1e6f, 1e6f, d.speedValue, d.speed);
      parameter(j, "phase", ptr, kDegrees, -1e6f, 1e6f, d.phaseValue, d.phase);
    }
    deformationFor(scene_, shape).deformers.push_back(std::move(d));
  }

  const JsonReader& r_;
  Scene& scene_;
  float fps_ = 24.0f;
  float maxTime_ = 0.0f;
};

}  // namespace

Animation parseAnimation(const JsonReader& reader, const nlohmann::json& block, const std::string& ptr, Scene& scene) {
  return AnimationParser(reader, scene).parse(block, ptr);
}

}  // namespace gt::scene

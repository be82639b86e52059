// Keyframes in scene files, shared by the animation block and by shapes that carry
// their own keys (metaballs): key times are frames (fractional allowed), strictly
// increasing, stored in seconds (frame / fps) in geom::Track.
#pragma once
#include <string>
#include <vector>

#include "geometry/keyframes.h"
#include "scene/json_reader.h"

namespace gt::scene {

constexpr std::size_t kMaxKeysPerTrack = 100000;

// obj["interpolation"]: "linear" (the default when absent) or "step".
inline geom::Interpolation parseInterpolation(const JsonReader& r, const nlohmann::json& obj, const std::string& ptr) {
  if (!obj.contains("interpolation")) return geom::Interpolation::Linear;
  const std::string ip = JsonReader::child(ptr, "interpolation");
  const std::string s = r.string(obj["interpolation"], ip);
  if (s == "linear") return geom::Interpolation::Linear;
  if (s == "step") return geom::Interpolation::Step;
  r.fail(ip, "unknown interpolation '" + s + "' (linear, step)");
}

// A key's frame at `ptr`, appended to `times` in seconds; it must follow the last one.
inline float parseKeyFrame(const JsonReader& r, const nlohmann::json& j, const std::string& ptr, float fps,
                           std::vector<float>& times) {
  const float frame = r.number(j, ptr, -1e6f, 1e6f);
  const float t = frame / fps;
  if (!times.empty() && !(t > times.back()))
    r.fail(ptr, "key frames must be strictly increasing (frame " + std::to_string(frame) +
                    " does not follow the previous key)");
  times.push_back(t);
  return t;
}

// [[frame, value], ...] (at least one key); read(json, ptr) parses and checks a value.
template <class T, class Read>
geom::Track<T> parseKeyArray(const JsonReader& r, const nlohmann::json& j, const std::string& ptr, float fps,
                             Read read) {
  r.requireArray(j, ptr);
  if (j.empty()) r.fail(ptr, "needs at least one key [frame, value]");
  if (j.size() > kMaxKeysPerTrack) r.fail(ptr, "more than " + std::to_string(kMaxKeysPerTrack) + " keys");
  geom::Track<T> track;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string kp = ptr + "/" + std::to_string(i);
    if (!j[i].is_array() || j[i].size() != 2) r.fail(kp, "expected [frame, value]");
    parseKeyFrame(r, j[i][0], kp + "/0", fps, track.times);
    track.values.push_back(read(j[i][1], kp + "/1"));
  }
  return track;
}

}  // namespace gt::scene

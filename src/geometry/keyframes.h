// Keyframed values over time (seconds): what animation blocks, animated implicit
// primitives and glTF animation channels store. Before the first key and after the last
// the end values hold (glTF's convention).
#pragma once
#include <Imath/ImathQuat.h>
#include <Imath/ImathVec.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace gt::geom {

enum class Interpolation : unsigned char { Step, Linear };

template <class T>
struct Track {
  std::vector<float> times;  // strictly increasing
  std::vector<T> values;     // one per time
  Interpolation interpolation = Interpolation::Linear;

  bool empty() const { return times.empty(); }
  // The value at time t; `fallback` when the track has no keys.
  T at(float t, const T& fallback) const {
    if (times.empty()) return fallback;
    if (t <= times.front()) return values.front();
    if (t >= times.back()) return values.back();
    const std::size_t i = std::size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    if (interpolation == Interpolation::Step) return values[i];
    const float w = (t - times[i]) / (times[i + 1] - times[i]);
    return blend(values[i], values[i + 1], w);
  }

 private:
  template <class U>
  static U blend(const U& a, const U& b, float w) {
    return a * (1.0f - w) + b * w;
  }
  // Rotations interpolate on the sphere (shortest arc), as glTF's "LINEAR" means for them.
  static Imath::Quatf blend(const Imath::Quatf& a, const Imath::Quatf& b, float w) {
    return Imath::slerpShortestArc(a, b, w);
  }
};

}  // namespace gt::geom

#include "render/film.h"

#include <cmath>

namespace gt::render {

const std::vector<std::string>& filmChannelNames() {
  static const std::vector<std::string> names = {
      "R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "normal.X", "normal.Y", "normal.Z",
      "depth.Z", "position.X", "position.Y", "position.Z", "footprint.Y"};
  return names;
}

Film::Film(int x0, int y0, int x1, int y1)
    : x0_(x0), y0_(y0), image_(x1 - x0, y1 - y0, filmChannelNames()) {}

void Film::setPixel(int x, int y, const PathSample& m) {
  float* p = &image_.pixels[(std::size_t(y - y0_) * image_.width + (x - x0_)) * image_.channels];
  const float v[] = {m.L.x,        m.L.y,        m.L.z,        m.albedo.x,   m.albedo.y,
                     m.albedo.z,   m.normal.x,   m.normal.y,   m.normal.z,   m.depth,
                     m.position.x, m.position.y, m.position.z, m.footprint};
  for (int c = 0; c < 14; ++c) p[c] = v[c];
}

void PixelAccumulator::add(const PathSample& s) {
  if (!isFinite(s.L)) {
    ++rejected;
    return;
  }
  ++count;
  sum.L += s.L;
  sum.albedo += s.albedo;
  sum.normal += s.normal;
  sum.depth += s.depth;
  sum.position += s.position;
  sum.footprint += s.footprint;
}

PathSample PixelAccumulator::mean() const {
  PathSample m;
  if (count == 0) return m;
  float inv = 1.0f / float(count);
  m.L = sum.L * inv;
  m.albedo = sum.albedo * inv;
  m.normal = sum.normal * inv;
  m.depth = sum.depth * inv;
  m.position = sum.position * inv;
  m.footprint = sum.footprint * inv;
  return m;
}

namespace {
float srgbEncode(float v) {
  if (!(v > 0.0f)) return 0.0f;
  if (v >= 1.0f) return 1.0f;
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}
}  // namespace

io::Image previewImage(const io::Image& film, float exposureStops) {
  io::Image out(film.width, film.height, {"R", "G", "B"});
  // Beauty by name: a film read back from an EXR has its channels sorted (B, G, R, ...).
  int from[3] = {0, 1, 2};
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < film.channels; ++k)
      if (film.channelNames[k] == out.channelNames[c]) from[c] = k;
  float scale = std::exp2(exposureStops);
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = srgbEncode(film.at(x, y, from[c]) * scale);
  return out;
}

}  // namespace gt::render

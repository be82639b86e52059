#include "app/study_images.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "texture/colormap.h"

namespace gt::app {

io::Image beautyOf(const render::RenderResult& r) {
  io::Image b(r.image.width, r.image.height, {"R", "G", "B"});
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      for (int c = 0; c < 3; ++c) b.at(x, y, c) = r.image.at(x, y, c);
  return b;
}

float toSrgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

io::Image display(const io::Image& linear) {
  io::Image d = linear;
  for (float& v : d.pixels) v = toSrgb(v);
  return d;
}

io::Image heatMap(const io::Image& img, const io::Image& ref, double scale) {
  const tex::ColorMap map = tex::ColorMap::builtin("inferno");
  io::Image h(img.width, img.height, {"R", "G", "B"});
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double e = 0;
      for (int c = 0; c < 3; ++c) e += std::abs(img.at(x, y, c) - ref.at(x, y, c)) / 3.0;
      const tex::Rgb col = map.at(float(e / scale));
      h.at(x, y, 0) = toSrgb(col.r), h.at(x, y, 1) = toSrgb(col.g), h.at(x, y, 2) = toSrgb(col.b);
    }
  return h;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace gt::app

#include "render/texture.h"

#include <cmath>

namespace gt::render {

C3f texel(const scene::Texture& tex, int x, int y) {
  x %= tex.width;
  y %= tex.height;
  if (x < 0) x += tex.width;
  if (y < 0) y += tex.height;
  const float* p = &tex.pixels[(std::size_t(y) * tex.width + x) * tex.channels];
  if (tex.channels >= 3) return {p[0], p[1], p[2]};
  return C3f(p[0]);
}

C3f sampleBilinear(const scene::Texture& tex, const V2f& uv) {
  if (tex.width <= 0 || tex.height <= 0 || tex.channels <= 0 ||
      tex.pixels.size() < std::size_t(tex.width) * tex.height * tex.channels)
    return C3f(1.0f);
  // Texel centres sit at half-integers.
  float x = uv.x * float(tex.width) - 0.5f, y = uv.y * float(tex.height) - 0.5f;
  if (!std::isfinite(x) || !std::isfinite(y)) return texel(tex, 0, 0);
  float fx = std::floor(x), fy = std::floor(y);
  // Reduce to the texture's period first so huge uvs do not overflow int.
  double px = std::fmod(double(fx), double(tex.width)), py = std::fmod(double(fy), double(tex.height));
  int x0 = int(px), y0 = int(py);
  float tx = x - fx, ty = y - fy;
  C3f a = texel(tex, x0, y0), b = texel(tex, x0 + 1, y0);
  C3f c = texel(tex, x0, y0 + 1), d = texel(tex, x0 + 1, y0 + 1);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

}  // namespace gt::render

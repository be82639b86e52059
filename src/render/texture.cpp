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

namespace {

using Imath::V4f;

// Texel index i (any integer, as a double so huge uvs cannot overflow) wrapped into
// [0, n) by the sampler's mode (glTF 2.0, 3.8.4.3, as OpenGL defines the modes).
int wrapIndex(double i, int n, scene::TextureWrap mode) {
  switch (mode) {
    case scene::TextureWrap::ClampToEdge:
      return int(std::clamp(i, 0.0, double(n - 1)));
    case scene::TextureWrap::MirroredRepeat: {
      double m = std::fmod(i, 2.0 * n);
      if (m < 0) m += 2.0 * n;
      return int(m < n ? m : 2.0 * n - 1.0 - m);
    }
    case scene::TextureWrap::Repeat:
    default: {
      double m = std::fmod(i, double(n));
      if (m < 0) m += n;
      return std::min(int(m), n - 1);
    }
  }
}

V4f rgba(const scene::Texture& t, int x, int y) {
  const float* p = &t.pixels[(std::size_t(y) * t.width + x) * t.channels];
  switch (t.channels) {
    case 1: return {p[0], p[0], p[0], 1.0f};
    case 2: return {p[0], p[0], p[0], p[1]};
    case 3: return {p[0], p[1], p[2], 1.0f};
    default: return {p[0], p[1], p[2], p[3]};
  }
}

}  // namespace

V2f transformUv(const scene::TextureRef& ref, const V2f& uv) {
  if (ref.rotation == 0.0f && ref.scale == V2f(1, 1) && ref.offset == V2f(0, 0)) return uv;
  // KHR_texture_transform: T * R * S, with the README's GLSL rotation
  // mat3(cos, sin, 0, -sin, cos, 0, 0, 0, 1) read column by column.
  const float c = std::cos(ref.rotation), s = std::sin(ref.rotation);
  const V2f v(uv.x * ref.scale.x, uv.y * ref.scale.y);
  return {ref.offset.x + c * v.x - s * v.y, ref.offset.y + s * v.x + c * v.y};
}

UvFootprint transformFootprint(const scene::TextureRef& ref, const UvFootprint& d) {
  if (ref.rotation == 0.0f && ref.scale == V2f(1, 1)) return d;
  const float c = std::cos(ref.rotation), s = std::sin(ref.rotation);
  auto map = [&](float du, float dv) {
    const float x = du * ref.scale.x, y = dv * ref.scale.y;
    return V2f(c * x - s * y, s * x + c * y);
  };
  const V2f dx = map(d.dudx, d.dvdx), dy = map(d.dudy, d.dvdy);
  return {dx.x, dx.y, dy.x, dy.y};
}

V4f sampleTexture(const scene::Scene& scene, const scene::TextureRef& ref, const V2f& uv, const UvFootprint& d,
                  const FilteredTextures* filtered) {
  V4f out;
  if (filtered && !ref.nearest && ref.texture >= 0 &&
      filtered->lookup(ref.texture, transformUv(ref, uv), transformFootprint(ref, d), ref.wrapS, ref.wrapT, out))
    return out;
  return sampleTexture(scene, ref, uv);
}

V4f sampleTexture(const scene::Scene& scene, const scene::TextureRef& ref, const V2f& uvIn) {
  if (ref.texture < 0 || ref.texture >= int(scene.textures.size())) return V4f(1.0f);
  const scene::Texture& t = scene.textures[ref.texture];
  if (t.width <= 0 || t.height <= 0 || t.channels <= 0 ||
      t.pixels.size() < std::size_t(t.width) * t.height * t.channels)
    return V4f(1.0f);
  const V2f uv = transformUv(ref, uvIn);
  double x = double(uv.x) * t.width - 0.5, y = double(uv.y) * t.height - 0.5;
  if (!std::isfinite(x) || !std::isfinite(y)) return rgba(t, 0, 0);
  if (ref.nearest)
    return rgba(t, wrapIndex(std::floor(x + 0.5), t.width, ref.wrapS), wrapIndex(std::floor(y + 0.5), t.height, ref.wrapT));
  const double fx = std::floor(x), fy = std::floor(y);
  const float tx = float(x - fx), ty = float(y - fy);
  const int x0 = wrapIndex(fx, t.width, ref.wrapS), x1 = wrapIndex(fx + 1, t.width, ref.wrapS);
  const int y0 = wrapIndex(fy, t.height, ref.wrapT), y1 = wrapIndex(fy + 1, t.height, ref.wrapT);
  return (rgba(t, x0, y0) * (1 - tx) + rgba(t, x1, y0) * tx) * (1 - ty) +
         (rgba(t, x0, y1) * (1 - tx) + rgba(t, x1, y1) * tx) * ty;
}

}  // namespace gt::render

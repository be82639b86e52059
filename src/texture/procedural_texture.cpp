#include "texture/procedural_texture.h"

#include <cmath>
#include <stdexcept>

namespace gt::tex {

ProceduralTexture::ProceduralTexture(const ProceduralTextureDesc& desc)
    : desc_(desc),
      noise_(desc.noise),
      map_(desc.stops),
      prefiltered_(map_, NoiseToT::fromSigma(noise_.sigma(), desc.range)),
      mapping_(NoiseToT::fromSigma(noise_.sigma(), desc.range)) {
  if (!std::isfinite(desc.bump)) throw std::invalid_argument("bump must be finite");
}

Rgb ProceduralTexture::color(const ShadingPoint& sp) const {
  const bool prefilter = desc_.prefilter && desc_.noise.filter;
  const NoiseSample s = noise_.sample(sp, prefilter, false);
  if (!prefilter) return map_.at(mapping_.t(s.value));
  return prefiltered_.atNoise(s.value, std::sqrt(s.removedVariance));
}

Vec3 ProceduralTexture::bumpedNormal(const ShadingPoint& sp) const {
  const Vec3 n = gabor::normalize(sp.n);
  if (desc_.bump == 0.0f) return n;
  const NoiseSample s = noise_.sample(sp, false, true);
  const float k = desc_.bump / float(noise_.sigma());
  Vec3 g = k * s.gradient;
  g = g - gabor::dot(g, n) * n;  // only the tangential part tilts the normal
  const Vec3 b = gabor::normalize(n - g);
  return gabor::isFinite(b) ? b : n;
}

}  // namespace gt::tex

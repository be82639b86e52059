#include "texture/procedural_texture.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gt::tex {

ProceduralTexture::ProceduralTexture(const ProceduralTextureDesc& desc)
    : desc_(desc),
      noise_(desc.noise),
      map_(desc.stops),
      prefiltered_(map_, NoiseToT::fromSigma(noise_.sigma(), desc.range)),
      mapping_(NoiseToT::fromSigma(noise_.sigma(), desc.range)) {
  if (!std::isfinite(desc.bump)) throw std::invalid_argument("bump must be finite");
  const gabor::NoiseOutput o = desc.noise.noise.output;
  if (desc.bump != 0.0f && o != gabor::NoiseOutput::Value)
    throw std::invalid_argument(std::string("bump needs the noise's value output, not \"") + gabor::toString(o) +
                                "\" (its gradient is only computed for the value)");
  // Where the outputs land on the map: phase (-pi, pi] -> [0, 1) as Blender's Phase; a
  // phasor profile [-1, 1] -> [0, 1]; intensity [0, range sigma] -> [0, 1].
  if (o == gabor::NoiseOutput::Phase) outputToT_ = {float(0.5 / M_PI), 0.5f};
  else if (o == gabor::NoiseOutput::Phasor) outputToT_ = {0.5f, 0.5f};
  else if (o == gabor::NoiseOutput::Intensity) outputToT_ = {noise_.sigma() > 0.0 ? float(1.0 / (desc.range * noise_.sigma())) : 0.0f, 0.0f};
}

Rgb ProceduralTexture::color(const ShadingPoint& sp) const {
  // Non-value outputs are already footprint averages (phasor.h): mapped, not prefiltered.
  if (desc_.noise.noise.output != gabor::NoiseOutput::Value) return map_.at(outputToT_.t(noise_.output(sp)));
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

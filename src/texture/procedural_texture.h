// texture = colormap(noise): a NoiseTexture read through a colour map, prefiltered as in
// Hart et al. 1999 (the paper's Sec. 5.2, end): when filtering removes noise variance,
// the colour is the map averaged over a Gaussian of that variance around the filtered
// value, not the map of the filtered value. Scalars (roughness, metallic, masks) are a
// two-stop grey map from `lo` to `hi`; bumps use the noise gradient.
#pragma once
#include <memory>
#include <string>

#include "texture/colormap.h"
#include "texture/noise_texture.h"

namespace gt::tex {

struct ProceduralTextureDesc {
  NoiseTextureDesc noise;
  std::vector<ColorStop> stops;  // the colour map (linear RGB); scalars: grey stops
  float range = 3.0f;            // noise sigmas that reach the ends of the map (value and
                                 // intensity outputs; phase and phasor fill [0, 1] exactly)
  bool prefilter = true;         // average the map over the removed variance
  float bump = 0.0f;             // bump height per noise sigma (world units); 0 = none
};

class ProceduralTexture {
 public:
  // Throws std::invalid_argument / gabor::ParamError for invalid descriptions.
  explicit ProceduralTexture(const ProceduralTextureDesc& desc);

  Rgb color(const ShadingPoint& sp) const;
  float scalar(const ShadingPoint& sp) const { return color(sp).r; }  // grey maps
  // The shading normal perturbed by the bump height h = bump * noise / sigma:
  // n' = normalize(n - grad h), with grad h along the surface (Blinn 1978).
  Vec3 bumpedNormal(const ShadingPoint& sp) const;
  bool hasBump() const { return desc_.bump != 0.0f; }

  const ProceduralTextureDesc& desc() const { return desc_; }
  const NoiseTexture& noise() const { return noise_; }

 private:
  ProceduralTextureDesc desc_;
  NoiseTexture noise_;
  ColorMap map_;
  PrefilteredColorMap prefiltered_;
  NoiseToT mapping_;
  NoiseToT outputToT_;  // phase, intensity and phasor outputs -> t
};

}  // namespace gt::tex

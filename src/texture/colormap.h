// Colour maps for procedural textures: piecewise-linear gradients over t in [0, 1], the
// mapping from a noise value to t, and the prefiltered lookup of Hart et al. 1999 (the
// colour averaged over the noise variance that filtering removed; paper Sec. 5.2).
// Standard C++ only. All colours are linear RGB. See docs/COLORMAPS.md.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace gt::tex {

struct Rgb {
  float r = 0.0f, g = 0.0f, b = 0.0f;
};

struct ColorStop {
  float position;  // in [0, 1]; strictly increasing along a map, first 0, last 1
  Rgb color;       // linear RGB, finite and >= 0
};

// sRGB transfer function to linear (IEC 61966-2-1), for the built-in tables which are
// published in sRGB.
float srgbToLinear(float v);

class ColorMap {
 public:
  // Throws std::invalid_argument naming the offending stop index when: fewer than 2
  // stops, a non-finite position or colour, a negative colour component, positions not
  // strictly increasing, or first position != 0 / last != 1.
  explicit ColorMap(std::vector<ColorStop> stops);

  // Linear interpolation between the neighbouring stops; t is clamped to [0, 1] and a
  // NaN t is taken as 0.5 (the noise mean), so the result is always a finite colour.
  Rgb at(float t) const;

  const std::vector<ColorStop>& stops() const { return stops_; }

  // Built-in maps by name (see builtinNames()); throws std::invalid_argument listing the
  // valid names for an unknown one.
  static ColorMap builtin(const std::string& name);
  static std::vector<std::string> builtinNames();

 private:
  std::vector<ColorStop> stops_;
};

// Noise value -> t, as the noise command's PNG mapping: t = 0.5 + 0.5 n / (range sigma).
struct NoiseToT {
  float scale = 0.0f;   // 0.5 / (range sigma)
  float offset = 0.5f;

  // sigma: the noise's analytic standard deviation (>= 0; 0 maps everything to 0.5);
  // range: how many sigmas reach the ends of the map (> 0). Throws std::invalid_argument
  // on negative or non-finite arguments.
  static NoiseToT fromSigma(double sigma, double range = 3.0);

  float t(float n) const { return offset + scale * n; }
  // A standard deviation in noise units expressed in t units (the s_t of the table).
  float sigmaToT(float s) const { return (scale < 0.0f ? -scale : scale) * s; }
};

// Table of entry(t, s) = E[ map(clamp(t + s Z, 0, 1)) ], Z ~ N(0, 1): the colour map
// averaged over a Gaussian of std s (in t units) around t. The clamp is part of the
// definition (noise beyond the map's range saturates), so as s grows the entry tends to
// (map(0) + map(1)) / 2. Entries are computed in closed form (erf) per linear segment;
// lookups interpolate bilinearly. Immutable after construction: share it between render
// threads freely.
class PrefilteredColorMap {
 public:
  struct Options {
    int tResolution = 512;  // nodes t_i = i / (tResolution - 1)
    // Columns: s_0 = 0 (the map itself), then s_1 = minS ... s_{n-1} = maxS spaced
    // geometrically. Entries depend on (t - stop) / s, so a constant ratio between
    // columns gives a constant relative interpolation error in s.
    int sResolution = 64;
    float minS = 1e-3f;  // about half a t cell: narrower blurs are below the t resolution
    float maxS = 1.0f;   // s beyond this uses the last column
  };

  // Throws std::invalid_argument on tResolution < 2, sResolution < 3 (either > 8192),
  // or not 0 < minS < maxS <= 100.
  PrefilteredColorMap(const ColorMap& map, NoiseToT mapping, Options options);
  PrefilteredColorMap(const ColorMap& map, NoiseToT mapping);

  // s_t: the removed standard deviation in t units. s_t <= 0 or NaN gives map.at(t)
  // exactly (column 0 is the map itself, not a sampled copy); s_t > maxS clamps.
  Rgb at(float t, float sT) const;
  // The same in noise units: n the filtered noise value, removedSigma the std of the
  // noise variance the filter removed (sqrt(sigma^2 - filtered variance)).
  Rgb atNoise(float n, float removedSigma) const {
    return at(mapping_.t(n), mapping_.sigmaToT(removedSigma));
  }

  // Exact (closed-form, double precision) average at one (t, s): what the table samples.
  Rgb exact(float t, float sT) const;

  const ColorMap& map() const { return map_; }
  const NoiseToT& mapping() const { return mapping_; }
  const Options& options() const { return options_; }
  float sNode(int j) const;  // position of column j
  float tNode(int i) const { return float(i) / float(options_.tResolution - 1); }

 private:
  Rgb node(int i, int j) const { return table_[std::size_t(j) * std::size_t(options_.tResolution) + std::size_t(i)]; }
  Rgb lerpT(int j, int i0, float ft) const;

  ColorMap map_;
  NoiseToT mapping_;
  Options options_;
  double logRatio_ = 0.0;    // ln(maxS / minS)
  std::vector<float> sNodes_;  // sNode(j) for every column
  std::vector<Rgb> table_;  // column-major in s: table_[j * tResolution + i]
};

}  // namespace gt::tex

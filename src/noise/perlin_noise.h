// Improved Perlin noise (Perlin 2002, "Improving Noise", SIGGRAPH) and its fractal sums
// (fBm, turbulence) with the octave clamping from the ray-differential footprint that
// pbrt-v4 uses (Pharr, Jakob & Humphreys, pbrt-v4, src/pbrt/util/noise.cpp, FBm and
// Turbulence). A comparison noise for the Gabor noise beside it: same value + gradient
// interface, 2D on the plane and 3D (solid, evaluated at a surface's hit position).
// Standard C++ only. docs/NOISE.md, "Perlin noise", states the normalisation.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "noise/params.h"
#include "noise/surface_noise.h"
#include "noise/vec3.h"

namespace gabor {

enum class PerlinFractal : uint8_t {
  Fbm,         // sum_i gain^i N(f lacunarity^i p)
  Turbulence,  // sum_i gain^i |N(f lacunarity^i p)|, centred (see PerlinNoise)
};

struct PerlinParams {
  uint32_t seed = 0;          // picks the lattice permutations (one per octave)
  float frequency = 1.0f;     // lattice cells per unit length of the first octave
  int octaves = 8;            // pbrt-v4's FBm / wrinkled textures default to 8
  // pbrt-v4 scales each octave by 1.99, not 2, so the octaves' lattices do not line up
  // (with exactly 2 every octave vanishes at the first octave's lattice points).
  float lacunarity = 1.99f;
  float gain = 0.5f;          // amplitude ratio of successive octaves (pbrt's omega)
  PerlinFractal fractal = PerlinFractal::Fbm;
};

constexpr int kMaxPerlinOctaves = 32;
constexpr float kMaxPerlinLacunarity = 16.0f;
// Highest octave's frequency f lacunarity^(octaves - 1), cycles per unit: beyond it a
// float position cannot place a point inside its lattice cell for any useful extent.
constexpr double kMaxPerlinFrequency = 1e7;

// Throws ParamError ("/octaves", "/lacunarity", "/gain", "/frequency") for NaN,
// octaves outside [1, 32], lacunarity outside (1, 16], gain outside (0, 1), and a
// non-positive or absurd frequency.
void validate(const PerlinParams& params);
const char* toString(PerlinFractal f);

// One octave: Perlin's improved gradient noise on the integer lattice, for one
// permutation. Perlin 2002: the quintic fade 6t^5 - 15t^4 + 10t^3 (C2, so the second
// derivative is continuous across cells, Sec. 2), gradients from the 12 directions to
// the edge midpoints of a cube (padded to 16 by repeating four, so the hash needs only
// "& 15", Sec. 3), and a 256-entry permutation hashed as P[P[P[X] + Y] + Z]. Perlin's
// reference fixes one permutation; ours is shuffled from the seed (Fisher-Yates with
// the library's PRNG), so different seeds give different, deterministic noises.
class PerlinLattice {
 public:
  explicit PerlinLattice(uint32_t seed);

  // Raw noise, unnormalised: exactly 0 at every lattice point (the corner's own
  // gradient sees a zero offset and every other corner's fade weight is 0). Period 256.
  float noise3(Vec3 p, Vec3* gradient = nullptr) const;
  // The z = 0 slice of noise3 (only the four z = 0 corners contribute there, whose
  // gradients project to (+-1, +-1), (+-1, 0), (0, +-1)); gradient d/dx, d/dy.
  float noise2(float x, float y, float* gx = nullptr, float* gy = nullptr) const;

 private:
  template <bool kGrad>
  float noise3Impl(Vec3 p, Vec3* gradient) const;
  template <bool kGrad>
  float noise2Impl(float x, float y, float* gx, float* gy) const;
  std::array<uint8_t, 512> perm_{};  // the permutation, doubled so P[i + j] needs no wrap
};

// Spatial average variance of the raw noise over a lattice cell, in closed form: with
// corner weights w(t) = fade(t) or 1 - fade(t) and offsets t or t - 1, the cross terms
// of different corners average to 0 and each corner's term separates per axis:
//   3D: tr(E[g g^T]) A B^2,  2D (z = 0): (E[gx^2] + E[gy^2]) A B,
//   A = int_0^1 2 (1 - fade)^2 t^2 dt = 535/9009, B = int_0^1 2 fade^2 dt = 181/231,
// E[g g^T] = diag(10, 12, 10) / 16 for the 16-entry gradient table (every entry is
// used equally often: each level of the hash is a permutation). Exact rationals:
constexpr double kPerlinVariance3D = 35054270.0 / 480729249.0;  // 0.0729189 (sd 0.27004)
constexpr double kPerlinVariance2D = 96835.0 / 1513512.0;       // 0.0639803 (sd 0.25294)
// For one seed the spatial variance departs from these by a few per cent (sd 4 % over
// seeds, measured): Perlin's hash builds each row of the lattice from shifts of one
// 256-entry sequence, so neighbouring corners' cross terms do not cancel in a single
// realisation. Over 128 seeds x 2^20 points the measured means are 0.072914 and 0.064010.
// E|N| / sd(N): the mean absolute value of one normalised octave, measured the same way
// (128 seeds x 2^20 points: 3D 0.81539, 2D 0.80932, standard errors 0.0008 and 0.0011;
// a Gaussian would give 0.798). Turbulence subtracts it, where pbrt-v4 adds 0.2 for
// each clamped octave (close to the raw E|N| = 0.8154 * 0.2700 = 0.220). The test
// PerlinLattice.VarianceAndMeanAbsoluteValueMatchTheConstants re-measures it.
constexpr double kPerlinMeanAbs3D = 0.8154;
constexpr double kPerlinMeanAbs2D = 0.8093;

// Each octave is normalised to unit variance (N / sd above) and the sum is divided by
// sqrt(sum_i gain^(2i)), so fBm has unit variance when octaves are uncorrelated (each
// octave has its own permutation; measured in the tests). Turbulence is centred:
//   T = sum_i gain^i (|n_i| - m) / (sqrt(sum_i gain^(2i)) sqrt(1 - m^2)),  m = E|n_i|,
// unit variance and zero mean, so it maps through colour maps like the Gabor noise. A
// clamped octave then contributes 0, which is pbrt-v4's replacing it by its mean.
class PerlinNoise {
 public:
  explicit PerlinNoise(const PerlinParams& params);  // throws ParamError

  // All octaves (no footprint).
  float evaluate(float x, float y) const { return fractal2(x, y, params_.octaves, nullptr, nullptr); }
  float evaluateGrad(float x, float y, float& gx, float& gy) const { return fractal2(x, y, params_.octaves, &gx, &gy); }
  float evaluate(Vec3 p) const { return fractal3(p, params_.octaves, nullptr); }
  float evaluateGrad(Vec3 p, Vec3& gradient) const { return fractal3(p, params_.octaves, &gradient); }

  // pbrt-v4's clamping. Octave i has lattice frequency f L^i; sampled with spacing
  // len (the larger ray differential) it aliases once f L^i len exceeds 1/2, so the
  // octave count is limited to the real number
  //   n = clamp(log_L(1 / (2 f len)), 0, octaves)
  // (pbrt: n = -1 - log2(len) with f = 1 and log2 for its L = 1.99). Octaves below
  // floor(n) are summed in full; octave floor(n) is faded in by smoothstep(0.3, 0.7,
  // n - floor(n)), so n (and the texture) changes continuously with the footprint; the
  // rest are dropped. len = 2 sigma max(|dpdx|, |dpdy|): the default filter width
  // sigma = 0.5 pixels is pbrt's rule exactly. A zero footprint gives n = octaves, a
  // non-finite or huge one n = 0 (the noise's mean, 0).
  double octaveCount(const Footprint& f, float sigma) const;
  double octaveCount(double len) const;
  // Octaves whose value is evaluated at n: floor(n), plus one if the faded one has weight.
  int octavesEvaluated(double n) const;

  // The fractal sum clamped to n octaves as above (n = octaves: the full sum).
  float fractal3(Vec3 p, double n, Vec3* gradient) const;
  float fractal2(float x, float y, double n, float* gx, float* gy) const;
  float evaluateFiltered(Vec3 p, const Footprint& f, float sigma, Vec3* gradient = nullptr) const {
    return fractal3(p, octaveCount(f, sigma), gradient);
  }

  // Variance of the sum of the first n octaves (the model: octaves uncorrelated, each of
  // unit variance): 1 at n = octaves, sum of the kept weights^2 over the full sum.
  double variance() const { return 1.0; }
  double clampedVariance(double n) const;
  double sigma() const { return 1.0; }

  const PerlinParams& params() const { return params_; }

 private:
  // Weight of octave i at octave count n: 1, the smoothstep fade, or 0.
  static double octaveWeight(int i, double n);

  PerlinParams params_;
  std::vector<PerlinLattice> lattices_;  // one permutation per octave
  std::vector<float> frequency_;         // f L^i
  std::vector<float> amplitude_;         // gain^i / norm (/ sd of one octave, per dimension below)
  float scale2_ = 1.0f, scale3_ = 1.0f;  // 1 / sd of a raw octave (2D slice, 3D)
  float meanAbs2_ = 0.0f, meanAbs3_ = 0.0f;  // turbulence centring, in normalised units
  double norm2Sum_ = 1.0;                // sum_i gain^(2i)
};

}  // namespace gabor

// Wavelet noise (R. L. Cook & T. DeRose, "Wavelet Noise", SIGGRAPH 2005): a tile of
// random coefficients of a quadratic B-spline from which the part a coarser B-spline can
// represent has been subtracted, so each band holds roughly one octave of frequencies,
// [1/4, 1/2] cycles per coefficient, with little energy below it. Evaluation is the
// B-spline sum (Sec. 3.1), multi-band sums are the same tile at doubling frequencies with
// band weights (Sec. 3.4), and 3D noise on a surface is the paper's projected noise
// (Sec. 3.3), which keeps the band limit a plain 2D slice of 3D noise loses. Because the
// bands are band-limited, dropping the bands finer than the pixel footprint is a real
// low-pass filter (Sec. 4), unlike Perlin's octave clamping. A comparison noise beside
// Gabor, with the same value + gradient interface, 2D (its own 2D tile) and 3D.
// Standard C++ only. docs/NOISE.md, "Wavelet noise", gives the measured numbers.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "noise/params.h"
#include "noise/surface_noise.h"
#include "noise/vec3.h"

namespace gabor {

struct WaveletParams {
  uint32_t seed = 0;          // picks the tile's white noise and the bands' offsets
  float frequency = 1.0f;     // coefficients per unit length of band 0 (its band: [f/4, f/2] cycles/unit)
  int bands = 4;              // band b has frequency f 2^b (the construction is dyadic)
  float gain = 0.5f;          // band weights w_b = gain^b, unless `weights` is given
  std::vector<float> weights; // the paper's w_b explicitly (size == bands), or empty
  int tileSize = 128;         // coefficients per tile side: even (the paper: n even)
  bool projected = true;      // on surfaces: the projected noise (Sec. 3.3), else the 3D slice
};

constexpr int kMaxWaveletBands = 24;
constexpr int kMinWaveletTile = 8, kMaxWaveletTile = 256;  // 256^3 floats = 64 MiB
constexpr double kMaxWaveletFrequency = 1e7;               // as Perlin's: float positions

// Throws ParamError ("/bands", "/gain", "/weights", "/weights/<i>", "/frequency",
// "/tile_size") for NaN, bands outside [1, 24], gain outside (0, 1], negative weights or
// weights all 0, a weights list whose size is not bands, an odd tile size or one outside
// [8, 256], and a non-positive or absurd frequency.
void validate(const WaveletParams& params);

// The paper's refinement filter p and downsampling filter a (its Appendix tabulates a;
// we compute it). Quadratic B-spline B on [0, 3): B(x) = sum_k p_k B(2x - k),
// p = (1, 3, 3, 1) / 4. Upsampling a coarse sequence r: n_i = sum_j p_{i - 2j} r_j.
// Downsampling is the least-squares projection of sum_i n_i B(x - i) onto the coarse
// B-splines B(x/2 - j): r_j = sum_d a_d n_{2j + d}, a = G^-1 applied to the inner
// products of coarse and fine B-splines (G: the coarse basis's Gram matrix, whose rows
// are the quintic B-spline at the integers, (1, 26, 66, 26, 1) / 120). a is infinite but
// decays like 0.43^|t|; we keep d in [kWaveletFilterLo, kWaveletFilterLo + 32), 16 taps
// either side of its centre 1.5, as the paper does (its ARAD = 16).
constexpr int kWaveletFilterLo = -14;
const std::array<double, 32>& waveletDownsampleFilter();  // a_d at d = kWaveletFilterLo + index
constexpr double kWaveletUpsampleFilter[4] = {0.25, 0.75, 0.75, 0.25};

// One periodic line: `fine` has n (even) entries, `coarse` n / 2, both read/written with a
// stride (so one routine serves every axis of a tile).
void waveletDownsample(const float* fine, float* coarse, int n, int stride);
void waveletUpsample(const float* coarse, float* fine, int n, int stride);

// A band-limited noise tile (Cook & DeRose, Sec. 3.2 and the Appendix): white Gaussian
// coefficients R, minus their projection onto the coarse space (downsample then upsample
// along each axis in turn), plus the result shifted by an odd offset along every axis
// (the projection treats even and odd coefficients differently; adding an odd shift
// evens out their variances, as the paper does). Then centred and scaled so the
// B-spline-interpolated noise has exactly zero mean and unit variance over the tile.
// Periodic with period `size`; dims 2 or 3.
class WaveletTile {
 public:
  // Cached per (seed, size, dims): built once (thread-safe), shared while in use.
  static std::shared_ptr<const WaveletTile> get(uint32_t seed, int size, int dims);
  // Uncached (the cache calls it).
  WaveletTile(uint32_t seed, int size, int dims);

  int size() const { return size_; }
  int dims() const { return dims_; }
  const std::vector<float>& coefficients() const { return c_; }  // x fastest
  // Spatial variance of the interpolated noise before the final scaling, per unit
  // variance of the white noise (docs/NOISE.md states it).
  double rawVariance() const { return rawVariance_; }

 private:
  int size_, dims_;
  std::vector<float> c_;
  double rawVariance_ = 0.0;
};

// Exact spatial mean and variance over one period of the noise sum_c c_c B(x - c) for a
// periodic coefficient array (size^dims, x fastest): the mean is the mean coefficient
// (B sums to 1), the second moment sum_c c_c (G * c)_c / size^dims with G the B-spline's
// autocorrelation at the integers, separable (1, 26, 66, 26, 1) / 120 per axis.
void waveletTileMoments(const std::vector<float>& c, int size, int dims, double& mean, double& variance);

// Variance of one band of the projected noise (Sec. 3.3) relative to the plain 3D
// noise's, which is 1 by the tile's normalisation; the projected noise is divided by its
// square root. Measured: 4 seeds x 2^17 points with uniformly random normals, tile 128:
// 1.5029, 1.5260, 1.5115, 1.5218. It depends on the normal by a few per cent (axis
// normals ~1.57, the (1,1,1) diagonal ~1.48), so the projected noise's variance is 1
// within about +-4 %. (The paper's code divides its 3D and projected noises by the
// square roots of 0.210 and 0.296, a ratio of 1.41, for its own tile.)
constexpr double kWaveletProjectedVariance = 1.5155;

// The noise: sum over bands b < n of a_b w_b(n) N(f 2^b p + o_b), with N one band of the
// tile (unit variance), a_b = w_b / sqrt(sum_b w_b^2) (so the full sum has unit variance
// when bands are uncorrelated: they occupy disjoint octaves; measured in the tests), w_b(n)
// the footprint's weight of band b (1, a fade, 0) and o_b a per-band offset drawn from the
// seed (so the bands are not aligned at the origin).
class WaveletNoise {
 public:
  explicit WaveletNoise(const WaveletParams& params);  // throws ParamError

  // All bands, no footprint. 2D: the 2D tile; 3D: the 3D tile; projected: the 3D tile
  // projected onto the plane through p with unit normal n (Sec. 3.3).
  float evaluate(float x, float y) const { return bands2(x, y, params_.bands, nullptr, nullptr); }
  float evaluateGrad(float x, float y, float& gx, float& gy) const { return bands2(x, y, params_.bands, &gx, &gy); }
  float evaluate(Vec3 p) const { return bands3(p, params_.bands, nullptr); }
  float evaluateGrad(Vec3 p, Vec3& gradient) const { return bands3(p, params_.bands, &gradient); }
  float evaluateProjected(Vec3 p, Vec3 n, Vec3* gradient = nullptr) const {
    return bandsProjected(p, n, params_.bands, gradient);
  }

  // Footprint band selection. Band b's finest frequency is f 2^b / 2; sampled with
  // spacing len it stays below Nyquist 1 / (2 len) while f 2^b len <= 1, so
  //   n = clamp(1 + log2(1 / (f len)), 0, bands)
  // bands are alias-free. Bands below floor(n) count fully, band floor(n) is faded in by
  // smoothstep(0.3, 0.7, n - floor(n)) (as PerlinNoise does, so the texture changes
  // continuously with the footprint), the rest are dropped: the paper's Sec. 4 drops
  // whole bands. len = 2 sigma max(|dpdx|, |dpdy|); zero footprint: all bands; a
  // non-finite or huge one: none (the mean, 0).
  double bandCount(const Footprint& f, float sigma) const;
  double bandCount(double len) const;
  int bandsEvaluated(double n) const;

  // The band sums up to n bands (n = bands: all). The projected one falls back to the
  // plain 3D noise for a zero or non-finite normal.
  float bands2(float x, float y, double n, float* gx, float* gy) const;
  float bands3(Vec3 p, double n, Vec3* gradient) const;
  float bandsProjected(Vec3 p, Vec3 normal, double n, Vec3* gradient) const;

  // Variance of the sum of the first n bands in the model (bands uncorrelated, each of
  // unit variance): 1 at n = bands.
  double variance() const { return 1.0; }
  double clampedVariance(double n) const;
  double sigma() const { return 1.0; }

  // One band, unit variance, at q in coefficient units (band 0 at q = f p); gradients in
  // coefficient units too.
  float band2(double x, double y, float* gx, float* gy) const;
  float band3(const double q[3], Vec3* gradient) const;
  float bandProjected(const double q[3], Vec3 n, Vec3* gradient) const;

  const WaveletParams& params() const { return params_; }
  const WaveletTile& tile2() const;
  const WaveletTile& tile3() const;

 private:
  static double bandWeight(int b, double n);

  WaveletParams params_;
  std::vector<double> frequency_;  // f 2^b
  std::vector<float> amplitude_;   // w_b / sqrt(sum w^2)
  std::vector<std::array<double, 3>> offset_;  // o_b, coefficient units in [0, size)
  double norm2Sum_ = 1.0;
  // Tiles are built on first use (the 2D image command never needs the 3D tile).
  struct Tiles;
  std::shared_ptr<Tiles> tiles_;
};

}  // namespace gabor

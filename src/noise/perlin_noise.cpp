#include "noise/perlin_noise.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "noise/prng.h"
#include "noise/footprint_fade.h"
#include "noise/seeding.h"

namespace gabor {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Perlin 2002, Sec. 3: the 12 vectors from a cube's centre to its edge midpoints, then
// four of them again (1,1,0), (-1,1,0), (0,-1,1), (0,-1,-1) so that a 4-bit hash picks
// one; the repetition skews the choice slightly, which the paper accepts (and which the
// variance constants in the header account for).
constexpr float kGradients[16][3] = {{1, 1, 0},  {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
                                     {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1},  {0, 1, -1}, {0, -1, -1},
                                     {1, 1, 0},  {-1, 1, 0}, {0, -1, 1}, {0, -1, -1}};

// Perlin 2002, Sec. 2: the quintic fade 6t^5 - 15t^4 + 10t^3, whose first and second
// derivatives vanish at t = 0 and 1 (the original 3t^2 - 2t^3 left the second derivative
// discontinuous across cells, visible in bump-mapped noise). Its derivative 30t^2 (t-1)^2.
inline float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
inline float fadeDerivative(float t) { return 30.0f * t * t * (t - 1.0f) * (t - 1.0f); }

// The lattice cell of a coordinate, reduced modulo the 256 period in double precision
// (exact for every float), and the float offset inside the cell.
inline void cell(float x, int& i, float& f) {
  const double fl = std::floor(double(x));
  f = float(double(x) - fl);
  if (f >= 1.0f) f = 0.99999994f;  // x - floor(x) rounded up to 1 for tiny negative x
  // fmod is slow: only coordinates beyond int64 need it (two's complement & 255 is the
  // positive remainder for negative cells too).
  const int64_t k = std::fabs(fl) < 9e18 ? int64_t(fl) : int64_t(std::fmod(fl, 256.0));
  i = int(k & 255);
}

// Value and gradient of one lerp stage: lerp(t, a, b) = a + t (b - a) keeps a exactly at
// t = 0 (so the noise is exactly 0 at lattice points); its derivative along the stage's
// axis gains dt (b - a).
struct VG {
  float v;
  float g[3];
};
template <bool kGrad>
inline VG lerp(float t, float dt, int axis, const VG& a, const VG& b) {
  VG r{};  // g stays 0 without kGrad (copying it uninitialised warned)
  r.v = a.v + t * (b.v - a.v);
  if (kGrad) {
    for (int k = 0; k < 3; ++k) r.g[k] = a.g[k] + t * (b.g[k] - a.g[k]);
    r.g[axis] += dt * (b.v - a.v);
  }
  return r;
}

}  // namespace

const char* toString(PerlinFractal f) { return f == PerlinFractal::Fbm ? "fbm" : "turbulence"; }

void validate(const PerlinParams& p) {
  if (p.octaves < 1 || p.octaves > kMaxPerlinOctaves)
    throw ParamError("/octaves", "must be an integer in [1, " + std::to_string(kMaxPerlinOctaves) + "], got " +
                                     std::to_string(p.octaves));
  if (!std::isfinite(p.lacunarity) || !(p.lacunarity > 1.0f) || p.lacunarity > kMaxPerlinLacunarity)
    throw ParamError("/lacunarity", "must be a number in (1, " + fmt(kMaxPerlinLacunarity) +
                                        "] (each octave's frequency over the previous one's), got " + fmt(p.lacunarity));
  if (!std::isfinite(p.gain) || !(p.gain > 0.0f && p.gain < 1.0f))
    throw ParamError("/gain", "must be a number strictly between 0 and 1, got " + fmt(p.gain));
  if (!std::isfinite(p.frequency) || !(p.frequency > 0.0f))
    throw ParamError("/frequency", "must be a positive finite number, got " + fmt(p.frequency));
  const double top = double(p.frequency) * std::pow(double(p.lacunarity), double(p.octaves - 1));
  if (!(top <= kMaxPerlinFrequency))
    throw ParamError("/frequency", "the highest octave's frequency, frequency * lacunarity^(octaves - 1) = " +
                                       fmt(top) + " cycles per unit, exceeds " + fmt(kMaxPerlinFrequency) +
                                       " (float positions cannot resolve it)");
}

PerlinLattice::PerlinLattice(uint32_t seed) {
  for (int i = 0; i < 256; ++i) perm_[std::size_t(i)] = uint8_t(i);
  // Fisher-Yates; the multiply-shift takes the generator's high bits (the low bits of a
  // power-of-two-modulus LCG have short periods).
  Prng rng(scrambleSeed(seed));
  for (int i = 255; i > 0; --i) {
    const int j = int((uint64_t(rng.next()) * uint64_t(i + 1)) >> 32);
    std::swap(perm_[std::size_t(i)], perm_[std::size_t(j)]);
  }
  for (int i = 0; i < 256; ++i) perm_[std::size_t(256 + i)] = perm_[std::size_t(i)];
}

template <bool kGrad>
float PerlinLattice::noise3Impl(Vec3 p, Vec3* gradient) const {
  if (!isFinite(p)) {
    if (gradient) *gradient = {};
    return 0.0f;
  }
  int X, Y, Z;
  float fx, fy, fz;
  cell(p.x, X, fx);
  cell(p.y, Y, fy);
  cell(p.z, Z, fz);
  // Corner (a, b, c): hash P[P[P[X + a] + Y + b] + Z + c] & 15 picks its gradient, dotted
  // with the offset from the corner (Perlin 2002, Sec. 3).
  auto corner = [&](int a, int b, int c) {
    const int h = perm_[std::size_t(perm_[std::size_t(perm_[std::size_t(X + a)] + Y + b)] + Z + c)] & 15;
    const float* g = kGradients[h];
    const float dx = fx - float(a), dy = fy - float(b), dz = fz - float(c);
    return VG{g[0] * dx + g[1] * dy + g[2] * dz, {g[0], g[1], g[2]}};
  };
  const float u = fade(fx), v = fade(fy), w = fade(fz);
  const float du = fadeDerivative(fx), dv = fadeDerivative(fy), dw = fadeDerivative(fz);
  const VG x00 = lerp<kGrad>(u, du, 0, corner(0, 0, 0), corner(1, 0, 0));
  const VG x10 = lerp<kGrad>(u, du, 0, corner(0, 1, 0), corner(1, 1, 0));
  const VG x01 = lerp<kGrad>(u, du, 0, corner(0, 0, 1), corner(1, 0, 1));
  const VG x11 = lerp<kGrad>(u, du, 0, corner(0, 1, 1), corner(1, 1, 1));
  const VG y0 = lerp<kGrad>(v, dv, 1, x00, x10), y1 = lerp<kGrad>(v, dv, 1, x01, x11);
  const VG r = lerp<kGrad>(w, dw, 2, y0, y1);
  if (gradient) *gradient = {r.g[0], r.g[1], r.g[2]};
  return r.v;
}

float PerlinLattice::noise3(Vec3 p, Vec3* gradient) const {
  return gradient ? noise3Impl<true>(p, gradient) : noise3Impl<false>(p, nullptr);
}

template <bool kGrad>
float PerlinLattice::noise2Impl(float x, float y, float* gx, float* gy) const {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    if (gx) *gx = 0.0f;
    if (gy) *gy = 0.0f;
    return 0.0f;
  }
  int X, Y;
  float fx, fy;
  cell(x, X, fx);
  cell(y, Y, fy);
  // noise3 at z = 0: Z = 0, fz = 0, the fade weight of the z = 1 corners is 0 and
  // g.z * 0 adds nothing, so this is the same value, bit for bit.
  auto corner = [&](int a, int b) {
    const int h = perm_[std::size_t(perm_[std::size_t(perm_[std::size_t(X + a)] + Y + b)])] & 15;
    const float* g = kGradients[h];
    const float dx = fx - float(a), dy = fy - float(b);
    return VG{g[0] * dx + g[1] * dy, {g[0], g[1], 0.0f}};
  };
  const float u = fade(fx), v = fade(fy);
  const float du = fadeDerivative(fx), dv = fadeDerivative(fy);
  const VG x0 = lerp<kGrad>(u, du, 0, corner(0, 0), corner(1, 0));
  const VG x1 = lerp<kGrad>(u, du, 0, corner(0, 1), corner(1, 1));
  const VG r = lerp<kGrad>(v, dv, 1, x0, x1);
  if (gx) *gx = r.g[0];
  if (gy) *gy = r.g[1];
  return r.v;
}

float PerlinLattice::noise2(float x, float y, float* gx, float* gy) const {
  return gx || gy ? noise2Impl<true>(x, y, gx, gy) : noise2Impl<false>(x, y, nullptr, nullptr);
}

PerlinNoise::PerlinNoise(const PerlinParams& params) : params_(params) {
  validate(params_);
  norm2Sum_ = 0.0;
  double amp = 1.0, freq = params_.frequency;
  for (int i = 0; i < params_.octaves; ++i) {
    // Each octave its own permutation: the octaves are then uncorrelated, so the sum's
    // variance is the sum of theirs (pbrt-v4 reuses one lattice for all octaves).
    lattices_.emplace_back(params_.seed + 0x9E3779B9u * uint32_t(i));
    frequency_.push_back(float(freq));
    amplitude_.push_back(float(amp));
    norm2Sum_ += amp * amp;
    amp *= params_.gain;
    freq *= params_.lacunarity;
  }
  const double norm = std::sqrt(norm2Sum_);
  for (float& a : amplitude_) a = float(a / norm);
  scale2_ = float(1.0 / std::sqrt(kPerlinVariance2D));
  scale3_ = float(1.0 / std::sqrt(kPerlinVariance3D));
  meanAbs2_ = float(kPerlinMeanAbs2D);
  meanAbs3_ = float(kPerlinMeanAbs3D);
}

double PerlinNoise::octaveCount(double len) const {
  const double full = params_.octaves;
  if (len == 0.0) return full;
  if (!std::isfinite(len) || !(len > 0.0) || len > 1e30) return 0.0;
  const double n = std::log(1.0 / (2.0 * double(params_.frequency) * len)) / std::log(double(params_.lacunarity));
  return std::clamp(n, 0.0, full);
}

double PerlinNoise::octaveCount(const Footprint& f, float sigma) const {
  if (!(sigma > 0.0f)) return params_.octaves;
  return octaveCount(detail::samplingSpacing(f, sigma));
}

double PerlinNoise::octaveWeight(int i, double n) { return detail::fadedLevelWeight(i, n); }

int PerlinNoise::octavesEvaluated(double n) const {
  int count = 0;
  for (int i = 0; i < params_.octaves; ++i) count += octaveWeight(i, n) > 0.0 ? 1 : 0;
  return count;
}

double PerlinNoise::clampedVariance(double n) const {
  double v = 0.0, amp = 1.0;
  for (int i = 0; i < params_.octaves; ++i, amp *= params_.gain) {
    const double w = octaveWeight(i, n) * amp;
    v += w * w;
  }
  return v / norm2Sum_;
}

float PerlinNoise::fractal3(Vec3 p, double n, Vec3* gradient) const {
  const bool turbulence = params_.fractal == PerlinFractal::Turbulence;
  float sum = 0.0f;
  Vec3 grad{};
  for (int i = 0; i < params_.octaves; ++i) {
    const float w = float(octaveWeight(i, n));
    if (w == 0.0f) break;
    const float f = frequency_[std::size_t(i)];
    Vec3 g;
    float v = scale3_ * lattices_[std::size_t(i)].noise3(f * p, gradient ? &g : nullptr);
    float dsign = 1.0f;
    if (turbulence) {
      dsign = v < 0.0f ? -1.0f : 1.0f;
      v = std::fabs(v) - meanAbs3_;
    }
    const float a = amplitude_[std::size_t(i)] * w;
    sum += a * v;
    if (gradient) grad = grad + (a * dsign * scale3_ * f) * g;
  }
  if (turbulence) {
    const float t = float(1.0 / std::sqrt(1.0 - double(meanAbs3_) * meanAbs3_));
    sum *= t;
    grad = t * grad;
  }
  if (gradient) *gradient = grad;
  return sum;
}

float PerlinNoise::fractal2(float x, float y, double n, float* gx, float* gy) const {
  const bool turbulence = params_.fractal == PerlinFractal::Turbulence;
  const bool wantGrad = gx || gy;
  float sum = 0.0f, sx = 0.0f, sy = 0.0f;
  for (int i = 0; i < params_.octaves; ++i) {
    const float w = float(octaveWeight(i, n));
    if (w == 0.0f) break;
    const float f = frequency_[std::size_t(i)];
    float ox = 0.0f, oy = 0.0f;
    float v = scale2_ * lattices_[std::size_t(i)].noise2(f * x, f * y, wantGrad ? &ox : nullptr, wantGrad ? &oy : nullptr);
    float dsign = 1.0f;
    if (turbulence) {
      dsign = v < 0.0f ? -1.0f : 1.0f;
      v = std::fabs(v) - meanAbs2_;
    }
    const float a = amplitude_[std::size_t(i)] * w;
    sum += a * v;
    const float k = a * dsign * scale2_ * f;
    sx += k * ox;
    sy += k * oy;
  }
  if (turbulence) {
    const float t = float(1.0 / std::sqrt(1.0 - double(meanAbs2_) * meanAbs2_));
    sum *= t, sx *= t, sy *= t;
  }
  if (gx) *gx = sx;
  if (gy) *gy = sy;
  return sum;
}

}  // namespace gabor

#include "noise/sparse_convolution_noise.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "noise/prng.h"
#include "noise/evaluation_common.h"
#include "noise/seeding.h"

namespace gabor {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEW2 = 1.0 / 3.0;  // weights uniform on [-1, 1]
constexpr int kPower = 3;           // h = (1 - d^2/r^2)^3

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// int over R^n of (1 - |x|^2)_+^v: pi^(n/2) Gamma(v + 1) / Gamma(v + 1 + n/2).
double powerKernelIntegral(double v, double n) {
  return std::pow(kPi, n / 2) * std::exp(std::lgamma(v + 1) - std::lgamma(v + 1 + n / 2));
}

// Fourier transform of (1 - |x|^2)_+^v in n dimensions at radial frequency xi (Stein &
// Weiss): Gamma(v + 1) pi^-v xi^-(v + n/2) J_{v + n/2}(2 pi xi); its limit at 0 is the
// integral above (small xi by the Bessel series' first two terms).
double powerKernelTransform(double v, double n, double xi) {
  const double mu = v + n / 2;
  if (xi < 1e-4) {
    const double z = kPi * xi;  // J_mu(2 z) ~ z^mu / Gamma(mu + 1) (1 - z^2 / (mu + 1))
    return powerKernelIntegral(v, n) * (1.0 - z * z / (mu + 1));
  }
  return std::exp(std::lgamma(v + 1)) * std::pow(kPi, -v) * std::pow(xi, -mu) * std::cyl_bessel_j(mu, 2 * kPi * xi);
}

inline float smoothstep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Cells whose index would not fit the seeding (3D Morton codes hold |i| < 2^20) are out
// of range; the noise is 0 there rather than wrapping silently.
constexpr float kMaxCell2 = 1e9f, kMaxCell3 = float(1 << 20) - 2.0f;

}  // namespace

void validate(const SparseConvolutionParams& p) {
  if (!std::isfinite(p.radius) || !(p.radius > 0.0f) || p.radius < 1e-6f || p.radius > 1e6f)
    throw ParamError("/radius", "must be a number in [1e-6, 1e6] (units), got " + fmt(p.radius));
  if (!std::isfinite(p.impulses) || !(p.impulses > 0.0f) || p.impulses > kMaxSparseImpulses)
    throw ParamError("/impulses", "must be a number in (0, " + fmt(kMaxSparseImpulses) +
                                      "] (expected impulses per kernel), got " + fmt(p.impulses));
}

SparseConvolutionNoise::SparseConvolutionNoise(const SparseConvolutionParams& params) : params_(params) {
  validate(params_);
  const double r = params_.radius;
  lambda2_ = params_.impulses / (kPi * r * r);
  lambda3_ = params_.impulses / (4.0 / 3.0 * kPi * r * r * r);
  expNegMean2_ = std::exp(-lambda2_ * r * r);
  expNegMean3_ = std::exp(-lambda3_ * r * r * r);
  // Campbell's theorem: var = lambda E[w^2] int h^2, int h^2 = r^n int (1 - u^2)^6.
  raw2_ = lambda2_ * kEW2 * r * r * powerKernelIntegral(2 * kPower, 2);
  raw3_ = lambda3_ * kEW2 * r * r * r * powerKernelIntegral(2 * kPower, 3);
  scale2_ = float(1.0 / std::sqrt(raw2_));
  scale3_ = float(1.0 / std::sqrt(raw3_));
  offset_ = detail::layerOffset(params_.seed, 0);
}

double SparseConvolutionNoise::spectrum2D(double f) const {
  const double r = params_.radius, H = r * r * powerKernelTransform(kPower, 2, std::fabs(f) * r);
  return lambda2_ * kEW2 * H * H / raw2_;
}

double SparseConvolutionNoise::spectrum3D(double f) const {
  const double r = params_.radius, H = r * r * r * powerKernelTransform(kPower, 3, std::fabs(f) * r);
  return lambda3_ * kEW2 * H * H / raw3_;
}

float SparseConvolutionNoise::eval2(float x, float y, float* gx, float* gy) const {
  const float inv = 1.0f / params_.radius;
  const float cx = x * inv, cy = y * inv;  // cell units
  float sum = 0.0f, sx = 0.0f, sy = 0.0f;
  if (std::fabs(cx) < kMaxCell2 && std::fabs(cy) < kMaxCell2) {
    const float fi = std::floor(cx), fj = std::floor(cy);
    const int32_t i0 = int32_t(fi), j0 = int32_t(fj);
    const float ux = cx - fi, uy = cy - fj;  // position inside its cell
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        Prng rng(scrambleSeed(nonperiodicSeed2(i0 + di, j0 + dj, offset_)));
        const unsigned count = rng.poisson(expNegMean2_);
        for (unsigned k = 0; k < count; ++k) {
          const float px = float(di) + rng.uniform(), py = float(dj) + rng.uniform();
          const float w = rng.uniform(-1.0f, 1.0f);
          const float dx = ux - px, dy = uy - py, s = dx * dx + dy * dy;  // (d / r)^2
          if (s >= 1.0f) continue;
          const float t = 1.0f - s;
          sum += w * t * t * t;
          // d/dx (1 - |d|^2/r^2)^3 = -6 t^2 d_x / r^2 (d in cell units: d_x r).
          const float g = -6.0f * w * t * t * inv;
          sx += g * dx, sy += g * dy;
        }
      }
  }
  if (gx) *gx = scale2_ * sx;
  if (gy) *gy = scale2_ * sy;
  return scale2_ * sum;
}

float SparseConvolutionNoise::eval3(Vec3 p, Vec3* gradient) const {
  const float inv = 1.0f / params_.radius;
  const Vec3 c = inv * p;
  float sum = 0.0f;
  Vec3 grad{};
  if (std::fabs(c.x) < kMaxCell3 && std::fabs(c.y) < kMaxCell3 && std::fabs(c.z) < kMaxCell3) {
    const float fi = std::floor(c.x), fj = std::floor(c.y), fk = std::floor(c.z);
    const int32_t i0 = int32_t(fi), j0 = int32_t(fj), k0 = int32_t(fk);
    const Vec3 u{c.x - fi, c.y - fj, c.z - fk};
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          Prng rng(scrambleSeed(nonperiodicSeed3(i0 + di, j0 + dj, k0 + dk, offset_)));
          const unsigned count = rng.poisson(expNegMean3_);
          for (unsigned n = 0; n < count; ++n) {
            const float px = float(di) + rng.uniform(), py = float(dj) + rng.uniform(),
                        pz = float(dk) + rng.uniform();
            const float w = rng.uniform(-1.0f, 1.0f);
            const Vec3 d{u.x - px, u.y - py, u.z - pz};
            const float s = dot(d, d);
            if (s >= 1.0f) continue;
            const float t = 1.0f - s;
            sum += w * t * t * t;
            grad = grad + (-6.0f * w * t * t * inv) * d;
          }
        }
  }
  if (gradient) *gradient = scale3_ * grad;
  return scale3_ * sum;
}

float SparseConvolutionNoise::fadeWeight(const Footprint& f, float sigma) const {
  if (!(sigma > 0.0f)) return 1.0f;
  const float len = 2.0f * sigma * std::max(length(f.dpdx), length(f.dpdy));
  if (std::isnan(len)) return 0.0f;
  return 1.0f - smoothstep(0.5f, 2.0f, len / params_.radius);
}

float SparseConvolutionNoise::evaluateFiltered(Vec3 p, const Footprint& f, float sigma, Vec3* gradient) const {
  const float w = fadeWeight(f, sigma);
  if (w == 0.0f) {
    if (gradient) *gradient = {};
    return 0.0f;
  }
  Vec3 g;
  const float v = eval3(p, gradient ? &g : nullptr);
  if (gradient) *gradient = w * g;
  return w * v;
}

}  // namespace gabor

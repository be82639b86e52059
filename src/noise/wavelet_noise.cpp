#include "noise/wavelet_noise.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <tuple>

#include "noise/prng.h"
#include "noise/footprint_fade.h"
#include "noise/seeding.h"

namespace gabor {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

inline int wrap(int64_t i, int n) {
  const int64_t m = i % n;
  return int(m < 0 ? m + n : m);
}

// Centred quadratic B-spline weights of the three coefficients nearest q (Sec. 3.1):
// mid = round(q), t = mid - q + 1/2 in (0, 1]; coefficient mid - 1 gets t^2 / 2,
// mid + 1 gets (1 - t)^2 / 2, mid the rest. Derivatives d/dq: -t, 2t - 1, 1 - t.
struct Weights {
  int64_t mid;
  float w[3], dw[3];
};
inline Weights weights(double q) {
  Weights r;
  const double m = std::floor(q + 0.5);
  r.mid = int64_t(m);
  const float t = float(m - q + 0.5);
  r.w[0] = 0.5f * t * t;
  r.w[2] = 0.5f * (1.0f - t) * (1.0f - t);
  r.w[1] = 1.0f - r.w[0] - r.w[2];
  r.dw[0] = -t;
  r.dw[1] = 2.0f * t - 1.0f;
  r.dw[2] = 1.0f - t;
  return r;
}

// The centred quadratic B-spline (support [-1.5, 1.5]) and its derivative.
inline float bspline(float x) {
  const float a = std::fabs(x);
  if (a < 0.5f) return 0.75f - a * a;
  if (a < 1.5f) return 0.5f * (1.5f - a) * (1.5f - a);
  return 0.0f;
}
inline float bsplineDerivative(float x) {
  const float a = std::fabs(x);
  if (a < 0.5f) return -2.0f * x;
  if (a < 1.5f) return x > 0.0f ? -(1.5f - a) : (1.5f - a);
  return 0.0f;
}

// Coordinates beyond this (coefficient units) lose the sub-coefficient position in a
// double; the noise is 0 there, as for sparse convolution noise's far cells.
constexpr double kMaxCoefficient = 1e15;

// Applies `op` to every line of a size^dims array along `axis`, through a buffer.
template <typename Op>
void forEachLine(std::vector<float>& a, int n, int dims, int axis, Op op) {
  const int64_t stride = axis == 0 ? 1 : axis == 1 ? n : int64_t(n) * n;
  const int64_t lines = dims == 2 ? n : int64_t(n) * n;
  std::vector<float> line(std::size_t(n), 0.0f);
  for (int64_t l = 0; l < lines; ++l) {
    // The line's first element: l enumerates the other axes' indices.
    int64_t base;
    if (axis == 0) base = l * n;
    else if (axis == 1) base = (l / n) * int64_t(n) * n + (l % n);
    else base = l;
    for (int i = 0; i < n; ++i) line[std::size_t(i)] = a[std::size_t(base + i * stride)];
    op(line.data());
    for (int i = 0; i < n; ++i) a[std::size_t(base + i * stride)] = line[std::size_t(i)];
  }
}

}  // namespace

void validate(const WaveletParams& p) {
  if (p.bands < 1 || p.bands > kMaxWaveletBands)
    throw ParamError("/bands", "must be an integer in [1, " + std::to_string(kMaxWaveletBands) + "], got " +
                                   std::to_string(p.bands));
  if (!std::isfinite(p.gain) || !(p.gain > 0.0f && p.gain <= 1.0f))
    throw ParamError("/gain", "must be a number in (0, 1] (each band's weight over the previous one's), got " +
                                  fmt(p.gain));
  if (!p.weights.empty()) {
    if (int(p.weights.size()) != p.bands)
      throw ParamError("/weights", "has " + std::to_string(p.weights.size()) + " entries; it needs one per band (" +
                                       std::to_string(p.bands) + ")");
    double sum = 0.0;
    for (std::size_t i = 0; i < p.weights.size(); ++i) {
      if (!std::isfinite(p.weights[i]) || p.weights[i] < 0.0f)
        throw ParamError("/weights/" + std::to_string(i), "must be a finite number >= 0, got " + fmt(p.weights[i]));
      sum += double(p.weights[i]) * p.weights[i];
    }
    if (!(sum > 0.0)) throw ParamError("/weights", "are all 0: the noise would have no energy");
  }
  if (p.tileSize < kMinWaveletTile || p.tileSize > kMaxWaveletTile || p.tileSize % 2 != 0)
    throw ParamError("/tile_size", "must be an even integer in [" + std::to_string(kMinWaveletTile) + ", " +
                                       std::to_string(kMaxWaveletTile) + "] (coefficients per tile side), got " +
                                       std::to_string(p.tileSize));
  if (!std::isfinite(p.frequency) || !(p.frequency > 0.0f))
    throw ParamError("/frequency", "must be a positive finite number, got " + fmt(p.frequency));
  const double top = double(p.frequency) * std::ldexp(1.0, p.bands - 1);
  if (!(top <= kMaxWaveletFrequency))
    throw ParamError("/frequency", "the finest band's frequency, frequency * 2^(bands - 1) = " + fmt(top) +
                                       " coefficients per unit, exceeds " + fmt(kMaxWaveletFrequency) +
                                       " (float positions cannot resolve it)");
}

const std::array<double, 32>& waveletDownsampleFilter() {
  static const std::array<double, 32> a = [] {
    // g: the quadratic B-spline's autocorrelation at the integers (the quintic B-spline),
    // i.e. the coarse basis's Gram matrix rows.
    const double g[5] = {1.0 / 120, 26.0 / 120, 66.0 / 120, 26.0 / 120, 1.0 / 120};  // e = -2..2
    auto gram = [&](int e) { return std::abs(e) <= 2 ? g[e + 2] : 0.0; };
    // c(d) = <B(x/2 - j), B(x - 2j - d)> per unit coarse spacing: by the refinement
    // relation, 1/2 sum_k p_k g(d - k) (the 1/2 from the fine basis' half width).
    auto c = [&](int d) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += kWaveletUpsampleFilter[k] * gram(d - k);
      return 0.5 * s;
    };
    // G^-1(t) from the Gram symbol G(w) = (66 + 52 cos w + 2 cos 2w) / 120 >= 16/120:
    // a periodic analytic function, so a 512-point rule is exact to rounding.
    constexpr int M = 512, T = 40;
    double ginv[2 * T + 1];
    for (int t = -T; t <= T; ++t) {
      double s = 0.0;
      for (int m = 0; m < M; ++m) {
        const double w = 2 * kPi * m / M;
        s += std::cos(w * t) / ((66.0 + 52.0 * std::cos(w) + 2.0 * std::cos(2 * w)) / 120.0);
      }
      ginv[t + T] = s / M;
    }
    // r_j = sum_m G^-1(j - m) sum_i c(i - 2m) n_i, so a(d) = sum_t G^-1(t) c(d + 2t).
    // Truncation to 32 taps: the tails beyond are folded into the outermost taps, so
    // the filter still sums to 1 (a constant stays a constant). The paper's tabulated
    // outer taps (0.000334) show the same folding; inner taps agree to 1e-6 (tested).
    auto full = [&](int d) {
      double s = 0.0;
      for (int t = -T; t <= T; ++t) s += ginv[t + T] * c(d + 2 * t);
      return s;
    };
    std::array<double, 32> out{};
    for (int k = 0; k < 32; ++k) out[std::size_t(k)] = full(kWaveletFilterLo + k);
    for (int d = kWaveletFilterLo - 1; d > kWaveletFilterLo - 2 * T; --d) out[0] += full(d);
    for (int d = kWaveletFilterLo + 32; d < kWaveletFilterLo + 31 + 2 * T; ++d) out[31] += full(d);
    return out;
  }();
  return a;
}

void waveletDownsample(const float* fine, float* coarse, int n, int stride) {
  const std::array<double, 32>& a = waveletDownsampleFilter();
  for (int j = 0; j < n / 2; ++j) {
    double s = 0.0;
    for (int k = 0; k < 32; ++k) s += a[std::size_t(k)] * fine[std::size_t(wrap(2 * j + kWaveletFilterLo + k, n)) * stride];
    coarse[std::size_t(j) * stride] = float(s);
  }
}

void waveletUpsample(const float* coarse, float* fine, int n, int stride) {
  // n_i = sum_j p_{i - 2j} r_j: two coarse coefficients per fine one.
  const int h = n / 2;
  for (int i = 0; i < n; ++i) {
    const int j = i / 2, k = i % 2;
    fine[std::size_t(i) * stride] = float(kWaveletUpsampleFilter[k] * coarse[std::size_t(wrap(j, h)) * stride] +
                                          kWaveletUpsampleFilter[k + 2] * coarse[std::size_t(wrap(j - 1, h)) * stride]);
  }
}

void waveletTileMoments(const std::vector<float>& c, int n, int dims, double& mean, double& variance) {
  double sum = 0.0;
  for (float v : c) sum += v;
  mean = sum / double(c.size());
  // (G * c) separably, in double, then sum_c c_c (G * c)_c.
  std::vector<double> t(c.begin(), c.end());
  for (double& v : t) v -= mean;
  std::vector<double> line(static_cast<std::size_t>(n));
  const double g[5] = {1.0 / 120, 26.0 / 120, 66.0 / 120, 26.0 / 120, 1.0 / 120};
  for (int axis = 0; axis < dims; ++axis) {
    const int64_t stride = axis == 0 ? 1 : axis == 1 ? n : int64_t(n) * n;
    const int64_t lines = dims == 2 ? n : int64_t(n) * n;
    for (int64_t l = 0; l < lines; ++l) {
      const int64_t base = axis == 0 ? l * n : axis == 1 ? (l / n) * int64_t(n) * n + (l % n) : l;
      for (int i = 0; i < n; ++i) {
        double s = 0.0;
        for (int e = -2; e <= 2; ++e) s += g[e + 2] * t[std::size_t(base + wrap(i + e, n) * stride)];
        line[std::size_t(i)] = s;
      }
      for (int i = 0; i < n; ++i) t[std::size_t(base + i * stride)] = line[std::size_t(i)];
    }
  }
  double m2 = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) m2 += (double(c[i]) - mean) * t[i];
  variance = m2 / double(c.size());
}

WaveletTile::WaveletTile(uint32_t seed, int n, int dims) : size_(n), dims_(dims) {
  if (n < 2 || n % 2 != 0 || (dims != 2 && dims != 3)) throw ParamError("/tile_size", "must be even");
  const std::size_t count = dims == 2 ? std::size_t(n) * n : std::size_t(n) * n * n;
  // Step 1: white Gaussian coefficients. Millions of draws, so a long-period generator
  // (mt19937, whose output sequence the standard fixes) with Box-Muller written out
  // (std::normal_distribution differs between standard libraries).
  std::mt19937 rng(scrambleSeed(seed ^ (dims == 2 ? 0x2D2D2D2Du : 0x3D3D3D3Du)));
  auto uniform = [&] { return (double(rng()) + 0.5) * (1.0 / 4294967296.0); };  // (0, 1)
  std::vector<float> r(count);
  for (std::size_t i = 0; i < count; i += 2) {
    const double rad = std::sqrt(-2.0 * std::log(uniform())), phi = 2 * kPi * uniform();
    r[i] = float(rad * std::cos(phi));
    if (i + 1 < count) r[i + 1] = float(rad * std::sin(phi));
  }
  // Steps 2-3: the projection onto the coarse space, downsample then upsample along each
  // axis (the 2D/3D projection is separable), and its subtraction: what is left is the
  // detail a half-resolution B-spline cannot represent.
  std::vector<float> t = r;
  std::vector<float> half(static_cast<std::size_t>(n / 2));
  for (int axis = 0; axis < dims; ++axis)
    forEachLine(t, n, dims, axis, [&](float* line) {
      waveletDownsample(line, half.data(), n, 1);
      waveletUpsample(half.data(), line, n, 1);
    });
  for (std::size_t i = 0; i < count; ++i) r[i] -= t[i];
  // Step 4: even and odd coefficients have different variances after the projection;
  // adding the tile shifted by an odd offset along every axis pairs each with one of the
  // other parity.
  int offset = n / 2;
  if (offset % 2 == 0) ++offset;
  c_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const int x = int(i % std::size_t(n)), y = int((i / std::size_t(n)) % std::size_t(n));
    const int z = dims == 3 ? int(i / (std::size_t(n) * n)) : 0;
    std::size_t j = std::size_t(wrap(x + offset, n)) + std::size_t(wrap(y + offset, n)) * std::size_t(n);
    if (dims == 3) j += std::size_t(wrap(z + offset, n)) * std::size_t(n) * n;
    c_[i] = r[i] + r[j];
  }
  // Normalisation: zero mean and unit variance of the interpolated noise, exactly.
  double mean = 0.0, var = 0.0;
  waveletTileMoments(c_, n, dims, mean, var);
  rawVariance_ = var;
  const float scale = float(1.0 / std::sqrt(var));
  for (float& v : c_) v = float((double(v) - mean) * scale);
}

std::shared_ptr<const WaveletTile> WaveletTile::get(uint32_t seed, int size, int dims) {
  static std::mutex mutex;
  static std::map<std::tuple<uint32_t, int, int>, std::weak_ptr<const WaveletTile>> cache;
  // One lock for lookup and build: builds are rare (once per tile) and a second thread
  // asking for the same tile must wait for it anyway.
  std::lock_guard<std::mutex> lock(mutex);
  std::weak_ptr<const WaveletTile>& slot = cache[{seed, size, dims}];
  std::shared_ptr<const WaveletTile> tile = slot.lock();
  if (!tile) {
    tile = std::make_shared<const WaveletTile>(seed, size, dims);
    slot = tile;
  }
  return tile;
}

struct WaveletNoise::Tiles {
  std::once_flag once2, once3;
  std::shared_ptr<const WaveletTile> t2, t3;
};

WaveletNoise::WaveletNoise(const WaveletParams& params) : params_(params), tiles_(std::make_shared<Tiles>()) {
  validate(params_);
  norm2Sum_ = 0.0;
  std::vector<double> w(std::size_t(params_.bands));
  for (int b = 0; b < params_.bands; ++b) {
    w[std::size_t(b)] = params_.weights.empty() ? std::pow(double(params_.gain), b) : double(params_.weights[std::size_t(b)]);
    norm2Sum_ += w[std::size_t(b)] * w[std::size_t(b)];
    frequency_.push_back(double(params_.frequency) * std::ldexp(1.0, b));
  }
  for (double v : w) amplitude_.push_back(float(v / std::sqrt(norm2Sum_)));
  Prng rng(scrambleSeed(params_.seed ^ 0xB5297A4Du));
  for (int b = 0; b < params_.bands; ++b)
    offset_.push_back({rng.uniform() * float(params_.tileSize), rng.uniform() * float(params_.tileSize),
                       rng.uniform() * float(params_.tileSize)});
}

const WaveletTile& WaveletNoise::tile2() const {
  std::call_once(tiles_->once2, [&] { tiles_->t2 = WaveletTile::get(params_.seed, params_.tileSize, 2); });
  return *tiles_->t2;
}

const WaveletTile& WaveletNoise::tile3() const {
  std::call_once(tiles_->once3, [&] { tiles_->t3 = WaveletTile::get(params_.seed, params_.tileSize, 3); });
  return *tiles_->t3;
}

float WaveletNoise::band2(double x, double y, float* gx, float* gy) const {
  if (!(std::fabs(x) < kMaxCoefficient && std::fabs(y) < kMaxCoefficient)) {
    if (gx) *gx = 0.0f;
    if (gy) *gy = 0.0f;
    return 0.0f;
  }
  const WaveletTile& T = tile2();
  const int n = T.size();
  const float* c = T.coefficients().data();
  const Weights wx = weights(x), wy = weights(y);
  float v = 0.0f, dx = 0.0f, dy = 0.0f;
  for (int j = 0; j < 3; ++j) {
    const std::size_t row = std::size_t(wrap(wy.mid + j - 1, n)) * std::size_t(n);
    float rv = 0.0f, rd = 0.0f;
    for (int i = 0; i < 3; ++i) {
      const float k = c[row + std::size_t(wrap(wx.mid + i - 1, n))];
      rv += wx.w[i] * k;
      rd += wx.dw[i] * k;
    }
    v += wy.w[j] * rv;
    dx += wy.w[j] * rd;
    dy += wy.dw[j] * rv;
  }
  if (gx) *gx = dx;
  if (gy) *gy = dy;
  return v;
}

float WaveletNoise::band3(const double q[3], Vec3* gradient) const {
  if (!(std::fabs(q[0]) < kMaxCoefficient && std::fabs(q[1]) < kMaxCoefficient && std::fabs(q[2]) < kMaxCoefficient)) {
    if (gradient) *gradient = {};
    return 0.0f;
  }
  const WaveletTile& T = tile3();
  const int n = T.size();
  const float* c = T.coefficients().data();
  const Weights wx = weights(q[0]), wy = weights(q[1]), wz = weights(q[2]);
  std::size_t ix[3], iy[3], iz[3];  // wrapped once, not per coefficient
  for (int i = 0; i < 3; ++i) {
    ix[i] = std::size_t(wrap(wx.mid + i - 1, n));
    iy[i] = std::size_t(wrap(wy.mid + i - 1, n)) * std::size_t(n);
    iz[i] = std::size_t(wrap(wz.mid + i - 1, n)) * std::size_t(n) * std::size_t(n);
  }
  float v = 0.0f, gx = 0.0f, gy = 0.0f, gz = 0.0f;
  for (int k = 0; k < 3; ++k) {
    float sv = 0.0f, sx = 0.0f, sy = 0.0f;
    for (int j = 0; j < 3; ++j) {
      const std::size_t row = iz[k] + iy[j];
      float rv = 0.0f, rd = 0.0f;
      for (int i = 0; i < 3; ++i) {
        const float a = c[row + ix[i]];
        rv += wx.w[i] * a;
        rd += wx.dw[i] * a;
      }
      sv += wy.w[j] * rv;
      sx += wy.w[j] * rd;
      sy += wy.dw[j] * rv;
    }
    v += wz.w[k] * sv;
    gx += wz.w[k] * sx;
    gy += wz.w[k] * sy;
    gz += wz.dw[k] * sv;
  }
  if (gradient) *gradient = {gx, gy, gz};
  return v;
}

// Projected noise (Sec. 3.3): the paper evaluates each coefficient's 3D basis function
// at the coefficient moved halfway towards p along the normal, i.e. with the offset
// u = q - c replaced by M u, M = I - n n^T / 2: the basis stretched to twice its width
// along n. The sum then averages the 3D noise along the normal over about 6
// coefficients, which suppresses the frequencies with a large component along n; what
// remains is close to the spectrum's slice k . n = 0 (the projection-slice theorem),
// which is as band-limited as the 3D noise, where a plain slice z = const collects the
// energy of every k_z and so fills in the low frequencies (the paper's Fig. 6).
// Support: |(M u)_i| < 1.5 for all i, and M^-1 = I + n n^T, so
// |u_i| < 1.5 (1 + |n_i| |n|_1). Gradient d/dq = M sum_c a_c h_c with
// h_i = B'(v_i) prod_{k != i} B(v_k), v = M u (M is symmetric).
float WaveletNoise::bandProjected(const double q[3], Vec3 nrm, Vec3* gradient) const {
  if (!(std::fabs(q[0]) < kMaxCoefficient && std::fabs(q[1]) < kMaxCoefficient && std::fabs(q[2]) < kMaxCoefficient)) {
    if (gradient) *gradient = {};
    return 0.0f;
  }
  const WaveletTile& T = tile3();
  const int n = T.size();
  const float* c = T.coefficients().data();
  const float nv[3] = {nrm.x, nrm.y, nrm.z};
  const float l1 = std::fabs(nrm.x) + std::fabs(nrm.y) + std::fabs(nrm.z);
  int64_t lo[3], hi[3];
  float frac[3];  // q - floor(q): offsets in float relative to the integer base
  int64_t base[3];
  for (int i = 0; i < 3; ++i) {
    const double fl = std::floor(q[i]);
    base[i] = int64_t(fl);
    frac[i] = float(q[i] - fl);
    const double s = 1.5 * (1.0 + double(std::fabs(nv[i])) * l1);
    lo[i] = int64_t(std::ceil(q[i] - s)) - base[i];
    hi[i] = int64_t(std::floor(q[i] + s)) - base[i];
  }
  // At most 7 coefficients per axis (|u_i| < 3): their wrapped offsets, computed once.
  std::size_t off[3][8];
  const std::size_t stride[3] = {1, std::size_t(n), std::size_t(n) * std::size_t(n)};
  for (int i = 0; i < 3; ++i)
    for (int64_t d = lo[i]; d <= hi[i]; ++d) off[i][d - lo[i]] = std::size_t(wrap(base[i] + d, n)) * stride[i];
  float v = 0.0f, h[3] = {0.0f, 0.0f, 0.0f};
  for (int64_t dz = lo[2]; dz <= hi[2]; ++dz) {
    const std::size_t slab = off[2][dz - lo[2]];
    const float uz = frac[2] - float(dz);
    for (int64_t dy = lo[1]; dy <= hi[1]; ++dy) {
      const std::size_t row = slab + off[1][dy - lo[1]];
      const float uy = frac[1] - float(dy);
      const float partial = nv[1] * uy + nv[2] * uz;
      for (int64_t dx = lo[0]; dx <= hi[0]; ++dx) {
        const float u[3] = {frac[0] - float(dx), uy, uz};
        const float half = 0.5f * (nv[0] * u[0] + partial);
        const float m[3] = {u[0] - half * nv[0], u[1] - half * nv[1], u[2] - half * nv[2]};
        if (!(std::fabs(m[0]) < 1.5f && std::fabs(m[1]) < 1.5f && std::fabs(m[2]) < 1.5f)) continue;
        const float b0 = bspline(m[0]), b1 = bspline(m[1]), b2 = bspline(m[2]);
        const float w = b0 * b1 * b2;
        const float a = c[row + off[0][dx - lo[0]]];
        v += w * a;
        if (gradient) {
          h[0] += a * bsplineDerivative(m[0]) * b1 * b2;
          h[1] += a * b0 * bsplineDerivative(m[1]) * b2;
          h[2] += a * b0 * b1 * bsplineDerivative(m[2]);
        }
      }
    }
  }
  const float s = float(1.0 / std::sqrt(kWaveletProjectedVariance));
  if (gradient) {
    const float half = 0.5f * (nv[0] * h[0] + nv[1] * h[1] + nv[2] * h[2]);
    *gradient = s * Vec3{h[0] - half * nv[0], h[1] - half * nv[1], h[2] - half * nv[2]};
  }
  return s * v;
}

double WaveletNoise::bandCount(double len) const {
  const double full = params_.bands;
  if (len == 0.0) return full;
  if (!std::isfinite(len) || !(len > 0.0) || len > 1e30) return 0.0;
  return std::clamp(1.0 + std::log2(1.0 / (double(params_.frequency) * len)), 0.0, full);
}

double WaveletNoise::bandCount(const Footprint& f, float sigma) const {
  if (!(sigma > 0.0f)) return params_.bands;
  return bandCount(detail::samplingSpacing(f, sigma));
}

double WaveletNoise::bandWeight(int b, double n) { return detail::fadedLevelWeight(b, n); }

int WaveletNoise::bandsEvaluated(double n) const {
  int count = 0;
  for (int b = 0; b < params_.bands; ++b) count += bandWeight(b, n) > 0.0 && amplitude_[std::size_t(b)] != 0.0f;
  return count;
}

double WaveletNoise::clampedVariance(double n) const {
  double v = 0.0;
  for (int b = 0; b < params_.bands; ++b) {
    const double a = bandWeight(b, n) * amplitude_[std::size_t(b)];
    v += a * a;
  }
  return v;
}

float WaveletNoise::bands2(float x, float y, double n, float* gx, float* gy) const {
  const bool wantGrad = gx || gy;
  float sum = 0.0f, sx = 0.0f, sy = 0.0f;
  if (std::isfinite(x) && std::isfinite(y))
    for (int b = 0; b < params_.bands; ++b) {
      const float w = float(bandWeight(b, n)) * amplitude_[std::size_t(b)];
      if (bandWeight(b, n) == 0.0) break;
      if (w == 0.0f) continue;
      const double f = frequency_[std::size_t(b)];
      float ox = 0.0f, oy = 0.0f;
      const float v = band2(f * x + offset_[std::size_t(b)][0], f * y + offset_[std::size_t(b)][1],
                            wantGrad ? &ox : nullptr, wantGrad ? &oy : nullptr);
      sum += w * v;
      sx += w * float(f) * ox;
      sy += w * float(f) * oy;
    }
  if (gx) *gx = sx;
  if (gy) *gy = sy;
  return sum;
}

float WaveletNoise::bands3(Vec3 p, double n, Vec3* gradient) const {
  float sum = 0.0f;
  Vec3 grad{};
  if (isFinite(p))
    for (int b = 0; b < params_.bands; ++b) {
      const float w = float(bandWeight(b, n)) * amplitude_[std::size_t(b)];
      if (bandWeight(b, n) == 0.0) break;
      if (w == 0.0f) continue;
      const double f = frequency_[std::size_t(b)];
      const std::array<double, 3>& o = offset_[std::size_t(b)];
      const double q[3] = {f * p.x + o[0], f * p.y + o[1], f * p.z + o[2]};
      Vec3 g;
      sum += w * band3(q, gradient ? &g : nullptr);
      if (gradient) grad = grad + (w * float(f)) * g;
    }
  if (gradient) *gradient = grad;
  return sum;
}

float WaveletNoise::bandsProjected(Vec3 p, Vec3 normal, double n, Vec3* gradient) const {
  const float len = length(normal);
  if (!(len > 1e-6f) || !isFinite(normal)) return bands3(p, n, gradient);
  const Vec3 u = (1.0f / len) * normal;
  float sum = 0.0f;
  Vec3 grad{};
  if (isFinite(p))
    for (int b = 0; b < params_.bands; ++b) {
      const float w = float(bandWeight(b, n)) * amplitude_[std::size_t(b)];
      if (bandWeight(b, n) == 0.0) break;
      if (w == 0.0f) continue;
      const double f = frequency_[std::size_t(b)];
      const std::array<double, 3>& o = offset_[std::size_t(b)];
      const double q[3] = {f * p.x + o[0], f * p.y + o[1], f * p.z + o[2]};
      Vec3 g;
      sum += w * bandProjected(q, u, gradient ? &g : nullptr);
      if (gradient) grad = grad + (w * float(f)) * g;
    }
  if (gradient) *gradient = grad;
  return sum;
}

}  // namespace gabor

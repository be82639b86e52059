#include "noise/gabor_noise2d.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "noise/evaluation_common.h"
#include "noise/fast_math.h"
#include "noise/impulse_cache.h"
#include "noise/impulses.h"
#include "noise/kernel_loops.h"
#include "noise/spectrum.h"

namespace gabor {
namespace {

using detail::layerOffset;
using detail::Sum8;

constexpr float kTwoPi = 6.28318530717958648f;

// The term loops run in whole blocks of kLanes (as kernel_loops.cpp's): no scalar
// epilogue, whose branchy sin/cos cost as much as the vector body for ~30 kernels. Lanes
// past the count compute on Compact's padding and are never summed.
constexpr std::size_t kLanes = 16;

// Per-call constants of one layer in cell units (the evaluator works in the frame of the
// cell holding the point, which keeps precision far from the origin).
struct LayerFrame {
  float piA2;       // pi a^2 cell^2
  float radius2;    // r^2 / cell^2
  float invRadius2;
  float fx, fy;     // 2 pi F0 cell (cos w0, sin w0) when F0 and w0 are fixed
  float twoPiCell;  // 2 pi cell
  uint32_t skipMul;
  bool fixedFrequency;
  bool window;

  explicit LayerFrame(const Layer2D& L) {
    const float c = L.cellSize;
    piA2 = L.piA2 * c * c;
    radius2 = L.radius2 * L.invCellSize * L.invCellSize;
    invRadius2 = 1.0f / radius2;
    twoPiCell = kTwoPi * c;
    fixedFrequency = !(L.flags & (GaborNoise2D::kFlagRandomF0 | GaborNoise2D::kFlagRandomW0));
    fx = twoPiCell * L.F0min * std::cos(L.w0min);
    fy = twoPiCell * L.F0min * std::sin(L.w0min);
    skipMul = Prng::multiplierPower(detail::drawsAfterPosition(L.flags));
    window = (L.flags & GaborNoise2D::kFlagWindow) != 0;
  }

  void frequency(float F0, float w0, float& ox, float& oy) const {
    if (fixedFrequency) {
      ox = fx;
      oy = fy;
    } else {
      ox = twoPiCell * F0 * std::cos(w0);
      oy = twoPiCell * F0 * std::sin(w0);
    }
  }
};

// One kernel term (Eq. 6): K w exp(-pi a^2 d^2) cos(phase) [* window], d2 in cell units.
// The optional C1 window (1 - d^2/r^2)^2 vanishes with its derivative at r.
template <bool kWindow>
inline float kernelValue(float piA2, float invRadius2, float amp, float d2, float phase) {
  float s, c;
  fastmath::sinCos(phase, s, c);
  float v = amp * fastmath::expNonPositive(-piA2 * d2) * c;
  if constexpr (kWindow) {
    const float t = 1.0f - d2 * invRadius2;
    v *= t * t;
  }
  return v;
}

// The complex kernel (Tricard et al. 2019): re as kernelValue, im with sin for cos.
template <bool kWindow>
inline void kernelPhasor(float piA2, float invRadius2, float amp, float d2, float phase, float& re, float& im) {
  float s, c;
  fastmath::sinCos(phase, s, c);
  const float e = amp * fastmath::expNonPositive(-piA2 * d2);
  re = e * c;
  im = e * s;
  if constexpr (kWindow) {
    const float t = 1.0f - d2 * invRadius2;
    re *= t * t;
    im *= t * t;
  }
}

inline float kernelValue(const LayerFrame& F, float amp, float d2, float phase) {
  return F.window ? kernelValue<true>(F.piA2, F.invRadius2, amp, d2, phase)
                  : kernelValue<false>(F.piA2, F.invRadius2, amp, d2, phase);
}

// Cached impulses of the 3x3 neighbourhood of one cell, struct-of-arrays.
struct Neighbourhood {
  int32_t ci = 0, cj = 0;
  bool valid = false;
  std::size_t n = 0;  // impulses; the arrays keep their (larger) size, so rebuilds do not
                      // zero-fill them
  std::vector<float> x, y, amp, fx, fy;
};

// Impulses within the radius of one point, compacted so exp/cos run only on them.
struct Compact {
  std::vector<float> d2, phase, amp, dx, dy, fx, fy, term, gx, gy;
  std::vector<float> allD2, allPhase;  // value path: every impulse, before culling
  std::size_t size = 0;                 // of every array
  void reserve(std::size_t n) {
    if (n <= size) return;
    size = 2 * n;
    for (auto* v : {&d2, &phase, &amp, &dx, &dy, &fx, &fy, &term, &gx, &gy, &allD2, &allPhase}) v->resize(size);
  }
};

// The 3x3 cells around (ci, cj), each from the thread's CellCache (impulse_cache.h; a
// cell's records: position in the cell, K w, and the frequency fx, fy of Eq. 6 in the
// fields Ux, Uy, WK, F0, O1), generated on a miss: the rows of an image share cells, so
// most are generated once per image rather than once per row. x = di + (position in the
// cell) is the sum forEachImpulse forms, so the impulses are the same bits either way.
void fill(Neighbourhood& h, const Layer2D& L, const LayerFrame& F, int32_t ci, int32_t cj) {
  h.n = 0;
  detail::CellCache& cache = detail::threadCellCache();
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const detail::CellImpulses c = cache.get(L.id, ci + di, cj + dj, 0, [&](auto&& reserve) {
        detail::CellSink sink{nullptr, 0};
        std::size_t m = 0;
        detail::forEachImpulse(
            L, ci + di, cj + dj, 0.0f, 0.0f, F.skipMul, [](float, float) { return true; },
            [&](float x, float y, float w, float F0, float w0) {
              float fx, fy;
              F.frequency(F0, w0, fx, fy);
              sink.put(m++, x, y, 0.0f, L.K * w, fx, fy, 0.0f, 0.0f);
            },
            [&](unsigned count) { sink = reserve(count); });
      });
      const float ox = float(di), oy = float(dj);
      const float* ux = c.data + (detail::kUx - detail::kUx) * c.stride;
      const float* uy = c.data + (detail::kUy - detail::kUx) * c.stride;
      const float* amp = c.data + (detail::kWK - detail::kUx) * c.stride;
      const float* fx = c.data + (detail::kF0 - detail::kUx) * c.stride;
      const float* fy = c.data + (detail::kO1 - detail::kUx) * c.stride;
      const std::size_t n0 = h.n, n = c.count;
      if (h.x.size() < n0 + n)
        for (auto* v : {&h.x, &h.y, &h.amp, &h.fx, &h.fy}) v->resize(2 * (n0 + n));
      float* __restrict x = h.x.data() + n0;
      float* __restrict y = h.y.data() + n0;
      for (std::size_t m = 0; m < n; ++m) x[m] = ox + ux[m], y[m] = oy + uy[m];
      std::memcpy(h.amp.data() + n0, amp, n * sizeof(float));
      std::memcpy(h.fx.data() + n0, fx, n * sizeof(float));
      std::memcpy(h.fy.data() + n0, fy, n * sizeof(float));
      h.n = n0 + n;
    }
  h.ci = ci;
  h.cj = cj;
  h.valid = true;
}

// Distance and phase of every impulse of the neighbourhood to (lx, ly), cell units.
// Vectorised (cheap for all ~3 N impulses); exp/cos wait until after culling.
__attribute__((target_clones("arch=x86-64-v3", "default")))
void distancesAndPhases(std::size_t n, float lx, float ly, const float* __restrict x, const float* __restrict y,
                        const float* __restrict fx, const float* __restrict fy, float* __restrict d2,
                        float* __restrict phase) {
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = lx - x[i], dy = ly - y[i];
    d2[i] = dx * dx + dy * dy;
    phase[i] = fx[i] * dx + fy[i] * dy;
  }
}

// Value path: keeps the impulses within the radius of (lx, ly); returns their count.
// Portable version: vectorised distances, then a branch-free scalar compaction.
std::size_t cullPortable(const Neighbourhood& h, const LayerFrame& F, float lx, float ly, Compact& c) {
  const std::size_t n = h.n;
  distancesAndPhases(n, lx, ly, h.x.data(), h.y.data(), h.fx.data(), h.fy.data(), c.allD2.data(), c.allPhase.data());
  const float* __restrict allD2 = c.allD2.data();
  const float* __restrict allPhase = c.allPhase.data();
  const float* __restrict allAmp = h.amp.data();
  float* __restrict d2 = c.d2.data();
  float* __restrict phase = c.phase.data();
  float* __restrict amp = c.amp.data();
  const float radius2 = F.radius2;
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Branch-free compaction: always write, advance only when inside.
    d2[m] = allD2[i];
    phase[m] = allPhase[i];
    amp[m] = allAmp[i];
    m += allD2[i] < radius2 ? 1 : 0;
  }
  return m;
}

#if defined(__x86_64__) && defined(__GNUC__)
// AVX2 version: distances, phases and an 8-wide left-pack (a permutation looked up from
// the comparison mask) in one pass. Same operations in the same order as the portable
// version (explicit mul/add, no FMA), so the results are bit-identical.
using detail::kLeftPack;  // kernel_loops.h

__attribute__((target("avx2,popcnt")))
std::size_t cullAvx2(const Neighbourhood& h, const LayerFrame& F, float lx, float ly, Compact& c) {
  const std::size_t n = h.n;
  const float *x = h.x.data(), *y = h.y.data(), *fx = h.fx.data(), *fy = h.fy.data(), *am = h.amp.data();
  float *d2o = c.d2.data(), *pho = c.phase.data(), *ampo = c.amp.data();
  const __m256 vlx = _mm256_set1_ps(lx), vly = _mm256_set1_ps(ly), vr2 = _mm256_set1_ps(F.radius2);
  std::size_t m = 0, i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 dx = _mm256_sub_ps(vlx, _mm256_loadu_ps(x + i));
    const __m256 dy = _mm256_sub_ps(vly, _mm256_loadu_ps(y + i));
    const __m256 d2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy));
    const __m256 ph = _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(fx + i), dx), _mm256_mul_ps(_mm256_loadu_ps(fy + i), dy));
    const unsigned mask = unsigned(_mm256_movemask_ps(_mm256_cmp_ps(d2, vr2, _CMP_LT_OQ)));
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLeftPack.perm[mask]));
    _mm256_storeu_ps(d2o + m, _mm256_permutevar8x32_ps(d2, perm));
    _mm256_storeu_ps(pho + m, _mm256_permutevar8x32_ps(ph, perm));
    _mm256_storeu_ps(ampo + m, _mm256_permutevar8x32_ps(_mm256_loadu_ps(am + i), perm));
    m += unsigned(__builtin_popcount(mask));
  }
  for (; i < n; ++i) {
    const float dx = lx - x[i], dy = ly - y[i];
    const float d2 = dx * dx + dy * dy;
    d2o[m] = d2;
    pho[m] = fx[i] * dx + fy[i] * dy;
    ampo[m] = am[i];
    m += d2 < F.radius2 ? 1 : 0;
  }
  return m;
}

const bool kHasAvx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
#endif

std::size_t cull(const Neighbourhood& h, const LayerFrame& F, float lx, float ly, Compact& c) {
  c.reserve(h.n + kLanes);  // 8-wide stores and 16-lane term blocks pass the count
#if defined(__x86_64__) && defined(__GNUC__)
  if (kHasAvx2) return cullAvx2(h, F, lx, ly, c);
#endif
  return cullPortable(h, F, lx, ly, c);
}

// Gradient path: also keeps the offsets and frequencies.
std::size_t cullWithOffsets(const Neighbourhood& h, const LayerFrame& F, float lx, float ly, Compact& c) {
  const std::size_t n = h.n;
  c.reserve(n + kLanes);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = lx - h.x[i], dy = ly - h.y[i];
    const float d2 = dx * dx + dy * dy;
    c.d2[m] = d2;
    c.dx[m] = dx;
    c.dy[m] = dy;
    c.amp[m] = h.amp[i];
    c.fx[m] = h.fx[i];
    c.fy[m] = h.fy[i];
    m += d2 < F.radius2 ? 1 : 0;
  }
  return m;
}

template <bool kWindow>
inline void kernelTermsLoop(float piA2, float invRadius2, std::size_t n, const float* __restrict d2,
                            const float* __restrict phase, const float* __restrict amp, float* __restrict term) {
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
    for (std::size_t i = i0; i < i0 + kLanes; ++i) term[i] = kernelValue<kWindow>(piA2, invRadius2, amp[i], d2[i], phase[i]);
}

// The vectorisable inner loops, cloned for AVX2 and dispatched at run time (the default
// clone is plain x86-64 SSE2). Same arithmetic in every clone: identical results.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void kernelTerms(const LayerFrame& F, std::size_t n, const float* d2, const float* phase, const float* amp,
                 float* term) {
  if (F.window)
    kernelTermsLoop<true>(F.piA2, F.invRadius2, n, d2, phase, amp, term);
  else
    kernelTermsLoop<false>(F.piA2, F.invRadius2, n, d2, phase, amp, term);
}

template <bool kWindow>
inline void kernelTermsPhasorLoop(float piA2, float invRadius2, std::size_t n, const float* __restrict d2,
                                  const float* __restrict phase, const float* __restrict amp, float* __restrict re,
                                  float* __restrict im) {
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
    for (std::size_t i = i0; i < i0 + kLanes; ++i)
      kernelPhasor<kWindow>(piA2, invRadius2, amp[i], d2[i], phase[i], re[i], im[i]);
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void kernelTermsPhasor(const LayerFrame& F, std::size_t n, const float* d2, const float* phase, const float* amp,
                       float* re, float* im) {
  if (F.window)
    kernelTermsPhasorLoop<true>(F.piA2, F.invRadius2, n, d2, phase, amp, re, im);
  else
    kernelTermsPhasorLoop<false>(F.piA2, F.invRadius2, n, d2, phase, amp, re, im);
}

// Gradient with respect to the point, in cell units (the caller divides by the cell size):
// d/dx [e(d2) cos(phase) W(d2)] = e W (-2 pi a^2 dx cos - fx sin) + e cos W' 2 dx.
template <bool kWindow>
inline void kernelValueGrad(float piA2, float invRadius2, float amp, float d2, float dx, float dy, float fx,
                            float fy, float& v, float& gx, float& gy) {
  float s, c;
  fastmath::sinCos(fx * dx + fy * dy, s, c);
  const float e = amp * fastmath::expNonPositive(-piA2 * d2);
  float win = 1.0f, dwin = 0.0f;  // W and dW/d(d2)
  if constexpr (kWindow) {
    const float t = 1.0f - d2 * invRadius2;
    win = t * t;
    dwin = -2.0f * t * invRadius2;
  }
  const float radial = -2.0f * piA2 * c * win + 2.0f * c * dwin;
  v = e * c * win;
  gx = e * (radial * dx - s * fx * win);
  gy = e * (radial * dy - s * fy * win);
}

inline void kernelValueGrad(const LayerFrame& F, float amp, float d2, float dx, float dy, float fx, float fy,
                            float& v, float& gx, float& gy) {
  if (F.window)
    kernelValueGrad<true>(F.piA2, F.invRadius2, amp, d2, dx, dy, fx, fy, v, gx, gy);
  else
    kernelValueGrad<false>(F.piA2, F.invRadius2, amp, d2, dx, dy, fx, fy, v, gx, gy);
}

template <bool kWindow>
inline void kernelTermsGradLoop(float piA2, float invRadius2, std::size_t n, const float* __restrict d2,
                                const float* __restrict dx, const float* __restrict dy,
                                const float* __restrict amp, const float* __restrict fx,
                                const float* __restrict fy, float* __restrict term, float* __restrict gx,
                                float* __restrict gy) {
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
  for (std::size_t i = i0; i < i0 + kLanes; ++i) {
    float v, x, y;
    kernelValueGrad<kWindow>(piA2, invRadius2, amp[i], d2[i], dx[i], dy[i], fx[i], fy[i], v, x, y);
    term[i] = v;
    gx[i] = x;
    gy[i] = y;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void kernelTermsGrad(const LayerFrame& F, std::size_t n, const float* d2, const float* dx, const float* dy,
                     const float* amp, const float* fx, const float* fy, float* term, float* gx, float* gy) {
  if (F.window)
    kernelTermsGradLoop<true>(F.piA2, F.invRadius2, n, d2, dx, dy, amp, fx, fy, term, gx, gy);
  else
    kernelTermsGradLoop<false>(F.piA2, F.invRadius2, n, d2, dx, dy, amp, fx, fy, term, gx, gy);
}

inline void cellOf(const Layer2D& L, float x, float y, int32_t& ci, int32_t& cj, float& lx, float& ly) {
  const float u = x * L.invCellSize, v = y * L.invCellSize;
  const float fu = std::floor(u), fv = std::floor(v);
  ci = int32_t(fu);
  cj = int32_t(fv);
  lx = u - fu;
  ly = v - fv;
}

// Single-point evaluation of one layer, culling during generation. Terms are summed in
// the same (generation, mod-8) order as the batch path. kOut: 0 value, 1 value and
// gradient (gx, gy), 2 phasor (gx = imaginary part).
template <int kOut>
void evaluateLayerPoint(const Layer2D& L, float x, float y, float& v, float& gx, float& gy) {
  constexpr bool kGrad = kOut == 1;
  const LayerFrame F(L);
  int32_t ci, cj;
  float lx, ly;
  cellOf(L, x, y, ci, cj, lx, ly);
  Sum8 sv, sx, sy;
  unsigned index = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      float dxk = 0, dyk = 0, d2k = 0;
      detail::forEachImpulse(
          L, ci + di, cj + dj, float(di), float(dj), F.skipMul,
          [&](float px, float py) {
            dxk = lx - px;
            dyk = ly - py;
            d2k = dxk * dxk + dyk * dyk;
            return d2k < F.radius2;
          },
          [&](float, float, float w, float F0, float w0) {
            float fx, fy;
            F.frequency(F0, w0, fx, fy);
            const float amp = L.K * w;
            if constexpr (kGrad) {
              float tv, tx, ty;
              kernelValueGrad(F, amp, d2k, dxk, dyk, fx, fy, tv, tx, ty);
              sv.add(index, tv);
              sx.add(index, tx);
              sy.add(index, ty);
            } else if constexpr (kOut == 2) {
              float re, im;
              if (F.window) kernelPhasor<true>(F.piA2, F.invRadius2, amp, d2k, fx * dxk + fy * dyk, re, im);
              else kernelPhasor<false>(F.piA2, F.invRadius2, amp, d2k, fx * dxk + fy * dyk, re, im);
              sv.add(index, re);
              sx.add(index, im);
            } else {
              sv.add(index, kernelValue(F, amp, d2k, fx * dxk + fy * dyk));
            }
            ++index;
          });
    }
  v = sv.total();
  gx = kOut == 2 ? sx.total() : sx.total() * L.invCellSize;
  gy = sy.total() * L.invCellSize;
}

}  // namespace

GaborNoise2D::GaborNoise2D(const NoiseParams& params) : params_(params) {
  validate(params_);
  const bool fast = params_.mode == EvalMode::Fast;
  for (std::size_t k = 0; k < params_.layers.size(); ++k) {
    const LayerParams& lp = params_.layers[k];
    const LayerGrid g = layerGrid(lp, params_, k);
    Layer2D L{};
    L.weight = lp.weight;
    L.K = lp.K;
    L.piA2 = float(M_PI * double(lp.a) * double(lp.a));
    L.radius2 = float(g.radius * g.radius);
    L.cellSize = float(g.cellSize);
    L.invCellSize = float(1.0 / g.cellSize);
    L.F0min = lp.band.F0min;
    L.F0range = lp.band.F0max - lp.band.F0min;
    L.w0min = lp.band.w0min;
    L.w0range = lp.band.w0max - lp.band.w0min;
    L.expNegMean = std::exp(-g.meanPerCell);  // > 0: layerGrid caps the mean at 700
    L.offset = layerOffset(params_.seed, k);
    L.period = g.period;
    L.fixedCount = uint16_t(g.fixedCount);
    L.strata = uint8_t(g.strata);
    L.flags = 0;
    L.id = uint32_t(detail::newLayerId());
    if (fast) L.flags |= kFlagFast;
    if (fast && params_.window) L.flags |= kFlagWindow;
    const BandType t = lp.band.type;
    if (t == BandType::Sector && L.F0range > 0.0f) L.flags |= kFlagRandomF0;
    if (t == BandType::Isotropic || (t == BandType::Sector && L.w0range > 0.0f)) L.flags |= kFlagRandomW0;
    if (t == BandType::Isotropic) {
      L.w0min = 0.0f;
      L.w0range = float(2.0 * M_PI);
    }
    if (t == BandType::Isotropic || t == BandType::Anisotropic) L.F0range = 0.0f;
    layers_.push_back(L);
  }
  variance_ = noiseVariance(params_);
}

double GaborNoise2D::sigma() const { return std::sqrt(variance_); }

float GaborNoise2D::evaluate(float x, float y) const {
  float total = 0.0f;
  for (const Layer2D& L : layers_) {
    float v, gx, gy;
    evaluateLayerPoint<0>(L, x, y, v, gx, gy);
    total += L.weight * v;
  }
  return total;
}

ValueGrad2 GaborNoise2D::evaluateGrad(float x, float y) const {
  ValueGrad2 r;
  for (const Layer2D& L : layers_) {
    float v, gx, gy;
    evaluateLayerPoint<1>(L, x, y, v, gx, gy);
    r.value += L.weight * v;
    r.dx += L.weight * gx;
    r.dy += L.weight * gy;
  }
  return r;
}

Phasor GaborNoise2D::evaluatePhasor(float x, float y) const {
  Phasor z;
  for (const Layer2D& L : layers_) {
    float v, im, unused;
    evaluateLayerPoint<2>(L, x, y, v, im, unused);
    z.re += L.weight * v;
    z.im += L.weight * im;
  }
  return z;
}

namespace {

// What a batch computes: the value, the value and gradient, or the phasor (its imaginary
// part carried in ValueGrad2::dx).
enum class Batch { Value, Grad, Phasor };

template <Batch kWhat, class Out>
void evaluateBatch(const std::vector<Layer2D>& layers, const float* xs, const float* ys, std::size_t n, Out&& out) {
  std::vector<Neighbourhood> hoods(layers.size());
  std::vector<LayerFrame> frames;
  frames.reserve(layers.size());
  for (const Layer2D& L : layers) frames.emplace_back(L);
  Compact c;
  for (std::size_t p = 0; p < n; ++p) {
    ValueGrad2 r;
    for (std::size_t k = 0; k < layers.size(); ++k) {
      const Layer2D& L = layers[k];
      const LayerFrame& F = frames[k];
      int32_t ci, cj;
      float lx, ly;
      cellOf(L, xs[p], ys[p], ci, cj, lx, ly);
      Neighbourhood& h = hoods[k];
      if (!h.valid || h.ci != ci || h.cj != cj) fill(h, L, F, ci, cj);
      Sum8 sv, sx, sy;
      if constexpr (kWhat == Batch::Phasor) {  // the value path's cull, then complex terms
        const std::size_t m = cull(h, F, lx, ly, c);
        kernelTermsPhasor(F, m, c.d2.data(), c.phase.data(), c.amp.data(), c.term.data(), c.gx.data());
        sv.addAll(c.term.data(), m);
        sx.addAll(c.gx.data(), m);
        r.dx += L.weight * sx.total();
      } else if constexpr (kWhat == Batch::Grad) {
        const std::size_t m = cullWithOffsets(h, F, lx, ly, c);
        kernelTermsGrad(F, m, c.d2.data(), c.dx.data(), c.dy.data(), c.amp.data(), c.fx.data(), c.fy.data(),
                        c.term.data(), c.gx.data(), c.gy.data());
        sv.addAll(c.term.data(), m);
        sx.addAll(c.gx.data(), m);
        sy.addAll(c.gy.data(), m);
        r.dx += L.weight * (sx.total() * L.invCellSize);
        r.dy += L.weight * (sy.total() * L.invCellSize);
      } else {
        const std::size_t m = cull(h, F, lx, ly, c);
        kernelTerms(F, m, c.d2.data(), c.phase.data(), c.amp.data(), c.term.data());
        sv.addAll(c.term.data(), m);
      }
      r.value += L.weight * sv.total();
    }
    out(p, r);
  }
}

}  // namespace

namespace {

// One row of a separable kernel added to the image (rasterize): out += Re[row * col]
// where the pixel is within the truncation radius, times the C1 window in fast mode.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void splatRow(float* __restrict out, int n, const float* __restrict re, const float* __restrict im,
              const float* __restrict dx2, float cr, float ci, float dy2, float r2, float invR2, bool window) {
  if (window) {
    for (int q = 0; q < n; ++q) {
      const float d2 = dx2[q] + dy2, t = 1.0f - d2 * invR2;
      const float v = (re[q] * cr - im[q] * ci) * t * t;
      out[q] += d2 < r2 ? v : 0.0f;
    }
  } else {
    for (int q = 0; q < n; ++q) {
      const float v = re[q] * cr - im[q] * ci;
      out[q] += dx2[q] + dy2 < r2 ? v : 0.0f;
    }
  }
}

}  // namespace

void GaborNoise2D::rasterize(double ox, double oy, double scale, int W, int H, float* out) const {
  if (W <= 0 || H <= 0) return;
  // Splatting visits every cell reaching the image; when cells are far smaller than
  // pixels (large a) that is more work than evaluating the pixels, so evaluate them.
  const double pixels = double(W) * H;
  for (const Layer2D& L : layers_) {
    const double span = (std::max(W, H) * scale + 2.0 * std::sqrt(double(L.radius2))) / L.cellSize + 2.0;
    if (span * span > 4.0 * pixels + 64.0) {
      std::vector<float> xs(static_cast<std::size_t>(W)), ys(static_cast<std::size_t>(W));
      for (int i = 0; i < W; ++i) xs[i] = float(ox + (i + 0.5) * scale);
      for (int j = 0; j < H; ++j) {
        std::fill(ys.begin(), ys.end(), float(oy + (j + 0.5) * scale));
        evaluate(xs.data(), ys.data(), out + std::size_t(j) * W, std::size_t(W));
      }
      return;
    }
  }
  std::fill(out, out + std::size_t(W) * std::size_t(H), 0.0f);
  std::vector<float> rowRe, rowIm, rowD2, colRe, colIm, colD2;
  for (const Layer2D& L : layers_) {
    const LayerFrame F(L);
    const double c = L.cellSize, r2 = L.radius2, r = std::sqrt(r2);
    const bool window = (L.flags & kFlagWindow) != 0;
    // Cells whose kernels reach the image.
    const auto cellRange = [&](double o, int n, int32_t& lo, int32_t& hi) {
      lo = int32_t(std::floor((o - r) / c));
      hi = int32_t(std::floor((o + n * scale + r) / c));
    };
    int32_t ci0, ci1, cj0, cj1;
    cellRange(ox, W, ci0, ci1);
    cellRange(oy, H, cj0, cj1);
    for (int32_t cj = cj0; cj <= cj1; ++cj)
      for (int32_t ci = ci0; ci <= ci1; ++ci)
        detail::forEachImpulse(
            L, ci, cj, 0.0f, 0.0f, F.skipMul, [](float, float) { return true; },
            [&](float px, float py, float w, float F0, float w0) {
              // World position and frequency (2 pi F0 (cos w0, sin w0), Eq. 6).
              const double X = (ci + double(px)) * c, Y = (cj + double(py)) * c;
              const double fx = F.fixedFrequency ? 2.0 * M_PI * L.F0min * std::cos(double(L.w0min))
                                                 : 2.0 * M_PI * F0 * std::cos(double(w0));
              const double fy = F.fixedFrequency ? 2.0 * M_PI * L.F0min * std::sin(double(L.w0min))
                                                 : 2.0 * M_PI * F0 * std::sin(double(w0));
              // Pixels within the truncation radius along each axis.
              const int i0 = std::max(0, int(std::ceil((X - r - ox) / scale - 0.5)));
              const int i1 = std::min(W - 1, int(std::floor((X + r - ox) / scale - 0.5)));
              const int j0 = std::max(0, int(std::ceil((Y - r - oy) / scale - 0.5)));
              const int j1 = std::min(H - 1, int(std::floor((Y + r - oy) / scale - 0.5)));
              if (i0 > i1 || j0 > j1) return;
              const float amp = L.weight * L.K * w;
              const int nx = i1 - i0 + 1, ny = j1 - j0 + 1;
              rowRe.resize(nx), rowIm.resize(nx), rowD2.resize(nx);
              colRe.resize(ny), colIm.resize(ny), colD2.resize(ny);
              // e^{-pi a^2 d^2} e^{i f d} at d = d0 + k scale by recurrences (double, a few
              // dozen steps): the Gaussian's ratio between neighbours is itself geometric,
              // the phasor turns by e^{i f scale} per step.
              const double piA2 = double(L.piA2);
              const auto axis = [&](double d0, int n, double f, double gain, float* re, float* im, float* d2) {
                double g = gain * std::exp(-piA2 * d0 * d0);
                double q = std::exp(-piA2 * (2.0 * d0 * scale + scale * scale));
                const double qq = std::exp(-2.0 * piA2 * scale * scale);
                double zr = std::cos(f * d0), zi = std::sin(f * d0);
                const double rr = std::cos(f * scale), ri = std::sin(f * scale);
                for (int k = 0; k < n; ++k) {
                  const double d = d0 + k * scale;
                  re[k] = float(g * zr);
                  im[k] = float(g * zi);
                  d2[k] = float(d * d);
                  g *= q;
                  q *= qq;
                  const double t = zr * rr - zi * ri;
                  zi = zr * ri + zi * rr;
                  zr = t;
                }
              };
              axis(ox + (i0 + 0.5) * scale - X, nx, fx, amp, rowRe.data(), rowIm.data(), rowD2.data());
              axis(oy + (j0 + 0.5) * scale - Y, ny, fy, 1.0, colRe.data(), colIm.data(), colD2.data());
              const float rr = float(r2), invR2 = float(1.0 / r2);
              const double xFirst = ox + (i0 + 0.5) * scale - X;  // offset of pixel i0
              for (int k = 0; k < ny; ++k) {
                // Only the chord of the disk on this row (the mask decides its end pixels).
                const double half = std::sqrt(std::max(0.0, r2 - double(colD2[k])));
                const int q0 = std::max(0, int(std::floor((-half - xFirst) / scale)));
                const int q1 = std::min(nx - 1, int(std::ceil((half - xFirst) / scale)));
                if (q0 > q1) continue;
                splatRow(out + std::size_t(j0 + k) * W + i0 + q0, q1 - q0 + 1, rowRe.data() + q0, rowIm.data() + q0,
                         rowD2.data() + q0, colRe[k], colIm[k], colD2[k], rr, invR2, window);
              }
            });
  }
}

void GaborNoise2D::evaluate(const float* xs, const float* ys, float* out, std::size_t n) const {
  evaluateBatch<Batch::Value>(layers_, xs, ys, n, [out](std::size_t p, const ValueGrad2& r) { out[p] = r.value; });
}

void GaborNoise2D::evaluatePhasor(const float* xs, const float* ys, Phasor* out, std::size_t n) const {
  evaluateBatch<Batch::Phasor>(layers_, xs, ys, n,
                               [out](std::size_t p, const ValueGrad2& r) { out[p] = Phasor{r.value, r.dx}; });
}

void GaborNoise2D::evaluateGrad(const float* xs, const float* ys, ValueGrad2* out, std::size_t n) const {
  evaluateBatch<Batch::Grad>(layers_, xs, ys, n, [out](std::size_t p, const ValueGrad2& r) { out[p] = r; });
}

}  // namespace gabor

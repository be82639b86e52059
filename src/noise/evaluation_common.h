// Small pieces shared by the 2D, surface and solid evaluators.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

#include "noise/filter.h"
#include "noise/impulse_cache.h"
#include "noise/kernel_lanes.h"
#include "noise/kernel_loops.h"
#include "noise/prng.h"
#include "noise/seeding.h"
#include "noise/surface_noise.h"
#include "noise/vec3.h"

namespace gabor::detail {

// Deterministic summation: eight partial sums by index mod 8, combined pairwise. Every
// evaluator adds its terms in this order, so single-point and batch results are
// bit-equal and the batch path can still add eight lanes at a time.
struct Sum8 {
  float p[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  void add(unsigned index, float v) { p[index & 7u] += v; }
  // Adds v[0..n) as add(i, v[i]) would, eight lanes at a time. The partial sums stay in
  // locals indexed by constants, so in registers: p itself may alias v, and kept in memory
  // each block's add waited on the last block's store (~2.6 % of evaluateImpl on snake).
  void addAll(const float* v, std::size_t n) {
    float a[8];
    for (unsigned k = 0; k < 8; ++k) a[k] = p[k];
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8)
      for (unsigned k = 0; k < 8; ++k) a[k] += v[i + k];
    for (unsigned k = 0; k < 8; ++k)
      if (i + k < n) a[k] += v[i + k];
    for (unsigned k = 0; k < 8; ++k) p[k] = a[k];
  }
  float total() const { return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7])); }
};

// A PixelFilter built in place when a layer first needs one, with no placeholder before
// it: a default value or a std::optional was cleared by a rep stos on every call (GCC 12;
// ~4 % of a bench evaluation). Read it only after build().
class FilterSlot {
 public:
  FilterSlot() {}
  template <class... Args>
  void build(Args&&... args) {
    new (&u_.f) PixelFilter(std::forward<Args>(args)...);
  }
  const PixelFilter& operator*() const { return u_.f; }
  const PixelFilter* operator->() const { return &u_.f; }

 private:
  static_assert(std::is_trivially_destructible_v<PixelFilter>, "rebuilt in place, never destroyed");
  union Storage {
    Storage() {}
    PixelFilter f;
  } u_;
};

// int32_t(std::floor(x)) without the baseline x86-64's floorf expansion (a branch and
// ten instructions: no SSE4.1 round): truncate, then step down where that rounded up.
// Equal for every float in int32 range (outside it and for NaN both give x86's INT32_MIN).
inline int32_t floorToInt(float x) {
  const int32_t i = int32_t(x);
  return i - int32_t(float(i) > x && i != INT32_MIN);
}

// Layer offsets o (Sec. 4) derived from the user's seed by a bijective mixer rather than
// used as given: with Eq. 16, offsets o and o + 1 make the same tile shifted by one
// cell (and Morton seeds the same cells permuted), so seeds 1, 2, 3 would not be
// independent realisations. Layer k mixes in k so layers are independent too.
inline uint32_t layerOffset(uint32_t seed, std::size_t k) { return scrambleSeed(seed + uint32_t(k) * 0x9E3779B9u); }

// An orthonormal frame (t, b = n x t) of the tangent plane at s, with t as close to s.t
// as possible; any frame when s.t is unusable (parallel to n, zero, NaN).
inline void tangentFrameOf(const SurfacePoint& s, Vec3& n, Vec3& t, Vec3& b) {
  n = normalize(s.n);
  t = s.t - dot(s.t, n) * n;
  if (!(length(t) > 1e-6f) || !isFinite(t)) {
    const Vec3 helper = std::abs(n.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    t = helper - dot(helper, n) * n;
  }
  t = normalize(t);
  b = cross(n, t);
}

// tangentFrameOf, with each thread's last frame kept: a plane's samples, and a hit's
// several slots and layers, ask again for the same normal and tangent bits (two square
// roots and six divisions each time).
inline void tangentFrame(const SurfacePoint& s, Vec3& n, Vec3& t, Vec3& b) {
  struct Last {
    uint32_t in[6] = {};
    Vec3 n, t, b;
    bool valid = false;
  };
  thread_local Last last;
  uint32_t in[6];
  std::memcpy(in, &s.n, sizeof s.n);
  std::memcpy(in + 3, &s.t, sizeof s.t);
  if (last.valid && in[0] == last.in[0] && in[1] == last.in[1] && in[2] == last.in[2] && in[3] == last.in[3] &&
      in[4] == last.in[4] && in[5] == last.in[5]) {
    n = last.n, t = last.t, b = last.b;
    return;
  }
  tangentFrameOf(s, n, t, b);
  std::memcpy(last.in, in, sizeof in);
  last.n = n, last.t = t, last.b = b, last.valid = true;
}

// Copies the tangent frame into a lane frame (lanes::SurfaceFrame or SolidFrame).
template <class Frame>
inline void setPlane(Frame& F, Vec3 n, Vec3 t, Vec3 b) {
  const Vec3 frame[3] = {n, t, b};
  float* dst[3] = {F.n, F.t, F.b};
  for (int a = 0; a < 3; ++a) dst[a][0] = frame[a].x, dst[a][1] = frame[a].y, dst[a][2] = frame[a].z;
}

// The footprint in the tangent frame (t, b): the Jacobian of Eq. 20-23.
inline Jacobian2 footprintJacobian(Vec3 t, Vec3 b, const Footprint& f) {
  return {dot(t, f.dpdx), dot(t, f.dpdy), dot(b, f.dpdx), dot(b, f.dpdy)};
}

// A footprint that filters nothing: zero Jacobian (a camera ray without differentials)
// or a zero filter width.
inline bool noFiltering(const Jacobian2& J, float sigma) {
  return (J.j00 == 0.0 && J.j01 == 0.0 && J.j10 == 0.0 && J.j11 == 0.0) || !(sigma > 0.0f);
}

// The generator of 3D cell (i, j, k) of a layer (surface or solid), positioned after its
// impulse count: Sec. 4's per-cell seeding, Poisson count (classic) or fixed (fast).
template <class L>
inline Prng cellGenerator3(const L& layer, int32_t i, int32_t j, int32_t k, unsigned& count) {
  const uint32_t seed =
      layer.period ? periodicSeed3(i, j, k, layer.period, layer.offset) : nonperiodicSeed3(i, j, k, layer.offset);
  Prng rng(scrambleSeed(seed));
  count = layer.fast ? layer.fixedCount : rng.poisson(layer.expNegMean);
  return rng;
}

// The reference's draws of an impulse after its position (the scalar twin of
// generateImpulses): weight, F0 when random, the orientation's uniforms.
inline void drawImpulseKernel(const lanes::ImpulseGen& G, Prng& rng, float& wK, float& F0, float& o1, float& o2,
                              float& o3) {
  const float uw = rng.uniform();
  const float uF = G.F0range > 0.0f ? rng.uniform() : 0.0f;
  const float ua = G.orientDraws > 0 ? rng.uniform() : 0.0f;
  const float ub = G.orientDraws > 1 ? rng.uniform() : 0.0f;
  lanes::impulseKernel(G, uw, uF, ua, ub, wK, F0, o1, o2, o3);
}

// Every impulse of cell (i, j, k) of a layer, into the cache (CellCache::get's generator).
template <class L, class Reserve>
void generateCell(const L& layer, int32_t i, int32_t j, int32_t k, Reserve&& reserve) {
  unsigned count;
  const Prng rng = cellGenerator3(layer, i, j, k, count);
  const CellSink out = reserve(count);
  generateImpulses(layer.gen, rng.state(), count, out.data, out.stride);
}

}  // namespace gabor::detail

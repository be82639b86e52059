#include "noise/surface_noise.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "noise/evaluation_common.h"
#include "noise/fast_math.h"
#include "noise/impulse_cache.h"
#include "noise/intensity_filter.h"
#include "noise/kernel_loops.h"
#include "noise/prng.h"
#include "noise/seeding.h"
#include "noise/spectrum.h"

namespace gabor {
namespace {

using detail::layerOffset;
using detail::Sum8;
using detail::noFiltering;
using detail::setPlane;
using detail::tangentFrame;

constexpr float kTwoPi = 6.28318530717958648f;

}  // namespace

SurfaceGaborNoise::SurfaceGaborNoise(const NoiseParams& params) : params_(params) {
  validate(params_);
  const bool fast = params_.mode == EvalMode::Fast;
  for (std::size_t k = 0; k < params_.layers.size(); ++k) {
    const LayerParams& lp = params_.layers[k];
    const LayerGrid g = layerGrid(lp, params_, k);
    Layer L{};
    L.weight = lp.weight;
    L.K = lp.K;
    L.a = lp.a;
    L.radius = float(g.radius);
    L.cell = float(g.cellSize);
    L.invCell = float(1.0 / g.cellSize);
    L.F0min = lp.band.F0min;
    L.F0range = lp.band.type == BandType::Sector ? lp.band.F0max - lp.band.F0min : 0.0f;
    L.w0min = lp.band.w0min;
    L.w0range = lp.band.type == BandType::Sector ? lp.band.w0max - lp.band.w0min : 0.0f;
    L.type = uint8_t(lp.band.type);
    L.period = g.period;
    L.offset = layerOffset(params_.seed, k);
    L.fast = fast;
    L.window = fast && params_.window;
    L.orient = lp.band.type == BandType::Isotropic ? lanes::kDir3 : L.w0range > 0.0f ? lanes::kRandomW0 : lanes::kFixedW0;
    L.cosW0 = std::cos(L.w0min), L.sinW0 = std::sin(L.w0min);
    const float none[3] = {0.0f, 0.0f, 0.0f};
    L.gen = lanes::ImpulseGen::make(L.K, fast, L.F0min, L.F0range, L.orient == lanes::kDir3, L.orient == lanes::kRandomW0,
                                    L.w0min, L.w0range, false, 0.0f, 0.0f,
                                    L.orient == lanes::kDir3 ? lanes::kOutDir3
                                    : L.orient == lanes::kRandomW0 ? lanes::kOutCosSin
                                                                   : lanes::kOutFixed,
                                    none);
    // 3D density lambda / (2 r) (so the slab of thickness 2 r projects to lambda), with
    // lambda = N / (pi r^2): expected impulses per 3D cell = lambda cell^3 / (2 r).
    const double lambda = double(lp.impulses) / (M_PI * g.radius * g.radius);
    const double mean = lambda / (2.0 * g.radius) * g.cellSize * g.cellSize * g.cellSize;
    const std::string at = "/layers/" + std::to_string(k) + "/impulses";
    if (!fast && mean > 700.0) throw ParamError(at, "more than 700 expected impulses per cell");
    if (fast && mean > 65535.0) throw ParamError(at, "too many impulses per cell");
    L.expNegMean = std::exp(-mean);
    L.fixedCount = uint16_t(std::max(1.0, std::round(mean)));
    const double projected = fast ? double(L.fixedCount) / (g.cellSize * g.cellSize * g.cellSize) * 2.0 * g.radius
                                  : lambda;
    const double ew2 = fast ? 1.0 : 1.0 / 3.0;
    L.lambdaEW2 = projected * ew2 / 3.0;  // E[(1 - |h|/r)^2] = 1/3 for h uniform on [-r, r]
    L.intensity = IntensityProfile::of(L.weight, L.lambdaEW2, L.K, L.a, L.radius, L.window, false);
    // What the cells and neighbourhoods depend on (layerNeighbourhood copies by orient).
    L.ref = detail::SharedLayer(detail::LayerKey('S')
                                     .add(L.period).add(L.offset).add(L.fast).add(L.fixedCount)
                                     .add(L.expNegMean).add(L.orient).add(L.gen).bytes);
    L.id = L.ref.id();
    const float key[8] = {L.a, L.radius, L.cell, L.invCell, L.cosW0, L.sinW0, L.window ? 1.0f : 0.0f, float(L.orient)};
    std::memcpy(L.keptSumsKey, key, sizeof key);
    layers_.push_back(L);
  }
  // Unfiltered variance with the exact truncated (or windowed) kernel energy.
  variance_ = 0.0;
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    const Layer& L = layers_[k];
    const LayerParams& lp = params_.layers[k];
    double energy = 0.0;
    const int nf = L.F0range > 0.0f ? 16 : 1;
    for (int i = 0; i < nf; ++i)
      energy += kernelEnergy(L.K, L.a, L.F0min + (i + 0.5) / nf * L.F0range, L.radius, L.window) / nf;
    variance_ += double(lp.weight) * lp.weight * L.lambdaEW2 * energy;
  }
}

Jacobian2 SurfaceGaborNoise::jacobian(const SurfacePoint& s, const Footprint& f) {
  Vec3 n, t, b;
  tangentFrame(s, n, t, b);
  return detail::footprintJacobian(t, b, f);
}

void SurfaceGaborNoise::layerFrame(const Layer& L, const SurfacePoint& s, const Vec3& n, const Vec3& t, const Vec3& b,
                                   const PixelFilter& filter, lanes::SurfaceFrame& F, int32_t lo[3],
                                   int32_t hi[3]) const {
  F.pc[0] = s.p.x * L.invCell, F.pc[1] = s.p.y * L.invCell, F.pc[2] = s.p.z * L.invCell;
  F.cell = L.cell, F.r = L.radius, F.r2 = L.radius * L.radius, F.invR = 1.0f / L.radius;
  F.invR2 = 1.0f / F.r2;
  setPlane(F, n, t, b);
  F.fixedCos = L.cosW0, F.fixedSin = L.sinW0;
  F.piA2 = float(M_PI) * L.a * L.a;
  F.window = L.window ? 1.0f : 0.0f;
  F.filter = lanes::FloatFilter::from(filter);
  // The cells the cylinder reaches: its extent along each axis is r (|n_i| + sqrt(1 - n_i^2)).
  for (int axis = 0; axis < 3; ++axis) {
    const float na = F.n[axis];
    const float ext = (std::abs(na) + std::sqrt(std::max(0.0f, 1.0f - na * na))) * L.radius * L.invCell;
    lo[axis] = detail::floorToInt(F.pc[axis] - ext);
    hi[axis] = detail::floorToInt(F.pc[axis] + ext);
  }
}

const detail::Neighbourhood& SurfaceGaborNoise::layerNeighbourhood(const Layer& L, const int32_t lo[3],
                                                                   const int32_t hi[3]) const {
  return detail::neighbourhood(L.id, lo, hi, L.orient == lanes::kDir3 ? 8u : L.orient == lanes::kRandomW0 ? 7u : 5u,
                               [&](int32_t i, int32_t j, int32_t k, auto&& reserve) {
                                 detail::generateCell(L, i, j, k, reserve);
                               });
}

namespace {

// A shared layer's last sums, per layer id (direct-mapped), keyed by what they are a pure
// function of, as bits: the point (position, normal, tangent), the footprint and filter
// width, the layer's id (its cells) and the layer fields its frame and filter read. The
// bump slot's value-and-gradient pass leaves the value that the colour slot then asks for
// at the same hit (kTermGrad's value is kTermValue's, term by term and in the same order),
// and a colour slot the value a roughness slot over the same layer asks for. The key needs
// no frame, filter or neighbourhood, so a kept layer skips building them. Off for unshared
// layers.
struct SumsInputs {
  float point[9];       // s.p, s.n, s.t
  int32_t filtered;     // a footprint was given
  double footprint[5];  // J (zero when none), sigma
  float layer[8];       // a, radius, cell, invCell, cosW0, sinW0, window, orient
  uint64_t id;
};
constexpr unsigned kSumsKey = sizeof(SumsInputs) / 8;
static_assert(sizeof(SumsInputs) == 4 * (9 + 1 + 10 + 8 + 2), "no padding inside the key: its bytes are compared");
static_assert(sizeof(SumsInputs) % 8 == 0, "compared as 64-bit words");
struct KeptSums {
  uint64_t key[kSumsKey] = {};  // all zero: never a real key (radius > 0)
  int out = -1;
  float sums[3] = {};
};
// Inline word compares, not memcmp: asked once per shared layer and call.
uint64_t keyWord(const SumsInputs& in, unsigned w) {
  uint64_t v;
  std::memcpy(&v, reinterpret_cast<const char*>(&in) + 8 * w, 8);
  return v;
}
thread_local KeptSums keptSumsTable[8];

// The call's part of the key (point, footprint), once per call, written in place as the
// 64-bit words keptSums reads: floats stored one by one and then read in pairs (and the
// struct returned by value, then copied in 16-byte moves) stalled on store forwarding,
// ~12 % of evaluateImpl's own samples on snake.
void callInputs(SumsInputs& in, const SurfacePoint& s, const Jacobian2* J, float sigma) {
  const auto bits = [](float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return uint64_t(u);
  };
  static_assert(offsetof(SumsInputs, point) == 0 && offsetof(SumsInputs, filtered) == 36 &&
                    offsetof(SumsInputs, footprint) == 40,
                "point and filtered are the key's first five words");
  const auto word = [&](unsigned k, uint64_t v) { std::memcpy(reinterpret_cast<char*>(&in) + 8 * k, &v, 8); };
  word(0, bits(s.p.x) | bits(s.p.y) << 32);
  word(1, bits(s.p.z) | bits(s.n.x) << 32);
  word(2, bits(s.n.y) | bits(s.n.z) << 32);
  word(3, bits(s.t.x) | bits(s.t.y) << 32);
  word(4, bits(s.t.z) | uint64_t(uint32_t(J != nullptr)) << 32);
  in.footprint[0] = J ? J->j00 : 0.0, in.footprint[1] = J ? J->j01 : 0.0;
  in.footprint[2] = J ? J->j10 : 0.0, in.footprint[3] = J ? J->j11 : 0.0;
  in.footprint[4] = sigma;
}

// The layer's part of the key, from the fields set at construction (Layer::keptSumsKey: built
// float by float here, its 16-byte reads stalled on the stores, ~0.5 % of snake's render).
template <class Layer>  // SurfaceGaborNoise::Layer
void sumsKey(SumsInputs& in, const Layer& L) {
  std::memcpy(in.layer, L.keptSumsKey, sizeof in.layer);
  in.id = L.id;
}

bool keptSums(const SumsInputs& in, int out, float* sums) {
  const KeptSums& k = keptSumsTable[in.id % 8];
  // A value-and-gradient pass also serves a value; otherwise the same output only.
  if (!(k.out == out || (k.out == lanes::kTermGrad && out == lanes::kTermValue))) return false;
  bool same = true;
  for (unsigned w = 0; w < kSumsKey; ++w) same &= k.key[w] == keyWord(in, w);
  if (!same) return false;
  std::memcpy(sums, k.sums, sizeof k.sums);
  return true;
}

void keepSums(const SumsInputs& in, int out, const float* sums) {
  KeptSums& k = keptSumsTable[in.id % 8];
  for (unsigned w = 0; w < kSumsKey; ++w) k.key[w] = keyWord(in, w);
  k.out = out;
  std::memcpy(k.sums, sums, sizeof k.sums);
}

// The impulses of box that can reach the points of the quarter-cell sub-box holding pc
// whose frame is F's, bit for bit (threadSubNeighbourhood: a plane's points, or a pixel's
// samples on a flat triangle), or box itself. Each point's cylinder lies within the slab
// and cylinder of lanes::surfaceSubReach around the sub-box's centre, grown by the sub-box's
// extent along n (its support, sum |n_i| / 8) and across it (its largest corner offset
// projected on (t, b)): exact for the float frame, orthonormal or not. The cull's float h
// and d2 are within a few ulps of the exact values at pc (relative 1e-6 of r; pc - floor(pc)
// is exact or off by 1e-7 cells); the reaches add 1e-4 relative. So the accepted impulses,
// their order and their sums are the same bits as with the whole box.
//
// A layer of random 3D directions (kDir3) gets each kept impulse's direction projected on
// the frame (lanes::surfaceDirection, the terms' own computation) into O1, O2 once, and
// its points then take the kRandomW0 terms, which read them: the same bits, without a
// square root and division per term. orient says which the neighbourhood returned holds.
//
// The sub-box is looked up first: a valid one needs no box (box() builds or finds it).
template <class Box>
const detail::Neighbourhood& subBox(uint64_t id, const int32_t lo[3], const int32_t hi[3], Box&& box,
                                    const lanes::SurfaceFrame& F, int& orient) {
  detail::SubKey key;
  int q[3];  // the quarter of its cell pc is in, per axis
  for (int a = 0; a < 3; ++a) {
    const float c = float(detail::floorToInt(F.pc[a]));  // std::floor's bits below 2^31
    if (!(std::abs(c) < 4194304.0f)) return box();  // below 2^22 the centre's quarters are exact
    q[a] = std::min(3, int((F.pc[a] - c) * 4.0f));
    key.at[a] = int32_t(c);
    key.at[3] |= q[a] << (2 * a);
  }
  std::memcpy(key.frame, F.n, sizeof F.n);
  std::memcpy(key.frame + 3, F.t, sizeof F.t);
  std::memcpy(key.frame + 6, F.b, sizeof F.b);
  detail::Neighbourhood* s = detail::threadSubNeighbourhood(id, lo, hi, key);
  if (!s) return box();
  if (!s->valid) {  // the pre-cull, once per sub-box and frame
    detail::SurfaceSubReach R;
    for (int a = 0; a < 3; ++a) {
      R.centre[a] = (float(key.at[a]) - float(lo[a])) + (float(q[a]) + 0.5f) * 0.25f;
      R.n[a] = F.n[a], R.t[a] = F.t[a], R.b[a] = F.b[a];
    }
    const float half = 0.125f;  // the sub-box's half side, cell units
    const float along = half * (std::abs(F.n[0]) + std::abs(F.n[1]) + std::abs(F.n[2]));
    float across2 = 0.0f;
    for (int corner = 0; corner < 4; ++corner) {  // (+-1, +-1, 1) / 8: the others are their negatives
      const float e[3] = {corner & 1 ? -half : half, corner & 2 ? -half : half, half};
      const float u = e[0] * F.t[0] + e[1] * F.t[1] + e[2] * F.t[2];
      const float v = e[0] * F.b[0] + e[1] * F.b[1] + e[2] * F.b[2];
      across2 = std::max(across2, u * u + v * v);
    }
    const float r = F.r / F.cell;
    R.hReach = (r + along) * (1.0f + 1e-4f);
    const float l = (r + std::sqrt(across2)) * (1.0f + 1e-4f);
    R.lReach2 = l * l;
    detail::surfaceSubCull(box(), R, *s);
    if (orient == lanes::kDir3)
      for (std::size_t i = 0; i < s->n; ++i) {
        float* o[3] = {&s->f[detail::kO1][i], &s->f[detail::kO2][i], &s->f[detail::kO3][i]};
        lanes::surfaceDirection<lanes::kDir3>(F, *o[0], *o[1], *o[2], *o[0], *o[1]);
      }
    s->sub = key;
    s->valid = true;
  }
  if (orient == lanes::kDir3) orient = lanes::kRandomW0;
  return *s;
}

// Calls f with the orientation, filtering and output (lanes::TermOut) as compile-time
// constants.
template <class F>
void withVariant(int orient, bool filtered, int out, F&& f) {
  auto outs = [&](auto o, auto fi) {
    if (out == lanes::kTermGrad) f(o, fi, std::integral_constant<int, lanes::kTermGrad>{});
    else if (out == lanes::kTermPhasor) f(o, fi, std::integral_constant<int, lanes::kTermPhasor>{});
    else f(o, fi, std::integral_constant<int, lanes::kTermValue>{});
  };
  auto go = [&](auto o) {
    if (filtered) outs(o, std::true_type{});
    else outs(o, std::false_type{});
  };
  if (orient == lanes::kFixedW0) go(std::integral_constant<int, lanes::kFixedW0>{});
  else if (orient == lanes::kRandomW0) go(std::integral_constant<int, lanes::kRandomW0>{});
  else go(std::integral_constant<int, lanes::kDir3>{});
}

}  // namespace

namespace {
// Average filtered energy over the band's kernel parameters: w0 uniform over the circle
// (isotropic: closed form) or the sector, F0 over its range. For a layer that is kept
// (the caller has asked PixelFilter::negligible).
double layerEnergy(const PixelFilter& filter, double K, double F0min, double F0range, double w0min, double w0range,
                   bool iso) {
  if (iso) return filter.ringFilteredEnergy(K, F0min);
  const int nf = F0range > 0 ? 8 : 1;
  const int nw = w0range > 0 ? 16 : 1;
  double e = 0;
  for (int i = 0; i < nf; ++i)
    for (int j = 0; j < nw; ++j) {
      const double F0 = F0min + (i + 0.5) / nf * F0range;
      const double w0 = w0min + (nw > 1 ? (j + 0.5) / nw * w0range : 0.0);
      e += filter.filteredEnergy(K, F0 * std::cos(w0), F0 * std::sin(w0));
    }
  return e / (nf * nw);
}
}  // namespace

float SurfaceGaborNoise::evaluateImpl(const SurfacePoint& s, const Footprint* f, float sigma, int termOut,
                                      Evaluator evaluator, Vec3* gradient, float* imag, double* variance) const {
  float value = 0.0f;
  const bool grad = termOut == lanes::kTermGrad, phasor = termOut == lanes::kTermPhasor;
  if (gradient) *gradient = Vec3{};
  if (imag) *imag = 0.0f;
  if (!isFinite(s.p) || !isFinite(s.n) || !(length(s.n) > 0.0f)) return value;
  Vec3 n, t, b;
  tangentFrame(s, n, t, b);  // once: the footprint's Jacobian is taken in the same frame
  Jacobian2 footprint;
  const Jacobian2* J = nullptr;  // none: the kernels are not filtered
  if (f) {
    footprint = detail::footprintJacobian(t, b, *f);
    if (!noFiltering(footprint, sigma)) J = &footprint;
  }
  float gt = 0.0f, gb = 0.0f;
  const auto accumulate = [&](const Layer& L, const float* sums) {
    value += L.weight * sums[0];
    if (grad) {
      gt += L.weight * sums[1];
      gb += L.weight * sums[2];
    }
    if (phasor) gt += L.weight * sums[1];
  };
  const Layer* previous = nullptr;  // the last layer whose filter was built, and its filter
  detail::FilterSlot filter;
  SumsInputs inputs;
  bool haveInputs = false;
  for (const Layer& L : layers_) {
    float sums[3];  // the layer's value and gradient (or imaginary part) sums
    const bool keep = evaluator == Evaluator::Cached && L.ref.shared();
    bool kept = false;
    if (keep) {
      if (!haveInputs) callInputs(inputs, s, J, sigma), haveInputs = true;
      sumsKey(inputs, L);
      kept = keptSums(inputs, termOut, sums);
    }
    // Filtering: the footprint-dependent part of Eq. 22-23, once per point for each
    // bandwidth (layers of one bandwidth share it: the snake's three directions).
    if (!kept || variance) {
      if (!previous || previous->a != L.a) {
        if (J) filter.build(L.a, *J, sigma);
        else filter.build(PixelFilter::identity(L.a));
      }
      previous = &L;
    }
    // A dropped layer averages to its mean, 0, or all but (PixelFilter::negligible);
    // decided once for the value and the variance.
    const bool drop = (!kept || variance) && filter->negligible(L.F0min);
    if (variance) *variance += layerVariance(L, *filter, drop);  // what filteredVariance adds, bit for bit
    if (kept) {
      accumulate(L, sums);
      continue;
    }
    if (drop) continue;
    const bool filtered = !filter->nothing();
    lanes::SurfaceFrame F;  // layerFrame sets every field (zeroing it first cost a rep stos per layer)
    int32_t lo[3], hi[3];
    layerFrame(L, s, n, t, b, *filter, F, lo, hi);
    Sum8 sv, sx, sy;
    if (evaluator == Evaluator::Cached) {
      int orient = L.orient;  // kRandomW0 for a kDir3 layer's sub-box (projected directions)
      const detail::Neighbourhood& nb =
          subBox(L.id, lo, hi, [&]() -> const detail::Neighbourhood& { return layerNeighbourhood(L, lo, hi); }, F, orient);
      detail::LaneScratch& ls = detail::threadLaneScratch();
      const std::size_t m = detail::surfaceTerms(F, orient, filtered, termOut, nb, ls, keep);
      sv.addAll(ls.val.data(), m);
      if (phasor || grad) sx.addAll(ls.g0.data(), m);
      if (grad) sy.addAll(ls.g1.data(), m);
      sums[0] = sv.total(), sums[1] = sx.total(), sums[2] = sy.total();
      if (keep) keepSums(inputs, termOut, sums);
    } else {
      // Reference: every impulse of every cell, generated afresh; culled ones skip the
      // rest of their draws.
      const uint32_t skipMul = Prng::multiplierPower(L.gen.draws - 3u);
      withVariant(L.orient, filtered, termOut, [&](auto o, auto fi, auto g) {
        unsigned index = 0;
        for (int32_t k = lo[2]; k <= hi[2]; ++k)
          for (int32_t j = lo[1]; j <= hi[1]; ++j)
            for (int32_t i = lo[0]; i <= hi[0]; ++i) {
              unsigned count;
              Prng rng = detail::cellGenerator3(L, i, j, k, count);
              for (unsigned m = 0; m < count; ++m) {
                const float ux = rng.uniform(), uy = rng.uniform(), uz = rng.uniform();
                float h, u, v, d2;
                if (!lanes::surfaceOffsets(F, float(i), float(j), float(k), ux, uy, uz, h, u, v, d2)) {
                  rng.skip(skipMul);
                  continue;
                }
                float wK, F0, o1, o2, o3, val, tg = 0.0f, bg = 0.0f;
                detail::drawImpulseKernel(L.gen, rng, wK, F0, o1, o2, o3);
                lanes::surfaceTerm<decltype(o)::value, decltype(fi)::value, decltype(g)::value>(
                    F, h, u, v, d2, wK, F0, o1, o2, o3, val, tg, bg);
                sv.add(index, val);
                sx.add(index, tg);
                sy.add(index, bg);
                ++index;
              }
            }
      });
      sums[0] = sv.total(), sums[1] = sx.total(), sums[2] = sy.total();
    }
    accumulate(L, sums);
  }
  if (grad && gradient) *gradient = gt * t + gb * b;
  if (phasor && imag) *imag = gt;
  return value;
}

float SurfaceGaborNoise::evaluate(const SurfacePoint& s, Evaluator e) const {
  return evaluateImpl(s, nullptr, 0.0f, lanes::kTermValue, e);
}

float SurfaceGaborNoise::evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma, Evaluator e) const {
  return evaluateImpl(s, &f, sigma, lanes::kTermValue, e);
}

float SurfaceGaborNoise::evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma,
                                          double& filteredVar, Evaluator e) const {
  filteredVar = 0.0;
  if (!isFinite(s.p) || !isFinite(s.n) || !(length(s.n) > 0.0f)) {  // evaluateImpl returns early
    filteredVar = filteredVariance(s, f, sigma);
    return evaluateImpl(s, &f, sigma, lanes::kTermValue, e);
  }
  return evaluateImpl(s, &f, sigma, lanes::kTermValue, e, nullptr, nullptr, &filteredVar);
}

SurfaceValueGrad SurfaceGaborNoise::evaluateGrad(const SurfacePoint& s, const Footprint* f, float sigma,
                                                 Evaluator e) const {
  SurfaceValueGrad r;
  r.value = evaluateImpl(s, f, f ? sigma : 0.0f, lanes::kTermGrad, e, &r.gradient);
  return r;
}

Phasor SurfaceGaborNoise::evaluatePhasor(const SurfacePoint& s, const Footprint* f, float sigma, Evaluator e) const {
  Phasor z;
  z.re = evaluateImpl(s, f, f ? sigma : 0.0f, lanes::kTermPhasor, e, nullptr, &z.im);
  return z;
}

double SurfaceGaborNoise::filteredIntensity(const SurfacePoint& s, const Footprint& f, float sigma) const {
  if (!isFinite(s.p) || !isFinite(s.n) || !(length(s.n) > 0.0f)) return 0.0;
  Vec3 n, t, b;
  tangentFrame(s, n, t, b);
  std::vector<PlaneKernels> groups;
  for (const Layer& L : layers_) {
    lanes::SurfaceFrame F{};
    int32_t lo[3], hi[3];
    layerFrame(L, s, n, t, b, PixelFilter::identity(L.a), F, lo, hi);
    detail::LaneScratch& ls = detail::threadLaneScratch();
    // The cull and compaction of the value path; its accepted impulses stay in ls.accepted.
    const std::size_t m = detail::surfaceTerms(F, L.orient, false, lanes::kTermValue, layerNeighbourhood(L, lo, hi), ls,
                                               L.ref.shared());
    PlaneKernels g;
    g.a = L.a;
    for (std::size_t i = 0; i < m; ++i) {
      using LS = detail::LaneScratch;
      const float h = ls.accepted[LS::kA][i], u = ls.accepted[LS::kB][i], v = ls.accepted[LS::kC][i];
      const float d2 = ls.accepted[LS::kD][i];
      float cw, sw;
      const float o1 = ls.accepted[LS::kO1][i], o2 = ls.accepted[LS::kO2][i], o3 = ls.accepted[LS::kO3][i];
      if (L.orient == lanes::kFixedW0) lanes::surfaceDirection<lanes::kFixedW0>(F, o1, o2, o3, cw, sw);
      else if (L.orient == lanes::kRandomW0) lanes::surfaceDirection<lanes::kRandomW0>(F, o1, o2, o3, cw, sw);
      else lanes::surfaceDirection<lanes::kDir3>(F, o1, o2, o3, cw, sw);
      // The fast mode's window taken at the point (a product of windows is no Gaussian).
      const float tt = 1.0f - d2 * F.invR2;
      const float win = L.window ? tt * tt : 1.0f;
      const double F0 = ls.accepted[LS::kF0][i];
      // Kernel of Eq. 6 centred at q: tangent offset q - p = (u, v), phase 0 there.
      const double w = double(L.weight) * ls.accepted[LS::kWK][i] * (1.0 - std::abs(h) * F.invR) * win;
      g.add(u, v, w, F0 * cw, F0 * sw, 0.0);
    }
    groups.push_back(std::move(g));
  }
  const Jacobian2 J = detail::footprintJacobian(t, b, f);  // in the frame above
  double missing = 0.0;  // the kernels beyond r that the footprint reaches, in expectation
  for (const Layer& L : layers_) missing += L.intensity.missing(J, sigma);
  return std::sqrt(std::max(0.0, footprintMeanIntensity2(groups, J, sigma) + missing));
}


double SurfaceGaborNoise::layerVariance(const Layer& L, const PixelFilter& filter, bool drop) {
  if (drop) return 0.0;
  return double(L.weight) * L.weight * L.lambdaEW2 *
         layerEnergy(filter, L.K, L.F0min, L.F0range, L.w0min, L.w0range, L.type == uint8_t(BandType::Isotropic));
}

double SurfaceGaborNoise::filteredVariance(const SurfacePoint& s, const Footprint& f, float sigma) const {
  const Jacobian2 J = jacobian(s, f);
  double v = 0;
  for (const Layer& L : layers_) {
    const PixelFilter filter(L.a, J, sigma);
    v += layerVariance(L, filter, filter.negligible(L.F0min));
  }
  return v;
}

double SurfaceGaborNoise::untruncatedVariance() const {
  double v = 0;
  for (const Layer& L : layers_) v += layerVariance(L, PixelFilter(L.a, Jacobian2{}, 0.0), false);  // none dropped
  return v;
}

}  // namespace gabor

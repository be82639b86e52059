#include "noise/gabor_noise3d.h"

#include <algorithm>
#include <cmath>
#include <string>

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

// 8-point Gauss-Legendre nodes on [-1, 1], for integrateRadius and sliceVariance.
constexpr double kX8[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                        0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double kW8[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                        0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// An isotropic layer's slice energy per unit K^2 (see sliceVariance).
template <class Layer>
double isoSliceEnergy(const PixelFilter& filter, const Layer& L) {
  double e = 0.0;
  for (int q = 0; q < 8; ++q) e += 0.5 * kW8[q] * filter.ringFilteredEnergy(1.0, L.sliceF0[q], L.sliceDamp[q]);
  return e / (L.a * std::sqrt(2.0));
}

using detail::layerOffset;
using detail::Sum8;

constexpr float kTwoPi = 6.28318530717958648f;

// Composite 8-point Gauss-Legendre on [0, R] (as in spectrum.cpp).
template <class F>
double integrateRadius(F&& f, double R, int pieces) {
  const double h = R / pieces;
  double sum = 0;
  for (int p = 0; p < pieces; ++p)
    for (int k = 0; k < 8; ++k) sum += kW8[k] * f((p + 0.5) * h + 0.5 * h * kX8[k]);
  return sum * 0.5 * h;
}

}  // namespace

double kernelEnergy3DUntruncated(double K, double a, double F0) {
  return K * K / 2.0 * std::pow(2.0 * a * a, -1.5) * (1.0 + std::exp(-2.0 * M_PI * F0 * F0 / (a * a)));
}

double kernelEnergy3D(double K, double a, double F0, double R, bool window) {
  // Angular average of cos^2(2 pi F0 rho cos th) over the sphere: (1 + sinc(4 pi F0 rho)) / 2.
  auto f = [&](double rho) {
    const double t = window ? 1.0 - rho * rho / (R * R) : 1.0;
    const double x = 4.0 * M_PI * F0 * rho;
    const double sinc = x > 1e-8 ? std::sin(x) / x : 1.0;
    return 4.0 * M_PI * rho * rho * std::exp(-2.0 * M_PI * a * a * rho * rho) * t * t * t * t * 0.5 * (1.0 + sinc);
  };
  const int pieces = int(std::clamp(std::ceil(8.0 * F0 * R) + 32.0, 32.0, 20000.0));
  return K * K * integrateRadius(f, R, pieces);
}

double isotropicSolidSpectrum(double lambdaEW2, double K, double a, double F0, double fr) {
  // |G|^2 averaged over directions: e^{-2pi(fr^2+F0^2)/a^2} (sinh x / x) per lobe squared
  // (both the same) plus the cross term e^{-2pi(fr^2+F0^2)/a^2}; written with
  // e^{-2pi(fr-F0)^2/a^2} (1 - e^{-2x}) / (2x) so nothing overflows.
  const double a2 = a * a, x = 4.0 * M_PI * F0 * fr / a2;
  const double shell = x > 1e-8 ? std::exp(-2.0 * M_PI * (fr - F0) * (fr - F0) / a2) * (-std::expm1(-2.0 * x)) / (2.0 * x)
                                : std::exp(-2.0 * M_PI * (fr * fr + F0 * F0) / a2);
  return lambdaEW2 * K * K / (2.0 * a2 * a2 * a2) * (std::exp(-2.0 * M_PI * (fr * fr + F0 * F0) / a2) + shell);
}

double solidLambdaEW2(const LayerParams& lp, const NoiseParams& noise, std::size_t index) {
  const LayerGrid g = layerGrid(lp, noise, index);
  const double lambda = double(lp.impulses) / (4.0 / 3.0 * M_PI * g.radius * g.radius * g.radius);
  if (noise.mode == EvalMode::Classic) return lambda / 3.0;
  const double mean = lambda * g.cellSize * g.cellSize * g.cellSize;
  return std::max(1.0, std::round(mean)) / (g.cellSize * g.cellSize * g.cellSize);
}

GaborNoise3D::GaborNoise3D(const NoiseParams& params) : params_(params) {
  validate(params_);
  const bool fast = params_.mode == EvalMode::Fast;
  for (std::size_t k = 0; k < params_.layers.size(); ++k) {
    const LayerParams& lp = params_.layers[k];
    const LayerGrid g = layerGrid(lp, params_, k);
    const Band& b = lp.band;
    Layer L{};
    L.weight = lp.weight;
    L.K = lp.K;
    L.a = lp.a;
    L.radius = float(g.radius);
    L.cell = float(g.cellSize);
    L.invCell = float(1.0 / g.cellSize);
    L.type = uint8_t(b.type);
    const bool sector = b.type == BandType::Sector;
    L.F0min = b.F0min;
    L.F0range = sector ? b.F0max - b.F0min : 0.0f;
    L.w0min = b.w0min;
    L.w0range = sector ? b.w0max - b.w0min : 0.0f;
    L.cosThMin = std::cos(b.th0max);
    L.cosThRange = sector ? std::cos(b.th0min) - std::cos(b.th0max) : 0.0f;
    L.dirX = std::sin(b.th0min) * std::cos(b.w0min);
    L.dirY = std::sin(b.th0min) * std::sin(b.w0min);
    L.dirZ = std::cos(b.th0min);
    L.period = g.period;
    L.offset = layerOffset(params_.seed, k);
    L.fast = fast;
    L.window = fast && params_.window;
    const float dir[3] = {L.dirX, L.dirY, L.dirZ};
    const bool iso = b.type == BandType::Isotropic;
    L.gen = lanes::ImpulseGen::make(L.K, fast, L.F0min, L.F0range, iso, L.w0range > 0.0f, L.w0min, L.w0range,
                                    L.cosThRange > 0.0f, L.cosThMin, L.cosThRange,
                                    iso || sector ? lanes::kOutDir3 : lanes::kOutFixed, dir);
    const double lambda = double(lp.impulses) / (4.0 / 3.0 * M_PI * g.radius * g.radius * g.radius);
    const double mean = lambda * g.cellSize * g.cellSize * g.cellSize;  // 3 N / (4 pi) when cell = r
    const std::string at = "/layers/" + std::to_string(k) + "/impulses";
    if (!fast && mean > 700.0) throw ParamError(at, "more than 700 expected impulses per cell");
    if (fast && mean > 65535.0) throw ParamError(at, "too many impulses per cell");
    L.expNegMean = std::exp(-mean);
    L.fixedCount = uint16_t(std::max(1.0, std::round(mean)));
    L.intensity = IntensityProfile::of(L.weight, solidLambdaEW2(lp, params_, k), L.K, L.a, L.radius, L.window, true);
    // The shared id only: solid noise keeps no culls, so it holds no SharedLayer.
    L.id = detail::SharedLayer(detail::LayerKey('V')
                                     .add(L.period).add(L.offset).add(L.fast).add(L.fixedCount)
                                     .add(L.expNegMean).add(L.gen).bytes)
               .id();
    for (int q = 0; q < 8; ++q) {  // sliceVariance's nodes on [0, 1]
      const double z = 0.5 + 0.5 * kX8[q];
      L.sliceDamp[q] = std::exp(-2.0 * M_PI * L.F0min * L.F0min * z * z / (double(L.a) * L.a));
      L.sliceF0[q] = L.F0min * std::sqrt(1.0 - z * z);
    }
    L.isoSliceUnfiltered = isoSliceEnergy(PixelFilter(L.a, Jacobian2{}, 0.0), L);
    L.lambdaEW2 = solidLambdaEW2(lp, params_, k);
    layers_.push_back(L);

    const int nf = L.F0range > 0.0f ? 16 : 1;
    double energy = 0.0;
    for (int i = 0; i < nf; ++i)
      energy += kernelEnergy3D(L.K, L.a, L.F0min + (i + 0.5) / nf * L.F0range, L.radius, L.window) / nf;
    variance_ += double(lp.weight) * lp.weight * solidLambdaEW2(lp, params_, k) * energy;
  }
}

double GaborNoise3D::sigma() const { return std::sqrt(variance_); }

namespace {

// The impulses of box (the 3x3x3 cells around cell c) that can reach the points of the
// half-cell sub-box of c holding pc (threadSubNeighbourhood), or box itself for a
// point that is alone in its sub-box so far. Exact: the cull's float d2 is within a few
// ulps (relative 1e-6, or 1e-7 cell^2 absolute) of the exact squared distance to the point,
// which is at least that to the sub-box (pc - c is exact, the sub-box's sides are halves);
// reach2 adds 1e-4 relative. So the accepted impulses, their order and their sums are the
// same bits as with the whole box.
//
// The sub-box is looked up first: a valid one needs no box (box() builds or finds it).
template <class Box>
const detail::Neighbourhood& subBox(uint64_t id, const int32_t c[3], Box&& box, const lanes::SolidFrame& F) {
  int sub = 0;
  float lo[3], hi[3];  // the sub-box, cell units relative to the box's low corner c - 1
  for (int a = 0; a < 3; ++a) {
    const bool upper = F.pc[a] - float(c[a]) >= 0.5f;
    sub |= int(upper) << a;
    lo[a] = 1.0f + (upper ? 0.5f : 0.0f);
    hi[a] = lo[a] + 0.5f;
  }
  detail::SubKey key;
  key.at[3] = sub;
  const int32_t boxLo[3] = {c[0] - 1, c[1] - 1, c[2] - 1}, boxHi[3] = {c[0] + 1, c[1] + 1, c[2] + 1};
  detail::Neighbourhood* s = detail::threadSubNeighbourhood(id, boxLo, boxHi, key);
  if (!s) return box();
  if (!s->valid) {
    detail::solidSubCull(box(), lo, hi, F.r2 / (F.cell * F.cell) * (1.0f + 1e-4f), *s);
    s->sub = key;
    s->valid = true;
  }
  return *s;
}

}  // namespace

lanes::SolidFrame GaborNoise3D::layerFrame(const Layer& L, Vec3 p) const {
  lanes::SolidFrame F{};
  F.pc[0] = p.x * L.invCell, F.pc[1] = p.y * L.invCell, F.pc[2] = p.z * L.invCell;
  F.cell = L.cell, F.r2 = L.radius * L.radius, F.invR2 = 1.0f / F.r2;
  F.piA2 = float(M_PI) * L.a * L.a;
  F.window = L.window ? 1.0f : 0.0f;
  return F;
}

const detail::Neighbourhood& GaborNoise3D::layerNeighbourhood(const Layer& L, int32_t ci, int32_t cj, int32_t ck) const {
  const int32_t lo[3] = {ci - 1, cj - 1, ck - 1}, hi[3] = {ci + 1, cj + 1, ck + 1};
  return detail::neighbourhood(L.id, lo, hi, detail::kCellFields, [&](int32_t i, int32_t j, int32_t k, auto&& reserve) {
    detail::generateCell(L, i, j, k, reserve);
  });
}

double GaborNoise3D::filteredIntensity(const SurfacePoint& s, const Footprint& f, float sigma) const {
  if (!isFinite(s.p) || !isFinite(s.n) || !(length(s.n) > 0.0f)) return 0.0;
  Vec3 n, t, b;
  detail::tangentFrame(s, n, t, b);
  std::vector<PlaneKernels> groups;
  for (const Layer& L : layers_) {
    lanes::SolidFrame F = layerFrame(L, s.p);
    detail::setPlane(F, n, t, b);
    const int32_t ci = detail::floorToInt(F.pc[0]), cj = detail::floorToInt(F.pc[1]), ck = detail::floorToInt(F.pc[2]);
    detail::LaneScratch& ls = detail::threadLaneScratch();
    // The value path's cull; its accepted impulses stay in ls.dense.
    const std::size_t m = detail::solidTerms(F, lanes::kSolidValue, layerNeighbourhood(L, ci, cj, ck), ls);
    PlaneKernels g;
    g.a = L.a;
    using LS = detail::LaneScratch;
    for (std::size_t i = 0; i < m; ++i) {
      const float dx = ls.dense[LS::kA][i], dy = ls.dense[LS::kB][i], dz = ls.dense[LS::kC][i], d2 = ls.dense[LS::kD][i];
      const float Dx = ls.dense[LS::kO1][i], Dy = ls.dense[LS::kO2][i], Dz = ls.dense[LS::kO3][i];
      const double F0 = ls.dense[LS::kF0][i];
      // The kernel's slice (as lanes::solidTerm's slice mode): in-plane offset p - q =
      // (ex, ey), amplitude w K e^{-pi a^2 h^2}, in-plane frequency F0 (d.t, d.b), phase
      // 2 pi F0 (d.n) h at its centre; the fast mode's window taken at the point.
      const double h = dx * n.x + dy * n.y + dz * n.z;
      const double ex = dx * t.x + dy * t.y + dz * t.z, ey = dx * b.x + dy * b.y + dz * b.z;
      const double mt = Dx * t.x + Dy * t.y + Dz * t.z, mb = Dx * b.x + Dy * b.y + Dz * b.z;
      const double mn = Dx * n.x + Dy * n.y + Dz * n.z;
      const double tt = 1.0 - d2 * F.invR2;
      const double win = L.window ? tt * tt : 1.0;
      g.add(-ex, -ey, double(L.weight) * ls.dense[LS::kWK][i] * std::exp(-M_PI * L.a * L.a * h * h) * win, F0 * mt,
            F0 * mb, 2.0 * M_PI * F0 * mn * h);
    }
    groups.push_back(std::move(g));
  }
  const Jacobian2 J = detail::footprintJacobian(t, b, f);  // in the frame above
  double missing = 0.0;  // the kernels beyond r that the footprint reaches, in expectation
  for (const Layer& L : layers_) missing += L.intensity.missing(J, sigma);
  return std::sqrt(std::max(0.0, footprintMeanIntensity2(groups, J, sigma) + missing));
}

template <int kMode>
float GaborNoise3D::evaluateImpl(Vec3 p, Vec3* grad, const Vec3* frame, const Jacobian2* J, float sigma,
                                 Evaluator evaluator, float* imag, double* variance) const {
  constexpr bool kSlice = kMode == lanes::kSolidSlice || kMode == lanes::kSolidSlicePhasor;
  constexpr bool kPhasor = kMode == lanes::kSolidPhasor || kMode == lanes::kSolidSlicePhasor;
  if (imag) *imag = 0.0f;
  if (!isFinite(p)) {
    if (grad) *grad = Vec3{};
    return 0.0f;
  }
  float total = 0.0f, totalIm = 0.0f;
  Vec3 g{};
  const Layer* previous = nullptr;  // the last layer whose filter was built, and its filter
  detail::FilterSlot filter;
  for (const Layer& L : layers_) {
    lanes::SolidFrame F = layerFrame(L, p);
    if constexpr (kSlice) {
      // Slice filtering: the footprint-dependent part of Eq. 22-23 once per point for each
      // bandwidth (as surface noise does).
      if (!previous || previous->a != L.a) filter.build(L.a, *J, sigma);
      previous = &L;
      // A slice's projected frequencies reach 0, so only the amplitude bound can drop it;
      // decided once for the value and the variance.
      const bool drop = filter->negligible(0.0);
      if (variance) *variance += sliceLayerVariance(L, *filter, drop, frame[0], frame[1], frame[2]);
      if (drop) continue;
      F.filter = lanes::FloatFilter::from(*filter);
      detail::setPlane(F, frame[0], frame[1], frame[2]);
    }
    const int32_t ci = detail::floorToInt(F.pc[0]), cj = detail::floorToInt(F.pc[1]), ck = detail::floorToInt(F.pc[2]);
    Sum8 sv, sx, sy, sz;
    if (evaluator == Evaluator::Cached) {
      detail::LaneScratch& ls = detail::threadLaneScratch();
      const int32_t c[3] = {ci, cj, ck};
      const auto box = [&]() -> const detail::Neighbourhood& { return layerNeighbourhood(L, ci, cj, ck); };
      const std::size_t m = detail::solidTerms(F, kMode, subBox(L.id, c, box, F), ls);
      sv.addAll(ls.val.data(), m);
      if constexpr (kPhasor) sx.addAll(ls.g0.data(), m);
      if constexpr (kMode == lanes::kSolidGrad) {
        sx.addAll(ls.g0.data(), m);
        sy.addAll(ls.g1.data(), m);
        sz.addAll(ls.g2.data(), m);
      }
    } else {
      // Reference: the 27 cells' impulses generated afresh; culled ones skip their draws.
      const uint32_t skipMul = Prng::multiplierPower(L.gen.draws - 3u);
      unsigned index = 0;
      for (int32_t k = ck - 1; k <= ck + 1; ++k)
        for (int32_t j = cj - 1; j <= cj + 1; ++j)
          for (int32_t i = ci - 1; i <= ci + 1; ++i) {
            unsigned count;
            Prng rng = detail::cellGenerator3(L, i, j, k, count);
            for (unsigned m = 0; m < count; ++m) {
              const float ux = rng.uniform(), uy = rng.uniform(), uz = rng.uniform();
              float dx, dy, dz, d2;
              if (!lanes::solidOffsets(F, float(i), float(j), float(k), ux, uy, uz, dx, dy, dz, d2)) {
                rng.skip(skipMul);
                continue;
              }
              float wK, F0, Dx, Dy, Dz, val, gx = 0.0f, gy = 0.0f, gz = 0.0f;
              detail::drawImpulseKernel(L.gen, rng, wK, F0, Dx, Dy, Dz);
              lanes::solidTerm<kMode>(F, dx, dy, dz, d2, wK, F0, Dx, Dy, Dz, val, gx, gy, gz);
              sv.add(index, val);
              sx.add(index, gx);
              sy.add(index, gy);
              sz.add(index, gz);
              ++index;
            }
          }
    }
    total += L.weight * sv.total();
    if constexpr (kMode == lanes::kSolidGrad) g = g + L.weight * Vec3{sx.total(), sy.total(), sz.total()};
    if constexpr (kPhasor) totalIm += L.weight * sx.total();
  }
  if (grad) *grad = g;
  if (imag) *imag = totalIm;
  return total;
}

float GaborNoise3D::evaluate(Vec3 p, Evaluator e) const {
  return evaluateImpl<lanes::kSolidValue>(p, nullptr, nullptr, nullptr, 0.0f, e);
}

float GaborNoise3D::evaluateGrad(Vec3 p, Vec3& gradient, Evaluator e) const {
  return evaluateImpl<lanes::kSolidGrad>(p, &gradient, nullptr, nullptr, 0.0f, e);
}

float GaborNoise3D::evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma, Evaluator e) const {
  if (!isFinite(s.n) || !(length(s.n) > 0.0f)) return evaluate(s.p, e);
  Vec3 frame[3];  // n, t, b: the slice's plane and the frame the footprint is taken in
  detail::tangentFrame(s, frame[0], frame[1], frame[2]);
  const Jacobian2 J = detail::footprintJacobian(frame[1], frame[2], f);
  if (detail::noFiltering(J, sigma)) return evaluate(s.p, e);
  return evaluateImpl<lanes::kSolidSlice>(s.p, nullptr, frame, &J, sigma, e);
}

float GaborNoise3D::evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma, double& filteredVar,
                                     Evaluator e) const {
  filteredVar = 0.0;
  Vec3 frame[3];
  bool slice = isFinite(s.p) && isFinite(s.n) && length(s.n) > 0.0f;
  Jacobian2 J;
  if (slice) {
    detail::tangentFrame(s, frame[0], frame[1], frame[2]);
    J = detail::footprintJacobian(frame[1], frame[2], f);
    slice = !detail::noFiltering(J, sigma);
  }
  if (!slice) {  // the cases evaluateFiltered does not slice, or evaluateImpl returns early
    filteredVar = sliceVariance(s, f, sigma);
    return evaluateFiltered(s, f, sigma, e);
  }
  return evaluateImpl<lanes::kSolidSlice>(s.p, nullptr, frame, &J, sigma, e, nullptr, &filteredVar);
}

Phasor GaborNoise3D::evaluatePhasor(Vec3 p, Evaluator e) const {
  Phasor z;
  z.re = evaluateImpl<lanes::kSolidPhasor>(p, nullptr, nullptr, nullptr, 0.0f, e, &z.im);
  return z;
}

Phasor GaborNoise3D::evaluatePhasorFiltered(const SurfacePoint& s, const Footprint& f, float sigma, Evaluator e) const {
  if (!isFinite(s.n) || !(length(s.n) > 0.0f)) return evaluatePhasor(s.p, e);
  Vec3 frame[3];
  detail::tangentFrame(s, frame[0], frame[1], frame[2]);
  const Jacobian2 J = detail::footprintJacobian(frame[1], frame[2], f);
  if (detail::noFiltering(J, sigma)) return evaluatePhasor(s.p, e);
  Phasor z;
  z.re = evaluateImpl<lanes::kSolidSlicePhasor>(s.p, nullptr, frame, &J, sigma, e, &z.im);
  return z;
}

}  // namespace gabor

namespace gabor {
namespace {

// Energy of the filtered slice of one unit 3D kernel with direction d (see the header).
double sliceEnergy(const PixelFilter& filter, double a, double F0, Vec3 d, Vec3 n, Vec3 t, Vec3 b) {
  const double damp = std::exp(-2.0 * M_PI * F0 * F0 * double(dot(d, n)) * dot(d, n) / (a * a));
  return filter.filteredEnergy(1.0, F0 * dot(d, t), F0 * dot(d, b), damp) / (a * std::sqrt(2.0));
}

}  // namespace

double GaborNoise3D::sliceLayerVariance(const Layer& L, const PixelFilter& filter, bool drop, Vec3 n, Vec3 t,
                                        Vec3 b) {
  if (drop) return 0.0;
  const double lew2 = L.lambdaEW2;
  double e = 0.0;
  if (L.type == uint8_t(BandType::Isotropic)) {
    // Directions uniform on the sphere: z = d.n uniform on [-1, 1] (even integrand: [0, 1]),
    // the in-plane azimuth uniform, whose average is the ring's closed form at F0 sqrt(1 - z^2).
    // 8 Gauss-Legendre nodes on [0, 1]: against 512 nodes, off by at most 0.4 % of the
    // largest slice variance over random normals, footprints and bands (16 nodes: 0.2 %),
    // at half the cost; prefiltering the colour map needs no more.
    e = filter.nothing() ? L.isoSliceUnfiltered : isoSliceEnergy(filter, L);  // nothing(): no footprint
  } else if (L.type == uint8_t(BandType::Sector)) {
    // Directions: a Fibonacci set over the band's zone, 48 points; F0 at 4 points of its range.
    const int nd = 48, nf = L.F0range > 0.0f ? 4 : 1;
    for (int i = 0; i < nf; ++i) {
      const double F0 = L.F0min + (i + 0.5) / nf * L.F0range;
      for (int j = 0; j < nd; ++j) {
        const double z = L.cosThMin + (j + 0.5) / nd * L.cosThRange;
        const double phi = L.w0min + std::fmod(j * 0.618033988749895, 1.0) * L.w0range;
        const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
        const Vec3 d{float(rho * std::cos(phi)), float(rho * std::sin(phi)), float(z)};
        e += sliceEnergy(filter, L.a, F0, d, n, t, b) / (nd * nf);
      }
    }
  } else {
    e = sliceEnergy(filter, L.a, L.F0min, Vec3{L.dirX, L.dirY, L.dirZ}, n, t, b);
  }
  return double(L.weight) * L.weight * lew2 * L.K * L.K * e;
}

double GaborNoise3D::sliceVariance(const SurfacePoint& s, const Footprint& f, float sigma) const {
  if (!isFinite(s.n) || !(length(s.n) > 0.0f)) return 0.0;
  Vec3 n, t, b;
  detail::tangentFrame(s, n, t, b);
  const Jacobian2 J = detail::footprintJacobian(t, b, f);
  double v = 0.0;
  for (const Layer& L : layers_) {
    const PixelFilter filter(L.a, J, sigma);  // once per layer: Eq. 20-23's footprint part
    v += sliceLayerVariance(L, filter, filter.negligible(0.0), n, t, b);  // evaluateImpl drops the same layers
  }
  return v;
}

}  // namespace gabor

#include "noise/surface_noise.h"

#include <algorithm>
#include <cmath>

#include "noise/evaluation_common.h"
#include "noise/fast_math.h"
#include "noise/prng.h"
#include "noise/seeding.h"
#include "noise/spectrum.h"

namespace gabor {
namespace {

using detail::layerOffset;
using detail::Sum8;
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
  return {dot(t, f.dpdx), dot(t, f.dpdy), dot(b, f.dpdx), dot(b, f.dpdy)};
}

template <bool kGrad>
SurfaceValueGrad SurfaceGaborNoise::evaluateImpl(const SurfacePoint& s, const Jacobian2* J, float sigma) const {
  SurfaceValueGrad out;
  if (!isFinite(s.p) || !isFinite(s.n) || !(length(s.n) > 0.0f)) return out;
  Vec3 n, t, b;
  tangentFrame(s, n, t, b);
  float gt = 0.0f, gb = 0.0f;
  for (const Layer& L : layers_) {
    const float r = L.radius, r2 = r * r, invR = 1.0f / r;
    const bool iso = L.type == uint8_t(BandType::Isotropic);
    const bool randomF0 = L.F0range > 0.0f, randomW0 = !iso && L.w0range > 0.0f;
    // Draws after the position: weight, F0 if random, 2 for an isotropic direction or 1
    // for a random w0.
    const uint32_t skipMul = Prng::multiplierPower(1u + (randomF0 ? 1u : 0u) + (iso ? 2u : randomW0 ? 1u : 0u));
    // The cylinder's extent along each axis: r (|n_i| + sqrt(1 - n_i^2)), up to r sqrt 2.
    const float pc[3] = {s.p.x * L.invCell, s.p.y * L.invCell, s.p.z * L.invCell};
    const float nc[3] = {n.x, n.y, n.z};
    int lo[3], hi[3];
    for (int axis = 0; axis < 3; ++axis) {
      const float ext = (std::abs(nc[axis]) + std::sqrt(std::max(0.0f, 1.0f - nc[axis] * nc[axis]))) * r * L.invCell;
      lo[axis] = int(std::floor(pc[axis] - ext));
      hi[axis] = int(std::floor(pc[axis] + ext));
    }
    // Filtering: the footprint-dependent part of Eq. 22-23, once per layer and pixel.
    const PixelFilter filter(L.a, J ? *J : Jacobian2{}, J ? sigma : 0.0f);
    if (filter.killsAll()) continue;  // the layer averages to its mean, 0
    const float aPrime = float(filter.a());
    const float fixedCos = std::cos(L.w0min), fixedSin = std::sin(L.w0min);
    Sum8 sv, sx, sy;
    unsigned index = 0;
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const uint32_t seed = L.period ? periodicSeed3(i, j, k, L.period, L.offset) : nonperiodicSeed3(i, j, k, L.offset);
          Prng rng(scrambleSeed(seed));
          const unsigned count = L.fast ? L.fixedCount : rng.poisson(L.expNegMean);
          // Cell origin relative to p, in cell units (keeps precision far from 0).
          const float ox = float(i) - pc[0], oy = float(j) - pc[1], oz = float(k) - pc[2];
          for (unsigned m = 0; m < count; ++m) {
            const float qx = ox + rng.uniform(), qy = oy + rng.uniform(), qz = oz + rng.uniform();
            const Vec3 d = L.cell * Vec3{qx, qy, qz};  // impulse minus p, world units
            const float h = dot(d, n);
            const float u = dot(d, t), v = dot(d, b);
            const float d2 = u * u + v * v;
            if (std::abs(h) >= r || d2 >= r2) {
              rng.skip(skipMul);
              continue;
            }
            const float uw = rng.uniform();
            const float w = L.fast ? (uw < 0.5f ? -1.0f : 1.0f) : 2.0f * uw - 1.0f;
            const float F0 = randomF0 ? L.F0min + L.F0range * rng.uniform() : L.F0min;
            float cw, sw;
            if (iso) {
              // A random 3D direction per kernel, projected onto the tangent plane: the
              // kernel's orientation is then continuous as n varies (no frame seams).
              const float z = 2.0f * rng.uniform() - 1.0f, phi = kTwoPi * rng.uniform();
              const float rho = std::sqrt(std::max(0.0f, 1.0f - z * z));
              float sp, cp;
              fastmath::sinCos(phi, sp, cp);
              const Vec3 dir{rho * cp, rho * sp, z};
              const float a1 = dot(dir, t), a2 = dot(dir, b), len = std::sqrt(a1 * a1 + a2 * a2);
              cw = len > 1e-12f ? a1 / len : 1.0f;
              sw = len > 1e-12f ? a2 / len : 0.0f;
            } else if (randomW0) {
              fastmath::sinCos(L.w0min + L.w0range * rng.uniform(), sw, cw);
            } else {
              cw = fixedCos;
              sw = fixedSin;
            }
            float K = L.K, a = L.a, fx = kTwoPi * F0 * cw, fy = kTwoPi * F0 * sw;
            if (!filter.nothing()) {
              double ux, uy, kScale;
              filter.apply(F0 * cw, F0 * sw, ux, uy, kScale);
              K = float(L.K * kScale);
              a = aPrime;
              fx = kTwoPi * float(ux);
              fy = kTwoPi * float(uy);
            }
            // Kernel of Eq. 6 at p - q (tangent coordinates (-u, -v)), weighted by w and
            // by 1 - |h| / r; the C1 window in the fast mode.
            const float dx = -u, dy = -v;
            float sn, cs;
            fastmath::sinCos(fx * dx + fy * dy, sn, cs);
            const float piA2 = float(M_PI) * a * a;
            const float amp = w * (1.0f - std::abs(h) * invR) * K;
            const float e = amp * fastmath::expNonPositive(-piA2 * d2);
            float win = 1.0f, dwin = 0.0f;
            if (L.window) {
              const float tt = 1.0f - d2 / r2;
              win = tt * tt;
              dwin = -2.0f * tt / r2;
            }
            sv.add(index, e * cs * win);
            if constexpr (kGrad) {
              const float radial = -2.0f * piA2 * cs * win + 2.0f * cs * dwin;
              sx.add(index, e * (radial * dx - sn * fx * win));
              sy.add(index, e * (radial * dy - sn * fy * win));
            }
            ++index;
          }
        }
    out.value += L.weight * sv.total();
    if constexpr (kGrad) {
      gt += L.weight * sx.total();
      gb += L.weight * sy.total();
    }
  }
  if constexpr (kGrad) out.gradient = gt * t + gb * b;
  return out;
}

float SurfaceGaborNoise::evaluate(const SurfacePoint& s) const { return evaluateImpl<false>(s, nullptr, 0.0f).value; }

namespace {
// No footprint (or no filter width): nothing to filter, evaluate the kernels as they are.
bool noFiltering(const Jacobian2& J, float sigma) {
  return (J.j00 == 0.0 && J.j01 == 0.0 && J.j10 == 0.0 && J.j11 == 0.0) || !(sigma > 0.0f);
}
}  // namespace

float SurfaceGaborNoise::evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma) const {
  const Jacobian2 J = jacobian(s, f);
  return evaluateImpl<false>(s, noFiltering(J, sigma) ? nullptr : &J, sigma).value;
}

SurfaceValueGrad SurfaceGaborNoise::evaluateGrad(const SurfacePoint& s, const Footprint* f, float sigma) const {
  if (!f) return evaluateImpl<true>(s, nullptr, 0.0f);
  const Jacobian2 J = jacobian(s, *f);
  return evaluateImpl<true>(s, noFiltering(J, sigma) ? nullptr : &J, sigma);
}

namespace {
// Average filtered energy over the band's kernel parameters: w0 uniform over the full
// circle (isotropic; energy has period pi in w0) or the sector, F0 over its range.
double averageFilteredEnergy(double K, double a, double F0min, double F0range, double w0min, double w0range,
                             bool iso, const Jacobian2& J, double sigma) {
  const int nf = F0range > 0 ? 8 : 1;
  const int nw = iso ? 16 : (w0range > 0 ? 16 : 1);
  const double wlo = iso ? 0.0 : w0min, wr = iso ? M_PI : w0range;
  double e = 0;
  for (int i = 0; i < nf; ++i)
    for (int j = 0; j < nw; ++j) {
      const double F0 = F0min + (i + 0.5) / nf * F0range;
      const double w0 = wlo + (nw > 1 ? (j + 0.5) / nw * wr : 0.0);
      e += filteredKernelEnergy(filterKernel(K, a, F0, w0, J, sigma));
    }
  return e / (nf * nw);
}
}  // namespace

double SurfaceGaborNoise::filteredVariance(const SurfacePoint& s, const Footprint& f, float sigma) const {
  const Jacobian2 J = jacobian(s, f);
  double v = 0;
  for (const Layer& L : layers_)
    v += double(L.weight) * L.weight * L.lambdaEW2 *
         averageFilteredEnergy(L.K, L.a, L.F0min, L.F0range, L.w0min, L.w0range, L.type == uint8_t(BandType::Isotropic), J, sigma);
  return v;
}

double SurfaceGaborNoise::untruncatedVariance() const {
  double v = 0;
  for (const Layer& L : layers_)
    v += double(L.weight) * L.weight * L.lambdaEW2 *
         averageFilteredEnergy(L.K, L.a, L.F0min, L.F0range, L.w0min, L.w0range, L.type == uint8_t(BandType::Isotropic), Jacobian2{}, 0.0);
  return v;
}

}  // namespace gabor

#include "noise/gabor_noise3d.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "noise/evaluation_common.h"
#include "noise/fast_math.h"
#include "noise/prng.h"
#include "noise/seeding.h"
#include "noise/spectrum.h"

namespace gabor {
namespace {

using detail::layerOffset;
using detail::Sum8;

constexpr float kTwoPi = 6.28318530717958648f;

// Composite 8-point Gauss-Legendre on [0, R] (as in spectrum.cpp).
template <class F>
double integrateRadius(F&& f, double R, int pieces) {
  static constexpr double x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                                  0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static constexpr double w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                                  0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double h = R / pieces;
  double sum = 0;
  for (int p = 0; p < pieces; ++p)
    for (int k = 0; k < 8; ++k) sum += w[k] * f((p + 0.5) * h + 0.5 * h * x[k]);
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
    const double lambda = double(lp.impulses) / (4.0 / 3.0 * M_PI * g.radius * g.radius * g.radius);
    const double mean = lambda * g.cellSize * g.cellSize * g.cellSize;  // 3 N / (4 pi) when cell = r
    const std::string at = "/layers/" + std::to_string(k) + "/impulses";
    if (!fast && mean > 700.0) throw ParamError(at, "more than 700 expected impulses per cell");
    if (fast && mean > 65535.0) throw ParamError(at, "too many impulses per cell");
    L.expNegMean = std::exp(-mean);
    L.fixedCount = uint16_t(std::max(1.0, std::round(mean)));
    layers_.push_back(L);

    const int nf = L.F0range > 0.0f ? 16 : 1;
    double energy = 0.0;
    for (int i = 0; i < nf; ++i)
      energy += kernelEnergy3D(L.K, L.a, L.F0min + (i + 0.5) / nf * L.F0range, L.radius, L.window) / nf;
    variance_ += double(lp.weight) * lp.weight * solidLambdaEW2(lp, params_, k) * energy;
  }
}

double GaborNoise3D::sigma() const { return std::sqrt(variance_); }

template <int kMode>
float GaborNoise3D::evaluateImpl(Vec3 p, Vec3* grad, const SurfacePoint* s, const Jacobian2* J, float sigma) const {
  if (!isFinite(p)) {
    if (grad) *grad = Vec3{};
    return 0.0f;
  }
  Vec3 n{}, t{}, b{};
  if constexpr (kMode == 2) {
    detail::tangentFrame(*s, n, t, b);
  }
  float total = 0.0f;
  Vec3 g{};
  for (const Layer& L : layers_) {
    const bool iso = L.type == uint8_t(BandType::Isotropic);
    const bool randomF0 = L.F0range > 0.0f, randomW0 = L.w0range > 0.0f, randomTh = L.cosThRange > 0.0f;
    const unsigned after = 1u + (randomF0 ? 1u : 0u) + (iso ? 2u : (randomW0 ? 1u : 0u) + (randomTh ? 1u : 0u));
    const uint32_t skipMul = Prng::multiplierPower(after);
    const bool sector = L.type == uint8_t(BandType::Sector);
    const float r2 = L.radius * L.radius, piA2 = float(M_PI) * L.a * L.a;
    const float pc[3] = {p.x * L.invCell, p.y * L.invCell, p.z * L.invCell};
    const int ci = int(std::floor(pc[0])), cj = int(std::floor(pc[1])), ck = int(std::floor(pc[2]));
    // Slice filtering: the footprint-dependent part of Eq. 22-23 once per layer.
    std::optional<PixelFilter> filter;  // no heap allocation on the per-pixel path
    float ap2 = 0.0f;
    if constexpr (kMode == 2) {
      filter.emplace(L.a, *J, sigma);
      if (filter->killsAll()) continue;
      ap2 = float(M_PI * filter->a() * filter->a());
    }
    Sum8 sv, sx, sy, sz;
    unsigned index = 0;
    for (int k = ck - 1; k <= ck + 1; ++k)
      for (int j = cj - 1; j <= cj + 1; ++j)
        for (int i = ci - 1; i <= ci + 1; ++i) {
          const uint32_t seed = L.period ? periodicSeed3(i, j, k, L.period, L.offset) : nonperiodicSeed3(i, j, k, L.offset);
          Prng rng(scrambleSeed(seed));
          const unsigned count = L.fast ? L.fixedCount : rng.poisson(L.expNegMean);
          const float ox = pc[0] - float(i), oy = pc[1] - float(j), oz = pc[2] - float(k);
          for (unsigned m = 0; m < count; ++m) {
            // d = p - q, in world units.
            const float ux = rng.uniform(), uy = rng.uniform(), uz = rng.uniform();
            const Vec3 d = L.cell * Vec3{ox - ux, oy - uy, oz - uz};
            const float d2 = dot(d, d);
            if (d2 >= r2) {
              rng.skip(skipMul);
              continue;
            }
            const float uw = rng.uniform();
            const float w = L.fast ? (uw < 0.5f ? -1.0f : 1.0f) : 2.0f * uw - 1.0f;
            const float F0 = randomF0 ? L.F0min + L.F0range * rng.uniform() : L.F0min;
            Vec3 dir{L.dirX, L.dirY, L.dirZ};
            if (iso || sector) {
              float z, phi;
              if (iso) {
                z = 2.0f * rng.uniform() - 1.0f;
                phi = kTwoPi * rng.uniform();
              } else {
                phi = randomW0 ? L.w0min + L.w0range * rng.uniform() : L.w0min;
                z = randomTh ? L.cosThMin + L.cosThRange * rng.uniform() : L.cosThMin;
              }
              const float rho = std::sqrt(std::max(0.0f, 1.0f - z * z));
              float sp, cp;
              fastmath::sinCos(phi, sp, cp);
              dir = Vec3{rho * cp, rho * sp, z};
            }
            float win = 1.0f, dwin = 0.0f;
            if (L.window) {
              const float tt = 1.0f - d2 / r2;
              win = tt * tt;
              dwin = -2.0f * tt / r2;
            }
            if constexpr (kMode == 2) {
              // Slice through the tangent plane: in-plane offset (dx, dy) of p from the
              // kernel's centre, normal offset h; amplitude K e^{-pi a^2 h^2}, in-plane
              // frequency F0 (dir.t, dir.b), phase 2 pi F0 (dir.n) h.
              const float h = dot(d, n), dx = dot(d, t), dy = dot(d, b);
              const float mt = dot(dir, t), mb = dot(dir, b);
              const float phase0 = kTwoPi * F0 * dot(dir, n) * h;
              const float K2 = L.K * fastmath::expNonPositive(-piA2 * h * h);
              double ux, uy, kScale;
              filter->apply(F0 * mt, F0 * mb, ux, uy, kScale);
              const float fx = kTwoPi * float(ux), fy = kTwoPi * float(uy);
              float sn, cs;
              fastmath::sinCos(fx * dx + fy * dy + phase0, sn, cs);
              sv.add(index, w * K2 * float(kScale) * fastmath::expNonPositive(-ap2 * (dx * dx + dy * dy)) * cs * win);
            } else {
              const Vec3 f = kTwoPi * F0 * dir;
              float sn, cs;
              fastmath::sinCos(dot(f, d), sn, cs);
              const float e = w * L.K * fastmath::expNonPositive(-piA2 * d2);
              sv.add(index, e * cs * win);
              if constexpr (kMode == 1) {
                const float radial = -2.0f * piA2 * cs * win + 2.0f * cs * dwin;
                sx.add(index, e * (radial * d.x - sn * f.x * win));
                sy.add(index, e * (radial * d.y - sn * f.y * win));
                sz.add(index, e * (radial * d.z - sn * f.z * win));
              }
            }
            ++index;
          }
        }
    total += L.weight * sv.total();
    if constexpr (kMode == 1) g = g + L.weight * Vec3{sx.total(), sy.total(), sz.total()};
  }
  if (grad) *grad = g;
  return total;
}

float GaborNoise3D::evaluate(Vec3 p) const { return evaluateImpl<0>(p, nullptr, nullptr, nullptr, 0.0f); }

float GaborNoise3D::evaluateGrad(Vec3 p, Vec3& gradient) const {
  return evaluateImpl<1>(p, &gradient, nullptr, nullptr, 0.0f);
}

float GaborNoise3D::evaluateFiltered(const SurfacePoint& s, const Footprint& f, float sigma) const {
  if (!isFinite(s.n) || !(length(s.n) > 0.0f)) return evaluate(s.p);
  const Jacobian2 J = SurfaceGaborNoise::jacobian(s, f);
  if ((J.j00 == 0.0 && J.j01 == 0.0 && J.j10 == 0.0 && J.j11 == 0.0) || !(sigma > 0.0f)) return evaluate(s.p);
  return evaluateImpl<2>(s.p, nullptr, &s, &J, sigma);
}

}  // namespace gabor

namespace gabor {
namespace {

// Energy of the filtered slice of one unit 3D kernel with direction d (see the header).
double sliceEnergy(double a, double F0, Vec3 d, Vec3 n, Vec3 t, Vec3 b, const Jacobian2& J, double sigma) {
  const double dt = dot(d, t), db = dot(d, b), dn = dot(d, n);
  const double Ft = F0 * std::sqrt(dt * dt + db * db);
  const FilteredKernel k = filterKernel(1.0, a, Ft, std::atan2(db, dt), J, sigma);
  if (k.K == 0.0) return 0.0;
  const double cross = std::exp(-2.0 * M_PI * F0 * F0 * dn * dn / (a * a)) * std::exp(-2.0 * M_PI * k.F0 * k.F0 / (k.a * k.a));
  return k.K * k.K / (4.0 * k.a * k.a) * (1.0 + cross) / (a * std::sqrt(2.0));
}

}  // namespace

double GaborNoise3D::sliceVariance(const SurfacePoint& s, const Footprint& f, float sigma) const {
  if (!isFinite(s.n) || !(length(s.n) > 0.0f)) return 0.0;
  Vec3 n, t, b;
  detail::tangentFrame(s, n, t, b);
  const Jacobian2 J = SurfaceGaborNoise::jacobian(s, f);
  double v = 0.0;
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    const Layer& L = layers_[k];
    const double lew2 = solidLambdaEW2(params_.layers[k], params_, k);
    double e = 0.0;
    if (L.type == uint8_t(BandType::Isotropic) || L.type == uint8_t(BandType::Sector)) {
      // Directions: a Fibonacci set over the band's zone (the whole sphere when
      // isotropic), 48 points; F0 at 4 points of its range.
      const bool iso = L.type == uint8_t(BandType::Isotropic);
      const int nd = 48, nf = L.F0range > 0.0f ? 4 : 1;
      for (int i = 0; i < nf; ++i) {
        const double F0 = L.F0min + (i + 0.5) / nf * L.F0range;
        for (int j = 0; j < nd; ++j) {
          const double z = iso ? 1.0 - (2.0 * j + 1.0) / nd : L.cosThMin + (j + 0.5) / nd * L.cosThRange;
          const double phi = iso ? j * 2.399963229728653 : L.w0min + std::fmod(j * 0.618033988749895, 1.0) * L.w0range;
          const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
          const Vec3 d{float(rho * std::cos(phi)), float(rho * std::sin(phi)), float(z)};
          e += sliceEnergy(L.a, F0, d, n, t, b, J, sigma) / (nd * nf);
        }
      }
    } else {
      e = sliceEnergy(L.a, L.F0min, Vec3{L.dirX, L.dirY, L.dirZ}, n, t, b, J, sigma);
    }
    v += double(L.weight) * L.weight * lew2 * L.K * L.K * e;
  }
  return v;
}

}  // namespace gabor

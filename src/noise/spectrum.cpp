#include "noise/spectrum.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace gabor {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 8-point Gauss-Legendre rule on [-1, 1].
constexpr double kGLx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                            0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double kGLw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                            0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Composite Gauss-Legendre on [lo, hi] with `pieces` subintervals: exact to double
// precision for the smooth, mildly oscillating integrands here when pieces follow the
// number of oscillations.
template <class F>
double integrate(F&& f, double lo, double hi, int pieces) {
  const double h = (hi - lo) / pieces;
  double sum = 0.0;
  for (int p = 0; p < pieces; ++p) {
    const double mid = lo + (p + 0.5) * h;
    for (int k = 0; k < 8; ++k) sum += kGLw[k] * f(mid + 0.5 * h * kGLx[k]);
  }
  return sum * 0.5 * h;
}

// Pieces for an integrand over [0, R] oscillating at up to `cycles` per unit.
int piecesFor(double R, double cycles) {
  return int(std::clamp(std::ceil(4.0 * cycles * R) + 32.0, 32.0, 20000.0));
}

// C1 window of the fast mode: (1 - rho^2 / R^2)^2, zero with zero slope at R.
double window(double rho, double R) {
  const double t = 1.0 - (rho * rho) / (R * R);
  return t * t;
}

// I0(x) e^{-x}: std::cyl_bessel_i overflows past x ~ 700; the asymptotic series
// (Abramowitz & Stegun 9.7.1) is accurate to ~1e-10 beyond 50.
double besselI0Scaled(double x) {
  if (x < 50.0) return std::cyl_bessel_i(0.0, x) * std::exp(-x);
  const double t = 1.0 / (8.0 * x);
  return (1.0 + t * (1.0 + t * (9.0 / 2.0 + t * (225.0 / 6.0)))) / std::sqrt(2.0 * kPi * x);
}

}  // namespace

double besselJ0(double x) {
  x = std::fabs(x);
  if (x < 20.0) return std::cyl_bessel_j(0.0, x);
  // J0(x) = sqrt(2 / (pi x)) (P cos chi - Q sin chi), chi = x - pi/4, with
  // P = sum_k (-1)^k a_2k / x^2k and Q = sum_k (-1)^k a_2k+1 / x^2k+1, where
  // a_k / a_k-1 = -(2k - 1)^2 / (8k) for order 0. The terms fall until k ~ 2x, so at
  // x >= 20 they reach 1e-17 well before the series turns.
  double P = 1.0, Q = 0.0, t = 1.0;
  for (int k = 1; k < 60; ++k) {
    t *= -double((2 * k - 1) * (2 * k - 1)) / (8.0 * k * x);  // a_k / x^k
    const double signed_t = ((k / 2) % 2 ? -t : t);          // (-1)^floor(k/2)
    if (k % 2) Q += signed_t;
    else P += signed_t;
    if (std::fabs(t) < 1e-17) break;
  }
  const double chi = x - 0.25 * kPi;
  return std::sqrt(2.0 / (kPi * x)) * (P * std::cos(chi) - Q * std::sin(chi));
}

double truncationRadius(double a, double cutoff) { return std::sqrt(-std::log(cutoff) / kPi) / a; }

LayerGrid layerGrid(const LayerParams& lp, const NoiseParams& noise, std::size_t index) {
  LayerGrid g{};
  g.radius = truncationRadius(lp.a, noise.cutoff);
  g.cellSize = g.radius;
  g.period = noise.period;
  if (noise.tileSize > 0.0f) {
    const double cells = std::floor(double(noise.tileSize) / g.radius);
    if (cells < 1.0)
      throw ParamError("/tile_size", "smaller than the kernel radius " + std::to_string(g.radius) + " of layer " +
                                         std::to_string(index));
    if (cells > 65536.0)
      throw ParamError("/tile_size", "more than 65536 cells per tile side for layer " + std::to_string(index) +
                                         " (kernel radius " + std::to_string(g.radius) + ")");
    g.period = uint32_t(cells);
    g.cellSize = double(noise.tileSize) / cells;
  }
  g.meanPerCell = double(lp.impulses) / (kPi * g.radius * g.radius) * g.cellSize * g.cellSize;
  const std::string at = "/layers/" + std::to_string(index) + "/impulses";
  if (noise.mode == EvalMode::Classic) {
    if (g.meanPerCell > 700.0) throw ParamError(at, "more than 700 expected impulses per cell");
  } else if (noise.stratified) {
    const double m = std::max(1.0, std::round(std::sqrt(g.meanPerCell)));
    if (m > 255.0) throw ParamError(at, "too many impulses per cell to stratify");
    g.strata = unsigned(m);
    g.fixedCount = g.strata * g.strata;
  } else {
    const double n = std::max(1.0, std::round(g.meanPerCell));
    if (n > 65535.0) throw ParamError(at, "too many impulses per cell");
    g.fixedCount = unsigned(n);
  }
  return g;
}

Density layerDensity(const LayerParams& lp, const NoiseParams& noise, std::size_t index) {
  const LayerGrid g = layerGrid(lp, noise, index);
  if (noise.mode == EvalMode::Classic) return {g.meanPerCell / (g.cellSize * g.cellSize), 1.0 / 3.0};
  return {double(g.fixedCount) / (g.cellSize * g.cellSize), 1.0};
}

double kernelEnergyUntruncated(double K, double a, double F0) {
  return K * K / (4.0 * a * a) * (1.0 + std::exp(-2.0 * kPi * F0 * F0 / (a * a)));
}

double kernelEnergy(double K, double a, double F0, double R, bool win) {
  // Eq. 9's energy of the truncated (and optionally windowed) kernel, split as
  // pi K^2 (int_0^R g rho drho + int_0^R g J0(b rho) rho drho), g = e^{-p rho^2} w^2.
  const double p = 2.0 * kPi * a * a, b = 4.0 * kPi * F0;
  auto g = [&](double rho) {
    const double w = win ? window(rho, R) : 1.0;
    return std::exp(-p * rho * rho) * w * w;
  };
  const double envelope = integrate([&](double rho) { return g(rho) * rho; }, 0.0, R, 64);
  double oscillating;
  if (2.0 * F0 * R <= 64.0) {
    oscillating = integrate([&](double rho) { return g(rho) * besselJ0(b * rho) * rho; }, 0.0, R, piecesFor(R, 2.0 * F0));
  } else {
    // Over 32 periods of J0 in [0, R], quadrature would take up to 10^5 Bessel values
    // per call (and a sector band averages hundreds of calls). Write the integral as
    // int_0^inf minus the tail. The first is the Gaussian's Hankel transform
    // e^{-b^2/4p}/2p (b^2/4p = 2 pi F0^2/a^2 > 27 here even for a cutoff of 1e-300,
    // > 6000 at the default 0.05). Integrating the tail by parts with
    // rho J0(b rho) = d/drho[rho J1(b rho)/b] leaves its end point, g(R) R J1(bR)/b,
    // with a remainder O(|g'(R)| R / b^2): a fraction 2 p R^2 / (bR) < 2 % of a term
    // that is itself < 1e-5 of the energy. With the window g(R) = 0 and its transform
    // falls as fast as the Gaussian's, so both terms vanish.
    oscillating = win ? 0.0 : std::exp(-b * b / (4.0 * p)) / (2.0 * p) + g(R) * R * std::cyl_bessel_j(1.0, b * R) / b;
  }
  return kPi * K * K * (envelope + oscillating);
}

double layerVariance(const LayerParams& lp, const NoiseParams& noise, std::size_t index) {
  const Density d = layerDensity(lp, noise, index);
  const double R = truncationRadius(lp.a, noise.cutoff);
  const bool win = noise.mode == EvalMode::Fast && noise.window;
  double energy;
  if (lp.band.type == BandType::Sector && lp.band.F0max > lp.band.F0min) {
    // F0 uniform on [F0min, F0max): average the energy over it (w0 does not change it).
    const double lo = lp.band.F0min, hi = lp.band.F0max;
    const int pieces = int(std::clamp(std::ceil(4.0 * (hi - lo) / lp.a), 2.0, 64.0));
    energy = integrate([&](double F0) { return kernelEnergy(lp.K, lp.a, F0, R, win); }, lo, hi, pieces) / (hi - lo);
  } else {
    energy = kernelEnergy(lp.K, lp.a, lp.band.F0min, R, win);
  }
  return d.lambda * d.meanSquareWeight * energy;  // Eq. 9
}

double noiseVariance(const NoiseParams& noise) {
  double v = 0.0;
  for (std::size_t k = 0; k < noise.layers.size(); ++k) {
    const double w = noise.layers[k].weight;
    v += w * w * layerVariance(noise.layers[k], noise, k);
  }
  return v;
}

double isotropicSpectrumEq13(double lambdaEW2, double K, double a, double F0, double fr) {
  // Eq. 13 with I0 scaled: e^{-2pi(fr^2+F0^2)/a^2} I0(x) = e^{-2pi(fr-F0)^2/a^2} I0(x) e^{-x},
  // x = 4 pi F0 fr / a^2, so nothing overflows.
  const double a2 = a * a;
  const double x = 4.0 * kPi * F0 * fr / a2;
  return lambdaEW2 * K * K / (2.0 * a2 * a2) *
         (std::exp(-2.0 * kPi * (fr * fr + F0 * F0) / a2) +
          std::exp(-2.0 * kPi * (fr - F0) * (fr - F0) / a2) * besselI0Scaled(x));
}

double isotropicSpectrumEq14(double lambdaEW2, double K, double a, double F0, double fr) {
  return lambdaEW2 * K * K / (4.0 * std::sqrt(2.0) * kPi * F0 * a * a * a) *
         std::exp(-2.0 * kPi / (a * a) * (fr - F0) * (fr - F0));
}

AnalyticSpectrum::AnalyticSpectrum(const NoiseParams& noise, bool exact) : exact_(exact) {
  validate(noise);
  for (std::size_t k = 0; k < noise.layers.size(); ++k) {
    const LayerParams& lp = noise.layers[k];
    const Density d = layerDensity(lp, noise, k);
    Layer L;
    L.scale = double(lp.weight) * lp.weight * d.lambda * d.meanSquareWeight;
    L.K = lp.K;
    L.a = lp.a;
    L.type = lp.band.type;
    L.F0min = lp.band.F0min;
    L.F0max = lp.band.type == BandType::Sector ? lp.band.F0max : lp.band.F0min;
    L.w0min = lp.band.type == BandType::Isotropic ? 0.0 : lp.band.w0min;
    L.w0max = lp.band.type == BandType::Isotropic ? 2.0 * kPi : lp.band.w0max;
    if (exact) {
      // Tabulate E(q) to 12 a: the Gaussian part is gone by 5 a, but the hard cut's
      // ringing (a sinc-like tail of relative size ~cutoff) shows on log plots further out.
      const double R = truncationRadius(lp.a, noise.cutoff);
      const bool win = noise.mode == EvalMode::Fast && noise.window;
      const double qmax = 12.0 * lp.a;
      const int n = 2048;
      L.dq = qmax / (n - 1);
      L.envelope.resize(n);
      for (int i = 0; i < n; ++i) {
        const double q = i * L.dq;
        auto f = [&](double rho) {
          return std::exp(-kPi * lp.a * lp.a * rho * rho) * (win ? window(rho, R) : 1.0) *
                 besselJ0(2.0 * kPi * q * rho) * rho;
        };
        L.envelope[i] = 2.0 * kPi * lp.K * integrate(f, 0.0, R, piecesFor(R, q));
      }
    }
    layers_.push_back(std::move(L));
  }
}

double AnalyticSpectrum::envelopeSpectrum(const Layer& L, double q) const {
  if (!exact_) return L.K / (L.a * L.a) * std::exp(-kPi * q * q / (L.a * L.a));
  const double t = q / L.dq;
  const std::size_t i = std::size_t(t);
  if (i + 1 >= L.envelope.size()) return 0.0;
  const double f = t - double(i);
  return L.envelope[i] * (1.0 - f) + L.envelope[i + 1] * f;
}

// |G(f)|^2 of one kernel (Eq. 7): G = (E(|f - mu|) + E(|f + mu|)) / 2.
double AnalyticSpectrum::kernelPower(const Layer& L, double fx, double fy, double F0, double w0) const {
  const double mx = F0 * std::cos(w0), my = F0 * std::sin(w0);
  const double g = 0.5 * (envelopeSpectrum(L, std::hypot(fx - mx, fy - my)) + envelopeSpectrum(L, std::hypot(fx + mx, fy + my)));
  return g * g;
}

double AnalyticSpectrum::layerSpectrum(const Layer& L, double fx, double fy) const {
  if (L.type == BandType::Anisotropic) return L.scale * kernelPower(L, fx, fy, L.F0min, L.w0min);  // Eq. 10
  if (L.type == BandType::Isotropic && !exact_)
    return isotropicSpectrumEq13(L.scale, L.K, L.a, L.F0min, std::hypot(fx, fy));  // Eq. 13
  // Eq. 12 generalised to the sector: average |G|^2 over F0 and w0 (midpoint rule; the
  // lobes are a / F0 radians wide, so sample each width ~16 times).
  const double wRange = L.w0max - L.w0min, fRange = L.F0max - L.F0min;
  const int nw = wRange > 0.0 ? int(std::clamp(std::ceil(16.0 * wRange * std::max(L.F0max, L.a) / L.a), 16.0, 4096.0)) : 1;
  const int nf = fRange > 0.0 ? int(std::clamp(std::ceil(16.0 * fRange / L.a), 4.0, 256.0)) : 1;
  double sum = 0.0;
  for (int i = 0; i < nf; ++i) {
    const double F0 = L.F0min + (i + 0.5) / nf * fRange;
    for (int j = 0; j < nw; ++j) sum += kernelPower(L, fx, fy, F0, L.w0min + (j + 0.5) / nw * wRange);
  }
  return L.scale * sum / (double(nf) * nw);
}

double AnalyticSpectrum::operator()(double fx, double fy) const {
  double s = 0.0;
  for (const Layer& L : layers_) s += layerSpectrum(L, fx, fy);
  return s;
}

void AnalyticSpectrum::grid(double f0, double df, int N, float* out) const {
  if (N <= 0) return;
  std::vector<double> sum(std::size_t(N) * N, 0.0);
  std::vector<int> stamp(std::size_t(N) * N, -1);
  const auto at = [&](int i) { return f0 + (i + 0.5) * df; };
  for (const Layer& L : layers_) {
    if (L.type != BandType::Sector) {
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) sum[std::size_t(j) * N + i] += layerSpectrum(L, at(i), at(j));
      continue;
    }
    // The quadrature nodes of layerSpectrum (Eq. 12 generalised to the sector).
    const double wRange = L.w0max - L.w0min, fRange = L.F0max - L.F0min;
    const int nw = wRange > 0.0 ? int(std::clamp(std::ceil(16.0 * wRange * std::max(L.F0max, L.a) / L.a), 16.0, 4096.0)) : 1;
    const int nf = fRange > 0.0 ? int(std::clamp(std::ceil(16.0 * fRange / L.a), 4.0, 256.0)) : 1;
    const double reach = (exact_ ? 12.0 : 3.0) * L.a, norm = L.scale / (double(nf) * nw);
    int node = 0;
    std::fill(stamp.begin(), stamp.end(), -1);
    for (int a = 0; a < nf; ++a) {
      const double F0 = L.F0min + (a + 0.5) / nf * fRange;
      for (int b = 0; b < nw; ++b, ++node) {
        const double w0 = L.w0min + (b + 0.5) / nw * wRange;
        const double mx = F0 * std::cos(w0), my = F0 * std::sin(w0);
        const auto box = [&](double cx, double cy) {
          const int i0 = std::max(0, int(std::floor((cx - reach - f0) / df))), i1 = std::min(N - 1, int(std::ceil((cx + reach - f0) / df)));
          const int j0 = std::max(0, int(std::floor((cy - reach - f0) / df))), j1 = std::min(N - 1, int(std::ceil((cy + reach - f0) / df)));
          for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
              const std::size_t c = std::size_t(j) * N + i;
              if (stamp[c] == node) continue;  // boxes overlap: each cell once per node
              stamp[c] = node;
              sum[c] += norm * kernelPower(L, at(i), at(j), F0, w0);
            }
        };
        box(mx, my);
        box(-mx, -my);
        if (F0 < reach) box(0.0, 0.0);  // the cross term E(|f - mu|) E(|f + mu|)
      }
    }
  }
  for (std::size_t c = 0; c < sum.size(); ++c) out[c] = float(sum[c]);
}

double AnalyticSpectrum::radial(double fr) const {
  double s = 0.0;
  for (const Layer& L : layers_) {
    if (L.type == BandType::Isotropic) {  // radially symmetric already
      s += layerSpectrum(L, fr, 0.0);
      continue;
    }
    const int n = int(std::clamp(std::ceil(32.0 * fr / L.a), 64.0, 4096.0));
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * kPi * (i + 0.5) / n;
      sum += layerSpectrum(L, fr * std::cos(t), fr * std::sin(t));
    }
    s += sum / n;
  }
  return s;
}

}  // namespace gabor

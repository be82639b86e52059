// Phasor outputs (Tricard et al. 2019; noise/phasor.h): the complex sum's real part is the
// noise bit for bit, its statistics are those of a circular Gaussian (phase uniform,
// intensity Rayleigh), the profiles' footprint averages are exact, and the filtered
// outputs approximate footprint averages of the unfiltered ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "noise/gabor_noise2d.h"
#include "noise/gabor_noise3d.h"
#include "noise/phasor.h"
#include "noise/spectrum.h"
#include "noise/surface_noise.h"

using namespace gabor;

namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec3 kUp{0, 0, 1}, kX{1, 0, 0};

NoiseParams params(Band band, EvalMode mode = EvalMode::Classic, uint32_t seed = 11u) {
  NoiseParams p;
  p.seed = seed;
  p.mode = mode;
  p.window = mode == EvalMode::Fast;
  p.layers[0].band = band;
  return p;
}

// Independent samples of a 2D noise: points 3 cells apart share no impulses.
std::vector<std::complex<double>> independentPhasors(const GaborNoise2D& noise, int side = 80) {
  const double cell = noise.layers()[0].cellSize;
  std::vector<std::complex<double>> z;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const Phasor p = noise.evaluatePhasor(float(3 * cell * (i + 0.31)), float(3 * cell * (j + 0.77)));
      z.emplace_back(p.re, p.im);
    }
  return z;
}

struct Stats {
  double mean = 0, var = 0, se = 0;  // se: standard error of the mean
};
template <class F>
Stats stats(const std::vector<std::complex<double>>& z, F&& f) {
  Stats s;
  for (auto v : z) s.mean += f(v);
  s.mean /= z.size();
  for (auto v : z) s.var += (f(v) - s.mean) * (f(v) - s.mean);
  s.var /= z.size() - 1;
  s.se = std::sqrt(s.var / z.size());
  return s;
}

}  // namespace

TEST(Phasor, RealPartIsTheValueBitForBit) {
  for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f), Band::sector(0.05f, 0.08f, 0.2f, 1.4f)})
    for (EvalMode mode : {EvalMode::Classic, EvalMode::Fast}) {
      const NoiseParams p = params(band, mode);
      // 2D: point and batch (one coherent row), both the value's bits.
      const GaborNoise2D n2(p);
      std::vector<float> xs, ys, v(600);
      for (int i = 0; i < 600; ++i) xs.push_back(0.37f * i - 40.0f), ys.push_back(13.3f + 0.011f * i);
      std::vector<Phasor> z(600);
      n2.evaluate(xs.data(), ys.data(), v.data(), v.size());
      n2.evaluatePhasor(xs.data(), ys.data(), z.data(), z.size());
      for (int i = 0; i < 600; ++i) {
        const Phasor q = n2.evaluatePhasor(xs[i], ys[i]);
        ASSERT_EQ(z[i].re, v[i]) << i;
        ASSERT_EQ(q.re, n2.evaluate(xs[i], ys[i])) << i;
        ASSERT_EQ(q.im, z[i].im) << i;
      }
      // Surface and solid, unfiltered and filtered, cached and reference.
      const SurfaceGaborNoise ns(p);
      const GaborNoise3D n3(p);
      std::mt19937 rng(5);
      std::uniform_real_distribution<float> u(-300.0f, 300.0f);
      for (int k = 0; k < 400; ++k) {
        const Vec3 nrm = normalize(Vec3{u(rng), u(rng), u(rng)});
        const SurfacePoint s{{u(rng), u(rng), u(rng)}, nrm, normalize(cross(nrm, Vec3{0.3f, 0.5f, 0.8f}))};
        const Footprint f{{1.5f, 0.2f, 0.0f}, {0.0f, 0.7f, 2.5f}};
        for (Evaluator e : {Evaluator::Cached, Evaluator::Reference}) {
          const Phasor a = ns.evaluatePhasor(s, nullptr, 0.0f, e), b = ns.evaluatePhasor(s, &f, 0.5f, e);
          ASSERT_EQ(a.re, ns.evaluate(s, e));
          ASSERT_EQ(b.re, ns.evaluateFiltered(s, f, 0.5f, e));
          ASSERT_EQ(a.im, ns.evaluatePhasor(s, nullptr, 0.0f, Evaluator::Reference).im);
          ASSERT_EQ(b.im, ns.evaluatePhasor(s, &f, 0.5f, Evaluator::Reference).im);
          const Phasor c = n3.evaluatePhasor(s.p, e), d = n3.evaluatePhasorFiltered(s, f, 0.5f, e);
          ASSERT_EQ(c.re, n3.evaluate(s.p, e));
          ASSERT_EQ(d.re, n3.evaluateFiltered(s, f, 0.5f, e));
          ASSERT_EQ(c.im, n3.evaluatePhasor(s.p, Evaluator::Reference).im);
          ASSERT_EQ(d.im, n3.evaluatePhasorFiltered(s, f, 0.5f, Evaluator::Reference).im);
        }
      }
    }
}

// The imaginary part is the same sum with sin for cos: for F0 well above a its variance
// is the value's (the kernels' energies differ by e^{-2 pi F0^2 / a^2} = 5e-5 here) and
// E[Re Im] = 0 (the sine kernel is odd). Tolerances: 5 standard errors of n = 6400
// independent samples.
TEST(Phasor, ImaginaryPartHasTheValuesVarianceAndIsUncorrelated) {
  for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f)}) {
    const GaborNoise2D noise(params(band));
    const auto z = independentPhasors(noise);
    const double s2 = noise.variance();
    const Stats im2 = stats(z, [](std::complex<double> v) { return v.imag() * v.imag(); });
    EXPECT_NEAR(im2.mean, s2, 5 * im2.se);
    const Stats cross = stats(z, [](std::complex<double> v) { return v.real() * v.imag(); });
    EXPECT_NEAR(cross.mean, 0.0, 5 * cross.se);
  }
}

// For an anisotropic band every complex kernel's spectrum sits at +F, so the complex
// autocorrelation E[conj z(x) z(x + d)] turns with the carrier: its argument is
// 2 pi F.d exactly. A quarter period along F gives pi / 2. Tolerance: 5 standard
// errors of the argument of the mean product.
TEST(Phasor, CorrelationTurnsWithTheCarrier) {
  const float F0 = 0.0625f, w0 = 0.5f;
  const GaborNoise2D noise(params(Band::anisotropic(F0, w0)));
  const double cell = noise.layers()[0].cellSize, q = 0.25 / F0;
  std::vector<std::complex<double>> w;
  for (int j = 0; j < 80; ++j)
    for (int i = 0; i < 80; ++i) {
      const float x = float(3 * cell * (i + 0.31)), y = float(3 * cell * (j + 0.77));
      const Phasor a = noise.evaluatePhasor(x, y);
      const Phasor b = noise.evaluatePhasor(x + float(q * std::cos(w0)), y + float(q * std::sin(w0)));
      w.push_back(std::conj(std::complex<double>(a.re, a.im)) * std::complex<double>(b.re, b.im));
    }
  std::complex<double> mean = 0;
  for (auto v : w) mean += v;
  mean /= double(w.size());
  const std::complex<double> turn = std::polar(1.0, -std::arg(mean));
  const Stats across = stats(w, [&](std::complex<double> v) { return (v * turn).imag(); });
  EXPECT_NEAR(std::arg(mean), kPi / 2, 5 * across.se / std::abs(mean));
}

// Circular Gaussian: the phase is uniform on (-pi, pi]. Kolmogorov-Smirnov statistic
// against the uniform CDF, critical value 1.95 / sqrt(n) (alpha = 0.001).
TEST(Phasor, PhaseIsUniform) {
  for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f)})
    for (EvalMode mode : {EvalMode::Classic, EvalMode::Fast}) {
      const GaborNoise2D noise(params(band, mode));
      const auto z = independentPhasors(noise);
      std::vector<double> phi;
      for (auto v : z) phi.push_back(phaseOf({float(v.real()), float(v.imag())}));
      std::sort(phi.begin(), phi.end());
      double d = 0;
      for (std::size_t i = 0; i < phi.size(); ++i) {
        const double cdf = (phi[i] + kPi) / (2 * kPi);
        d = std::max({d, std::abs(cdf - double(i) / phi.size()), std::abs(cdf - double(i + 1) / phi.size())});
      }
      EXPECT_LT(d, 1.95 / std::sqrt(double(phi.size()))) << toString(band.type) << " " << toString(mode);
    }
}

// E|z|^2 = E[Re^2] + E[Im^2] = 2 sigma^2 whatever the distribution; the mean intensity
// is Rayleigh's sigma sqrt(pi / 2) in the Gaussian limit (64 impulses per kernel).
// Tolerances: 5 standard errors.
TEST(Phasor, IntensityIsRayleigh) {
  for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f)}) {
    const GaborNoise2D noise(params(band));
    const auto z = independentPhasors(noise);
    const double s2 = noise.variance();
    const Stats i2 = stats(z, [](std::complex<double> v) { return std::norm(v); });
    EXPECT_NEAR(i2.mean, 2 * s2, 5 * i2.se);
    const Stats i1 = stats(z, [](std::complex<double> v) { return std::abs(v); });
    const OutputMoments m = outputMoments(NoiseOutput::Intensity, PhasorProfile::Sine, s2);
    EXPECT_NEAR(i1.mean, m.mean, 5 * i1.se);
    EXPECT_NEAR(i1.var, m.variance, 0.1 * m.variance);  // 5 SE of a variance: ~sqrt(2/n) * 5 < 10 %
  }
}

// Profiles of a uniform phase: mean 0, variances 1/2 (sine), 1 (square), 1/3 (saw).
TEST(Phasor, ProfileMomentsOfAUniformPhase) {
  const GaborNoise2D noise(params(Band::isotropic(0.0625f)));
  const auto z = independentPhasors(noise);
  for (PhasorProfile p : {PhasorProfile::Sine, PhasorProfile::Square, PhasorProfile::Saw}) {
    const Stats s = stats(z, [&](std::complex<double> v) {
      return double(outputOf({float(v.real()), float(v.imag())}, NoiseOutput::Phasor, p));
    });
    const OutputMoments m = outputMoments(NoiseOutput::Phasor, p, noise.variance());
    EXPECT_NEAR(s.mean, m.mean, 5 * s.se) << toString(p);
    // Variance of a bounded variable: its SE is at most sqrt(E[x^4] / n) <= 1 / sqrt(n).
    EXPECT_NEAR(s.var, m.variance, 5.0 / std::sqrt(double(z.size()))) << toString(p);
  }
}

// blurredProfile is E[profile(phi + s Z)]: checked against 200000 samples per case within
// 5 standard errors, and its two branches (erf sums up to s = 1, Fourier series above)
// agree across the switch.
TEST(BlurredProfile, IsTheGaussianAverageOfTheProfile) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> Z;
  for (PhasorProfile p : {PhasorProfile::Sine, PhasorProfile::Square, PhasorProfile::Saw})
    for (double s : {0.05, 0.4, 0.99, 1.01, 2.0, 5.0})
      for (double phi : {-3.0, -1.2, 0.0, 0.3, 1.7, 3.1}) {
        const int n = 200000;
        double sum = 0, sum2 = 0;
        for (int i = 0; i < n; ++i) {
          double x = std::remainder(phi + s * Z(rng), 2 * kPi);  // into [-pi, pi]
          const double v = profileOf(float(x), p);
          sum += v, sum2 += v * v;
        }
        const double mean = sum / n, se = std::sqrt(std::max(1e-12, sum2 / n - mean * mean) / n);
        EXPECT_NEAR(blurredProfile(phi, s, p), mean, 5 * se + 1e-6) << toString(p) << " s " << s << " phi " << phi;
      }
  for (PhasorProfile p : {PhasorProfile::Square, PhasorProfile::Saw})
    for (double phi : {-2.5, -0.4, 0.9, 2.2})
      EXPECT_NEAR(blurredProfile(phi, 1.0, p), blurredProfile(phi, 1.0 + 1e-9, p), 1e-7) << toString(p);
  EXPECT_EQ(blurredProfile(1.0, 0.0, PhasorProfile::Saw), double(profileOf(1.0f, PhasorProfile::Saw)));
}

// The filtered intensity is sqrt of the footprint average of |z|^2: with no footprint
// it is |z| (double sums of float kernels: 1e-4 relative), and against 4096 Gaussian
// footprint samples of |z|^2 it agrees within 5 standard errors plus 0.5 %. The pair
// sum keeps the kernels that reach the point, a sample those that reach it: with the
// default cutoff (5 % of K at r) that truncation alone moves |z|^2 by up to 15 % at
// weak points, so the kernels are cut at 1e-4 here, where it is below 0.5 %.
TEST(FilteredIntensity, IsTheFootprintMeanOfIntensitySquared) {
  for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f)}) {
    NoiseParams p = params(band);
    p.cutoff = 1e-4f;
    const SurfaceGaborNoise ns(p);
    const GaborNoise3D n3(p);
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> u(0.0f, 2000.0f);
    std::normal_distribution<float> Z;
    for (int k = 0; k < 12; ++k) {
      const SurfacePoint s{{u(rng), u(rng), 0.0f}, kUp, kX};
      const Phasor z = ns.evaluatePhasor(s);
      EXPECT_NEAR(ns.filteredIntensity(s, {}, 0.5f), std::hypot(z.re, z.im), 1e-4 * std::sqrt(ns.variance()));
      const Phasor z3 = n3.evaluatePhasor(s.p);
      EXPECT_NEAR(n3.filteredIntensity(s, {}, 0.5f), std::hypot(z3.re, z3.im), 1e-4 * std::sqrt(n3.variance()));
      const float h = 3.0f, sigma = 0.5f;  // footprint std sigma h = 1.5 units (wavelength 16)
      const Footprint f{{h, 0, 0}, {0, h, 0}};
      for (int which = 0; which < 2; ++which) {
        double sum = 0, sum2 = 0;
        const int n = 4096;
        for (int i = 0; i < n; ++i) {
          const SurfacePoint q{{s.p.x + sigma * h * Z(rng), s.p.y + sigma * h * Z(rng), 0.0f}, kUp, kX};
          const Phasor v = which == 0 ? ns.evaluatePhasor(q) : n3.evaluatePhasor(q.p);
          const double i2 = double(v.re) * v.re + double(v.im) * v.im;
          sum += i2, sum2 += i2 * i2;
        }
        const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
        const double exact = which == 0 ? ns.filteredIntensity(s, f, sigma) : n3.filteredIntensity(s, f, sigma);
        EXPECT_NEAR(exact * exact, mean, 5 * se + 0.005 * mean) << (which == 0 ? "surface" : "solid") << " point " << k;
      }
    }
  }
}

// Wide footprints: the footprint mean of |z|^2 has expectation E|z|^2 = 2 variance (Re
// and Im alike) at any footprint, but the pair sum keeps only the kernels within r of the
// point; IntensityProfile adds the expected rest. Mean filtered intensity^2 / E|z|^2 over
// 600 points of a plane, 2 to 80 units per pixel (r = 19.5 units), footprint 2:1: measured
// 0.92-1.05 (surface and solid, both bands); without the rest 0.81-0.84, 0.51-0.56 and
// 0.19-0.20 at 24, 40 and 80. Bound: 5 standard errors of the sample mean (from the
// sample) plus 3 % for the Gaussian stand-in for |g|^2 in the kept fraction.
TEST(FilteredIntensity, KeepsItsExpectationAtWideFootprints) {
  for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f)}) {
    const NoiseParams p = params(band);
    const SurfaceGaborNoise ns(p);
    const GaborNoise3D n3(p);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 20000.0f);
    for (float h : {2.0f, 12.0f, 24.0f, 40.0f, 80.0f}) {
      const Footprint f{{h, 0, 0}, {0, 0.5f * h, 0}};  // anisotropic, as at a grazing angle
      for (int which = 0; which < 2; ++which) {
        const double ez2 = 2.0 * (which == 0 ? ns.variance() : n3.variance());
        double sum = 0, sum2 = 0;
        const int n = 600;
        for (int k = 0; k < n; ++k) {
          const SurfacePoint s{{u(rng), u(rng), 0.0f}, kUp, kX};
          const double i = which == 0 ? ns.filteredIntensity(s, f, 0.5f) : n3.filteredIntensity(s, f, 0.5f);
          sum += i * i, sum2 += i * i * i * i;
        }
        const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
        EXPECT_NEAR(mean / ez2, 1.0, (5 * se + 0.03 * mean) / ez2)
            << (which == 0 ? "surface" : "solid") << " at " << h << " units per pixel";
      }
    }
  }
}

// The filtered outputs against footprint averages of the unfiltered ones (256 Gaussian
// samples per point, 300 random points of a plane, footprint std 3 units against a
// 16-unit wavelength, where the unfiltered outputs alias badly). The RMS error of the
// filtered output must be a fraction of the unfiltered one's: measured 0.09 (value),
// 0.28-0.48 (intensity), 0.25-0.40 (phasor profiles) at 600 x 400 samples; the bounds
// leave room for the sampling error of 300 x 256 (the reference's own error, ~0.03,
// enters both RMS values alike).
TEST(FilteredOutputs, ApproachFootprintAveragesWhereUnfilteredOnesAlias) {
  struct Case {
    NoiseOutput out;
    PhasorProfile prof;
    double bound;
  };
  const Case cases[] = {{NoiseOutput::Value, PhasorProfile::Sine, 0.2},
                        {NoiseOutput::Intensity, PhasorProfile::Sine, 0.65},
                        {NoiseOutput::Phasor, PhasorProfile::Sine, 0.55},
                        {NoiseOutput::Phasor, PhasorProfile::Square, 0.55},
                        {NoiseOutput::Phasor, PhasorProfile::Saw, 0.55}};
  for (Band band : {Band::anisotropic(0.0625f, 0.5f), Band::isotropic(0.0625f)}) {
    const SurfaceGaborNoise noise(params(band));
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> u(0.0f, 5000.0f);
    std::normal_distribution<float> Z;
    const float h = 6.0f, sigma = 0.5f;
    const Footprint f{{h, 0, 0}, {0, h, 0}};
    for (const Case& c : cases) {
      double errF = 0, errU = 0;
      const int n = 300, m = 256;
      for (int k = 0; k < n; ++k) {
        const SurfacePoint s{{u(rng), u(rng), 0.0f}, kUp, kX};
        const Phasor z = noise.evaluatePhasor(s), zf = noise.evaluatePhasor(s, &f, sigma);
        const double filtered = c.out == NoiseOutput::Intensity ? noise.filteredIntensity(s, f, sigma)
                                                                : filteredOutputOf(z, zf, c.out, c.prof);
        const double unfiltered = outputOf(z, c.out, c.prof);
        double ref = 0;
        for (int i = 0; i < m; ++i) {
          const SurfacePoint q{{s.p.x + sigma * h * Z(rng), s.p.y + sigma * h * Z(rng), 0.0f}, kUp, kX};
          ref += outputOf(noise.evaluatePhasor(q), c.out, c.prof);
        }
        ref /= m;
        errF += (filtered - ref) * (filtered - ref), errU += (unfiltered - ref) * (unfiltered - ref);
      }
      EXPECT_LT(std::sqrt(errF / n), c.bound * std::sqrt(errU / n))
          << toString(band.type) << " " << toString(c.out) << " " << toString(c.prof);
    }
  }
}

// Periodograms of rendered noise (OpenImageIO's FFT) against the analytic power spectra:
// anisotropic lobes at +-mu (Eq. 10), the isotropic ring at F0 (Eq. 13), a sector's
// energy inside its sector (Sec. 3.2). Fixed seeds; tolerances from the sample count.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "imageio/periodogram.h"
#include "noise/gabor_noise2d.h"
#include "noise/gabor_noise3d.h"
#include "noise/surface_noise.h"
#include "noise/spectrum.h"

using namespace gabor;

namespace {

constexpr int kSize = 256;         // pixels, one unit each
constexpr int kRealisations = 8;   // seeds 1..8, periodograms averaged

// A tile size equal to the image makes every realisation exactly periodic over the
// image, so the DFT sees no edge discontinuity (no leakage) and E[periodogram] equals
// S at each harmonic, up to aliasing above Nyquist (S(0.5) ~ 1e-40 here).
NoiseParams tiled(Band band, EvalMode mode = EvalMode::Classic) {
  NoiseParams p;
  p.mode = mode;
  p.tileSize = float(kSize);
  p.layers[0].band = band;
  return p;
}

struct Averaged {
  gt::io::Image psd;
  double sampleVariance = 0;
};

// `render(params, image)` fills the image with one realisation.
template <class Render>
Averaged averagedPeriodogram(NoiseParams p, Render&& render) {
  Averaged out;
  for (int s = 1; s <= kRealisations; ++s) {
    p.seed = uint32_t(s);
    gt::io::Image img(kSize, kSize, {"Y"});
    render(p, img);
    double m = 0, m2 = 0;
    for (float v : img.pixels) m += v, m2 += double(v) * v;
    m /= img.pixels.size();
    out.sampleVariance += (m2 / img.pixels.size() - m * m) / kRealisations;
    gt::io::Image psd = gt::io::periodogram(img, 1.0);
    if (out.psd.pixels.empty()) out.psd = psd;
    else
      for (std::size_t k = 0; k < psd.pixels.size(); ++k) out.psd.pixels[k] += psd.pixels[k];
  }
  for (float& v : out.psd.pixels) v /= kRealisations;
  return out;
}

void render2D(const NoiseParams& p, gt::io::Image& img) {
  const GaborNoise2D noise(p);
  std::vector<float> xs(kSize), ys(kSize);
  for (int j = 0; j < kSize; ++j) {
    for (int i = 0; i < kSize; ++i) xs[i] = i + 0.5f, ys[i] = j + 0.5f;
    noise.evaluate(xs.data(), ys.data(), &img.pixels[std::size_t(j) * kSize], kSize);
  }
}

Averaged averagedPeriodogram(const NoiseParams& p) { return averagedPeriodogram(p, render2D); }

double freq(int pixel) { return double(pixel - kSize / 2) / kSize; }

// Any analytic spectrum as a function of (fx, fy).
struct SpectrumFn {
  std::function<double(double, double)> f;
  double operator()(double fx, double fy) const { return f(fx, fy); }
};

// Radial bins of width one frequency step, measured and analytic averaged over the same
// frequency samples (so binning introduces no bias).
struct Radial {
  std::vector<double> measured, analytic, analytic2;  // analytic2: sum of S^2 per bin
  std::vector<int> count;
};
template <class Spectrum>
Radial radialProfiles(const gt::io::Image& psd, const Spectrum& S) {
  Radial r;
  const int bins = kSize / 2;
  r.measured.assign(bins, 0);
  r.analytic.assign(bins, 0);
  r.analytic2.assign(bins, 0);
  r.count.assign(bins, 0);
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      const double fx = freq(px), fy = freq(py);
      const int b = int(std::hypot(fx, fy) * kSize + 0.5);
      if (b >= bins) continue;
      r.measured[b] += psd.at(px, py, 0);
      const double s = S(fx, fy);
      r.analytic[b] += s;
      r.analytic2[b] += s * s;
      r.count[b] += 1;
    }
  for (int b = 0; b < bins; ++b)
    if (r.count[b]) r.measured[b] /= r.count[b], r.analytic[b] /= r.count[b];
  return r;
}

// Every radial bin holding real power agrees with the analytic spectrum. A periodogram
// sample P_i is exponentially distributed about its mean S_i (variance S_i^2), samples
// at different harmonics are independent, and a real image has P(f) = P(-f). So the
// mean over a bin of R realisations has variance 2 sum(S_i^2) / (R m^2), i.e. relative
// sd sqrt(2 sum S_i^2 / R) / sum S_i (a lobe crossing few samples counts few). Five sd.
void expectRadialAgreement(const Radial& r, double peakFraction = 0.1) {
  double peak = 0;
  for (double v : r.analytic) peak = std::max(peak, v);
  int checked = 0;
  for (std::size_t b = 1; b < r.analytic.size(); ++b) {
    if (r.analytic[b] < peakFraction * peak) continue;
    const double sd = std::sqrt(2.0 * r.analytic2[b] * r.count[b] / kRealisations) / (r.analytic[b] * r.count[b]);
    EXPECT_NEAR(r.measured[b] / r.analytic[b], 1.0, 5.0 * sd) << "radial bin " << b;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

}  // namespace

TEST(Periodogram, AnisotropicLobesAtPlusMinusMu) {
  for (EvalMode mode : {EvalMode::Classic, EvalMode::Fast}) {
    const NoiseParams p = tiled(Band::anisotropic(0.0625f, float(M_PI / 4)), mode);
    const Averaged a = averagedPeriodogram(p);
    const GaborNoise2D noise(p);
    // The sample variance of one 256^2 image of this noise scatters by 6.7 % (measured
    // over 32 seeds: stripes correlate over long distances); over 8 images 2.4 %. 5 sd.
    EXPECT_NEAR(a.sampleVariance / noise.variance(), 1.0, 0.12) << toString(mode);
    // The power-weighted centroid of each half-plane sits at +-mu (11.3 bins along each
    // axis). The lobe's sd is a / (2 sqrt(pi)) = 3.6 bins; its centroid averages ~40
    // samples x 8 realisations: sd ~0.2 bins. Allow one bin.
    const double mu = 0.0625 * std::cos(M_PI / 4) * kSize;
    for (int half : {+1, -1}) {
      double w = 0, cx = 0, cy = 0;
      for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
          if ((px - kSize / 2) * half <= 0) continue;
          const double v = a.psd.at(px, py, 0);
          w += v, cx += v * (px - kSize / 2), cy += v * (py - kSize / 2);
        }
      EXPECT_NEAR(cx / w, half * mu, 1.0) << toString(mode);
      EXPECT_NEAR(cy / w, half * mu, 1.0) << toString(mode);
    }
    expectRadialAgreement(radialProfiles(a.psd, AnalyticSpectrum(p, true)));
  }
}

TEST(Periodogram, IsotropicRingAtF0) {
  const NoiseParams p = tiled(Band::isotropic(0.0625f));
  const Averaged a = averagedPeriodogram(p);
  const Radial r = radialProfiles(a.psd, AnalyticSpectrum(p, false));  // Eq. 13
  int best = 0;
  for (std::size_t b = 1; b < r.measured.size(); ++b)
    if (r.measured[b] > r.measured[best]) best = int(b);
  EXPECT_NEAR(best, 0.0625 * kSize, 1.0);  // ring radius F0 = 16 bins
  expectRadialAgreement(r);
  // The ring is isotropic: the four quadrants near F0 carry equal power within noise.
  double quadrant[4] = {0, 0, 0, 0};
  int n[4] = {0, 0, 0, 0};
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      const double fx = freq(px), fy = freq(py), fr = std::hypot(fx, fy);
      if (std::abs(fr - 0.0625) > 0.02 || fx == 0 || fy == 0) continue;
      const int q = (fx > 0 ? 0 : 1) + (fy > 0 ? 0 : 2);
      quadrant[q] += a.psd.at(px, py, 0);
      n[q]++;
    }
  // Opposite quadrants are mirror images (real input); compare the two independent ones.
  // Each holds ~R n / 1 samples of relative sd 1 but correlated over a bandwidth of
  // ~a / (2 sqrt(pi)) / (1/256) ~ 3.6 bins, i.e. ~40 samples per independent value.
  const double q0 = quadrant[0] / n[0], q1 = quadrant[1] / n[1];
  EXPECT_NEAR(q0 / q1, 1.0, 5.0 * std::sqrt(2.0 * 40.0 / (kRealisations * n[0])));
}

TEST(Periodogram, SectorEnergyInsideTheSector) {
  const float F0lo = 0.04f, F0hi = 0.1f, wlo = 0.3f, whi = 1.2f;
  const NoiseParams p = tiled(Band::sector(F0lo, F0hi, wlo, whi));
  const Averaged a = averagedPeriodogram(p);
  const AnalyticSpectrum S(p, false);
  // Fraction of the power inside the annular sector and its mirror image.
  double inM = 0, allM = 0, inA = 0, allA = 0;
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      const double fx = freq(px), fy = freq(py), fr = std::hypot(fx, fy);
      double ang = std::atan2(fy, fx);
      if (ang < 0) ang += M_PI;  // fold the mirror lobe (-f) onto the sector
      const bool inside = fr >= F0lo && fr < F0hi && ang >= wlo && ang < whi;
      const double m = a.psd.at(px, py, 0), s = S(fx, fy);
      allM += m, allA += s;
      if (inside) inM += m, inA += s;
    }
  // The kernels' bandwidth a spreads power past the sector's edges: the analytic
  // fraction is what the measurement must reproduce. Both sums average thousands of
  // periodogram samples; correlated over ~40 samples each (see above), a few hundred
  // independent values: sd of the fraction ~1.5 %; allow 5 % absolute.
  EXPECT_GT(inA / allA, 0.5);
  EXPECT_NEAR(inM / allM, inA / allA, 0.05);
  // And it is not spread everywhere: the opposite sector (rotated by 90 degrees) is dark.
  double outM = 0;
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      const double fx = freq(px), fy = freq(py), fr = std::hypot(fx, fy);
      double ang = std::atan2(fy, fx);
      if (ang < 0) ang += M_PI;
      if (fr >= F0lo && fr < F0hi && ang >= wlo + M_PI / 2 && ang < whi + M_PI / 2) outM += a.psd.at(px, py, 0);
    }
  EXPECT_LT(outM / allM, 0.1 * inM / allM);
}

// Setup-free surface noise on a plane is 2D noise (Sec. 5.1): its spectrum is the 2D
// spectrum of the same band, times E[(1 - |h|/r)^2] = 1/3 from the impulse weights.
TEST(Periodogram, SurfaceNoiseOnAPlaneHasThe2DSpectrum) {
  const NoiseParams p = tiled(Band::isotropic(0.0625f));
  const Averaged a = averagedPeriodogram(p, [](const NoiseParams& q, gt::io::Image& img) {
    const SurfaceGaborNoise noise(q);
    for (int j = 0; j < kSize; ++j)
      for (int i = 0; i < kSize; ++i)
        img.at(i, j, 0) = noise.evaluate(SurfacePoint{{i + 0.5f, j + 0.5f, 13.7f}, {0, 0, 1}, {1, 0, 0}});
  });
  const AnalyticSpectrum S2(p, false);
  expectRadialAgreement(radialProfiles(a.psd, SpectrumFn{[&](double fx, double fy) { return S2(fx, fy) / 3.0; }}));
}

// A slice z = c of isotropic solid noise: its 2D spectrum is the 3D shell projected
// along z, S2(f) = int S3(sqrt(|f|^2 + fz^2)) dfz.
TEST(Periodogram, SolidNoiseSliceIsTheProjectedShell) {
  const NoiseParams p = tiled(Band::isotropic(0.0625f));
  const Averaged a = averagedPeriodogram(p, [](const NoiseParams& q, gt::io::Image& img) {
    const GaborNoise3D noise(q);
    for (int j = 0; j < kSize; ++j)
      for (int i = 0; i < kSize; ++i) img.at(i, j, 0) = noise.evaluate(Vec3{i + 0.5f, j + 0.5f, 37.3f});
  });
  const double lew2 = solidLambdaEW2(p.layers[0], p, 0);
  // Radial table of the projection, 8 entries per frequency bin, linearly interpolated.
  const double step = 1.0 / (8.0 * kSize);
  std::vector<double> table;
  for (double fr = 0; fr < 0.75; fr += step) {
    const double dz = 5e-4;  // the shell is ~0.014 wide: 28 samples across it
    double sum = 0;
    for (double fz = -0.4 + dz / 2; fz < 0.4; fz += dz)
      sum += isotropicSolidSpectrum(lew2, 1.0, 0.05, 0.0625, std::sqrt(fr * fr + fz * fz)) * dz;
    table.push_back(sum);
  }
  auto slice = [&](double fx, double fy) {
    const double t = std::hypot(fx, fy) / step;
    const std::size_t i = std::size_t(t);
    return i + 1 < table.size() ? table[i] + (t - i) * (table[i + 1] - table[i]) : 0.0;
  };
  // The projected shell is a disc with a bright rim at F0: check the rim and the inside.
  expectRadialAgreement(radialProfiles(a.psd, SpectrumFn{slice}), 0.2);
}

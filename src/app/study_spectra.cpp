// `gabortrace study spectra`: the paper's Fig. 3, 4 and 8. For each noise of kNoises
// below (Gabor anisotropic, isotropic, sector, layered; the FFT reference of each, white
// noise filtered to that Gabor spectrum (Fig. 8(h)); Perlin; sparse convolution): an
// image, the value histogram beside N(0, analytic variance), the periodogram averaged
// over R realisations, the analytic spectrum where one exists, and both radially
// averaged. Measures, each beside the value that estimation noise alone gives:
//  - block: relative L2 distance of the averaged periodogram to the analytic spectrum
//    after both are averaged over the same B x B blocks of frequencies, B = N / 32
//    (blocks 1/32 cycle per unit wide at one unit per pixel);
//  - radial: the same distance between their radial averages, annuli 4 frequency
//    samples wide, weighted by the samples in each annulus;
//  - variance: mean square of all pixels over the analytic variance (Eq. 9 for Gabor);
//  - histogram: two-sample Kolmogorov-Smirnov D (and its p-value) between a Gabor noise
//    and its FFT reference at points 2.02 kernel radii apart (independent in both).
// docs/SPECTRA.md reports what it found.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_parse.h"
#include "app/commands.h"
#include "app/study_images.h"
#include "imageio/atomic_file.h"
#include "imageio/image.h"
#include "imageio/montage.h"
#include "imageio/periodogram.h"
#include "imageio/spectral_synthesis.h"
#include "noise/gabor_noise2d.h"
#include "noise/perlin_noise.h"
#include "noise/sparse_convolution_noise.h"
#include "noise/wavelet_noise.h"
#include "noise/spectrum.h"

namespace gt::app {

void addStudySpectraCommand(CLI::App& study);  // registered by addStudyCommand

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SpectraOptions {
  std::string out = "study_spectra", size = "512", seeds = "16", only, threads;
  bool quiet = false;
};

// One noise of the study. Every image is N x N at one unit per pixel.
struct NoiseEntry {
  std::string name, label;
  std::function<std::vector<float>(uint32_t seed)> realise;
  std::function<const io::Image&()> analytic;  // on the periodogram's grid; empty: no closed form
  double variance = kNaN;                     // analytic variance (NaN: none)
  double independentSpacing = 0;              // points this far apart are independent (0: unknown)
  std::string histogramReference;             // entry whose values the KS statistic compares with
};

// A Gabor spec, its analytic spectrum on the periodogram grid and its FFT reference,
// computed once on first use (realisations run in parallel).
struct GaborSpec {
  gabor::NoiseParams params;
  int N;
  std::once_flag spectrumOnce, synthesisOnce;
  io::Image spectrum;
  std::optional<io::SpectralSynthesis> synthesis;

  const io::Image& analytic() {
    std::call_once(spectrumOnce, [&] {
      spectrum = io::Image(N, N, {"Y"});
      // Periodogram pixel i holds frequency (i - N/2) / N: grid cell centres f0 + (i + 0.5) df.
      gabor::AnalyticSpectrum(params, true).grid(-0.5 - 0.5 / N, 1.0 / N, N, spectrum.pixels.data());
    });
    return spectrum;
  }
  const io::SpectralSynthesis& reference() {
    std::call_once(synthesisOnce, [&] { synthesis.emplace(analytic(), 1.0); });
    return *synthesis;
  }
  double independentSpacing() const {
    double r = 0;
    for (const gabor::LayerParams& l : params.layers) r = std::max(r, gabor::truncationRadius(l.a, params.cutoff));
    return 2.02 * r;  // truncated kernels at points > 2r apart share no impulse
  }
};

// The global seed of realisation s: spaced by 0x9E3779B9 (the golden ratio of 2^32), not
// base + s. The sparse convolution noise used to seed each cell with scramble(Morton(cell)
// + seed), so seed + 1 handed many cells the impulses of a neighbouring cell (realisation
// 4001 shifted by one cell correlated 0.52 with 4000, found here); it now hashes the seed
// as Gabor does, and the spacing stays as a guard for any noise seeded that way.
uint32_t seedOffset(uint32_t base, uint32_t s) { return base + s * 0x9E3779B9u; }

gabor::LayerParams layer(gabor::Band band, float a, float weight = 1.0f) {
  gabor::LayerParams l;
  l.band = band;
  l.a = a;
  l.weight = weight;
  l.impulses = 64.0f;
  return l;
}

// An N x N image of a 2D noise at the pixel centres (one unit per pixel).
template <class Noise>
std::vector<float> atPixelCentres(const Noise& noise, int N) {
  std::vector<float> img(std::size_t(N) * N);
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) img[std::size_t(y) * N + x] = noise.evaluate(x + 0.5f, y + 0.5f);
  return img;
}

// The study's noises: one table, so that a further noise (wavelet noise) is one more
// entry: a name, a label, a realisation function and, if known, its analytic spectrum.
std::vector<NoiseEntry> noiseTable(int N) {
  std::vector<NoiseEntry> table;
  struct GaborConfig {
    const char* name;
    const char* label;
    std::vector<gabor::LayerParams> layers;
  };
  const GaborConfig gabors[] = {
      {"anisotropic", "anisotropic (Fig. 3)", {layer(gabor::Band::anisotropic(0.0625f, 0.785398163f), 0.05f)}},
      {"isotropic", "isotropic (Fig. 4, 8f)", {layer(gabor::Band::isotropic(0.0625f), 0.05f)}},
      {"sector", "sector", {layer(gabor::Band::sector(0.04f, 0.1f, 0.0f, 1.570796327f), 0.03f)}},
      {"layered", "layered", {layer(gabor::Band::anisotropic(0.1f, 0.0f), 0.04f), layer(gabor::Band::isotropic(0.04f), 0.05f, 0.7f)}},
  };
  for (const GaborConfig& g : gabors) {
    auto spec = std::make_shared<GaborSpec>();
    spec->params.layers = g.layers;
    // Periodic with the image's period (the periodic seeding of Eq. 16, an exact spatial
    // period): the periodogram's frequencies k / N are then the noise's own spectral
    // lines, with no leakage from the image's edges. A non-periodic image leaks ~r / N of
    // the power along the axes (measured: +4 % block distance at 512^2, +12 % at 128^2).
    spec->params.tileSize = float(N);
    spec->N = N;
    const double variance = gabor::noiseVariance(spec->params);  // Eq. 9
    table.push_back({std::string("gabor-") + g.name, std::string("Gabor ") + g.label,
                     [spec](uint32_t seed) {
                       gabor::NoiseParams p = spec->params;
                       p.seed = seedOffset(1000u, seed);
                       std::vector<float> img(std::size_t(spec->N) * spec->N);
                       gabor::GaborNoise2D(p).rasterize(0.0, 0.0, 1.0, spec->N, spec->N, img.data());
                       return img;
                     },
                     [spec]() -> const io::Image& { return spec->analytic(); }, variance, spec->independentSpacing(), ""});
    table.push_back({std::string("fft-") + g.name, std::string("FFT ref. of ") + g.name,
                     [spec](uint32_t seed) { return spec->reference().realise(2000u + seed).pixels; },
                     [spec]() -> const io::Image& { return spec->analytic(); }, variance, spec->independentSpacing(),
                     std::string("gabor-") + g.name});
  }
  // Perlin (Fig. 8(a)): one octave, lattice frequency 1/16; no closed-form spectrum.
  table.push_back({"perlin", "Perlin (Fig. 8a)",
                   [N](uint32_t seed) {
                     gabor::PerlinParams p;
                     p.seed = seedOffset(3000u, seed);
                     p.frequency = 0.0625f;
                     p.octaves = 1;
                     const gabor::PerlinNoise noise(p);
                     return atPixelCentres(noise, N);
                   },
                   {}, 1.0, 0.0, ""});
  // Wavelet noise (Cook and DeRose 2005; Fig. 8(c)-(d)'s band-limited comparison): one
  // band, 1/8 coefficient per pixel, so its band is [1/32, 1/16] cycles per pixel; the
  // tile (128 coefficients, 1024 pixels) is larger than the image. No closed form here.
  table.push_back({"wavelet", "wavelet (8c)",
                   [N](uint32_t seed) {
                     gabor::WaveletParams p;
                     p.seed = seedOffset(5000u, seed);
                     p.frequency = 0.125f;
                     p.bands = 1;
                     const gabor::WaveletNoise noise(p);
                     return atPixelCentres(noise, N);
                   },
                   {}, 1.0, 0.0, ""});
  // Sparse convolution (Fig. 8(b)): its closed-form spectrum lambda E[w^2] |H(f)|^2.
  gabor::SparseConvolutionParams sc;
  sc.radius = 16.0f;
  sc.impulses = 32.0f;
  struct LazySpectrum {
    std::once_flag once;
    io::Image S;
  };
  auto scSpectrum = std::make_shared<LazySpectrum>();
  table.push_back({"sparse-convolution", "sparse convolution (8b)",
                   [N, sc](uint32_t seed) {
                     gabor::SparseConvolutionParams p = sc;
                     p.seed = seedOffset(4000u, seed);
                     const gabor::SparseConvolutionNoise noise(p);
                     return atPixelCentres(noise, N);
                   },
                   [scSpectrum, sc, N]() -> const io::Image& {
                     std::call_once(scSpectrum->once, [&] {
                       const gabor::SparseConvolutionNoise noise(sc);
                       scSpectrum->S = io::sampleSpectrum(N, N, 1.0, [&](double fx, double fy) {
                         return noise.spectrum2D(std::hypot(fx, fy));
                       });
                     });
                     return scSpectrum->S;
                   },
                   1.0, 2.02 * sc.radius, ""});
  return table;
}

struct Result {
  const NoiseEntry* entry = nullptr;
  io::Image first, meanPsd;             // realisation 0; the averaged periodogram
  std::vector<float> independent;       // values at the independent lattice points
  std::vector<double> histogram;        // density over [-4 sd, 4 sd]
  double sd = 1, meanSquare = 0, varianceRelSd = kNaN;
  double blockErr = kNaN, blockFloor = kNaN, radialErr = kNaN, radialFloor = kNaN;
  std::vector<io::RadialBin> radial, radialRef;
  double ksD = kNaN, ksP = kNaN;
  double seconds = 0;
};

constexpr int kHistogramBins = 64;

Result measure(const NoiseEntry& e, int N, int R) {
  Result res;
  res.entry = &e;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<float>> images(R);
  std::vector<io::Image> psds(R);
  tbb::parallel_for(0, R, [&](int s) {
    images[s] = e.realise(uint32_t(s));
    io::Image mono(N, N, {"Y"});
    mono.pixels = images[s];
    psds[s] = io::periodogram(mono, 1.0);
  });
  res.meanPsd = io::Image(N, N, {"Y"});
  for (const io::Image& p : psds)  // in order: the result does not depend on scheduling
    for (std::size_t i = 0; i < p.pixels.size(); ++i) res.meanPsd.pixels[i] += p.pixels[i] / float(R);
  res.first = io::Image(N, N, {"Y"});
  res.first.pixels = images[0];

  // Values: mean square (the mean is 0 for every noise here), histogram, lattice points.
  res.sd = std::sqrt(std::isfinite(e.variance) ? e.variance : 1.0);
  res.histogram.assign(kHistogramBins, 0.0);
  const double lo = -4 * res.sd, width = 8 * res.sd / kHistogramBins;
  const int step = e.independentSpacing > 0 ? int(std::ceil(e.independentSpacing)) : 0;
  for (const std::vector<float>& img : images) {
    for (float v : img) {
      res.meanSquare += double(v) * v;
      const int b = int(std::floor((v - lo) / width));
      if (b >= 0 && b < kHistogramBins) res.histogram[b] += 1.0;
    }
    // N / step points per side keep the periodic FFT reference's wrap-around gap >= step too.
    if (step > 0)
      for (int y = 0; y + step <= N; y += step)
        for (int x = 0; x + step <= N; x += step) res.independent.push_back(img[std::size_t(y) * N + x]);
  }
  const double n = double(R) * N * N;
  res.meanSquare /= n;
  for (double& h : res.histogram) h /= n * width;

  if (e.analytic) {
    const io::Image& S = e.analytic();
    // Each periodogram value P_k is S_k times an exponential variable (variance S_k^2),
    // and P_k = P_-k: a mean over a set b of frequencies, averaged over R images, has
    // variance sum_{k in b} S_k (S_k + [-k in b] S_-k) / (R |b|^2).
    double sumS = 0, sumS2 = 0;
    for (float s : S.pixels) sumS += s, sumS2 += double(s) * s;
    // Mean square = sum_k P_k df^2 (Parseval), so its relative sd is sqrt(2 sum S^2 / R) / sum S.
    res.varianceRelSd = std::sqrt(2.0 * sumS2 / R) / sumS;

    const int B = N / 32;
    double num = 0, den = 0, var = 0;
    for (int by = 0; by < N / B; ++by)
      for (int bx = 0; bx < N / B; ++bx) {
        double est = 0, ref = 0, v = 0;
        for (int j = by * B; j < (by + 1) * B; ++j)
          for (int i = bx * B; i < (bx + 1) * B; ++i) {
            est += res.meanPsd.at(i, j, 0);
            const double s = S.at(i, j, 0);
            ref += s;
            const int mi = (2 * (N / 2) - i + N) % N, mj = (2 * (N / 2) - j + N) % N;
            const bool mirrorInside = mi / B == bx && mj / B == by;
            v += s * (s + (mirrorInside ? double(S.at(mi, mj, 0)) : 0.0));
          }
        const double m = double(B) * B;
        num += (est / m - ref / m) * (est / m - ref / m);
        den += (ref / m) * (ref / m);
        var += v / (double(R) * m * m);
      }
    res.blockErr = std::sqrt(num / den);
    res.blockFloor = std::sqrt(var / den);

    const int bins = N / 8;  // annuli 4 samples wide
    res.radial = io::radialAverage(res.meanPsd, 1.0, bins);
    res.radialRef = io::radialAverage(S, 1.0, bins);
    io::Image S2 = S;
    for (float& s : S2.pixels) s *= s;
    const std::vector<io::RadialBin> meanS2 = io::radialAverage(S2, 1.0, bins);
    double rn = 0, rd = 0, rv = 0;
    for (int b = 0; b < bins; ++b) {
      const double c = res.radial[b].samples, d = res.radial[b].meanPsd - res.radialRef[b].meanPsd;
      rn += c * d * d;
      rd += c * res.radialRef[b].meanPsd * res.radialRef[b].meanPsd;
      // An annulus holds -f with f: variance 2 sum S^2 / (R c^2) = 2 mean(S^2) / (R c).
      if (c > 0) rv += c * 2.0 * meanS2[b].meanPsd / (R * c);
    }
    res.radialErr = std::sqrt(rn / rd);
    res.radialFloor = std::sqrt(rv / rd);
  } else {
    res.radial = io::radialAverage(res.meanPsd, 1.0, N / 8);
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

// Two-sample Kolmogorov-Smirnov: D = sup |F_a - F_b| and its asymptotic p-value
// Q_KS((sqrt(ne) + 0.12 + 0.11 / sqrt(ne)) D), ne = n m / (n + m) (Numerical Recipes 14.3).
void kolmogorovSmirnov(std::vector<float> a, std::vector<float> b, double& D, double& p) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::size_t i = 0, j = 0;
  D = 0;
  while (i < a.size() && j < b.size()) {
    const float x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] <= x) ++i;
    while (j < b.size() && b[j] <= x) ++j;
    D = std::max(D, std::fabs(double(i) / a.size() - double(j) / b.size()));
  }
  const double ne = double(a.size()) * b.size() / double(a.size() + b.size());
  const double lambda = (std::sqrt(ne) + 0.12 + 0.11 / std::sqrt(ne)) * D;
  p = 0;
  for (int k = 1; k <= 100; ++k) p += 2.0 * (k % 2 ? 1 : -1) * std::exp(-2.0 * k * k * lambda * lambda);
  p = std::clamp(lambda < 0.2 ? 1.0 : p, 0.0, 1.0);  // the series converges slowly near 0, where Q = 1
}

// --- montage tiles ------------------------------------------------------------------

struct Colour {
  float r, g, b;
};
const Colour kMeasured{1.0f, 0.6f, 0.15f}, kAnalytic{0.35f, 0.8f, 1.0f};

io::Image greyTile(int T, const std::function<float(int, int)>& value) {
  io::Image t(T, T, {"R", "G", "B"});
  for (int y = 0; y < T; ++y)
    for (int x = 0; x < T; ++x) {
      const float v = std::clamp(value(x, y), 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) t.at(x, y, c) = v;
    }
  return t;
}

// The central T x T of a centred spectrum (|f| < T / (2 N)), log scale over 3 decades
// below `peak`.
io::Image spectrumTile(const io::Image& S, int T, double peak) {
  const int o = (S.width - T) / 2;
  return greyTile(T, [&](int x, int y) {
    const double v = S.at(o + x, o + y, 0);
    return v > 0 ? float(1.0 + std::log10(v / peak) / 3.0) : 0.0f;
  });
}

// Curves (x, y) on [x0, x1] x [0, ymax], axes at the bottom and left.
struct Curve {
  std::vector<std::pair<double, double>> points;
  Colour colour;
};
io::Image plot(int T, double x0, double x1, double ymax, const std::vector<Curve>& curves) {
  io::Image t(T, T, {"R", "G", "B"});
  auto put = [&](int x, int y, Colour c) {
    if (x < 0 || y < 0 || x >= T || y >= T) return;
    t.at(x, y, 0) = c.r, t.at(x, y, 1) = c.g, t.at(x, y, 2) = c.b;
  };
  for (float& v : t.pixels) v = 0.05f;
  const int m = 4;  // margin
  const Colour axis{0.6f, 0.6f, 0.6f};
  for (int i = m; i < T - m; ++i) put(i, T - 1 - m, axis), put(m, i, axis);
  if (x0 < 0 && x1 > 0) {  // the x = 0 line of the histogram
    const int xz = m + int((0 - x0) / (x1 - x0) * (T - 2 * m));
    for (int i = m; i < T - m; i += 3) put(xz, i, axis);
  }
  for (const Curve& c : curves)
    for (std::size_t k = 0; k + 1 < c.points.size(); ++k) {
      auto px = [&](double x) { return m + (x - x0) / (x1 - x0) * (T - 2 * m); };
      auto py = [&](double y) { return T - 1 - m - std::min(y / ymax, 1.0) * (T - 2 * m); };
      const double ax = px(c.points[k].first), ay = py(c.points[k].second);
      const double bx = px(c.points[k + 1].first), by = py(c.points[k + 1].second);
      const int steps = 1 + int(2 * std::hypot(bx - ax, by - ay));
      for (int s = 0; s <= steps; ++s) {
        const double u = double(s) / steps;
        const int x = int(ax + u * (bx - ax)), y = int(ay + u * (by - ay));
        put(x, y, c.colour), put(x + 1, y, c.colour), put(x, y + 1, c.colour), put(x + 1, y + 1, c.colour);
      }
    }
  return t;
}

std::string pct(double v) { return std::isfinite(v) ? fmt("%.2f %%", 100 * v) : std::string(""); }
std::string num(double v) { return std::isfinite(v) ? fmt("%.6g", v) : std::string(""); }

std::vector<io::MontageTile> rowTiles(const Result& r, int N) {
  const int T = N / 2;
  std::vector<io::MontageTile> tiles;
  const float sd = float(r.sd);
  tiles.push_back({greyTile(T, [&](int x, int y) { return 0.5f + r.first.at(x, y, 0) / (6.0f * sd); }),
                   r.entry->label + "\nimage, +-3 sd"});
  Curve hist{{}, kMeasured}, normal{{}, kAnalytic};
  const double width = 8 * r.sd / kHistogramBins;
  double hmax = 0;
  for (int b = 0; b < kHistogramBins; ++b) {
    const double x = -4 * r.sd + (b + 0.5) * width;
    hist.points.push_back({x, r.histogram[b]});
    normal.points.push_back({x, std::exp(-0.5 * x * x / (r.sd * r.sd)) / (r.sd * std::sqrt(2 * M_PI))});
    hmax = std::max({hmax, r.histogram[b], normal.points.back().second});
  }
  tiles.push_back({plot(T, -4 * r.sd, 4 * r.sd, 1.1 * hmax, {normal, hist}), "histogram (orange)\nN(0, variance) (blue)"});
  const io::Image* S = r.entry->analytic ? &r.entry->analytic() : nullptr;
  double peak = 0;
  for (float v : (S ? *S : r.meanPsd).pixels) peak = std::max(peak, double(v));
  tiles.push_back({spectrumTile(r.meanPsd, T, peak), "periodogram, mean\nlog 3 decades, |f|<0.25"});
  if (S)
    tiles.push_back({spectrumTile(*S, T, peak), "analytic spectrum\nsame scale"});
  else
    tiles.push_back({greyTile(T, [](int, int) { return 0.05f; }), "no closed-form\nspectrum"});
  Curve meas{{}, kMeasured}, ana{{}, kAnalytic};
  double ymax = 0;
  for (std::size_t b = 0; b < r.radial.size() && r.radial[b].frequency < 0.25; ++b) {
    meas.points.push_back({r.radial[b].frequency, r.radial[b].meanPsd});
    ymax = std::max(ymax, r.radial[b].meanPsd);
    if (!r.radialRef.empty()) {
      ana.points.push_back({r.radialRef[b].frequency, r.radialRef[b].meanPsd});
      ymax = std::max(ymax, r.radialRef[b].meanPsd);
    }
  }
  tiles.push_back({plot(T, 0.0, 0.25, 1.1 * ymax, {ana, meas}),
                   "radial mean, f<0.25 (or.)\n" + (S ? "analytic (blue) " + pct(r.radialErr) : std::string("no analytic"))});
  return tiles;
}

void run(const SpectraOptions& o) {
  namespace fs = std::filesystem;
  const int N = int(parseInt("--size", o.size, 64, 2048));
  if (N % 32) throw CommandError("--size: must be a multiple of 32 (frequency blocks of N/32), got " + o.size);
  const int R = int(parseInt("--seeds", o.seeds, 2, 256));
  std::optional<tbb::global_control> limit;
  if (!o.threads.empty()) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(parseInt("--threads", o.threads, 1, 1024)));

  std::vector<NoiseEntry> table = noiseTable(N);
  if (!o.only.empty()) {
    std::vector<NoiseEntry> kept;
    for (const std::string& name : splitCommas(o.only)) {
      auto it = std::find_if(table.begin(), table.end(), [&](const NoiseEntry& e) { return e.name == name; });
      if (it == table.end()) {
        std::string known;
        for (const NoiseEntry& e : table) known += (known.empty() ? "" : ", ") + e.name;
        throw CommandError("--only: unknown noise '" + name + "' (known: " + known + ")");
      }
      kept.push_back(*it);
    }
    table = kept;
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (!fs::is_directory(o.out)) throw CommandError("--out: cannot create directory '" + o.out + "'");

  std::vector<Result> results;
  results.reserve(table.size());
  for (const NoiseEntry& e : table) {
    if (!o.quiet) std::fprintf(stderr, "study spectra: %s ...\n", e.name.c_str());
    results.push_back(measure(e, N, R));
  }
  for (Result& r : results) {
    if (r.entry->histogramReference.empty()) continue;
    for (const Result& ref : results)
      if (ref.entry->name == r.entry->histogramReference)
        kolmogorovSmirnov(r.independent, ref.independent, r.ksD, r.ksP);
  }

  std::ostringstream csv;
  csv << "noise,size,realisations,variance_analytic,variance_measured,variance_ratio,variance_rel_sd,block_size,"
         "block_rel_l2,block_floor,radial_bins,radial_rel_l2,radial_floor,histogram_reference,ks_points,ks_d,ks_p,seconds\n";
  for (const Result& r : results) {
    const NoiseEntry& e = *r.entry;
    const bool ks = std::isfinite(r.ksD);
    csv << e.name << ',' << N << ',' << R << ',' << num(e.variance) << ',' << num(r.meanSquare) << ','
        << num(r.meanSquare / e.variance) << ',' << num(r.varianceRelSd) << ',' << N / 32 << ',' << num(r.blockErr) << ','
        << num(r.blockFloor) << ',' << N / 8 << ',' << num(r.radialErr) << ',' << num(r.radialFloor) << ','
        << e.histogramReference << ',' << (ks ? std::to_string(r.independent.size()) : "") << ',' << num(r.ksD) << ','
        << num(r.ksP) << ',' << fmt("%.2f", r.seconds) << '\n';
  }
  io::writeTextFile((fs::path(o.out) / "results.csv").string(), csv.str());

  std::vector<io::MontageTile> tiles;
  for (const Result& r : results)
    for (io::MontageTile& t : rowTiles(r, N)) tiles.push_back(std::move(t));
  io::writeImage((fs::path(o.out) / "montage.png").string(), io::montage(tiles, 5));

  std::ostringstream md;
  md << "# Noise spectra (Fig. 3, 4, 8)\n\n" << R << " realisations of " << N << "x" << N
     << " pixels, one unit per pixel. Relative L2 distances of the averaged periodogram to the analytic "
        "spectrum: *block* after averaging both over the same "
     << N / 32 << "x" << N / 32 << " blocks of frequencies (1/32 cycle per unit), *radial* between their radial averages in "
     << N / 8 << " annuli (4 samples wide), weighted by the samples per annulus. *floor*: the expected distance "
        "from estimation noise alone (periodogram values exponential about S). Variance: mean square over the "
        "analytic variance (Eq. 9 for Gabor), +- its relative sd. KS: two-sample Kolmogorov-Smirnov between a "
        "Gabor noise and its FFT reference at points 2.02 kernel radii apart.\n\n";
  md << "| noise | block | floor | radial | floor | variance ratio | +- sd | KS D (p) | seconds |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const Result& r : results)
    md << "| " << r.entry->name << " | " << pct(r.blockErr) << " | " << pct(r.blockFloor) << " | " << pct(r.radialErr)
       << " | " << pct(r.radialFloor) << " | " << fmt("%.4f", r.meanSquare / r.entry->variance) << " | "
       << (std::isfinite(r.varianceRelSd) ? fmt("%.4f", r.varianceRelSd) : std::string("")) << " | "
       << (std::isfinite(r.ksD) ? fmt("%.4f", r.ksD) + " (" + fmt("%.2g", r.ksP) + ", " +
                                      std::to_string(r.independent.size()) + " points)"
                                : std::string(""))
       << " | " << fmt("%.1f", r.seconds) << " |\n";
  md << "\nmontage.png: per noise an image, its histogram, the averaged periodogram, the analytic spectrum and "
        "both radially averaged.\n";
  io::writeTextFile((fs::path(o.out) / "summary.md").string(), md.str());
  if (!o.quiet) std::printf("%s", md.str().c_str());
}

}  // namespace

void addStudySpectraCommand(CLI::App& study) {
  auto o = std::make_shared<SpectraOptions>();
  CLI::App* cmd = study.add_subcommand(
      "spectra",
      "Fig. 3, 4 and 8: for Gabor noises, their FFT references, Perlin, wavelet and sparse convolution noise, an image, the "
      "periodogram averaged over realisations against the analytic spectrum; writes results.csv, summary.md, "
      "montage.png.");
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--size", o->size, "image size N (pixels, one unit each), a multiple of 32")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "realisations averaged per noise")->capture_default_str();
  cmd->add_option("--only", o->only, "comma-separated noise names (default: all)")->type_name("LIST");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")->type_name("N");
  cmd->add_flag("--quiet", o->quiet, "no progress or summary");
  cmd->callback([o] { run(*o); });
}

}  // namespace gt::app

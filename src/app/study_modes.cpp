// `gabortrace study modes`: quality against impulse density for the classic and fast
// modes (issue 9, item 5), and their speed at equal quality. After Tavernier et al. 2019,
// quality is how close the noise process is to the Gaussian process it converges to:
//  - Gaussianity of the values at independent points (spaced beyond twice the kernel
//    radius, where truncated kernels share no impulse): excess kurtosis and the
//    Cramer-von Mises distance of the standardised values to N(0, 1);
//  - the spectrum: relative L2 distance of the averaged periodogram to the analytic
//    spectrum (Eq. 10, 13 and the windowed kernel's), in 8x8-frequency blocks, beside
//    the distance that estimation noise alone gives.
// Speed: the 2D batch path (GaborNoise2D::rasterize), one thread, ns per evaluation.
// With --noise surface / solid, the same for surface noise on a plane (its spectrum is the
// 2D noise's scaled by the variances' ratio: the same kernels, another density and E[W^2])
// and solid noise at a plane's points (no spectrum: its slices' spectrum is not Eq. 10),
// timed over the periodogram image's points on the cached path.
// docs/NOISE.md reports what it found.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_parse.h"
#include "app/commands.h"
#include "imageio/atomic_file.h"
#include "imageio/image.h"
#include "imageio/periodogram.h"
#include "noise/gabor_noise2d.h"
#include "noise/gabor_noise3d.h"
#include "noise/spectrum.h"
#include "noise/surface_noise.h"

namespace gt::app {
namespace {

struct ModesOptions {
  std::string out = "study_modes";
  std::vector<std::string> noises = {"2d"};  // 2d, surface, solid
  std::vector<float> densities = {1, 2, 4, 8, 16, 32, 64, 128};
  int points = 65536;  // independent points per configuration (Gaussianity)
  int size = 256;      // periodogram images, pixels (1 unit per pixel)
  int seeds = 8;       // periodogram realisations
  bool quiet = false;
};

struct ModeConfig {
  const char* name;
  gabor::EvalMode mode;
  bool window, stratified;
};
const ModeConfig kModes[] = {{"classic", gabor::EvalMode::Classic, false, false},
                             {"fast", gabor::EvalMode::Fast, false, false},
                             {"fast+window", gabor::EvalMode::Fast, true, false},
                             {"fast+window+stratified", gabor::EvalMode::Fast, true, true}};

struct BandConfig {
  const char* name;
  gabor::Band band;
};
const BandConfig kBands[] = {{"anisotropic", gabor::Band::anisotropic(0.0625f, 0.785398163f)},
                             {"isotropic", gabor::Band::isotropic(0.0625f)}};

// Which noise is measured, and how its values at n points (x, y, z) are evaluated.
enum class NoiseKind { Plane2D, Surface, Solid };
NoiseKind noiseKind(const std::string& name) {
  if (name == "2d") return NoiseKind::Plane2D;
  if (name == "surface") return NoiseKind::Surface;
  if (name == "solid") return NoiseKind::Solid;
  throw CommandError("--noise: unknown noise '" + name + "' (2d, surface or solid)");
}

// One realisation of a noise kind: values at points, its analytic variance.
class Realisation {
 public:
  Realisation(NoiseKind kind, const gabor::NoiseParams& p) {
    if (kind == NoiseKind::Plane2D) plane_ = std::make_unique<gabor::GaborNoise2D>(p);
    if (kind == NoiseKind::Surface) surface_ = std::make_unique<gabor::SurfaceGaborNoise>(p);
    if (kind == NoiseKind::Solid) solid_ = std::make_unique<gabor::GaborNoise3D>(p);
  }
  double variance(const gabor::NoiseParams& p) const {
    return surface_ ? surface_->variance() : solid_ ? solid_->variance() : gabor::noiseVariance(p);  // Eq. 9
  }
  // 2D noise ignores z; surface noise takes the plane's normal (0, 0, 1) and tangent x.
  void evaluate(const float* x, const float* y, float z, float* out, int n) const {
    if (plane_) return plane_->evaluate(x, y, out, n);
    for (int i = 0; i < n; ++i)
      out[i] = surface_ ? surface_->evaluate({{x[i], y[i], z}, {0, 0, 1}, {1, 0, 0}})
                        : solid_->evaluate(gabor::Vec3{x[i], y[i], z});
  }
  // The N x N image of unit pixels (pixel centres), as GaborNoise2D::rasterize lays it out.
  void image(int N, float z, float* out) const {
    if (plane_) return plane_->rasterize(0.0, 0.0, 1.0, N, N, out);
    std::vector<float> xs(N), ys(N);
    for (int j = 0; j < N; ++j) {
      for (int i = 0; i < N; ++i) xs[i] = float(i) + 0.5f, ys[i] = float(j) + 0.5f;
      evaluate(xs.data(), ys.data(), z, out + std::size_t(j) * N, N);
    }
  }

 private:
  std::unique_ptr<gabor::GaborNoise2D> plane_;
  std::unique_ptr<gabor::SurfaceGaborNoise> surface_;
  std::unique_ptr<gabor::GaborNoise3D> solid_;
};

struct Row {
  std::string noise, band, mode;
  float impulses = 0;
  double kurtosis = 0, cvm = 0, varianceRatio = 0, spectrumError = 0, spectrumNoise = 0, ns = 0;
};

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Excess kurtosis and Cramer-von Mises omega^2 = W^2 / n of values standardised by their
// own mean and variance (shape only: the variance is checked against Eq. 9 separately).
void gaussianity(std::vector<float> v, double& kurtosis, double& cvm, double& variance) {
  const double n = double(v.size());
  double mean = 0;
  for (float x : v) mean += x;
  mean /= n;
  double m2 = 0, m4 = 0;
  for (float x : v) {
    const double d = x - mean;
    m2 += d * d;
    m4 += d * d * d * d;
  }
  m2 /= n;
  m4 /= n;
  variance = m2;
  kurtosis = m4 / (m2 * m2) - 3.0;
  std::sort(v.begin(), v.end());
  double w2 = 1.0 / (12.0 * n);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double F = normalCdf((v[i] - mean) / std::sqrt(m2)), e = (2.0 * double(i) + 1.0) / (2.0 * n);
    w2 += (F - e) * (F - e);
  }
  cvm = w2 / n;
}

Row measure(const std::string& noise, const BandConfig& band, const ModeConfig& mode, float impulses,
            const ModesOptions& o) {
  const NoiseKind kind = noiseKind(noise);
  gabor::NoiseParams p;
  p.layers[0].band = band.band;
  p.layers[0].impulses = impulses;
  p.mode = mode.mode;
  p.window = mode.window;
  p.stratified = mode.stratified;
  Row row{noise, band.name, mode.name, impulses};
  const double R = gabor::truncationRadius(p.layers[0].a, p.cutoff);
  // The plane's height: a generic one (surface and solid cells are R wide; not on a face).
  const float z = float(0.37 * R);

  // Gaussianity: a grid of points 2.02 R apart (no kernel reaches two of them: a surface
  // point's cylinder and a solid point's sphere have radius R too), in realisations of
  // 4096 points each (different seeds), so that the grid's extent stays within float
  // precision. Solid noise: a 16^3 grid, 16 planes of 16^2 points.
  std::vector<float> values;
  const int perSeed = 4096, side = kind == NoiseKind::Solid ? 16 : 64, planes = perSeed / (side * side);
  double analytic = 0;
  for (int s = 0; values.size() < std::size_t(o.points); ++s) {
    p.seed = 1000u + unsigned(s);
    const Realisation noise(kind, p);
    analytic = noise.variance(p);  // the seed does not change it
    std::vector<float> xs(side * side), ys(side * side), out(perSeed);
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        xs[j * side + i] = float((i + 0.5) * 2.02 * R);
        ys[j * side + i] = float((j + 0.5) * 2.02 * R);
      }
    for (int k = 0; k < planes; ++k)
      noise.evaluate(xs.data(), ys.data(), z + float(k * 2.02 * R), out.data() + k * side * side, side * side);
    const int take = std::min(perSeed, o.points - int(values.size()));
    values.insert(values.end(), out.begin(), out.begin() + take);
  }
  double variance = 0;
  gaussianity(values, row.kurtosis, row.cvm, variance);
  row.varianceRatio = variance / analytic;  // Eq. 9 (2D), the surface and solid noises' own

  // Spectrum: periodograms of `seeds` images, averaged, against the analytic spectrum,
  // both averaged over 8x8 blocks of frequencies.
  const int N = o.size, B = 8;
  io::Image mean(N, N, {"Y"});
  std::vector<float> img(std::size_t(N) * N);
  double seconds = 1e30;
  for (int s = 0; s < o.seeds; ++s) {
    p.seed = 5000u + unsigned(s);
    const Realisation noise(kind, p);
    // The time of an image is the least of 3 (the machine is shared: the minimum is
    // the run least disturbed), and of all images.
    for (int rep = 0; rep < (s == 0 ? 3 : 1); ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      noise.image(N, z, img.data());
      seconds = std::min(seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    io::Image mono(N, N, {"Y"});
    mono.pixels = img;
    const io::Image psd = io::periodogram(mono, 1.0);
    for (std::size_t i = 0; i < psd.pixels.size(); ++i) mean.pixels[i] += psd.pixels[i] / float(o.seeds);
  }
  row.ns = seconds * 1e9 / (double(N) * N);
  if (kind == NoiseKind::Solid) {  // no analytic slice spectrum to compare with
    row.spectrumError = row.spectrumNoise = std::nan("");
    return row;
  }
  const gabor::AnalyticSpectrum S(p, true);
  std::vector<float> exact(std::size_t(N) * N);
  // Periodogram pixel i holds frequency (i - N/2) / N: grid cell centres f0 + (i + 0.5) df.
  S.grid(-0.5 - 0.5 / N, 1.0 / N, N, exact.data());
  // Surface noise on a plane sums the same truncated 2D kernels as the 2D noise, with its
  // own density and E[W^2] (the tent over the slab's height): the same spectrum scaled
  // by the variances' ratio.
  if (kind == NoiseKind::Surface) {
    const double scale = analytic / gabor::noiseVariance(p);
    for (float& e : exact) e = float(e * scale);
  }
  double num = 0, den = 0;
  for (int by = 0; by < N / B; ++by)
    for (int bx = 0; bx < N / B; ++bx) {
      double est = 0, ref = 0;
      for (int j = 0; j < B; ++j)
        for (int i = 0; i < B; ++i) {
          const std::size_t k = std::size_t(by * B + j) * N + (bx * B + i);
          est += mean.pixels[k];
          ref += exact[k];
        }
      num += (est - ref) * (est - ref);
      den += ref * ref;
    }
  row.spectrumError = std::sqrt(num / den);
  // A periodogram value is S times an exponential variable (sd = mean), independent
  // across frequencies (up to the symmetry S(-f) = S(f), which halves the independent
  // ones): a block mean of B^2 values over `seeds` images has relative sd
  // 1 / sqrt(B^2 seeds / 2).
  row.spectrumNoise = 1.0 / std::sqrt(double(B * B) * o.seeds / 2.0);
  return row;
}

void run(const ModesOptions& o) {
  if (o.points < 1000 || o.points > 10000000) throw CommandError("--points must be in 1000..10000000");
  if (o.size < 32 || o.size > 2048 || o.size % 8) throw CommandError("--size must be a multiple of 8 in 32..2048");
  if (o.seeds < 1 || o.seeds > 256) throw CommandError("--seeds must be in 1..256");
  for (float d : o.densities)
    if (!(d >= 0.5f && d <= 1024.0f)) throw CommandError("--densities must be in 0.5..1024");
  if (o.noises.empty()) throw CommandError("--noise: give 2d, surface or solid");
  for (std::size_t i = 0; i < o.noises.size(); ++i) {  // every name checked before any work
    noiseKind(o.noises[i]);
    if (std::find(o.noises.begin(), o.noises.begin() + i, o.noises[i]) != o.noises.begin() + i)
      throw CommandError("--noise: '" + o.noises[i] + "' given twice");
  }
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);  // timings on one thread
  std::vector<Row> rows;
  for (const std::string& noise : o.noises)
    for (const BandConfig& band : kBands)
      for (const ModeConfig& mode : kModes)
        for (float d : o.densities) {
          rows.push_back(measure(noise, band, mode, d, o));
          const Row& r = rows.back();
          if (!o.quiet)
            std::fprintf(stderr,
                         "%-7s %-11s %-22s N=%-5g kurtosis %+.3f  CvM %.2e  var/analytic %.3f  spectrum %.3f (noise %.3f)  %.0f ns\n",
                         r.noise.c_str(), r.band.c_str(), r.mode.c_str(), r.impulses, r.kurtosis, r.cvm, r.varianceRatio,
                         r.spectrumError, r.spectrumNoise, r.ns);
        }

  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw CommandError("cannot create " + o.out + ": " + ec.message());
  std::ostringstream csv;
  // variance_over_analytic: Eq. 9 for 2D noise, the surface and solid noises' own (their
  // variance()); the spectrum fields are empty for solid noise.
  csv << "noise,band,mode,impulses,excess_kurtosis,cvm_omega2,variance_over_analytic,spectrum_rel_l2,"
         "spectrum_noise_floor,ns_per_eval\n";
  const auto field = [](double v) { return std::isnan(v) ? std::string() : (std::ostringstream() << v).str(); };
  for (const Row& r : rows)
    csv << r.noise << ',' << r.band << ',' << r.mode << ',' << r.impulses << ',' << r.kurtosis << ',' << r.cvm << ','
        << r.varianceRatio << ',' << field(r.spectrumError) << ',' << field(r.spectrumNoise) << ',' << r.ns << '\n';
  io::writeTextFile(o.out + "/results.csv", csv.str());

  // Equal quality: for each target of a measure, each mode's cheapest tested density
  // that reaches it, and its time. Two measures, since kurtosis alone can be near zero by
  // cancellation: |excess kurtosis| (standard error sqrt(24 / n) for n Gaussian values)
  // and the Cramer-von Mises omega^2 (about 0.05 / n for Gaussian values standardised by
  // their own mean and variance).
  std::ostringstream md;
  md << "# Classic vs fast at equal quality\n\n" << o.points << " independent points per configuration (kurtosis standard error "
     << std::sqrt(24.0 / o.points) << ", CvM floor ~" << 0.05 / o.points << "), " << o.seeds << " periodograms of " << o.size
     << "^2; one thread. Times per evaluation: 2D noise on its batch path (rasterize), surface and solid noise on the "
        "cached path at the periodogram image's points. Fast mode puts round(mean) impulses in a cell, at least 1, so "
        "low densities can be the same noise (2D: N <= 4; surface: N <= 9; solid: N <= 6 at cells r wide).\n\n";
  md << "| noise | band | target | mode | impulses | ns/eval | vs classic |\n|---|---|---|---|---|---|---|\n";
  struct Target {
    const char* name;
    double value;
    bool cvm;
  };
  const Target targets[] = {{"abs(kurtosis) <= 0.5", 0.5, false}, {"abs(kurtosis) <= 0.2", 0.2, false},
                            {"abs(kurtosis) <= 0.1", 0.1, false}, {"abs(kurtosis) <= 0.05", 0.05, false},
                            {"CvM <= 1e-4", 1e-4, true},          {"CvM <= 2e-5", 2e-5, true},
                            {"CvM <= 5e-6", 5e-6, true}};
  for (const std::string& noise : o.noises)
    for (const BandConfig& band : kBands)
      for (const Target& target : targets) {
        double classicNs = 0;  // classic comes first in kModes
        for (const ModeConfig& mode : kModes) {
          const Row* best = nullptr;
          for (const Row& r : rows) {
            const double q = target.cvm ? r.cvm : std::fabs(r.kurtosis);
            if (r.noise == noise && r.band == band.name && r.mode == mode.name && q <= target.value &&
                (!best || r.ns < best->ns))
              best = &r;
          }
          if (mode.mode == gabor::EvalMode::Classic && best) classicNs = best->ns;
          md << "| " << noise << " | " << band.name << " | " << target.name << " | " << mode.name << " | ";
          if (!best) {
            md << "not reached | | |\n";
            continue;
          }
          char ratio[64] = "";
          if (classicNs > 0 && mode.mode != gabor::EvalMode::Classic)
            std::snprintf(ratio, sizeof ratio, classicNs >= best->ns ? "%.1fx faster" : "%.1fx slower",
                          classicNs >= best->ns ? classicNs / best->ns : best->ns / classicNs);
          md << best->impulses << " | " << long(best->ns + 0.5) << " | " << ratio << " |\n";
        }
      }
  io::writeTextFile(o.out + "/summary.md", md.str());
  if (!o.quiet) std::printf("%s", md.str().c_str());
}

}  // namespace

void addStudyModesCommand(CLI::App& study) {
  auto o = std::make_shared<ModesOptions>();
  CLI::App* cmd = study.add_subcommand(
      "modes",
      "Quality (Gaussianity, spectrum error) against impulse density for the classic and fast modes, and their "
      "speed at equal quality; writes results.csv and summary.md.");
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--densities", o->densities, "impulses per kernel area, comma-separated")->delimiter(',')->capture_default_str();
  cmd->add_option("--points", o->points, "independent points per configuration")->capture_default_str();
  cmd->add_option("--size", o->size, "periodogram image size (pixels)")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "periodograms averaged per configuration")->capture_default_str();
  cmd->add_option("--noise", o->noises, "noises measured, comma-separated: 2d, surface (on a plane), solid")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress or summary");
  cmd->callback([o] { run(*o); });
}

}  // namespace gt::app

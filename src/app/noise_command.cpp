// `gabortrace noise`: renders a 2D Gabor noise (or a comparison noise: Perlin, sparse
// convolution, wavelet) to EXR/PNG, optionally with its measured and analytic power spectrum.
// Parameters come from a JSON spec (docs/NOISE_FORMAT.md) overridden by flags; the flags
// are merged into the spec's JSON so that one parser (gt::config) validates both and
// reports errors alike.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/noise_image.h"
#include "config/comparison_noise_json.h"
#include "config/noise_json.h"
#include "imageio/atomic_file.h"
#include "imageio/image.h"
#include "imageio/periodogram.h"
#include "noise/gabor_noise2d.h"
#include "noise/perlin_noise.h"
#include "noise/sparse_convolution_noise.h"
#include "noise/wavelet_noise.h"
#include "noise/phasor.h"
#include "noise/spectrum.h"

namespace gt::app {
namespace {

using nlohmann::json;

constexpr int kMaxSide = 16384;
constexpr long long kMaxPixels = 8192LL * 8192LL;  // 256 MiB of float noise
constexpr double kMaxCoordinate = 1e7;             // float positions keep ~1 unit precision

struct NoiseOptions {
  std::string spec, output = "noise.exr", size = "512", origin = "0,0";
  double scale = 1.0;
  int threads = 0;  // 0: all cores
  bool spectrum = false, printSpec = false, quiet = false;
  int window = 0, stratified = 0;  // 0 not given, +1 on, -1 off
  // Raw text of every value flag, by JSON key; parsed here so messages name the flag.
  std::map<std::string, std::string> values;
};

// JSON key -> flag, for the value flags.
const std::map<std::string, std::string>& flagOfKey() {
  static const std::map<std::string, std::string> m = {
      {"mode", "--mode"},     {"seed", "--seed"},     {"period", "--period"}, {"tile_size", "--tile-size"},
      {"cutoff", "--cutoff"}, {"type", "--type"},     {"weight", "--weight"}, {"K", "--K"},
      {"a", "--a"},           {"impulses", "--impulses"}, {"F0", "--F0"},     {"F0_max", "--F0-max"},
      {"omega0", "--omega0"}, {"omega0_max", "--omega0-max"},
      // Perlin specs (top-level keys).
      {"frequency", "--frequency"}, {"octaves", "--octaves"}, {"lacunarity", "--lacunarity"}, {"gain", "--gain"},
      {"fractal", "--fractal"},
      // Gabor outputs (Tricard et al. 2019 phasors).
      {"output", "--signal"}, {"profile", "--profile"},
      // Sparse convolution specs (--impulses is shared with Gabor layers).
      {"radius", "--radius"},
      // Wavelet specs (--frequency, --gain, --seed and --tile-size are shared).
      {"bands", "--bands"}};
  return m;
}
const char* const kLayerFlagKeys[] = {"type", "weight", "K", "a", "impulses", "F0", "F0_max", "omega0", "omega0_max"};

[[noreturn]] void fail(const std::string& message) { throw CommandError(message); }

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double parseNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) fail(flag + ": expected a number, got '" + text + "'");
  if (!std::isfinite(v)) fail(flag + ": must be a finite number, got '" + text + "'");
  return v;
}

// As JSON: integers stay integers, so messages quote the value as the user wrote it.
json numberJson(const std::string& flag, const std::string& text) {
  const double v = parseNumber(flag, text);
  const bool integer = text.find_first_not_of("+-0123456789") == std::string::npos && std::fabs(v) < 9e15;
  return integer ? json(int64_t(v)) : json(v);
}

uint64_t parseUnsigned(const std::string& flag, const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 10)
    fail(flag + ": expected an integer in [0, 4294967295], got '" + text + "'");
  const uint64_t v = std::stoull(text);
  if (v > 0xFFFFFFFFull) fail(flag + ": expected an integer in [0, 4294967295], got '" + text + "'");
  return v;
}

void parseSize(const std::string& text, int& w, int& h) {
  const std::string usage = "--size: expected N or WxH (e.g. 512 or 640x480), got '" + text + "'";
  const std::size_t x = text.find_first_of("xX");
  auto side = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) fail(usage);
    const long v = std::stol(s);
    if (v < 1 || v > kMaxSide)
      fail("--size: each side must lie in [1, " + std::to_string(kMaxSide) + "], got " + s);
    return int(v);
  };
  if (x == std::string::npos) {
    w = h = side(text);
  } else {
    w = side(text.substr(0, x));
    h = side(text.substr(x + 1));
  }
  const long long total = (long long)w * h;
  if (total > kMaxPixels)
    fail("--size: " + std::to_string(w) + "x" + std::to_string(h) + " is " + std::to_string(total) +
         " pixels, more than the limit of " + std::to_string(kMaxPixels) + " (8192x8192)");
}

void parseOrigin(const std::string& text, double& ox, double& oy) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) fail("--origin: expected x,y (e.g. 0,0), got '" + text + "'");
  ox = parseNumber("--origin", text.substr(0, comma));
  oy = parseNumber("--origin", text.substr(comma + 1));
}

// Merges the value flags into the spec JSON (flags win) and returns the merged document.
json mergeFlags(const NoiseOptions& o, json spec) {
  auto given = [&](const char* key) { return o.values.count(key) != 0; };
  auto value = [&](const char* key) { return o.values.at(key); };
  auto flag = [&](const char* key) { return flagOfKey().at(key); };

  // Global flags.
  if (given("mode")) spec["mode"] = value("mode");
  if (given("seed")) spec["seed"] = parseUnsigned(flag("seed"), value("seed"));
  if (given("period")) spec["period"] = parseUnsigned(flag("period"), value("period"));
  if (given("tile_size")) spec["tile_size"] = numberJson(flag("tile_size"), value("tile_size"));
  if (given("cutoff")) spec["cutoff"] = numberJson(flag("cutoff"), value("cutoff"));
  if (o.window) spec["window"] = o.window > 0;
  if (o.stratified) spec["stratified"] = o.stratified > 0;
  for (const char* k : {"frequency", "octaves", "lacunarity", "gain", "radius", "bands"})
    if (given(k)) spec[k] = numberJson(flag(k), value(k));
  if (given("fractal")) spec["fractal"] = value("fractal");
  if (given("output")) spec["output"] = value("output");
  if (given("profile")) spec["profile"] = value("profile");

  std::string firstLayerFlag;
  for (const char* k : kLayerFlagKeys)
    if (given(k) && firstLayerFlag.empty()) firstLayerFlag = flag(k);
  if (firstLayerFlag.empty()) return spec;

  // Layer flags: into the only layer, wherever the spec wrote it.
  json* layer = &spec;
  if (spec.contains("layers")) {
    json& layers = spec["layers"];
    if (!layers.is_array() || layers.size() != 1)
      fail(firstLayerFlag + ": layer flags need a single-layer spec, but '" + o.spec + "' has " +
           (layers.is_array() ? std::to_string(layers.size()) : std::string("no valid")) + " layers");
    layer = &layers[0];
    if (!layer->is_object()) return spec;  // the parser reports it with its pointer
  }
  json& L = *layer;
  if (given("type")) L["type"] = value("type");
  const std::string type = L.contains("type") && L["type"].is_string() ? L["type"].get<std::string>() : "anisotropic";
  const bool sector = type == "sector";
  for (const char* k : {"weight", "K", "a", "impulses"})
    if (given(k)) L[k] = numberJson(flag(k), value(k));

  // F0 and omega0 are numbers, or [min, max] for sectors; --*-max set the max.
  auto band = [&](const char* key, const char* maxKey) {
    if (!sector) {
      if (given(maxKey)) fail(flag(maxKey) + ": only for --type sector (this layer is " + type + ")");
      if (L.contains(key) && L[key].is_array() && !L[key].empty()) L[key] = json(L[key][0]);  // type changed
      if (given(key)) L[key] = numberJson(flag(key), value(key));
      return;
    }
    if (L.contains(key) && L[key].is_number()) L[key] = json::array({L[key], L[key]});  // type changed
    if (given(key) || given(maxKey)) {
      if (!L.contains(key) || !L[key].is_array() || L[key].size() != 2) {
        // A range from flags alone: a missing end equals the other one.
        const char* k = given(key) ? key : maxKey;
        const json v = numberJson(flag(k), value(k));
        L[key] = json::array({v, v});
      }
      if (given(key)) L[key][0] = numberJson(flag(key), value(key));
      if (given(maxKey)) L[key][1] = numberJson(flag(maxKey), value(maxKey));
    }
  };
  band("F0", "F0_max");
  if (type == "isotropic") {
    if (given("omega0") || given("omega0_max"))
      fail(flag(given("omega0") ? "omega0" : "omega0_max") +
           ": an isotropic layer has no orientation (it is uniform on [0, 2 pi))");
    L.erase("omega0");  // e.g. an anisotropic spec turned isotropic by --type
  } else {
    band("omega0", "omega0_max");
  }
  return spec;
}

// Names the flag responsible for a spec error, or "" if it came from the spec file.
std::string flagForPointer(const NoiseOptions& o, const std::string& pointer, bool singleLayerInArray) {
  std::string p = pointer;
  if (singleLayerInArray && p.rfind("/layers/0", 0) == 0) p = p.substr(9);
  if (p.empty() || p[0] != '/') return "";
  const std::size_t slash = p.find('/', 1);
  std::string key = p.substr(1, slash == std::string::npos ? std::string::npos : slash - 1);
  const std::string rest = slash == std::string::npos ? "" : p.substr(slash);
  std::vector<std::string> keys;
  if (key == "F0" || key == "omega0") {
    if (rest != "/1") keys.push_back(key);
    if (rest != "/0") keys.push_back(key + "_max");
  } else {
    keys.push_back(key);
  }
  if (key == "window" || key == "stratified") {
    const bool given = (key == "window" ? o.window : o.stratified) != 0;
    return o.spec.empty() || given ? "--" + key : "";
  }
  std::string flags;
  for (const std::string& k : keys) {
    const auto f = flagOfKey().find(k);
    if (f == flagOfKey().end()) continue;
    if (o.spec.empty() || o.values.count(k)) flags += (flags.empty() ? "" : "/") + f->second;
  }
  return flags;
}

// The spec after flags: a Gabor noise, a Perlin one ("type": "perlin"), a sparse
// convolution one ("type": "sparse_convolution") or a wavelet one ("type": "wavelet").
struct EffectiveSpec {
  bool perlin = false, sparse = false, wavelet = false;
  gabor::NoiseParams gabor;
  gabor::PerlinParams perlinParams;
  gabor::SparseConvolutionParams sparseParams;
  gabor::WaveletParams waveletParams;
};

EffectiveSpec effectiveParams(const NoiseOptions& o) {
  json spec = json::object();
  if (!o.spec.empty()) {
    try {
      spec = config::readJsonFile(o.spec);
    } catch (const config::ConfigError& e) {
      fail(e.what());
    }
    if (!spec.is_object()) {
      try {
        config::parseNoiseSpec(spec);
      } catch (const config::ConfigError& e) {
        fail(o.spec + ": " + e.what());
      }
    }
  }
  const bool singleLayerInArray =
      spec.contains("layers") && spec["layers"].is_array() && spec["layers"].size() == 1;
  const json merged = mergeFlags(o, spec);
  try {
    EffectiveSpec e;
    e.perlin = config::isPerlinSpec(merged);
    e.sparse = config::isSparseConvolutionSpec(merged);
    e.wavelet = config::isWaveletSpec(merged);
    if (e.perlin) e.perlinParams = config::parsePerlinSpec(merged);
    else if (e.sparse) e.sparseParams = config::parseSparseConvolutionSpec(merged);
    else if (e.wavelet) e.waveletParams = config::parseWaveletSpec(merged);
    else e.gabor = config::parseNoiseSpec(merged);
    return e;
  } catch (const config::ConfigError& e) {
    const std::string flag = flagForPointer(o, e.pointer(), singleLayerInArray);
    std::string what = e.what();
    const std::size_t colon = what.find(": ");
    if (!flag.empty()) fail(flag + ": " + (colon == std::string::npos ? what : what.substr(colon + 2)));
    fail(o.spec.empty() ? what : o.spec + ": " + what);
  }
}

std::string stemPath(const std::string& path) {
  const std::filesystem::path p(path);
  return (p.parent_path() / p.stem()).string();
}

// Display mapping from the spec: 0.5 + 0.5 n / (3 sigma), clamped to [0, 1] by the writer;
// the other outputs as texture slots map them: phase (-pi, pi] -> [0, 1), a phasor
// profile [-1, 1] -> [0, 1], intensity [0, 3 sigma] -> [0, 1].
io::Image displayImage(const io::Image& noise, double sigma, gabor::NoiseOutput output) {
  io::Image img(noise.width, noise.height, {"Y"});
  double scale = sigma > 0.0 ? 0.5 / (3.0 * sigma) : 0.0, offset = 0.5;
  if (output == gabor::NoiseOutput::Phase) scale = 0.5 / M_PI;
  if (output == gabor::NoiseOutput::Phasor) scale = 0.5;
  if (output == gabor::NoiseOutput::Intensity) scale = sigma > 0.0 ? 1.0 / (3.0 * sigma) : 0.0, offset = 0.0;
  for (std::size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float(offset + noise.pixels[i] * scale);
  return img;
}

// log10 of the PSD over the decades below its maximum. Three decades show the lobes of the
// spectrum; more would mostly show the raw periodogram's leakage (the image edges are not
// periodic, so every lobe smears along the axes as sinc^2, falling only as 1/k^2).
constexpr double kDisplayDecades = 3.0;
io::Image spectrumDisplay(const io::Image& psd) {
  float peak = 0.0f;
  for (float v : psd.pixels) peak = std::max(peak, v);
  io::Image img(psd.width, psd.height, {"Y"});
  if (!(peak > 0.0f)) return img;
  const double hi = std::log10(double(peak)), lo = hi - kDisplayDecades;
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const double v = psd.pixels[i] > 0.0f ? std::log10(double(psd.pixels[i])) : lo;
    img.pixels[i] = float((v - lo) / (hi - lo));
  }
  return img;
}

void runNoise(const NoiseOptions& o) {
  int W = 0, H = 0;
  parseSize(o.size, W, H);
  if (!(o.scale > 0.0) || !std::isfinite(o.scale))
    fail("--scale: must be a positive finite number of units per pixel, got " + fmt(o.scale));
  double ox = 0.0, oy = 0.0;
  parseOrigin(o.origin, ox, oy);
  const double extent = std::max(std::fabs(ox), std::fabs(oy)) + double(std::max(W, H)) * o.scale;
  if (!(extent <= kMaxCoordinate))
    fail("--origin/--scale: sample positions reach " + fmt(extent) + " units; keep them within +-" +
         fmt(kMaxCoordinate) + " (float precision)");
  if (o.threads < 0 || o.threads > 1024) fail("--threads: must lie in [1, 1024], got " + std::to_string(o.threads));

  const EffectiveSpec spec = effectiveParams(o);
  const gabor::NoiseParams& params = spec.gabor;
  if (o.printSpec) {
    const json printed = spec.perlin   ? config::toJson(spec.perlinParams)
                         : spec.sparse  ? config::toJson(spec.sparseParams)
                         : spec.wavelet ? config::toJson(spec.waveletParams)
                                        : config::toJson(params);
    std::printf("%s\n", printed.dump(2).c_str());
    return;
  }

  std::string ext = std::filesystem::path(o.output).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".exr" && ext != ".png") fail("--output: must end in .exr or .png, got '" + o.output + "'");
  const std::string stem = stemPath(o.output);
  const std::string exrPath = ext == ".exr" ? o.output : "", pngPath = stem + ".png";
  try {
    io::requireParentDirectory(o.output);  // fail before the work, not after it
  } catch (const io::IoError& e) {
    fail(e.what());
  }

  // Comparison noises: their 2D noise unfiltered (Perlin: every octave; wavelet: every
  // band of its 2D tile, where "projected" has nothing to act on), as for Gabor.
  std::unique_ptr<gabor::GaborNoise2D> gaborNoise;
  std::unique_ptr<gabor::PerlinNoise> perlin;
  std::unique_ptr<gabor::SparseConvolutionNoise> sparse;
  std::unique_ptr<gabor::WaveletNoise> wavelet;
  if (spec.perlin) perlin = std::make_unique<gabor::PerlinNoise>(spec.perlinParams);
  else if (spec.sparse) sparse = std::make_unique<gabor::SparseConvolutionNoise>(spec.sparseParams);
  else if (spec.wavelet) wavelet = std::make_unique<gabor::WaveletNoise>(spec.waveletParams);
  else gaborNoise = std::make_unique<gabor::GaborNoise2D>(params);
  const double sigma = perlin ? perlin->sigma() : sparse ? sparse->sigma() : wavelet ? wavelet->sigma() : gaborNoise->sigma();
  const double expectedVariance = perlin    ? perlin->variance()
                                  : sparse  ? sparse->variance()
                                  : wavelet ? wavelet->variance()
                                            : gaborNoise->variance();
  io::Image image(W, H, {"Y"});
  const int threads = o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency();
  const auto start = std::chrono::steady_clock::now();
  // TBB caps its workers at the core count unless told otherwise; --threads is obeyed
  // exactly (oversubscription is the user's choice).
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);
  arena.execute([&] {
    if (perlin) sampleNoiseImage(*perlin, W, H, o.scale, ox, oy, image.pixels.data());
    else if (sparse) sampleNoiseImage(*sparse, W, H, o.scale, ox, oy, image.pixels.data());
    else if (wavelet) sampleNoiseImage(*wavelet, W, H, o.scale, ox, oy, image.pixels.data());
    else sampleNoiseImage(*gaborNoise, W, H, o.scale, ox, oy, image.pixels.data());
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const SampleMoments moments = sampleMoments(image.pixels.data(), image.pixels.size());
  const double mean = moments.mean, variance = moments.variance;

  std::vector<std::string> written;
  try {
    // The spectrum before any file: if it cannot be had (no OpenImageIO module for its
    // FFT), the command fails having written nothing.
    io::Image psd;
    if (o.spectrum) psd = io::periodogram(image, o.scale);
    if (!exrPath.empty()) {
      io::writeImage(exrPath, image);
      written.push_back(exrPath);
    }
    io::writeImage(pngPath, displayImage(image, sigma, gaborNoise ? params.output : gabor::NoiseOutput::Value));
    written.push_back(pngPath);
    if (o.spectrum) {
      io::writeImage(stem + "_spectrum.exr", psd);
      io::writeImage(stem + "_spectrum.png", spectrumDisplay(psd));
      // Perlin and wavelet noise have no closed-form spectrum here: their analytic
      // column stays empty; sparse convolution noise's is lambda E[w^2] |H(f)|^2.
      std::unique_ptr<gabor::AnalyticSpectrum> analytic;
      // The other Gabor outputs are nonlinear in the noise: no closed form either.
      if (gaborNoise && params.output == gabor::NoiseOutput::Value)
        analytic = std::make_unique<gabor::AnalyticSpectrum>(params, /*exact=*/true);
      std::ostringstream csv;
      csv.precision(9);
      csv << "frequency,measured,analytic,samples\n";
      for (const io::RadialBin& b : io::radialAverage(psd, o.scale, std::max(1, std::min(W, H) / 2))) {
        csv << b.frequency << ',' << b.meanPsd << ',';
        if (analytic) csv << analytic->radial(b.frequency);
        if (sparse) csv << sparse->spectrum2D(b.frequency);  // radially symmetric: S(f) itself
        csv << ',' << b.samples << '\n';
      }
      io::writeTextFile(stem + "_spectrum.csv", csv.str());
      for (const char* s : {"_spectrum.exr", "_spectrum.png", "_spectrum.csv"}) written.push_back(stem + s);
    }
  } catch (const io::IoError& e) {
    fail(e.what());
  }

  if (!o.quiet) {
    std::string files;
    for (const std::string& f : written) files += (files.empty() ? "" : ", ") + f;
    // Perlin's and wavelet's are the variances their normalisations give (docs/NOISE.md),
    // not closed forms.
    if (gaborNoise && params.output != gabor::NoiseOutput::Value) {
      // Phase, intensity and phasor: their Gaussian-limit moments (noise/phasor.h).
      const gabor::OutputMoments m = gabor::outputMoments(params.output, params.profile, expectedVariance);
      std::printf("noise %dx%d (%s) in %.3f s (%d threads): mean %.6g, variance %.6g, Gaussian-limit mean %.6g, "
                  "variance %.6g -> %s\n",
                  W, H, gabor::toString(params.output), seconds, threads, mean, variance, m.mean, m.variance,
                  files.c_str());
    } else {
      std::printf("noise %dx%d in %.3f s (%d threads): mean %.6g, variance %.6g, %s variance %.6g -> %s\n", W, H,
                  seconds, threads, mean, variance, perlin || wavelet ? "expected" : "analytic", expectedVariance,
                  files.c_str());
    }
  }
}

}  // namespace

void addNoiseCommand(CLI::App& app) {
  auto o = std::make_shared<NoiseOptions>();
  CLI::App* cmd = app.add_subcommand(
      "noise",
      "Render a 2D Gabor noise image (or, with --type perlin / sparse_convolution / wavelet or such a spec, a comparison noise). Pixel (i, j) samples x = origin.x + (i + 0.5) scale, "
      "y = origin.y + (j + 0.5) scale; row j = 0 is the top of the image, so y grows downwards.");
  cmd->add_option("--spec", o->spec, "JSON noise spec (docs/NOISE_FORMAT.md); flags override it");
  auto value = [&](const char* flag, const char* key, const char* help) {
    cmd->add_option_function<std::string>(flag, [o, key](const std::string& v) { o->values[key] = v; }, help);
  };
  value("--mode", "mode", "classic | fast");
  value("--seed", "seed", "global seed offset (uint32)");
  value("--period", "period", "periodic noise with this many cells per tile side; 0 = off");
  value("--tile-size", "tile_size", "periodic noise with this period in units; 0 = off (wavelet: coefficients per tile side, even)");
  value("--cutoff", "cutoff", "envelope value (relative to K) at the truncation radius, in (0, 1)");
  cmd->add_flag_function("--window,!--no-window", [o](std::int64_t n) { o->window = n > 0 ? 1 : -1; },
                         "fast mode: C1 window on the kernel envelope");
  cmd->add_flag_function("--stratified,!--no-stratified", [o](std::int64_t n) { o->stratified = n > 0 ? 1 : -1; },
                         "fast mode: stratified impulse positions");
  value("--type", "type",
        "anisotropic | isotropic | sector (single-layer specs) | perlin | sparse_convolution | wavelet (comparison noises)");
  value("--weight", "weight", "layer weight");
  value("--K", "K", "kernel magnitude");
  value("--a", "a", "kernel bandwidth (1/units)");
  value("--F0", "F0", "principal frequency (cycles/unit); the minimum for a sector");
  value("--F0-max", "F0_max", "sector: maximum frequency");
  value("--omega0", "omega0", "orientation (radians); the minimum for a sector");
  value("--omega0-max", "omega0_max", "sector: maximum orientation");
  value("--impulses", "impulses", "expected impulses per kernel area (Gabor layers, sparse convolution)");
  value("--radius", "radius", "sparse convolution: kernel radius (units)");
  value("--frequency", "frequency", "Perlin: lattice cells per unit of the first octave; wavelet: coefficients per unit of band 0");
  value("--octaves", "octaves", "Perlin: octaves of the fractal sum, 1..32");
  value("--lacunarity", "lacunarity", "Perlin: frequency ratio of successive octaves, (1, 16]");
  value("--gain", "gain", "Perlin: amplitude ratio of successive octaves, (0, 1); wavelet: of successive bands, (0, 1]");
  value("--bands", "bands", "wavelet: bands of the sum, 1..24 (band b at frequency * 2^b)");
  value("--fractal", "fractal", "Perlin: fbm | turbulence");
  value("--signal", "output",
        "Gabor: which output: value (the paper's noise) | phase | intensity | phasor (Tricard et al. 2019)");
  value("--profile", "profile", "Gabor, --signal phasor: the phase's profile: sine | square | saw");
  cmd->add_option("--size", o->size, "N or WxH pixels")->capture_default_str();
  cmd->add_option("--scale", o->scale, "units per pixel")->capture_default_str();
  cmd->add_option("--origin", o->origin, "x,y of the image's top-left corner (units)")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "output .exr (plus a .png beside it) or .png")->capture_default_str();
  cmd->add_flag("--spectrum", o->spectrum, "also write <out>_spectrum.{png,exr,csv}");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)");
  cmd->add_flag("--print-spec", o->printSpec, "print the effective spec as JSON and exit");
  cmd->add_flag("--quiet", o->quiet, "no summary line");
  cmd->callback([o] { runNoise(*o); });
}

}  // namespace gt::app

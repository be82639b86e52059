// `gabortrace study filtering`: how well the anisotropic filtering of Sec. 5.2 does, and
// how it compares with the filtering other renderers use (issue 11). For each method
// (Gabor with Eq. 20-23, Perlin fBm with pbrt-v4 octave clamping, wavelet noise with
// band dropping) it renders one view (1) filtered at 1 spp, (2) unfiltered at 1, 4, 16,
// 64 spp, (3) an unfiltered reference of that method at high spp; writes every image, a
// CSV of RMSE / PSNR / FLIP against the method's reference and render time, a sweep of
// the filter width sigma, and a labelled montage with error heat maps.
// docs/FILTERING.md reports what it found.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_parse.h"
#include "app/commands.h"
#include "app/study_images.h"
#include "app/study_flip.h"
#include "imageio/atomic_file.h"
#include "imageio/compare.h"
#include "imageio/image.h"
#include "imageio/montage.h"
#include "render/film.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"
#include "texture/colormap.h"
#include "texture/noise_texture.h"

namespace gt::app {

void addStudySpectraCommand(CLI::App& study);  // `study spectra`, study_spectra.cpp

namespace {

// The built-in study scene: a large plane seen from a low camera pitched 30 degrees down
// (fov 50), so the top rows meet it at 5 degrees: footprints grow and stretch ~11x
// towards the top (the paper's Fig. 6), and no horizon or plane edge is in view (a
// geometric edge would measure edge aliasing, not texture filtering). The plane emits its
// texture and nothing lights it, so a pixel is exactly the filtered texture. Its colour
// map is linear, so the study measures the noise's filtering (Sec. 5.2); a curved map
// adds the error of the colour-map prefiltering (docs/FILTERING.md measures both).
const char* kTiltedPlane = R"({
  "description": "filtering study: an emissive plane with anisotropic + isotropic surface noise, low camera",
  "render": { "resolution": [320, 200], "spp": 1, "max_depth": 1 },
  "camera": { "look_at": { "from": [0, 1.2, 0], "to": [0, 0, -2.0785] }, "fov": 50 },
  "environment": { "color": 0 },
  "textures": {
    "stripes": {
      "noise": { "layers": [
        { "type": "anisotropic", "F0": 0.125, "omega0": 0.6, "a": 0.05, "impulses": 32 },
        { "type": "isotropic", "F0": 0.2, "a": 0.08, "impulses": 32, "weight": 0.6 } ] },
      "domain": "surface", "scale": 40, "direction": [1, 0, 0],
      "colormap": { "stops": [[0, [0.02, 0.03, 0.08]], [1, [1, 0.9, 0.7]]] } }
  },
  "materials": { "plane": { "type": "diffuse", "color": 0, "emission": 1, "slots": { "emission": "stripes" } } },
  "shapes": [ { "type": "quad", "size": [200, 200], "material": "plane",
                "transform": [ { "rotate": { "angle": -90, "axis": [1, 0, 0] } } ] } ]
})";

struct StudyOptions {
  std::string scene, out = "study_filtering";
  std::string referenceSpp = "1024", sppList = "1,4,16,64", sigmas = "0.25,0.35,0.5,0.7,1.0";
  std::string res, threads, pixelSigma = "0.5";
  std::string methods = "gabor,perlin,wavelet", flipPython;
  bool quiet = false;
};

struct Run {
  std::string name;
  bool filtered = false;
  float sigma = 0.0f;
  int spp = 1;
  double seconds = 0;
  io::ImageDifference diff;
  io::Image beauty;  // R, G, B
  std::string png;   // the sRGB preview written beside the EXR (FLIP's input)
  double flip = std::nan("");  // mean FLIP against the method's reference; NaN: not computed
};

// The scene with every procedural texture filtered (at width sigma) or not, and its
// colour map prefiltered (Hart et al.) or looked up at the filtered value.
scene::Scene withFiltering(const scene::Scene& base, bool filter, float sigma, bool prefilter = true) {
  scene::Scene s = base;
  for (auto& [name, desc] : s.textureSlots) {
    desc.noise.filter = filter;
    if (filter) desc.noise.filterWidth = sigma;
    desc.prefilter = prefilter;
  }
  return s;
}

// The comparison methods (issue 11): the same slots with their noise replaced. A Gabor
// slot's Perlin fBm and wavelet stand-ins start at half its highest F0 and add 4
// octaves / bands at gain 0.5, so their finest octave reaches ~2 F0max cycles per unit:
// the same scale of detail, aliasing at the same grazing angles. Slots that are not
// Gabor noise are left as they are. Each method is compared with its own reference.
const char* const kMethods[] = {"gabor", "perlin", "wavelet"};

scene::Scene withMethod(const scene::Scene& base, const std::string& method) {
  scene::Scene s = base;
  if (method == "gabor") return s;
  for (auto& [name, desc] : s.textureSlots) {
    tex::NoiseTextureDesc& n = desc.noise;
    if (n.kind != tex::NoiseKind::Gabor) continue;
    float f0 = 0.0f;
    for (const auto& layer : n.noise.layers) f0 = std::max(f0, layer.band.F0max);
    if (method == "perlin") {
      n.kind = tex::NoiseKind::Perlin;
      n.perlin = gabor::PerlinParams{};
      n.perlin.seed = n.noise.seed;
      n.perlin.frequency = 0.5f * f0;
      n.perlin.octaves = 4;
    } else {
      n.kind = tex::NoiseKind::Wavelet;
      n.wavelet = gabor::WaveletParams{};
      n.wavelet.seed = n.noise.seed;
      n.wavelet.frequency = 0.5f * f0;
      n.wavelet.bands = 4;
    }
  }
  return s;
}

std::vector<std::string> parseMethods(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string m;
  while (std::getline(ss, m, ',')) {
    if (std::find(std::begin(kMethods), std::end(kMethods), m) == std::end(kMethods))
      throw CommandError("--methods: unknown method '" + m + "' (the methods are gabor, perlin, wavelet)");
    if (std::find(out.begin(), out.end(), m) != out.end()) throw CommandError("--methods: '" + m + "' twice");
    out.push_back(m);
  }
  if (out.empty()) throw CommandError("--methods: give at least one of gabor, perlin, wavelet");
  return out;
}

// One method's renders: its reference, the filtered 1-spp render (with and without
// colour-map prefiltering), the unfiltered spp series and the filter-width sweep.
struct MethodRuns {
  std::string method;
  Run reference, plainMap;
  std::vector<Run> runs, sweep;  // runs: filtered 1 spp, then unfiltered at each spp
};

std::string flipText(double v) { return std::isnan(v) ? std::string() : fmt("%.5f", v); }

void run(const StudyOptions& o) {
  namespace fs = std::filesystem;
  scene::Scene base;
  const std::string sceneName = o.scene.empty() ? std::string("built-in tilted plane") : o.scene;
  try {
    base = o.scene.empty() ? scene::parseJsonScene(kTiltedPlane, "built-in tilted plane", ".") : scene::loadScene(o.scene);
  } catch (const std::exception& e) {
    throw CommandError(e.what());
  }
  if (base.textureSlots.empty())
    throw CommandError(sceneName + ": has no procedural textures (textures/noises) to filter");

  render::RenderOptions ro = render::optionsFromScene(base);
  // The built-in plane only emits: camera hits are the whole image, so no bounces.
  if (o.scene.empty()) ro.maxDepth = 0;
  if (!o.res.empty()) parseResolution("--res", o.res, ro.width, ro.height);
  if (!o.threads.empty()) ro.threads = int(parseInt("--threads", o.threads, 1, 1024));
  ro.progress = false;
  ro.pixelFilterSigma = float(parseReal("--pixel-sigma", o.pixelSigma));
  if (ro.pixelFilterSigma < 0.0f || ro.pixelFilterSigma > 16.0f)
    throw CommandError("--pixel-sigma: must lie in [0, 16] pixels (0: box filter)");
  const int refSpp = int(parseInt("--reference-spp", o.referenceSpp, 1, 1 << 16));
  const std::vector<int> spps = parseIntList("--spp", o.sppList, 1, 1 << 16);
  std::vector<float> sigmas;
  for (double s : parseRealList("--sigmas", o.sigmas)) {
    if (!(s > 0.0 && s <= 16.0)) throw CommandError("--sigmas: each width must lie in (0, 16] pixels");
    sigmas.push_back(float(s));
  }
  const std::vector<std::string> methods = parseMethods(o.methods);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (!fs::is_directory(o.out)) throw CommandError("--out: cannot create directory '" + o.out + "'");

  std::optional<tbb::global_control> limit;
  if (ro.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(ro.threads));

  const float defaultSigma = base.textureSlots.begin()->second.noise.filterWidth;
  std::vector<MethodRuns> all;
  for (const std::string& method : methods) {
    const scene::Scene ms = withMethod(base, method);
    const fs::path dir = fs::path(o.out) / method;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir)) throw CommandError("--out: cannot create directory '" + dir.string() + "'");
    auto renderOne = [&](const std::string& name, bool filtered, float sigma, int spp, bool prefilter = true) {
      render::RenderOptions r = ro;
      r.spp = spp;
      r.jitter = !(filtered && spp == 1);  // a filtered single sample belongs at the centre
      if (!o.quiet) std::fprintf(stderr, "study: %s %s ...\n", method.c_str(), name.c_str());
      render::RenderResult res;
      try {
        res = render::render(withFiltering(ms, filtered, sigma, prefilter), r);
      } catch (const gabor::ParamError& e) {
        throw CommandError(sceneName + ": the " + method + " stand-in noise: " + e.what());
      }
      const std::string png = render::writeOutputs(res, (dir / (name + ".exr")).string(), 0.0f);
      return Run{name, filtered, sigma, spp, res.seconds, {}, beautyOf(res), png, std::nan("")};
    };
    MethodRuns m;
    m.method = method;
    m.reference = renderOne("reference_" + std::to_string(refSpp) + "spp", false, 0.0f, refSpp);
    m.runs.push_back(renderOne("filtered_1spp", true, defaultSigma, 1));
    // The same without colour-map prefiltering: the map of the filtered value.
    m.plainMap = renderOne("filtered_1spp_no_prefilter", true, defaultSigma, 1, false);
    for (int spp : spps) m.runs.push_back(renderOne("unfiltered_" + std::to_string(spp) + "spp", false, 0.0f, spp));
    for (float s : sigmas) m.sweep.push_back(renderOne("filtered_1spp_sigma" + fmt("%.2f", s), true, s, 1));
    m.reference.diff = io::compareImages(m.reference.beauty, m.reference.beauty);
    for (auto* list : {&m.runs, &m.sweep})
      for (Run& r : *list) r.diff = io::compareImages(r.beauty, m.reference.beauty);
    m.plainMap.diff = io::compareImages(m.plainMap.beauty, m.reference.beauty);
    all.push_back(std::move(m));
  }

  // FLIP of every image against its method's reference, in one call of the helper.
  std::vector<Run*> scored;
  std::vector<std::pair<std::string, std::string>> pairs;
  for (MethodRuns& m : all) {
    std::vector<Run*> list = {&m.reference, &m.plainMap};
    for (Run& r : m.runs) list.push_back(&r);
    for (Run& r : m.sweep) list.push_back(&r);
    for (Run* r : list) scored.push_back(r), pairs.emplace_back(m.reference.png, r->png);
  }
  const std::string python = o.flipPython.empty() ? defaultFlipPython() : o.flipPython;
  std::string why;
  const auto flip = flipScores(python, pairs, (fs::path(o.out) / "flip.json").string(), why);
  if (flip)
    for (std::size_t i = 0; i < scored.size(); ++i) scored[i]->flip = (*flip)[i];
  else
    std::fprintf(stderr, "study: warning: FLIP skipped (column left empty): %s\n", why.c_str());

  // CSV: one row per render.
  std::ostringstream csv;
  csv << "method,name,filtered,sigma,spp,seconds,rmse,psnr,flip\n";
  for (const MethodRuns& m : all) {
    auto row = [&](const Run& r) {
      csv << m.method << ',' << r.name << ',' << (r.filtered ? 1 : 0) << ',' << r.sigma << ',' << r.spp << ','
          << r.seconds << ',' << r.diff.rmse << ',' << (std::isfinite(r.diff.psnr) ? r.diff.psnr : 999.0) << ','
          << flipText(r.flip) << '\n';
    };
    row(m.reference);
    for (const Run& r : m.runs) row(r);
    row(m.plainMap);
    for (const Run& r : m.sweep) row(r);
  }
  io::writeTextFile((fs::path(o.out) / "results.csv").string(), csv.str());

  // Montage: per method a row of images (filtered, unfiltered at each spp, reference)
  // over a row of error maps on one scale per method (each against its own reference).
  std::vector<io::MontageTile> tiles;
  int columns = 0;
  for (const MethodRuns& m : all) {
    double scale = 0;
    for (const Run& r : m.runs) scale = std::max(scale, 2.0 * r.diff.rmse);
    std::vector<const Run*> shown;
    for (const Run& r : m.runs) shown.push_back(&r);
    shown.push_back(&m.reference);
    columns = int(shown.size());
    for (const Run* r : shown) {
      std::string stats = r == &m.reference ? std::string("reference") : "RMSE " + fmt("%.4f", r->diff.rmse);
      if (r != &m.reference && !std::isnan(r->flip)) stats += "  FLIP " + fmt("%.3f", r->flip);
      tiles.push_back({display(r->beauty), m.method + " " + r->name + "\n" + stats + "  " + fmt("%.2f s", r->seconds)});
    }
    for (const Run* r : shown)
      tiles.push_back({heatMap(r->beauty, m.reference.beauty, scale > 0 ? scale : 1.0), m.method + " |error|\n0 .. " + fmt("%.3f", scale)});
  }
  io::writeImage((fs::path(o.out) / "montage.png").string(), io::montage(tiles, columns));

  if (!o.quiet) {
    std::printf("%-8s %-28s %8s %10s %8s %8s\n", "method", "render", "seconds", "RMSE", "PSNR", "FLIP");
    for (const MethodRuns& m : all) {
      auto line = [&](const Run& r) {
        std::printf("%-8s %-28s %8.2f %10.5f %8.2f %8s\n", m.method.c_str(), r.name.c_str(), r.seconds, r.diff.rmse,
                    r.diff.psnr, flipText(r.flip).c_str());
      };
      for (const Run& r : m.runs) line(r);
      line(m.plainMap);
      for (const Run& r : m.sweep) line(r);
      const Run* best = &m.sweep.front();
      for (const Run& r : m.sweep)
        if (r.diff.rmse < best->diff.rmse) best = &r;
      std::printf("%s reference: %d spp in %.2f s; best sigma %.2f (RMSE %.5f)\n", m.method.c_str(), refSpp,
                  m.reference.seconds, best->sigma, best->diff.rmse);
    }
    std::printf("results in %s\n", o.out.c_str());
  }
}

}  // namespace

void addStudyCommand(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "Measurement studies");
  study->require_subcommand(1);
  auto o = std::make_shared<StudyOptions>();
  CLI::App* cmd = study->add_subcommand(
      "filtering",
      "For each noise method (Gabor, Perlin fBm, wavelet), compare filtered noise at 1 spp with unfiltered noise at "
      "several spp against an unfiltered high-spp reference (RMSE, PSNR, FLIP); sweep the filter width; write "
      "images, results.csv and montage.png.");
  cmd->add_option("scene", o->scene, "scene with procedural textures; omitted: the built-in tilted plane")->type_name("FILE");
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--reference-spp", o->referenceSpp, "samples per pixel of the reference")->capture_default_str();
  cmd->add_option("--spp", o->sppList, "unfiltered sample counts, comma-separated")->capture_default_str();
  cmd->add_option("--sigmas", o->sigmas, "filter widths (pixels) to sweep at 1 spp, comma-separated")->capture_default_str();
  cmd->add_option("--pixel-sigma", o->pixelSigma,
                  "pixel filter of the sampled renders: a Gaussian of this sigma (pixels), 0 = box")
      ->capture_default_str();
  cmd->add_option("--methods", o->methods,
                  "noise methods to compare, comma-separated: gabor (the scene's own slots, Eq. 20-23 filtering), "
                  "perlin (fBm, octave clamping), wavelet (band dropping); each against its own reference")
      ->capture_default_str();
  cmd->add_option("--flip-python", o->flipPython,
                  "Python with flip-evaluator for FLIP (default: the repo's .venv from scripts/install-deps.sh); "
                  "missing: FLIP is skipped")
      ->type_name("PATH");
  cmd->add_option("--res", o->res, "resolution (default: the scene's)")->type_name("WxH");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")->type_name("N");
  cmd->add_flag("--quiet", o->quiet, "no progress or summary");
  cmd->callback([o] { run(*o); });
  addStudyModesCommand(*study);
  addStudySpectraCommand(*study);
  addStudyTexturesCommand(*study);
}

}  // namespace gt::app

// `gabortrace render`: load a scene (JSON, glTF/GLB, a mesh file) or the built-in
// default, render it with the path tracer and write a multichannel EXR plus a PNG
// preview. Flags override the scene's render settings, pbrt-style.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli_parse.h"
#include "app/commands.h"
#include "imageio/image.h"
#include "render/film.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace gt::app {

namespace {

struct RenderCommandOptions {
  std::string scene, output = "render.exr";
  std::string spp, maxDepth, threads, seed, res, crop, exposure, pixelSigma;
  bool quiet = false;
};

[[noreturn]] void fail(const std::string& message) { throw CommandError(message); }

// pbrt's --cropwindow: fractions of the image, x0 < x1 and y0 < y1 in [0, 1]; the
// pixels covered are [ceil(W x0), ceil(W x1)) x [ceil(H y0), ceil(H y1)).
render::PixelWindow parseCrop(const std::string& text, int w, int h) {
  const std::string usage = "--crop: expected x0,x1,y0,y1 as fractions of the image in [0,1], got '" + text + "'";
  std::vector<double> v;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = text.find(',', start);
    v.push_back(parseReal("--crop", text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 4) fail(usage);
  for (double f : v)
    if (f < 0.0 || f > 1.0) fail(usage);
  if (!(v[0] < v[1]) || !(v[2] < v[3])) fail("--crop: needs x0 < x1 and y0 < y1, got '" + text + "'");
  render::PixelWindow win{int(std::ceil(w * v[0])), int(std::ceil(w * v[1])), int(std::ceil(h * v[2])),
                          int(std::ceil(h * v[3]))};
  if (win.empty()) fail("--crop: '" + text + "' covers no pixel of a " + std::to_string(w) + "x" + std::to_string(h) + " image");
  return win;
}

void run(const RenderCommandOptions& o) {
  // Check the output before the (possibly long) render.
  std::filesystem::path out(o.output);
  std::string ext = out.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".exr") fail("-o: the output must be an .exr file (a .png preview is written beside it), got '" + o.output + "'");
  std::filesystem::path dir = out.parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    fail("-o: directory '" + dir.string() + "' does not exist");

  scene::Scene sc;
  std::vector<std::string> warnings;
  try {
    sc = o.scene.empty() ? scene::defaultScene() : scene::loadScene(o.scene, &warnings);
  } catch (const scene::SceneError& e) {
    fail(e.what());
  } catch (const std::exception& e) {
    fail((o.scene.empty() ? std::string("default scene") : o.scene) + ": " + e.what());
  }
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

  render::RenderOptions ro = render::optionsFromScene(sc);
  if (!o.spp.empty()) ro.spp = int(parseInt("--spp", o.spp, 1, 1 << 20));
  if (!o.maxDepth.empty()) ro.maxDepth = int(parseInt("--max-depth", o.maxDepth, 0, 1024));
  if (!o.seed.empty()) ro.seed = uint32_t(parseInt("--seed", o.seed, 0, 0x7FFFFFFF));
  if (!o.threads.empty()) ro.threads = int(parseInt("--threads", o.threads, 1, 1024));
  if (!o.res.empty()) parseResolution("--res", o.res, ro.width, ro.height);
  if (!o.crop.empty()) ro.crop = parseCrop(o.crop, ro.width, ro.height);
  if (!o.pixelSigma.empty()) {
    ro.pixelFilterSigma = float(parseReal("--pixel-sigma", o.pixelSigma));
    if (ro.pixelFilterSigma < 0.0f || ro.pixelFilterSigma > 16.0f) fail("--pixel-sigma: must lie in [0, 16] pixels (0: box)");
  }
  float exposure = sc.settings.exposure;
  if (!o.exposure.empty()) exposure = float(parseReal("--exposure", o.exposure));
  ro.progress = !o.quiet;

  // The process-wide limit also covers TBB work outside the renderer's arena.
  std::optional<tbb::global_control> limit;
  if (ro.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(ro.threads));

  render::RenderResult result;
  try {
    result = render::render(sc, ro);
  } catch (const std::exception& e) {
    fail((o.scene.empty() ? std::string("default scene") : o.scene) + ": " + e.what());
  }
  std::string png;
  try {
    png = render::writeOutputs(result, o.output, exposure);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (result.nonFiniteSamples > 0)
    std::fprintf(stderr, "warning: %llu NaN/Inf samples were discarded\n",
                 (unsigned long long)result.nonFiniteSamples);
  if (!o.quiet) {
    double samples = double(result.image.width) * result.image.height * ro.spp;
    std::fprintf(stderr, "rendered %dx%d, %d spp in %.2f s (%.2f Msamples/s): %s, %s\n", result.image.width,
                 result.image.height, ro.spp, result.seconds, samples / result.seconds * 1e-6, o.output.c_str(),
                 png.c_str());
  }
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Path-trace a scene (.json scene file, .gltf/.glb model, .obj/.ply/.off/.stl mesh; the built-in "
      "default scene when none is given) into a multichannel EXR (beauty R,G,B + albedo, normal, "
      "depth, position, footprint layers) and an sRGB PNG preview beside it.");
  cmd->add_option("scene", o->scene, "scene file; omitted: the built-in default scene")->type_name("FILE");
  cmd->add_option("-o,--output", o->output, "output EXR (the PNG preview gets the same name)")->type_name("FILE")->capture_default_str();
  cmd->add_option("--spp", o->spp, "samples per pixel (default: the scene's)")->type_name("N");
  cmd->add_option("--max-depth", o->maxDepth, "maximum number of bounces (default: the scene's)")->type_name("N");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")->type_name("N");
  cmd->add_option("--seed", o->seed, "sampler seed (default: the scene's)")->type_name("N");
  cmd->add_option("--res", o->res, "resolution (default: the scene's)")->type_name("WxH");
  cmd->add_option("--crop", o->crop, "render only this window, given as fractions of the image (pbrt's --cropwindow)")->type_name("x0,x1,y0,y1");
  cmd->add_option("--exposure", o->exposure, "exposure of the PNG preview in stops (default: the scene's)")->type_name("EV");
  cmd->add_option("--pixel-sigma", o->pixelSigma, "pixel filter: Gaussian of this sigma in pixels; 0 or omitted: box")->type_name("S");
  cmd->add_flag("--quiet", o->quiet, "no progress bar or summary");
  cmd->callback([o] { run(*o); });
}

}  // namespace gt::app

// `gabortrace render`: load a scene (JSON, glTF/GLB, a mesh file) or the built-in
// default, render it with the path tracer and write a multichannel EXR plus a PNG
// preview. Flags override the scene's render settings, pbrt-style.
#include <CLI/CLI.hpp>
#include <signal.h>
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
#include "app/interrupt.h"
#include "app/memory_budget.h"
#include "app/render_outputs.h"
#include "app/render_window.h"
#include "imageio/content_hash.h"
#include "imageio/image.h"
#include "render/film.h"
#include "render/part_metadata.h"
#include "render/renderer.h"
#include "scene/animation.h"
#include "scene/scene_loader.h"

namespace gt::app {

namespace {

struct RenderCommandOptions {
  std::string scene, output = "render.exr";
  std::string spp, maxDepth, threads, seed, res, crop, pixelBounds, tile, exposure, pixelSigma, frames, animation;
  std::string progress = "bar", checkpoint, maxMemory;
  bool quiet = false, skipExisting = false, resume = false;
};

[[noreturn]] void fail(const std::string& message) { throw CommandError(message); }

// The output name of a sequence: one run of '#' in the file name, replaced by the
// zero-padded frame number (at least as many digits as there are #).
struct FramePattern {
  std::string prefix, suffix;
  int width = 0;  // 0: no '#' in the name
  std::string name(int frame) const {
    std::string digits = std::to_string(frame);
    if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), '0');
    return prefix + digits + suffix;
  }
};

FramePattern parsePattern(const std::string& output) {
  FramePattern p;
  const std::string file = std::filesystem::path(output).filename().string();
  const std::size_t first = file.find('#');
  if (first == std::string::npos) return p;
  const std::size_t end = file.find_first_not_of('#', first);
  const std::size_t runEnd = end == std::string::npos ? file.size() : end;
  if (file.find('#', runEnd) != std::string::npos)
    fail("-o: the output name '" + output + "' has more than one run of '#' (one run is the frame number)");
  const std::size_t offset = output.size() - file.size();
  p.prefix = output.substr(0, offset + first);
  p.suffix = output.substr(offset + runEnd);
  p.width = int(runEnd - first);
  return p;
}

// --frames: "first:last" (inclusive) or one frame "n"; frame numbers 0..1000000.
void parseFrames(const std::string& text, int& first, int& last) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    first = last = int(parseInt("--frames", text, 0, 1000000));
    return;
  }
  first = int(parseInt("--frames", text.substr(0, colon), 0, 1000000));
  last = int(parseInt("--frames", text.substr(colon + 1), 0, 1000000));
  if (first > last) fail("--frames: first frame " + std::to_string(first) + " is after last frame " + std::to_string(last));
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

  const FramePattern pattern = parsePattern(o.output);
  int firstFrame = 0, lastFrame = 0;
  if (!o.frames.empty()) {
    parseFrames(o.frames, firstFrame, lastFrame);
    if (pattern.width == 0)
      fail("--frames: the output name needs a run of '#' for the frame number (e.g. out_####.exr), got '" + o.output + "'");
  }

  scene::Scene sc;
  std::vector<std::string> warnings;
  scene::LoadOptions load;
  load.animation = o.animation;
  if (!o.frames.empty()) {
    load.fitFirst = firstFrame;  // the automatic camera and ground fit every frame rendered
    load.fitLast = lastFrame;
  }
  load.fitSceneRange = o.frames.empty() && pattern.width > 0;
  if (o.scene.empty() && !o.animation.empty()) fail("--animation: the built-in default scene has no glTF animations");
  try {
    sc = o.scene.empty() ? scene::defaultScene() : scene::loadScene(o.scene, &warnings, load);
  } catch (const scene::SceneError& e) {
    fail(e.what());
  } catch (const std::exception& e) {
    fail((o.scene.empty() ? std::string("default scene") : o.scene) + ": " + e.what());
  }
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

  render::RenderOptions ro = render::optionsFromScene(sc);
  if (!o.spp.empty()) ro.spp = int(parseInt("--spp", o.spp, 1, 1 << 20));
  if (!o.maxDepth.empty()) ro.maxDepth = int(parseInt("--max-depth", o.maxDepth, 1, 1024));  // as scenes' max_depth
  if (!o.seed.empty()) ro.seed = uint32_t(parseInt("--seed", o.seed, 0, 0x7FFFFFFF));
  if (!o.threads.empty()) ro.threads = int(parseInt("--threads", o.threads, 1, 1024));
  if (!o.res.empty()) parseResolution("--res", o.res, ro.width, ro.height);
  if (int(!o.crop.empty()) + int(!o.pixelBounds.empty()) + int(!o.tile.empty()) > 1)
    fail("--crop, --pixelbounds and --tile each choose the pixels to render: give one of them");
  if (!o.crop.empty()) ro.crop = parseCrop(o.crop, ro.width, ro.height);
  if (!o.pixelBounds.empty()) ro.crop = parsePixelBounds(o.pixelBounds, ro.width, ro.height);
  if (!o.tile.empty()) ro.crop = parseTile(o.tile, ro.width, ro.height);
  if (!o.pixelSigma.empty()) {
    ro.pixelFilterSigma = float(parseReal("--pixel-sigma", o.pixelSigma));
    if (ro.pixelFilterSigma < 0.0f || ro.pixelFilterSigma > 16.0f) fail("--pixel-sigma: must lie in [0, 16] pixels (0: box)");
  }
  float exposure = sc.settings.exposure;
  if (!o.exposure.empty()) exposure = float(parseReal("--exposure", o.exposure));
  if (o.progress != "bar" && o.progress != "json" && o.progress != "none")
    fail("--progress: expected bar, json or none, got '" + o.progress + "'");
  const bool json = o.progress == "json";
  ro.progress = !o.quiet && o.progress == "bar";
  ro.progressJson = json;
  const bool quiet = o.quiet || json;  // JSON lines replace the human summary

  // The scene's identity for the EXR header: a hash of every file it was read from.
  render::RenderIdentity identity;
  identity.sceneName = o.scene.empty() ? std::string("default") : o.scene;
  identity.exposure = exposure;
  try {
    identity.sceneHash = sc.inputFiles.empty() ? io::hashText("gabortrace built-in default scene")
                                               : io::hashFiles(sc.inputFiles);
  } catch (const std::exception& e) {
    fail(e.what());
  }

  // The film (14 float channels), a snapshot or resumed copy of it, and the preview.
  {
    const render::PixelWindow w = ro.crop.empty() ? render::PixelWindow{0, ro.width, 0, ro.height} : ro.crop;
    const double pixels = double(w.x1 - w.x0) * double(w.y1 - w.y0);
    const int copies = (o.checkpoint.empty() && !o.resume) ? 1 : 2;
    const double needed = pixels * (double(render::filmChannelNames().size()) * copies + 3.0) * sizeof(float);
    requireMemory(needed, parseMemoryBudget("--max-memory", o.maxMemory),
                  "the film of " + std::to_string(w.x1 - w.x0) + "x" + std::to_string(w.y1 - w.y0) + " pixels (" +
                      (o.res.empty() ? (o.scene.empty() ? std::string("the default scene") : o.scene) + "'s resolution"
                                     : "--res " + o.res) + ")",
                  "render it in parts (--tile I/N, then gabortrace assemble) or raise --max-memory");
  }

  // The process-wide limit also covers TBB work outside the renderer's arena.
  std::optional<tbb::global_control> limit;
  if (ro.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(ro.threads));

  const std::string sceneName = o.scene.empty() ? std::string("default scene") : o.scene;
  const bool animated = scene::isAnimated(sc);
  const bool sequence = pattern.width > 0;
  if (!o.frames.empty() && !animated) fail("--frames: " + sceneName + " is not animated");
  if (sequence && o.frames.empty()) {
    // '#' without --frames: the scene's own frame range.
    if (!animated) fail("-o: '" + o.output + "' has a '#' frame number but " + sceneName + " is not animated (give a plain name)");
    firstFrame = sc.animation.firstFrame;
    lastFrame = sc.animation.lastFrame;
  }

  RenderOutputs outputs(ro, identity, exposure, {o.skipExisting, o.resume, json, quiet});
  // Signals stop the render taking tiles; what is done is written, marked incomplete.
  InterruptScope interrupts;
  ro.cancel = &InterruptScope::requested();
  const double checkpointSeconds = o.checkpoint.empty() ? 0.0 : parseReal("--checkpoint", o.checkpoint) * 60.0;
  if (!o.checkpoint.empty() && !(checkpointSeconds > 0.0 && checkpointSeconds <= 1e8))
    fail("--checkpoint: expected minutes > 0, got '" + o.checkpoint + "'");
  // Sets up `options` for one output: resume state and checkpoints. False: skip it.
  auto prepare = [&](render::RenderOptions& options, RenderOutputs::Plan& plan, const std::string& exr, int frame) {
    plan = outputs.plan(exr, frame);
    if (plan.start == RenderOutputs::Start::Skip) return false;
    const bool resume = plan.start == RenderOutputs::Start::Resume;
    if (resume) options.tileSize = plan.tiles.tileSize;  // tile size does not change a pixel
    options.resumeImage = resume ? &plan.image : nullptr;
    options.resumeTiles = resume ? &plan.tiles : nullptr;
    options.checkpointSeconds = checkpointSeconds;
    options.onCheckpoint = checkpointSeconds > 0 ? outputs.checkpointWriter(exr, frame) : nullptr;
    return true;
  };
  auto interrupted = [&] {
    const int sig = InterruptScope::signalNumber();
    return CommandExit(130, std::string("stopped by ") + (sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "SIGINT"));
  };

  if (!sequence) {
    // A still of an animated scene shows its first frame.
    const int frame = animated ? sc.animation.firstFrame : 0;
    RenderOutputs::Plan plan;
    if (!prepare(ro, plan, o.output, frame)) return;
    render::RenderResult result;
    try {
      if (animated) scene::applyFrame(sc, sc.animation.timeOfFrame(float(sc.animation.firstFrame)));
      result = render::render(sc, ro);
    } catch (const std::exception& e) {
      fail(sceneName + ": " + e.what());
    }
    if (!outputs.write(result, o.output, frame, "") || InterruptScope::requested()) throw interrupted();
    return;
  }

  // One Embree scene for all frames, refitted as meshes deform.
  const int count = lastFrame - firstFrame + 1;
  std::unique_ptr<render::SequenceRenderer> frames;
  try {
    frames = std::make_unique<render::SequenceRenderer>(sc, ro);
  } catch (const std::exception& e) {
    fail(sceneName + ": " + e.what());
  }
  for (int f = firstFrame; f <= lastFrame; ++f) {
    if (InterruptScope::requested()) throw interrupted();
    const std::string exr = pattern.name(f);
    RenderOutputs::Plan plan;
    if (!prepare(frames->options(), plan, exr, f)) continue;
    render::RenderResult result;
    try {
      result = frames->renderFrame(float(f));
    } catch (const std::exception& e) {
      fail(sceneName + ": frame " + std::to_string(f) + ": " + e.what());
    }
    const std::string what =
        "frame " + std::to_string(f) + " (" + std::to_string(f - firstFrame + 1) + "/" + std::to_string(count) + "): ";
    if (!outputs.write(result, exr, f, what)) throw interrupted();
  }
  if (InterruptScope::requested()) throw interrupted();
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
  cmd->add_option("--crop", o->crop,
                  "render only this window, given as fractions of the image (pbrt's --cropwindow); the EXR's data "
                  "window is the crop inside the full display window")
      ->type_name("x0,x1,y0,y1");
  cmd->add_option("--pixelbounds", o->pixelBounds, "render only pixels [x0,x1) x [y0,y1) (pbrt's --pixelbounds)")
      ->type_name("x0,x1,y0,y1");
  cmd->add_option("--tile", o->tile,
                  "render tile I (0-based) of N equal bands of rows, for a job array; `gabortrace assemble` joins them")
      ->type_name("I/N");
  cmd->add_flag("--skip-existing", o->skipExisting,
                "skip an output that exists, reads back whole and was rendered with the same scene and settings");
  cmd->add_option("--max-memory", o->maxMemory,
                  "refuse a film larger than this (e.g. 16G; default: half of physical RAM) instead of running out")
      ->type_name("SIZE");
  cmd->add_flag("--resume", o->resume,
                "continue an incomplete render (interrupted, or a checkpoint) of the same scene and settings; "
                "the result is bit-identical to an uninterrupted render. A complete output is left as it is");
  cmd->add_option("--checkpoint", o->checkpoint,
                  "every this many minutes, write what is done as an incomplete render that --resume continues")
      ->type_name("MINUTES");
  cmd->add_option("--progress", o->progress,
                  "bar (on a terminal), json (one JSON object per line on stdout, for farm managers) or none")
      ->type_name("MODE")
      ->capture_default_str();
  cmd->add_option("--exposure", o->exposure, "exposure of the PNG preview in stops (default: the scene's)")->type_name("EV");
  cmd->add_option("--pixel-sigma", o->pixelSigma, "pixel filter: Gaussian of this sigma in pixels; 0 or omitted: box")->type_name("S");
  cmd->add_option("--frames", o->frames,
                  "render frames first..last (inclusive) of the scene's animation, or one frame n; the output name "
                  "needs a run of # for the zero-padded frame number (out_####.exr). A # name without --frames "
                  "renders the scene's own frame range")
      ->type_name("FIRST:LAST");
  cmd->add_option("--animation", o->animation,
                  "the glTF animation clip that plays, by name or index (default: the first clip alone); in a JSON "
                  "scene, for gltf shapes without their own \"animation\"")
      ->type_name("NAME|INDEX");
  cmd->add_flag("--quiet", o->quiet, "no progress bar or summary");
  cmd->callback([o] { run(*o); });
}

}  // namespace gt::app

// `gabortrace study textures`: image textures filtered through OpenImageIO's
// TextureSystem (MIP maps, anisotropic filter, from the ray differentials' uv footprint)
// against bilinear lookups (issue 10, item 5). Renders one view filtered and bilinear at
// each sample count and a bilinear high-spp reference (the pixel's box average of the
// texture); writes every image, results.csv (RMSE, PSNR, seconds), summary.md and a
// labelled montage with error maps. docs/FILTERING.md reports what it found.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_parse.h"
#include "app/commands.h"
#include "app/study_images.h"
#include "imageio/atomic_file.h"
#include "imageio/compare.h"
#include "imageio/image.h"
#include "imageio/montage.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"
#include "texture/colormap.h"

namespace gt::app {
namespace {

// The built-in study scene: the filtering study's low camera over a large plane (the
// top rows meet it at 5 degrees, footprints stretch ~11x), no horizon or plane edge in
// view. The plane emits its image texture and nothing lights it, so a pixel is exactly
// the filtered texture through the emissive path; the base colour path runs the same
// lookup (tests/render/filtered_textures_test.cpp).
const char* kGrazingPlane = R"({
  "description": "texture filtering study: an emissive plane with an image texture, low camera",
  "render": { "resolution": [320, 200], "spp": 1, "max_depth": 1 },
  "camera": { "look_at": { "from": [0, 1.2, 0], "to": [0, 0, -2.0785] }, "fov": 50 },
  "environment": { "color": 0 },
  "materials": { "plane": { "type": "diffuse", "color": 0, "emission": 1 } },
  "shapes": [ { "type": "quad", "size": [200, 200], "material": "plane",
                "transform": [ { "rotate": { "angle": -90, "axis": [1, 0, 0] } } ] } ]
})";

// The texture: a 128 x 128 checkerboard of 16-texel squares, warm and dark blue, with a
// one-texel light grid line along every square's edge, repeated every 2 units of the
// plane (KHR_texture_transform scale 100 over its 200-unit uv range). Squares shrink
// below a pixel towards the top of the image: the bilinear lookups alias there.
scene::Texture studyTexture() {
  scene::Texture t;
  t.name = "built-in checkerboard";
  t.width = t.height = 128;
  t.channels = 3;
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      const bool line = x % 16 == 0 || y % 16 == 0;
      const bool warm = ((x / 16) + (y / 16)) % 2 == 0;
      const float c[3] = {line ? 0.9f : warm ? 0.8f : 0.03f, line ? 0.9f : warm ? 0.55f : 0.06f,
                          line ? 0.9f : warm ? 0.25f : 0.2f};
      t.pixels.insert(t.pixels.end(), c, c + 3);
    }
  return t;
}

struct TexturesOptions {
  std::string scene, out = "study_textures";
  std::string referenceSpp = "256", sppList = "1,4,16", res, threads, pixelSigma = "0";
  bool quiet = false;
};

struct Run {
  std::string name;
  bool filtered = false;
  int spp = 1;
  double seconds = 0;
  io::ImageDifference diff;
  io::Image beauty;  // R, G, B
};

scene::Scene builtInScene() {
  scene::Scene s = scene::parseJsonScene(kGrazingPlane, "built-in grazing plane", ".");
  s.textures.push_back(studyTexture());
  for (scene::Material& m : s.materials)
    if (m.name == "plane") {
      m.emissiveMap.texture = 0;
      m.emissiveMap.scale = Imath::V2f(100, 100);
    }
  return s;
}

void run(const TexturesOptions& o) {
  namespace fs = std::filesystem;
  scene::Scene base;
  const std::string sceneName = o.scene.empty() ? std::string("built-in grazing plane") : o.scene;
  try {
    base = o.scene.empty() ? builtInScene() : scene::loadScene(o.scene);
  } catch (const std::exception& e) {
    throw CommandError(e.what());
  }
  if (base.textures.empty()) throw CommandError(sceneName + ": has no image textures to filter");

  render::RenderOptions ro = render::optionsFromScene(base);
  if (o.scene.empty()) ro.maxDepth = 0;  // the plane only emits: camera hits are the image
  if (!o.res.empty()) parseResolution("--res", o.res, ro.width, ro.height);
  if (!o.threads.empty()) ro.threads = int(parseInt("--threads", o.threads, 1, 1024));
  ro.progress = false;
  ro.pixelFilterSigma = float(parseReal("--pixel-sigma", o.pixelSigma));
  if (ro.pixelFilterSigma < 0.0f || ro.pixelFilterSigma > 16.0f)
    throw CommandError("--pixel-sigma: must lie in [0, 16] pixels (0: box filter)");
  const int refSpp = int(parseInt("--reference-spp", o.referenceSpp, 1, 1 << 16));
  const std::vector<int> spps = parseIntList("--spp", o.sppList, 1, 1 << 16);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (!fs::is_directory(o.out)) throw CommandError("--out: cannot create directory '" + o.out + "'");

  std::optional<tbb::global_control> limit;
  if (ro.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(ro.threads));

  auto renderOne = [&](bool filtered, int spp) {
    const std::string name = std::string(filtered ? "filtered_" : "bilinear_") + std::to_string(spp) + "spp";
    render::RenderOptions r = ro;
    r.spp = spp;
    r.jitter = !(filtered && spp == 1);  // a filtered single sample belongs at the pixel centre
    scene::Scene s = base;
    s.settings.textureFilter = filtered ? scene::TextureFilter::Anisotropic : scene::TextureFilter::Bilinear;
    if (!o.quiet) std::fprintf(stderr, "study: %s ...\n", name.c_str());
    const render::RenderResult res = render::render(s, r);
    render::writeOutputs(res, (fs::path(o.out) / (name + ".exr")).string(), 0.0f);
    return Run{name, filtered, spp, res.seconds, {}, beautyOf(res)};
  };

  Run reference = renderOne(false, refSpp);
  reference.name = "reference_bilinear_" + std::to_string(refSpp) + "spp";
  std::vector<Run> runs;
  for (int spp : spps) {
    runs.push_back(renderOne(true, spp));
    runs.push_back(renderOne(false, spp));
  }
  reference.diff = io::compareImages(reference.beauty, reference.beauty);
  for (Run& r : runs) r.diff = io::compareImages(r.beauty, reference.beauty);

  std::ostringstream csv;
  csv << "name,filter,spp,seconds,rmse,psnr\n";
  auto row = [&](const Run& r) {
    csv << r.name << ',' << (r.filtered ? "anisotropic" : "bilinear") << ',' << r.spp << ',' << r.seconds << ','
        << r.diff.rmse << ',' << (std::isfinite(r.diff.psnr) ? r.diff.psnr : 999.0) << '\n';
  };
  row(reference);
  for (const Run& r : runs) row(r);
  io::writeTextFile((fs::path(o.out) / "results.csv").string(), csv.str());

  std::ostringstream md;
  md << "# Texture filtering study\n\n"
     << "Scene: " << sceneName << ", " << ro.width << "x" << ro.height << ", pixel filter "
     << (ro.pixelFilterSigma > 0 ? "Gaussian sigma " + fmt("%.2f", ro.pixelFilterSigma) : std::string("box"))
     << ". Reference: bilinear lookups at " << refSpp << " spp (" << fmt("%.2f", reference.seconds)
     << " s). Filtered: OpenImageIO TextureSystem, MIP-mapped, anisotropic, from the ray differentials' uv "
        "footprint; at 1 spp its one sample is at the pixel centre.\n\n"
     << "| render | filter | spp | seconds | RMSE | PSNR (dB) |\n|---|---|---:|---:|---:|---:|\n";
  for (const Run& r : runs)
    md << "| " << r.name << " | " << (r.filtered ? "anisotropic" : "bilinear") << " | " << r.spp << " | "
       << fmt("%.3f", r.seconds) << " | " << fmt("%.5f", r.diff.rmse) << " | " << fmt("%.2f", r.diff.psnr) << " |\n";
  io::writeTextFile((fs::path(o.out) / "summary.md").string(), md.str());

  // Montage: every render and the reference, error maps below on one scale.
  double scale = 0;
  for (const Run& r : runs) scale = std::max(scale, 2.0 * r.diff.rmse);
  if (!(scale > 0)) scale = 1.0;
  std::vector<const Run*> shown;
  for (const Run& r : runs) shown.push_back(&r);
  shown.push_back(&reference);
  std::vector<io::MontageTile> tiles;
  for (const Run* r : shown)
    tiles.push_back({display(r->beauty), r->name + "\n" +
                                             (r == &reference ? std::string("reference")
                                                              : "RMSE " + fmt("%.4f", r->diff.rmse)) +
                                             "  " + fmt("%.2f s", r->seconds)});
  for (const Run* r : shown) tiles.push_back({heatMap(r->beauty, reference.beauty, scale), "|error|\n0 .. " + fmt("%.3f", scale)});
  io::writeImage((fs::path(o.out) / "montage.png").string(), io::montage(tiles, int(shown.size())));

  if (!o.quiet) {
    std::printf("%-26s %8s %10s %8s\n", "render", "seconds", "RMSE", "PSNR");
    for (const Run& r : runs) std::printf("%-26s %8.3f %10.5f %8.2f\n", r.name.c_str(), r.seconds, r.diff.rmse, r.diff.psnr);
    std::printf("reference: %d spp bilinear in %.2f s; results in %s\n", refSpp, reference.seconds, o.out.c_str());
  }
}

}  // namespace

void addStudyTexturesCommand(CLI::App& study) {
  auto o = std::make_shared<TexturesOptions>();
  CLI::App* cmd = study.add_subcommand(
      "textures",
      "Compare image textures filtered through OpenImageIO's TextureSystem (MIP maps, anisotropic) with bilinear "
      "lookups at each spp against a bilinear high-spp reference; write images, results.csv, summary.md and "
      "montage.png.");
  cmd->add_option("scene", o->scene, "scene with image textures; omitted: the built-in grazing plane")->type_name("FILE");
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--reference-spp", o->referenceSpp, "samples per pixel of the reference")->capture_default_str();
  cmd->add_option("--spp", o->sppList, "sample counts of the filtered and bilinear renders, comma-separated")
      ->capture_default_str();
  cmd->add_option("--pixel-sigma", o->pixelSigma, "pixel filter: a Gaussian of this sigma (pixels), 0 = box")
      ->capture_default_str();
  cmd->add_option("--res", o->res, "resolution (default: the scene's)")->type_name("WxH");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")->type_name("N");
  cmd->add_flag("--quiet", o->quiet, "no progress or summary");
  cmd->callback([o] { run(*o); });
}

}  // namespace gt::app

// Rendering a scene into a film: tiles scheduled with TBB, every pixel independent and
// seeded by its own coordinates, so the result is bit-identical for any thread count,
// tile size, tile order and crop. Entry point of the render layer.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "imageio/image.h"
#include "render/camera.h"
#include "render/embree_scene.h"
#include "scene/scene.h"

namespace gt::render {

struct PixelWindow {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // [x0,x1) x [y0,y1), full-image pixels
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

struct RenderResult;

// A render's tiles in order: tilesX x tilesY tiles of tileSize pixels over the window,
// row by row. done[i] != 0: tile i is in the image (every sample of its pixels).
struct TileProgress {
  int tileSize = 0, tilesX = 0, tilesY = 0;
  std::vector<uint8_t> done;
  int64_t count() const;
  bool complete() const { return count() == int64_t(done.size()); }
};

struct RenderOptions {
  int width = 640, height = 480;
  int spp = 16;
  int maxDepth = 8;
  uint32_t seed = 0;
  int tileSize = 32;
  int threads = 0;        // 0: all available
  PixelWindow crop;       // empty: the full image
  bool progress = true;   // progress bar on stderr (only if it is a terminal)
  bool progressJson = false;  // instead: JSON progress lines on stdout (render/progress.h)
  // false: every camera sample at the pixel centre instead of jittered over the pixel.
  // With filtered textures at 1 spp the centre is the estimate of the pixel's filtered
  // value; a jittered single sample adds the texture's variation within the pixel.
  bool jitter = true;
  // Pixel filter: 0 = box (samples uniform over the pixel); > 0 = a Gaussian of this
  // standard deviation in pixels around the pixel centre, importance-sampled (samples
  // drawn from it, equally weighted), the filter Eq. 17 of Lagae et al. assumes.
  float pixelFilterSigma = 0.0f;

  // Long renders. `cancel` (set by a signal handler) stops the render taking new tiles:
  // tiles in flight finish and the result is incomplete (RenderResult::tiles).
  const std::atomic<bool>* cancel = nullptr;
  // Every checkpointSeconds (> 0), one worker calls onCheckpoint with a snapshot of the
  // tiles finished so far (other workers go on meanwhile).
  double checkpointSeconds = 0;
  std::function<void(const RenderResult&)> onCheckpoint;
  // Resuming: the tiles marked done in resumeTiles are copied from resumeImage (a window
  // of the same size) instead of rendered; same tile size. Pixels depend only on their
  // own samples, so the result is bit-identical to an uninterrupted render.
  const io::Image* resumeImage = nullptr;
  const TileProgress* resumeTiles = nullptr;
};

// The settings a scene asks for (resolution, spp, depth, seed, tile size).
RenderOptions optionsFromScene(const scene::Scene& scene);

struct RenderResult {
  io::Image image;              // crop window size; channels: filmChannelNames()
  PixelWindow window;           // which pixels of the full image it holds
  uint64_t nonFiniteSamples = 0;  // NaN/Inf samples dropped before reaching the film
  double seconds = 0;       // everything: scene build, tracing, film
  double traceSeconds = 0;  // the tile loop alone (path tracing throughput)
  TileProgress tiles;       // which tiles the image holds; all of them unless cancelled
};

// Throws RenderError on invalid options or scenes Embree rejects.
RenderResult render(const scene::Scene& scene, const RenderOptions& options);

// Renders `scene` with an Embree scene the caller built from it (and updated after
// posing it): what image sequences use to keep one BVH across frames. `seconds`
// excludes building `embree`.
RenderResult render(const scene::Scene& scene, const EmbreeScene& embree, const RenderOptions& options);

// Frames of an animated scene with one Embree scene reused across them: each frame poses
// `scene` in place (scene::applyFrame), then builds the Embree scene (first frame) or
// updates it (refit, or rebuild by `mode`), then renders. Frame k rendered here is the
// image frame k rendered alone gives (tests/render/animation_render_test.cpp).
class SequenceRenderer {
 public:
  SequenceRenderer(scene::Scene& scene, const RenderOptions& options, RebuildMode mode = RebuildMode::Refit);
  ~SequenceRenderer();
  RenderResult renderFrame(float frame);  // at time frame / fps
  double lastUpdateSeconds() const { return updateSeconds_; }  // pose + BVH build/update
  RenderOptions& options() { return options_; }  // e.g. to resume one frame

 private:
  scene::Scene& scene_;
  RenderOptions options_;
  RebuildMode mode_;
  std::unique_ptr<EmbreeScene> embree_;
  double updateSeconds_ = 0;
};

// Primary visibility only (no shading): the distance to the first hit of each pixel
// centre's camera ray (infinity on a miss), row-major over the window, on the calling
// thread. What the renderer does before shading; the benchmark compares it with raw
// rtcIntersect1 on the same rays.
void primaryVisibility(const EmbreeScene& scene, const Camera& camera, const PixelWindow& window,
                       std::vector<float>& distances);

// Writes the multichannel EXR at exrPath and the sRGB PNG preview beside it (same
// name, .png); both atomically through gt::io::writeImage. Returns the PNG path.
std::string writeOutputs(const RenderResult& result, const std::string& exrPath, float exposureStops);

}  // namespace gt::render

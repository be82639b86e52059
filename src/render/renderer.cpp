#include "render/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>

#include "render/film.h"
#include "render/progress.h"

namespace gt::render {

int64_t TileProgress::count() const {
  int64_t n = 0;
  for (uint8_t d : done) n += d != 0;
  return n;
}

RenderOptions optionsFromScene(const scene::Scene& scene) {
  RenderOptions o;
  o.width = scene.settings.width;
  o.height = scene.settings.height;
  o.spp = scene.settings.spp;
  o.maxDepth = scene.settings.maxDepth;
  o.seed = scene.settings.seed;
  o.tileSize = scene.settings.tileSize;
  o.pixelFilterSigma = scene.settings.pixelSigma;
  return o;
}

namespace {

constexpr int kMaxDimension = 1 << 15;

void validate(const RenderOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > kMaxDimension || o.height > kMaxDimension)
    throw RenderError("resolution " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                      " out of range (1.." + std::to_string(kMaxDimension) + ")");
  if (o.spp <= 0 || o.spp > (1 << 20)) throw RenderError("spp must be in 1..1048576");
  if (o.maxDepth < 0 || o.maxDepth > 1024) throw RenderError("max depth must be in 0..1024");
  if (o.tileSize <= 0 || o.tileSize > 4096) throw RenderError("tile size must be in 1..4096");
  if (o.threads < 0) throw RenderError("thread count must be >= 0");
  if (!std::isfinite(o.pixelFilterSigma) || o.pixelFilterSigma < 0.0f || o.pixelFilterSigma > 16.0f)
    throw RenderError("pixel filter sigma must be in [0, 16] pixels");
  if (!o.crop.empty() && (o.crop.x0 < 0 || o.crop.y0 < 0 || o.crop.x1 > o.width || o.crop.y1 > o.height))
    throw RenderError("crop window outside the image");
  if (o.checkpointSeconds < 0 || (o.checkpointSeconds > 0 && !o.onCheckpoint))
    throw RenderError("checkpoint interval without a checkpoint writer");
}

// A crop is a part of the full image: its EXR gets a data window inside the display window.
void placeWindow(io::Image& image, const PixelWindow& win, const RenderOptions& o) {
  if (win.x0 == 0 && win.y0 == 0 && win.x1 == o.width && win.y1 == o.height) return;
  image.originX = win.x0;
  image.originY = win.y0;
  image.fullWidth = o.width;
  image.fullHeight = o.height;
}

// The pixels of the done tiles of `from` copied into `to` (both window-sized).
void copyDoneTiles(const io::Image& from, io::Image& to, const TileProgress& t) {
  const std::size_t stride = std::size_t(to.channels);
  for (int i = 0; i < t.tilesX * t.tilesY; ++i) {
    if (!t.done[i]) continue;
    const int x0 = (i % t.tilesX) * t.tileSize, y0 = (i / t.tilesX) * t.tileSize;
    const int x1 = std::min(x0 + t.tileSize, to.width), y1 = std::min(y0 + t.tileSize, to.height);
    for (int y = y0; y < y1; ++y)
      std::copy(from.pixels.begin() + std::ptrdiff_t((std::size_t(y) * to.width + x0) * stride),
                from.pixels.begin() + std::ptrdiff_t((std::size_t(y) * to.width + x1) * stride),
                to.pixels.begin() + std::ptrdiff_t((std::size_t(y) * to.width + x0) * stride));
  }
}

// With n samples per pixel each sample stands for about 1/n of the pixel, so its
// differentials shrink by 1/sqrt(n) (pbrt-v4, floored at 1/8): filtered textures then
// blur over a sample's share of the pixel, not over the pixel again for every sample.
RayDifferential scaledDifferentials(RayDifferential ray, float s) {
  if (!ray.hasDifferentials || s == 1.0f) return ray;
  ray.rxOrigin = ray.o + (ray.rxOrigin - ray.o) * s;
  ray.ryOrigin = ray.o + (ray.ryOrigin - ray.o) * s;
  ray.rxDirection = ray.d + (ray.rxDirection - ray.d) * s;
  ray.ryDirection = ray.d + (ray.ryDirection - ray.d) * s;
  return ray;
}

// Where in its pixel a sample goes: uniform (box filter), or Gaussian by Box-Muller
// (radius capped at 5.6 sigma by keeping u.x above 1e-7).
V2f pixelOffset(const V2f& u, float sigma) {
  if (!(sigma > 0.0f)) return u;
  const float r = sigma * std::sqrt(-2.0f * std::log(std::max(u.x, 1e-7f)));
  const float phi = 2.0f * kPi * u.y;
  return {0.5f + r * std::cos(phi), 0.5f + r * std::sin(phi)};
}

}  // namespace

namespace {

// The tile loop; without `prebuilt` the Embree scene is built inside the task arena.
RenderResult renderImpl(const scene::Scene& scene, const EmbreeScene* prebuilt, const RenderOptions& options) {
  validate(options);
  auto start = std::chrono::steady_clock::now();
  PixelWindow win = options.crop.empty() ? PixelWindow{0, options.width, 0, options.height} : options.crop;
  RenderResult result;
  result.window = win;
  std::atomic<uint64_t> rejected{0};

  auto run = [&] {
    std::unique_ptr<EmbreeScene> own;
    if (!prebuilt) own = std::make_unique<EmbreeScene>(scene);
    const EmbreeScene& embree = prebuilt ? *prebuilt : *own;
    ProceduralMaterials procedural(scene);
    LightSet lights(scene, embree, &procedural);
    Camera camera(scene.camera, options.width, options.height);
    Integrator integrator(scene, embree, lights, camera, options.maxDepth, &procedural);
    Film film(win.x0, win.y0, win.x1, win.y1);
    const float diffScale = std::max(0.125f, 1.0f / std::sqrt(float(options.spp)));

    const int ts = options.tileSize;
    const int tilesX = (film.width() + ts - 1) / ts, tilesY = (film.height() + ts - 1) / ts;
    std::vector<std::atomic<uint8_t>> done(std::size_t(tilesX) * tilesY);
    if (const TileProgress* r = options.resumeTiles) {
      if (!options.resumeImage || r->tileSize != ts || r->tilesX != tilesX || r->tilesY != tilesY ||
          r->done.size() != done.size() ||
          options.resumeImage->width != film.width() || options.resumeImage->height != film.height() ||
          options.resumeImage->channels != film.image().channels)
        throw RenderError("the render to resume has a different window, tile layout or channels");
      copyDoneTiles(*options.resumeImage, film.image(), *r);
      for (std::size_t i = 0; i < done.size(); ++i) done[i].store(r->done[i]);
    }
    auto snapshot = [&] {
      RenderResult part;
      part.window = win;
      part.tiles = TileProgress{ts, tilesX, tilesY, std::vector<uint8_t>(done.size())};
      for (std::size_t i = 0; i < done.size(); ++i) part.tiles.done[i] = done[i].load(std::memory_order_acquire);
      part.image = io::Image(film.width(), film.height(), film.image().channelNames);
      copyDoneTiles(film.image(), part.image, part.tiles);
      placeWindow(part.image, win, options);
      return part;
    };
    std::mutex checkpointMutex;
    auto lastCheckpoint = std::chrono::steady_clock::now();
    Progress progress(int64_t(film.width()) * film.height(),
                      options.progressJson ? Progress::Mode::Json
                                           : (options.progress ? Progress::Mode::Bar : Progress::Mode::None),
                      options.spp);
    for (std::size_t i = 0; i < done.size(); ++i)  // resumed tiles count as done
      if (done[i]) {
        const int tx = int(i) % tilesX * ts, ty = int(i) / tilesX * ts;
        progress.advance(int64_t(std::min(ts, film.width() - tx)) * std::min(ts, film.height() - ty));
      }
    auto traceStart = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY, 1), [&](const tbb::blocked_range<int>& r) {
      for (int tile = r.begin(); tile != r.end(); ++tile) {
        if (done[tile].load(std::memory_order_relaxed)) continue;  // resumed
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) continue;
        int tx0 = win.x0 + (tile % tilesX) * ts, ty0 = win.y0 + (tile / tilesX) * ts;
        int tx1 = std::min(tx0 + ts, win.x1), ty1 = std::min(ty0 + ts, win.y1);
        uint64_t tileRejected = 0;
        bool dropped = false;
        for (int y = ty0; y < ty1 && !dropped; ++y) {
          // A long tile is dropped, not finished, when cancelled (checked once a row).
          if (y > ty0 && options.cancel && options.cancel->load(std::memory_order_relaxed)) {
            dropped = true;
            break;
          }
          for (int x = tx0; x < tx1; ++x) {
            PixelAccumulator acc;
            for (int s = 0; s < options.spp; ++s) {
              PixelSampler rng(x, y, s, options.spp, options.seed);
              const V2f u = rng.uniform2();
              V2f film2 = V2f(float(x), float(y)) + (options.jitter ? pixelOffset(u, options.pixelFilterSigma) : V2f(0.5f, 0.5f));
              V2f lens = rng.uniform2();
              acc.add(integrator.trace(scaledDifferentials(camera.generateRay(film2, lens), diffScale), rng));
            }
            tileRejected += uint64_t(acc.rejected);
            film.setPixel(x, y, acc.mean());
          }
        }
        if (dropped) continue;
        rejected += tileRejected;
        done[tile].store(1, std::memory_order_release);
        progress.advance(int64_t(tx1 - tx0) * (ty1 - ty0));
        if (options.checkpointSeconds > 0) {
          std::unique_lock<std::mutex> lock(checkpointMutex, std::try_to_lock);
          const auto now = std::chrono::steady_clock::now();
          if (lock.owns_lock() && std::chrono::duration<double>(now - lastCheckpoint).count() >= options.checkpointSeconds) {
            options.onCheckpoint(snapshot());
            lastCheckpoint = std::chrono::steady_clock::now();
          }
        }
      }
    });
    result.traceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - traceStart).count();
    progress.finish();
    result.tiles = TileProgress{ts, tilesX, tilesY, std::vector<uint8_t>(done.size())};
    for (std::size_t i = 0; i < done.size(); ++i) result.tiles.done[i] = done[i].load();
    // Cancelled: only whole tiles, so dropped tiles' half-written rows do not show.
    result.image = result.tiles.complete() ? std::move(film.image()) : snapshot().image;
    placeWindow(result.image, win, options);
  };
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute(run);
  } else {
    run();
  }
  result.nonFiniteSamples = rejected.load();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

RenderResult render(const scene::Scene& scene, const RenderOptions& options) {
  return renderImpl(scene, nullptr, options);
}

RenderResult render(const scene::Scene& scene, const EmbreeScene& embree, const RenderOptions& options) {
  return renderImpl(scene, &embree, options);
}

SequenceRenderer::SequenceRenderer(scene::Scene& scene, const RenderOptions& options, RebuildMode mode)
    : scene_(scene), options_(options), mode_(mode) {
  validate(options);
}

SequenceRenderer::~SequenceRenderer() = default;

RenderResult SequenceRenderer::renderFrame(float frame) {
  const auto start = std::chrono::steady_clock::now();
  scene::applyFrame(scene_, scene_.animation.timeOfFrame(frame));
  if (!embree_) embree_ = std::make_unique<EmbreeScene>(scene_, mode_);
  else embree_->update(scene_);
  updateSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return render(scene_, *embree_, options_);
}

void primaryVisibility(const EmbreeScene& scene, const Camera& camera, const PixelWindow& w,
                       std::vector<float>& distances) {
  distances.resize(std::size_t(w.x1 - w.x0) * std::size_t(w.y1 - w.y0));
  std::size_t i = 0;
  for (int y = w.y0; y < w.y1; ++y)
    for (int x = w.x0; x < w.x1; ++x) {
      RayDifferential ray = camera.generateRay(V2f(x + 0.5f, y + 0.5f), V2f(0.5f, 0.5f));
      RayHit hit;
      distances[i++] = scene.intersect(ray, hit) ? hit.t : std::numeric_limits<float>::infinity();
    }
}

std::string writeOutputs(const RenderResult& result, const std::string& exrPath, float exposureStops) {
  std::string pngPath = std::filesystem::path(exrPath).replace_extension(".png").string();
  io::writeImage(exrPath, result.image);
  io::writeImage(pngPath, previewImage(result.image, exposureStops));
  return pngPath;
}

}  // namespace gt::render

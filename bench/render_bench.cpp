// Renderer benchmarks (Google Benchmark). Run by hand:
//   build/bench/gt_render_bench
// PrimaryVisibility: camera rays of the default scene at 640x480, one thread, traced by
//   the renderer's primary pass (camera ray generation with differentials + the
//   EmbreeScene wrapper) and by raw rtcIntersect1 on the same precomputed rays, in the
//   same run; counters renderer_Mrays, embree_Mrays (best iteration of each) and their
//   ratio (target >= 0.85).
// PathTrace/threads:N: path tracing of the default scene (160x120, 4 spp), samples per
//   second on N threads, timed over the tile loop (RenderResult::traceSeconds: the
//   Embree build and setup, partly serial, are not path tracing); PathTraceSpeedup runs
//   1 and 2 threads back to back and reports the ratio (target >= 1.9 on an otherwise
//   idle 2-core machine), and the whole-render ratio beside it.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "render/camera.h"
#include "render/embree_scene.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace gt::render;

const gt::scene::Scene& defaultScene() {
  static const gt::scene::Scene s = gt::scene::defaultScene();
  return s;
}

void PrimaryVisibility(benchmark::State& state) {
  const gt::scene::Scene& sc = defaultScene();
  const int W = 640, H = 480;
  EmbreeScene embree(sc);
  Camera camera(sc.camera, W, H);
  PixelWindow window{0, W, 0, H};
  // The same rays, precomputed, for raw Embree.
  std::vector<RTCRayHit> rays(std::size_t(W) * H);
  for (int y = 0, i = 0; y < H; ++y)
    for (int x = 0; x < W; ++x, ++i) {
      RayDifferential r = camera.generateRay(V2f(x + 0.5f, y + 0.5f), V2f(0.5f, 0.5f));
      RTCRayHit& rh = rays[i];
      rh.ray.org_x = r.o.x, rh.ray.org_y = r.o.y, rh.ray.org_z = r.o.z;
      rh.ray.dir_x = r.d.x, rh.ray.dir_y = r.d.y, rh.ray.dir_z = r.d.z;
      rh.ray.tnear = 0.0f, rh.ray.time = 0.0f, rh.ray.mask = 0xFFFFFFFFu, rh.ray.id = 0, rh.ray.flags = 0;
    }
  std::vector<float> distances;
  // Best iteration of each pass: on a shared machine the minimum is the time free of
  // other processes' interference, and both passes get the same treatment.
  double ours = 1e30, raw = 1e30;
  std::size_t hitsOurs = 0, hitsRaw = 0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    primaryVisibility(embree, camera, window, distances);
    auto t1 = Clock::now();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (RTCRayHit& rh : rays) {
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(embree.handle(), &context, &rh);
      hitsRaw += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    auto t2 = Clock::now();
    for (float d : distances) hitsOurs += d < std::numeric_limits<float>::infinity();
    ours = std::min(ours, std::chrono::duration<double>(t1 - t0).count());
    raw = std::min(raw, std::chrono::duration<double>(t2 - t1).count());
    benchmark::DoNotOptimize(distances.data());
  }
  const double n = double(rays.size());
  state.counters["renderer_Mrays"] = n / ours * 1e-6;
  state.counters["embree_Mrays"] = n / raw * 1e-6;
  state.counters["ratio"] = raw / ours;
  // Both passes must have traced the same thing.
  if (hitsOurs != hitsRaw) state.SkipWithError("renderer and raw Embree disagree on the hits");
}
BENCHMARK(PrimaryVisibility)->Unit(benchmark::kMillisecond)->MinTime(2.0);

RenderOptions pathOptions(int threads) {
  RenderOptions o = optionsFromScene(defaultScene());
  o.width = 160;
  o.height = 120;
  o.spp = 4;
  o.threads = threads;
  o.progress = false;
  o.tileSize = 16;
  return o;
}

void PathTrace(benchmark::State& state) {
  RenderOptions o = pathOptions(int(state.range(0)));
  double seconds = 0, best = 1e30;
  for (auto _ : state) {
    RenderResult r = render(defaultScene(), o);
    seconds += r.traceSeconds;
    best = std::min(best, r.traceSeconds);
    benchmark::DoNotOptimize(r.image.pixels.data());
  }
  const double samples = double(o.width) * o.height * o.spp;
  state.counters["Msamples_per_s"] = samples * state.iterations() / seconds * 1e-6;
  state.counters["best_Msamples_per_s"] = samples / best * 1e-6;
}
BENCHMARK(PathTrace)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void PathTraceSpeedup(benchmark::State& state) {
  double t1 = 0, t2 = 0, w1 = 0, w2 = 0, b1 = 1e30, b2 = 1e30;
  for (auto _ : state) {
    for (int threads : {1, 2}) {
      RenderOptions o = pathOptions(threads);
      auto t0 = Clock::now();
      RenderResult r = render(defaultScene(), o);
      (threads == 1 ? w1 : w2) += std::chrono::duration<double>(Clock::now() - t0).count();
      (threads == 1 ? t1 : t2) += r.traceSeconds;
      double& best = threads == 1 ? b1 : b2;
      best = std::min(best, r.traceSeconds);
      benchmark::DoNotOptimize(r.image.pixels.data());
    }
  }
  state.counters["speedup_2_threads"] = t1 / t2;
  state.counters["speedup_whole_render"] = w1 / w2;
  state.counters["speedup_best"] = b1 / b2;  // best iteration of each: least disturbed
}
BENCHMARK(PathTraceSpeedup)->Unit(benchmark::kMillisecond)->MinTime(4.0);

}  // namespace

BENCHMARK_MAIN();

// Shading throughput of noise on surfaces (Google Benchmark): 512 x 512 primary hits on a
// plane facing the camera, surface noise and solid noise, unfiltered and filtered, at 30
// impulses per kernel, on 1 and 2 threads. The paper's GTX 280 shaded 512^2 surface noise
// at 13.5 MPix/s unfiltered and 6.1 MPix/s filtered.
//
//   cmake --build build --target gt_surface_noise_bench
//   build/bench/gt_surface_noise_bench --benchmark_min_time=0.5
// items_per_second = shaded pixels per second. The hits are computed analytically (a
// camera at distance 3 looking at the plane z = 0, 40 degree fov) so only shading is timed.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <vector>

#include "texture/noise_texture.h"

namespace {

constexpr int kSize = 512;

gt::tex::NoiseTextureDesc desc(gt::tex::NoiseDomain domain, bool filter) {
  gt::tex::NoiseTextureDesc d;
  d.domain = domain;
  d.filter = filter;
  d.noise.layers[0].impulses = 30;
  d.noise.layers[0].band = gabor::Band::isotropic(0.0625f);
  d.scale = 200.0f;  // ~12 noise cycles per unit: visible detail at 512^2
  return d;
}

// Pixel (i, j) of the camera at (0, 0, 3) looking down -z: the hit on z = 0 and its
// exact footprint (one pixel step on the plane).
gt::tex::ShadingPoint hit(int i, int j) {
  const float t = std::tan(20.0f * float(M_PI) / 180.0f), px = 2.0f * 3.0f * t / kSize;
  gt::tex::ShadingPoint s;
  s.p = s.pObject = {(i + 0.5f - kSize / 2) * px, (kSize / 2 - j - 0.5f) * px, 0.0f};
  s.n = s.nObject = {0, 0, 1};
  s.dpdx = s.dpdxObject = {px, 0, 0};
  s.dpdy = s.dpdyObject = {0, -px, 0};
  return s;
}

void BM_Shade(benchmark::State& state) {
  const auto domain = state.range(0) ? gt::tex::NoiseDomain::Solid : gt::tex::NoiseDomain::Surface;
  const bool filter = state.range(1) != 0;
  const int threads = int(state.range(2));
  const gt::tex::NoiseTexture tex(desc(domain, filter));
  tbb::task_arena arena(threads);
  std::vector<float> image(std::size_t(kSize) * kSize);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, kSize), [&](const tbb::blocked_range<int>& rows) {
        for (int j = rows.begin(); j < rows.end(); ++j)
          for (int i = 0; i < kSize; ++i) image[std::size_t(j) * kSize + i] = tex.sample(hit(i, j), false, false).value;
      });
    });
    benchmark::DoNotOptimize(image.data());
  }
  state.SetItemsProcessed(state.iterations() * kSize * kSize);
  state.SetLabel(std::string(domain == gt::tex::NoiseDomain::Solid ? "solid" : "surface") +
                 (filter ? " filtered" : " unfiltered") + ", " + std::to_string(threads) + " thread(s)");
}

}  // namespace

BENCHMARK(BM_Shade)
    ->ArgsProduct({{0, 1}, {0, 1}, {1, 2}})
    ->ArgNames({"solid", "filtered", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();

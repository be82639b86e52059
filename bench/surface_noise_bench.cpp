// Speed of surface and solid noise at hit points (Google Benchmark), with the two
// baselines the ratios need measured in the same run:
//   Eval       ns per evaluation over the 512 x 512 primary hits of a plane facing the
//              camera (30 impulses per kernel, isotropic, kernel radius ~23 px), for
//              evaluator=0 (the reference: scalar, every impulse generated per point)
//              and evaluator=1 (cached impulses, vector loops), unfiltered and filtered;
//   Floor      the hardware floor: exactly 30 pre-culled kernels per point, exp * cos with
//              the library's own polynomials, from arrays in L1, lanes over the impulses
//              (vectorised with the best ISA the machine has, as the noise's loops are);
//   Scattered  the same evaluations at random points of a sphere (no coherence: every
//              point needs other cells), the cache's worst case;
//   Shade      the texture layer (what the renderer calls) on 1 and 2 threads; the
//              paper's GTX 280 shaded 13.5 MPix/s unfiltered and 6.1 MPix/s filtered.
//
//   cmake --build build --target gt_surface_noise_bench
//   taskset -c 1 build/bench/gt_surface_noise_bench --benchmark_min_time=0.5
// (pin to one core so the other core's load does not land on the measured thread; report
// ratios Eval / Floor from one run, never absolute times from different runs).
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <random>
#include <vector>

#include "floor_bench.h"
#include "noise/fast_math.h"
#include "noise/gabor_noise3d.h"
#include "noise/kernel_loops.h"
#include "noise/surface_noise.h"
#include "texture/noise_texture.h"

namespace {

constexpr int kSize = 512;
constexpr float kScale = 200.0f;  // noise units per world unit: ~12 cycles across the image

gabor::NoiseParams params() {
  gabor::NoiseParams p;
  p.layers[0].impulses = 30;
  p.layers[0].band = gabor::Band::isotropic(0.0625f);
  return p;
}

// Pixel (i, j) of a camera at (0, 0, 3) looking down -z at the plane z = 0 (40 degree
// fov): the hit in noise units and its exact footprint (one pixel step on the plane).
struct Hit {
  gabor::SurfacePoint s;
  gabor::Footprint f;
};
std::vector<Hit> planeHits() {
  const float t = std::tan(20.0f * float(M_PI) / 180.0f), px = 2.0f * 3.0f * t / kSize * kScale;
  std::vector<Hit> hits;
  hits.reserve(std::size_t(kSize) * kSize);
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i)
      hits.push_back({{{(i + 0.5f - kSize / 2) * px, (kSize / 2 - j - 0.5f) * px, 0.0f}, {0, 0, 1}, {1, 0, 0}},
                      {{px, 0, 0}, {0, -px, 0}}});
  return hits;
}

// Random points of a sphere of radius 40 kernel radii, with a footprint of 1 / 20 radius.
std::vector<Hit> scatteredHits() {
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  std::vector<Hit> hits(1 << 16);
  for (Hit& h : hits) {
    gabor::Vec3 n = gabor::normalize({g(rng), g(rng), g(rng)});
    const gabor::Vec3 helper = std::abs(n.x) < 0.9f ? gabor::Vec3{1, 0, 0} : gabor::Vec3{0, 1, 0};
    const gabor::Vec3 t = gabor::normalize(helper - gabor::dot(helper, n) * n), b = gabor::cross(n, t);
    h.s = {800.0f * n, n, t};
    h.f = {1.0f * t, 1.0f * b};
  }
  return hits;
}

void setCounters(benchmark::State& state, std::size_t perIteration) {
  state.SetItemsProcessed(int64_t(state.iterations() * perIteration));
  state.counters["time_per_eval"] = benchmark::Counter(double(state.iterations() * perIteration),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <class Hits>
void run(benchmark::State& state, const Hits& hits) {
  const bool solid = state.range(0) != 0, filtered = state.range(1) != 0;
  const auto ev = state.range(2) ? gabor::Evaluator::Cached : gabor::Evaluator::Reference;
  const gabor::SurfaceGaborNoise surface(params());
  const gabor::GaborNoise3D solidNoise(params());
  // The reference is ~50x slower: a strided subset keeps its runs short.
  const std::size_t step = ev == gabor::Evaluator::Reference ? 7 : 1;
  float sum = 0.0f;
  std::size_t count = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < hits.size(); k += step) {
      const Hit& h = hits[k];
      if (solid)
        sum += filtered ? solidNoise.evaluateFiltered(h.s, h.f, 0.5f, ev) : solidNoise.evaluate(h.s.p, ev);
      else
        sum += filtered ? surface.evaluateFiltered(h.s, h.f, 0.5f, ev) : surface.evaluate(h.s, ev);
    }
    count = (hits.size() + step - 1) / step;
    benchmark::DoNotOptimize(sum);
  }
  setCounters(state, count);
  state.SetLabel(std::string(solid ? "solid" : "surface") + (filtered ? " filtered " : " unfiltered ") +
                 (ev == gabor::Evaluator::Cached ? "cached" : "reference") + " [" + gabor::detail::simdTarget() + "]");
}

void Eval(benchmark::State& state) {
  static const std::vector<Hit> hits = planeHits();
  run(state, hits);
}

void Scattered(benchmark::State& state) {
  static const std::vector<Hit> hits = scatteredHits();
  run(state, hits);
}

gt::tex::NoiseTextureDesc desc(gt::tex::NoiseDomain domain, bool filter) {
  gt::tex::NoiseTextureDesc d;
  d.domain = domain;
  d.filter = filter;
  d.noise = params();
  d.scale = kScale;
  return d;
}

void Shade(benchmark::State& state) {
  const auto domain = state.range(0) ? gt::tex::NoiseDomain::Solid : gt::tex::NoiseDomain::Surface;
  const bool filter = state.range(1) != 0;
  const int threads = int(state.range(2));
  const gt::tex::NoiseTexture tex(desc(domain, filter));
  const float t = std::tan(20.0f * float(M_PI) / 180.0f), px = 2.0f * 3.0f * t / kSize;
  tbb::task_arena arena(threads);
  std::vector<float> image(std::size_t(kSize) * kSize);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, kSize), [&](const tbb::blocked_range<int>& rows) {
        for (int j = rows.begin(); j < rows.end(); ++j)
          for (int i = 0; i < kSize; ++i) {
            gt::tex::ShadingPoint s;
            s.p = s.pObject = s.pRest = {(i + 0.5f - kSize / 2) * px, (kSize / 2 - j - 0.5f) * px, 0.0f};
            s.n = s.nObject = s.nRest = {0, 0, 1};
            s.dpdx = s.dpdxObject = s.dpdxRest = {px, 0, 0};
            s.dpdy = s.dpdyObject = s.dpdyRest = {0, -px, 0};
            image[std::size_t(j) * kSize + i] = tex.sample(s, filter, false).value;
          }
      });
    });
    benchmark::DoNotOptimize(image.data());
  }
  state.SetItemsProcessed(state.iterations() * kSize * kSize);
  state.SetLabel(std::string(domain == gt::tex::NoiseDomain::Solid ? "solid" : "surface") +
                 (filter ? " filtered + removed variance" : " unfiltered") + ", " + std::to_string(threads) +
                 " thread(s)");
}

}  // namespace

BENCHMARK(bench::Floor)->Name("Floor");
BENCHMARK(Eval)->ArgNames({"solid", "filtered", "cached"})->ArgsProduct({{0, 1}, {0, 1}, {0, 1}});
BENCHMARK(Scattered)->ArgNames({"solid", "filtered", "cached"})->ArgsProduct({{0, 1}, {0, 1}, {0, 1}});
BENCHMARK(Shade)
    ->ArgsProduct({{0, 1}, {0, 1}, {1, 2}})
    ->ArgNames({"solid", "filtered", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();

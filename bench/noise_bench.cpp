// Speed of 2D Gabor noise evaluation (Google Benchmark).
//
// Build and run (Release; the machine should be otherwise idle for stable numbers):
//   cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
//   cmake --build build --target gt_noise_bench
//   build/bench/gt_noise_bench --benchmark_min_time=0.5
// Filter with e.g. --benchmark_filter=Image512. Reported:
//   Batch/Single   time_per_eval  time per noise value (printed with its unit, e.g. 186ns):
//                                 batch API over image rows (coherent points) and
//                                 single-point API at random points;
//                                 kernels_per_eval is N, the impulses whose kernels reach a point
//   Image512       items_per_second = pixels/s (MPix/s = that / 1e6) on 1 and 2 threads
//   Floor          time_per_eval  the hardware floor (floor_bench.h): 30 pre-culled kernels
//                                 per point with the library's polynomials, best vector width;
//                                 the target for Batch is 2x this at 30 impulses
//   BaselineExpCos time_per_kernel one std::exp * std::cos, the floor of one kernel evaluation;
//                                 Batch time_per_eval / (N * this) says how close to that floor
//                                 the noise gets (it also visits impulses beyond the radius).
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <random>
#include <vector>

#include "floor_bench.h"
#include "noise/gabor_noise2d.h"

namespace {

gabor::NoiseParams benchParams(bool fast, float impulses) {
  gabor::NoiseParams p;  // the authors' example otherwise: a = 0.05, F0 = 1/16, 45 degrees
  p.mode = fast ? gabor::EvalMode::Fast : gabor::EvalMode::Classic;
  p.layers[0].impulses = impulses;
  return p;
}

void setEvalCounters(benchmark::State& state, double evalsPerIteration, double impulses) {
  state.SetItemsProcessed(int64_t(state.iterations() * evalsPerIteration));
  // kIsRate | kInvert turns evaluations per second into seconds per evaluation, printed
  // with its unit, e.g. "186ns".
  state.counters["time_per_eval"] = benchmark::Counter(state.iterations() * evalsPerIteration,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["kernels_per_eval"] = impulses;
}

// Batch API, one 512-point image row per call, one unit per pixel: coherent points.
void Batch(benchmark::State& state) {
  const bool fast = state.range(0) != 0;
  const float impulses = float(state.range(1));
  const gabor::GaborNoise2D noise(benchParams(fast, impulses));
  constexpr int W = 512;
  std::vector<float> xs(W), ys(W), out(W);
  for (int i = 0; i < W; ++i) xs[i] = i + 0.5f;
  int row = 0;
  for (auto _ : state) {
    std::fill(ys.begin(), ys.end(), float(row++ % 4096) + 0.5f);
    noise.evaluate(xs.data(), ys.data(), out.data(), W);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  setEvalCounters(state, W, impulses);
}

// Single-point API at random points: no coherence to exploit.
void Single(benchmark::State& state) {
  const bool fast = state.range(0) != 0;
  const float impulses = float(state.range(1));
  const gabor::GaborNoise2D noise(benchParams(fast, impulses));
  constexpr int kPoints = 4096;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 4096.0f);
  std::vector<float> xs(kPoints), ys(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    xs[i] = u(rng);
    ys[i] = u(rng);
  }
  for (auto _ : state) {
    float sum = 0.0f;
    for (int i = 0; i < kPoints; ++i) sum += noise.evaluate(xs[i], ys[i]);
    benchmark::DoNotOptimize(sum);
  }
  setEvalCounters(state, kPoints, impulses);
}

// A whole 512x512 image, rows in parallel as `gabortrace noise` does, 30 impulses/kernel.
void Image512(benchmark::State& state) {
  const bool fast = state.range(0) != 0;
  const int threads = int(state.range(1));
  const gabor::GaborNoise2D noise(benchParams(fast, 30.0f));
  constexpr int N = 512;
  std::vector<float> image(std::size_t(N) * N);
  tbb::task_arena arena(threads);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, N), [&](const tbb::blocked_range<int>& rows) {
        std::vector<float> xs(N), ys(N);
        for (int i = 0; i < N; ++i) xs[i] = i + 0.5f;
        for (int j = rows.begin(); j != rows.end(); ++j) {
          std::fill(ys.begin(), ys.end(), j + 0.5f);
          noise.evaluate(xs.data(), ys.data(), &image[std::size_t(j) * N], N);
        }
      });
    });
    benchmark::DoNotOptimize(image.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * int64_t(N) * N);  // items/s = pixels/s
  state.counters["threads"] = threads;
}

// The floor: one Gaussian envelope times one cosine, as a kernel evaluation needs.
void BaselineExpCos(benchmark::State& state) {
  constexpr int kN = 4096;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> d2(kN), phase(kN);
  for (int i = 0; i < kN; ++i) {
    d2[i] = u(rng) * 400.0f;       // squared distances within r ~ 20 units
    phase[i] = u(rng) * 8.0f;      // 2 pi F0 (x cos w + y sin w) for |x| < r
  }
  const float piA2 = float(M_PI) * 0.05f * 0.05f;
  for (auto _ : state) {
    float sum = 0.0f;
    for (int i = 0; i < kN; ++i) sum += std::exp(-piA2 * d2[i]) * std::cos(phase[i]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kN);
  state.counters["time_per_kernel"] =
      benchmark::Counter(state.iterations() * kN, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(bench::Floor)->Name("Floor");
// 30 impulses is the setting for the 2D target (<= 2x Floor); 32 is kept for the
// earlier tables in docs/PERFORMANCE.md.
BENCHMARK(Batch)->ArgNames({"fast", "impulses"})->ArgsProduct({{0, 1}, {16, 30, 32, 64}});
BENCHMARK(Single)->ArgNames({"fast", "impulses"})->ArgsProduct({{0, 1}, {16, 32, 64}});
BENCHMARK(Image512)->ArgNames({"fast", "threads"})->ArgsProduct({{0, 1}, {1, 2}})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BaselineExpCos);

BENCHMARK_MAIN();

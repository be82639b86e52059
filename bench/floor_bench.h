// The hardware floor both noise benches print in the same run as what they measure (the
// issue's ratios are taken against it): Floor, 30 pre-culled kernels per point.
#pragma once
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>

#include "noise/fast_math.h"
#include "noise/kernel_loops.h"

namespace bench {

// The floor: 30 kernels per point, already culled, their d^2 and phase in L1. Per point
// the arrays are read afresh (a point-dependent offset keeps the compiler from hoisting).
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
inline float floorPoint(const float* __restrict d2, const float* __restrict phase, const float* __restrict amp,
                        float shift, float piA2) {
  float lanes[32] = {};
  for (int i = 0; i < 32; ++i) {
    float s, c;
    gabor::fastmath::sinCos(phase[i] + shift, s, c);
    lanes[i] = amp[i] * gabor::fastmath::expNonPositive(-piA2 * d2[i]) * c;
  }
  float total = 0.0f;
  for (int i = 0; i < 32; ++i) total += lanes[i];
  return total;
}

inline void Floor(benchmark::State& state) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  alignas(64) float d2[32], phase[32], amp[32];
  for (int i = 0; i < 32; ++i) {
    d2[i] = u(rng) * 400.0f;
    phase[i] = u(rng) * 8.0f;
    amp[i] = i < 30 ? 2.0f * u(rng) - 1.0f : 0.0f;  // 30 kernels in 32 lanes
  }
  const float piA2 = float(M_PI) * 0.05f * 0.05f;
  constexpr int kPoints = 4096;
  for (auto _ : state) {
    float sum = 0.0f;
    for (int p = 0; p < kPoints; ++p) sum += floorPoint(d2, phase, amp, float(p) * 1e-3f, piA2);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(int64_t(state.iterations() * kPoints));
  state.counters["time_per_eval"] = benchmark::Counter(double(state.iterations() * kPoints),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string("30 kernels per point [") + gabor::detail::simdTarget() + "]");
}

}  // namespace bench

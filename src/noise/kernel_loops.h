// The vector loops of surface and solid noise, the one place where their SIMD lives (the
// 2D noise's older batch path still has its own AVX2 cull). Each loop applies a
// kernel_lanes.h function (the scalar twin that documents it) to arrays: generation of a
// missed cell's impulses 16 at a time, then three passes per layer and point:
//   1. offsets and the cull test for every candidate of the neighbourhood;
//   2. compaction of the accepted candidates (AVX-512 compress, AVX2 permute, or scalar);
//   3. kernel terms (Eq. 6, filtered by Eq. 20-23) of the accepted ones only.
// Cloned for x86-64-v4 (AVX-512), x86-64-v3 (AVX2 + FMA) and baseline x86-64 and chosen
// at run time; all clones give the same bits (no FP contraction), as does the scalar twin.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "noise/impulse_cache.h"
#include "noise/kernel_lanes.h"

namespace gabor::detail {

// Per-thread work arrays of the three passes (sized on demand, never shrunk).
struct LaneScratch {
  enum : unsigned { kA, kB, kC, kD, kWK, kF0, kO1, kO2, kO3, kArrays };
  std::vector<float> all[4];        // pass 1: per candidate (h,u,v,d2 or dx,dy,dz,d2)
  std::vector<int32_t> keep;        // pass 1: -1 accepted, 0 culled
  std::vector<float> dense[kArrays];  // pass 2: accepted candidates, compacted
  std::vector<float> val, g0, g1, g2;  // pass 3: terms
  void reserve(std::size_t n);
};
LaneScratch& threadLaneScratch();

// AVX2 left-packing: perm[mask] lists the lanes set in the 8-bit mask, in order (then 0s),
// for _mm256_permutevar8x32. Shared by these loops and the 2D noise's culling.
struct LeftPackTable {
  alignas(32) uint32_t perm[256][8];
  LeftPackTable();
};
extern const LeftPackTable kLeftPack;

// Which instruction set the loops run with ("avx512", "avx2" or "sse2"), for reports.
const char* simdTarget();

// Generates impulses [0, count) of a cell whose generator is at state x0 after the count
// (stride >= count rounded up to 16): field f of impulse m at data[f * stride + m].
void generateImpulses(const lanes::ImpulseGen& G, uint32_t x0, std::size_t count, float* data, std::size_t stride);

// Surface noise: passes 1-3 for one layer at one point; leaves the terms in s.val (with
// out = lanes::kTermGrad their tangent-frame gradients in s.g0 / s.g1; with kTermPhasor
// their imaginary parts in s.g0) and returns their count.
std::size_t surfaceTerms(const lanes::SurfaceFrame& F, int orient, bool filtered, int out,
                         const Neighbourhood& nb, LaneScratch& s);

// Solid noise: the same for mode kSolidValue, kSolidGrad (s.g0..g2 = 3D gradient),
// kSolidSlice (the filtered slice), or kSolidPhasor / kSolidSlicePhasor (s.g0 =
// imaginary parts).
std::size_t solidTerms(const lanes::SolidFrame& F, int mode, const Neighbourhood& nb, LaneScratch& s);

}  // namespace gabor::detail

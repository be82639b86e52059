// The vector loops of surface, solid and 2D noise, the one place where the noise's SIMD
// lives. Each loop applies a
// kernel_lanes.h function (the scalar twin that documents it) to arrays: generation of a
// missed cell's impulses 16 at a time, then three passes per layer and point:
//   1. offsets and the cull test for every candidate of the neighbourhood;
//   2. compaction of the accepted candidates (AVX-512 compress, or scalar); with AVX2,
//      passes 1 and 2 are one loop that left-packs each block of 8 as it is culled;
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
  std::vector<float> dense[kArrays];  // pass 2: accepted candidates (surface noise: unless kept)
  std::vector<float> val, g0, g1, g2;  // pass 3: terms
  void reserve(std::size_t n);

  // Surface noise keeps each layer's last cull's accepted candidates, keyed by the
  // neighbourhood (layer id and box: its contents) and the frame's cull inputs, so a
  // second texture slot evaluating the same layer at the same point (colour and bump,
  // colour and roughness: SharedLayer gives them one id) skips passes 1 and 2.
  static constexpr unsigned kKey = 24;  // bits of pc, cell, r, r2, n, t, b; box; layer id; orient
  struct Culled {
    uint32_t key[kKey] = {};  // all zero: never a real key (cell > 0)
    std::size_t m = 0;
    std::vector<float> dense[kArrays];
  };
  static constexpr unsigned kCulled = 8;  // direct-mapped by layer id
  Culled culled[kCulled];
  const float* accepted[kArrays] = {};  // the last surfaceTerms call's pass-2 arrays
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
// Tests: with false, AVX2 and AVX-512 run the two separate passes (cull loop, compaction)
// that SSE2 machines take, and the 2D culls and gathering and the solid sub-box
// pre-cull their scalar twins (as SSE2 machines do), so this machine checks them too. Not
// thread-safe.
void useFusedCull(bool on);
// Tests: surface and solid noise's fused cull at most this wide (16: AVX-512, 8: AVX2, 0:
// the two passes), as far as this machine runs them; returns the width it will use. Not
// thread-safe; useFusedCull(true) restores the machine's own.
int useFusedCullLanes(int lanes);

// Generates impulses [0, count) of a cell whose generator is at state x0 after the count
// (stride >= count rounded up to 16): field f of impulse m at data[f * stride + m].
void generateImpulses(const lanes::ImpulseGen& G, uint32_t x0, std::size_t count, float* data, std::size_t stride);

// Surface noise: passes 1-3 for one layer at one point (with keep, 1-2 from s.culled when
// they ran for it last); leaves the terms in s.val (with out = lanes::kTermGrad their
// tangent-frame gradients in s.g0 / s.g1; with kTermPhasor their imaginary parts in s.g0),
// the accepted candidates in s.accepted, and returns their count.
std::size_t surfaceTerms(const lanes::SurfaceFrame& F, int orient, bool filtered, int out,
                         const Neighbourhood& nb, LaneScratch& s, bool keep);

// Solid noise: the same for mode kSolidValue, kSolidGrad (s.g0..g2 = 3D gradient),
// kSolidSlice (the filtered slice), or kSolidPhasor / kSolidSlicePhasor (s.g0 =
// imaginary parts).
std::size_t solidTerms(const lanes::SolidFrame& F, int mode, const Neighbourhood& nb, LaneScratch& s);

// Pass 0 of solid noise for the points of one sub-box [lo, hi] (cell units relative to
// box.lo): box's impulses at squared distance below reach2 from it (lanes::boxDistance2 of
// (ci - box.lo) + ux, ...), in order, every field, into out (n, fields, id and box set;
// the caller, which had the slot from threadSubNeighbourhood, sets sub and valid).
void solidSubCull(const Neighbourhood& box, const float* lo, const float* hi, float reach2, Neighbourhood& out);

// Pass 0 of surface noise for the points of one sub-box that share one frame: box's
// impulses that lanes::surfaceSubReach keeps at offset ((ci - box.lo) + ux) - centre, ...,
// into out as solidSubCull does.
struct SurfaceSubReach {
  float centre[3];  // the sub-box's centre, cell units relative to box.lo
  float n[3], t[3], b[3];
  float hReach, lReach2;  // cell units
};
void surfaceSubCull(const Neighbourhood& box, const SurfaceSubReach& reach, Neighbourhood& out);

// 2D noise (GaborNoise2D's batch path and rasterisation), cell units; lanes::plane2*.
// Passes 1-2 over the n impulses (x, y, frequency fx, fy, amplitude amp) of a 3x3
// neighbourhood seen from (lx, ly): the d2, phase and amp of those within r (squared:
// radius2) into d2/phase/ampOut; returns their count. AVX2: one pass with an 8-wide
// left-pack; otherwise all distances into allD2/allPhase, then a scalar compaction.
// Outputs need n + 16 floats of room, the inputs 8 floats of padding past n.
std::size_t plane2Cull(std::size_t n, float lx, float ly, float radius2, const float* x, const float* y,
                       const float* fx, const float* fy, const float* amp, float* allD2, float* allPhase, float* d2,
                       float* phase, float* ampOut);
// A batch neighbourhood's gathering, for the points of the strip [0, 1] x [y0, y1] of the
// cell at the origin: of the n impulses of a cell (in: cell-local x, y, then fx, fy, amp)
// seen at offset (ox, oy), those at squared distance below reach2 from the strip
// (lanes::plane2RectDistance2 of x = ox + x, y = oy + y), in order, into out (same
// fields, x and y offset; 8 floats of room past the count); returns their count.
std::size_t plane2GatherCell(std::size_t n, float ox, float oy, float y0, float y1, float reach2,
                             const float* const* in, float* const* out);
// The gradient path's cull: also the offsets and frequencies of those kept.
std::size_t plane2CullWithOffsets(std::size_t n, float lx, float ly, float radius2, const float* x, const float* y,
                                  const float* fx, const float* fy, const float* amp, float* d2, float* dx, float* dy,
                                  float* ampOut, float* fxOut, float* fyOut);
// Pass 3 for m kernels, in whole blocks of 16 lanes (arrays padded to m + 16): values and
// gradients (cell units). (Values and phasors: plane2RunValues.)
void plane2TermsGrad(float piA2, float invRadius2, bool window, std::size_t m, const float* d2, const float* dx,
                     const float* dy, const float* amp, const float* fx, const float* fy, float* term, float* gx,
                     float* gy);
// The batch value (or phasor) path for k points (cell-local lx[q], ly[q]) sharing one
// neighbourhood of n impulses: each point's passes 1-3 and Sum8 total into sums[q] (with
// imag, the phasor's real part there and its imaginary part in imag[q]), as plane2Cull,
// the term loop and Sum8 per point give them. Scratch arrays need 2 n + 32 floats.
struct Plane2Run {
  std::size_t n;
  const float *x, *y, *fx, *fy, *am;  // the neighbourhood (8 floats of padding past n)
  float radius2, piA2, invRadius2;
  bool window;
  float *allD2, *allPhase, *d2, *phase, *amp, *term, *term2;  // scratch
};
void plane2RunValues(const Plane2Run& r, std::size_t k, const float* lx, const float* ly, float* sums,
                     float* imag = nullptr);
// Rasterisation: out[q] += lanes::plane2Splat(re[q], im[q], cr, ci, dx2[q], dy2, ...), q < n.
void plane2SplatRow(float* out, int n, const float* re, const float* im, const float* dx2, float cr, float ci,
                    float dy2, float r2, float invR2, bool window);

}  // namespace gabor::detail

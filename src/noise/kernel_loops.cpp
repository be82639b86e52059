#include "noise/kernel_loops.h"

#include "noise/evaluation_common.h"

#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define GT_X86 1
#endif

namespace gabor::detail {
namespace {

using namespace lanes;

#if GT_X86
// Every arithmetic loop is cloned per instruction set; GCC picks the clone at load time.
#define GT_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define GT_CLONES
#endif
#define GT_INLINE inline __attribute__((always_inline))

// The loops run in whole blocks of 16 lanes (an AVX-512 register, two AVX2 ones): no
// scalar epilogue, whose branchy sin/cos would cost as much as the vector body. The lanes
// past the count compute on padding (LaneScratch and Neighbourhood keep kPad floats of
// room) and are never summed.
constexpr std::size_t kLanes = 16;
static_assert(kLanes <= Neighbourhood::kPad, "padding must cover a block");

// AVX2 and AVX-512 run passes 1 and 2 as one loop unless a test asks for the two passes
// (useFusedCull; fusedLanes below), the 2D batch runs in pairs of points (16 or 8 lanes,
// as fusedLanes), and the 2D point culls and the sub-box pre-culls with AVX2 (on AVX-512
// machines too) unless it asks for their scalar twins.
bool fusedCull = true;

// ---- pass 2: compaction ---------------------------------------------------------------
// Copies src[a][i] for every i with keep[i] != 0, in order, to dst[a][0..m); returns m.
// dst arrays need n + 16 floats of room: the vector versions store whole registers.
std::size_t compactScalar(std::size_t n, const int32_t* keep, unsigned arrays, const float* const* src,
                          float* const* dst) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (unsigned a = 0; a < arrays; ++a) dst[a][m] = src[a][i];  // always write, advance if kept
    m += keep[i] ? 1 : 0;
  }
  return m;
}

#if GT_X86
// The lanes of the 16-lane block at i that lie below n.
__attribute__((target("avx512f"))) GT_INLINE __mmask16 liveMask16(std::size_t i, std::size_t n) {
  return n - i >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (n - i)) - 1u);
}

__attribute__((target("avx512f")))
std::size_t compactAvx512(std::size_t n, const int32_t* keep, unsigned arrays, const float* const* src,
                          float* const* dst) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 live = liveMask16(i, n);
    const __m512i k = _mm512_maskz_loadu_epi32(live, keep + i);
    const __mmask16 mask = _mm512_mask_cmpneq_epi32_mask(live, k, _mm512_setzero_si512());
    // Compress in a register, then a plain store: vcompressps to memory is microcoded
    // and several times slower on Intel cores. dst has room for 16 floats past m.
    for (unsigned a = 0; a < arrays; ++a)
      _mm512_storeu_ps(dst[a] + m, _mm512_maskz_compress_ps(mask, _mm512_maskz_loadu_ps(live, src[a] + i)));
    m += unsigned(__builtin_popcount(unsigned(mask)));
  }
  return m;
}

enum class Isa { kSse2, kAvx2, kAvx512 };
const Isa kIsa = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq")
                     ? Isa::kAvx512
                 : __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? Isa::kAvx2
                                                                                    : Isa::kSse2;
#endif

// Surface and solid noise's term loops run in blocks of 8 lanes, or 16 where AVX-512 runs
// them: a point's ~30 accepted kernels then compute ~4 lanes of padding on average, not ~8
// (AVX2, bench plane: solid filtered 6-8 % faster, the other kinds within noise). The 2D
// loops keep 16: their cheaper terms gain more from a block's two independent AVX2 chains
// than they lose to padding (blocks of 8 were 4-7 % slower there).
#if GT_X86
const bool kWideBlocks = kIsa == Isa::kAvx512;
#else
constexpr bool kWideBlocks = false;
#endif
// Surface and solid noise fuse passes 1 and 2 in one loop of this many lanes: 16 where
// AVX-512 runs, 8 with AVX2, 0 (the two passes) on SSE2 machines or when a test asks
// (useFusedCullLanes: an AVX-512 machine checks the AVX2 loops too).
#if GT_X86
const int kHostFusedLanes = kIsa == Isa::kAvx512 ? 16 : kIsa == Isa::kAvx2 ? 8 : 0;
#else
constexpr int kHostFusedLanes = 0;
#endif
int fusedLanes = kHostFusedLanes;

#define GT_BLOCKED(loop, targs, args) (kWideBlocks ? loop<16, targs> args : loop<8, targs> args)

std::size_t compact(std::size_t n, const int32_t* keep, unsigned arrays, const float* const* src,
                    float* const* dst) {
#if GT_X86
  if (kIsa == Isa::kAvx512) return compactAvx512(n, keep, arrays, src, dst);  // (the unfused passes: useFusedCull(false))
#endif
  return compactScalar(n, keep, arrays, src, dst);
}

// ---- generation -------------------------------------------------------------------------
// Impulses m0 .. m0 + kWidth of a block of 16 whose generator state is `base` (lane l of
// a block at base A^l, the next block at base A^16: ImpulseGen).
template <std::size_t kWidth>
GT_INLINE void generateBlock(const ImpulseGen& G, uint32_t base, std::size_t m0, float* __restrict ux,
                             float* __restrict uy, float* __restrict uz, float* __restrict wk, float* __restrict f0,
                             float* __restrict o1, float* __restrict o2, float* __restrict o3) {
  for (std::size_t m = m0; m < m0 + kWidth; ++m) {
    const uint32_t xm = base * G.lane[m - m0];
    float w, f, a, b, c;
    impulseKernel(G, uniformOf(xm * G.mW), uniformOf(xm * G.mF0), uniformOf(xm * G.mA), uniformOf(xm * G.mB), w, f,
                  a, b, c);
    wk[m] = w, f0[m] = f, o1[m] = a, o2[m] = b, o3[m] = c;
    ux[m] = uniformOf(xm * G.mX);
    uy[m] = uniformOf(xm * G.mY);
    uz[m] = uniformOf(xm * G.mZ);
  }
}

// Blocks of 16 lanes; a last block with at most 8 impulses computes only its first 8
// lanes: 3D cells hold ~4-5 impulses (30 per kernel over 2 pi cells), so most cells are
// one half block, and the generation of the cells a scattered point needs (bounce hits)
// halves.
GT_CLONES
void generateLoop(const ImpulseGen& g, uint32_t x0, std::size_t count, float* __restrict ux, float* __restrict uy,
                  float* __restrict uz, float* __restrict wk, float* __restrict f0, float* __restrict o1,
                  float* __restrict o2, float* __restrict o3) {
  const ImpulseGen G = g;
  uint32_t base = x0;
  for (std::size_t m0 = 0; m0 < count; m0 += kLanes, base *= G.block) {
    if (count - m0 <= 8) generateBlock<8>(G, base, m0, ux, uy, uz, wk, f0, o1, o2, o3);
    else generateBlock<kLanes>(G, base, m0, ux, uy, uz, wk, f0, o1, o2, o3);
  }
}

// ---- surface noise ----------------------------------------------------------------------
GT_CLONES
void surfaceCullLoop(const SurfaceFrame& frame, std::size_t n, const float* __restrict ci,
                     const float* __restrict cj, const float* __restrict ck, const float* __restrict ux,
                     const float* __restrict uy, const float* __restrict uz, float* __restrict h,
                     float* __restrict u, float* __restrict v, float* __restrict d2, int32_t* __restrict keep) {
  const SurfaceFrame F = frame;  // a local copy: the stores cannot alias it
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
    for (std::size_t i = i0; i < i0 + kLanes; ++i)
      keep[i] = surfaceOffsets(F, ci[i], cj[i], ck[i], ux[i], uy[i], uz[i], h[i], u[i], v[i], d2[i]) ? -1 : 0;
}

template <std::size_t kBlock, int kOrient, bool kFiltered, int kOut>
GT_INLINE void surfaceTermsLoop(const SurfaceFrame& F, std::size_t m, const float* __restrict h,
                                const float* __restrict u, const float* __restrict v, const float* __restrict d2,
                                const float* __restrict wK, const float* __restrict F0, const float* __restrict o1,
                                const float* __restrict o2, const float* __restrict o3, float* __restrict val,
                                float* __restrict gt, float* __restrict gb) {
  for (std::size_t i0 = 0; i0 < m; i0 += kBlock)
  for (std::size_t i = i0; i < i0 + kBlock; ++i) {
    float a, b = 0.0f, c = 0.0f;
    surfaceTerm<kOrient, kFiltered, kOut>(F, h[i], u[i], v[i], d2[i], wK[i], F0[i], o1[i], o2[i], o3[i], a, b, c);
    val[i] = a;
    if constexpr (kOut == kTermGrad) {
      gt[i] = b;
      gb[i] = c;
    } else if constexpr (kOut == kTermPhasor) {
      gt[i] = b;
    }
  }
}

GT_CLONES
void surfaceTermsDispatch(const SurfaceFrame& frame, int orient, bool filtered, int out, std::size_t m,
                          float* const* in, float* val, float* gt, float* gb) {
  const SurfaceFrame F = frame;
#define GT_SURFACE(O, FI, G)                                                                                \
  if (orient == O && filtered == FI && out == G)                                                            \
    return kWideBlocks ? surfaceTermsLoop<16, O, FI, G>(F, m, in[0], in[1], in[2], in[3], in[4], in[5], in[6],   \
                                                        in[7], in[8], val, gt, gb)                              \
                       : surfaceTermsLoop<8, O, FI, G>(F, m, in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], \
                                                       in[8], val, gt, gb);
#define GT_SURFACE_OUTS(O, FI) GT_SURFACE(O, FI, kTermValue) GT_SURFACE(O, FI, kTermGrad) GT_SURFACE(O, FI, kTermPhasor)
  GT_SURFACE_OUTS(kFixedW0, false) GT_SURFACE_OUTS(kFixedW0, true)
  GT_SURFACE_OUTS(kRandomW0, false) GT_SURFACE_OUTS(kRandomW0, true)
  GT_SURFACE_OUTS(kDir3, false) GT_SURFACE_OUTS(kDir3, true)
#undef GT_SURFACE_OUTS
#undef GT_SURFACE
}

// ---- solid noise ------------------------------------------------------------------------
GT_CLONES
void solidCullLoop(const SolidFrame& frame, std::size_t n, const float* __restrict ci, const float* __restrict cj,
                   const float* __restrict ck, const float* __restrict ux, const float* __restrict uy,
                   const float* __restrict uz, float* __restrict dx, float* __restrict dy, float* __restrict dz,
                   float* __restrict d2, int32_t* __restrict keep) {
  const SolidFrame F = frame;
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
    for (std::size_t i = i0; i < i0 + kLanes; ++i)
      keep[i] = solidOffsets(F, ci[i], cj[i], ck[i], ux[i], uy[i], uz[i], dx[i], dy[i], dz[i], d2[i]) ? -1 : 0;
}

template <std::size_t kBlock, int kMode>
GT_INLINE void solidTermsLoop(const SolidFrame& F, std::size_t m, const float* __restrict dx,
                              const float* __restrict dy, const float* __restrict dz, const float* __restrict d2,
                              const float* __restrict wK, const float* __restrict F0, const float* __restrict Dx,
                              const float* __restrict Dy, const float* __restrict Dz, float* __restrict val,
                              float* __restrict gx, float* __restrict gy, float* __restrict gz) {
  for (std::size_t i0 = 0; i0 < m; i0 += kBlock)
  for (std::size_t i = i0; i < i0 + kBlock; ++i) {
    float a, b = 0.0f, c = 0.0f, d = 0.0f;
    solidTerm<kMode>(F, dx[i], dy[i], dz[i], d2[i], wK[i], F0[i], Dx[i], Dy[i], Dz[i], a, b, c, d);
    val[i] = a;
    if constexpr (kMode == kSolidPhasor || kMode == kSolidSlicePhasor) gx[i] = b;
    if constexpr (kMode == kSolidGrad) {
      gx[i] = b;
      gy[i] = c;
      gz[i] = d;
    }
  }
}

GT_CLONES
void solidTermsDispatch(const SolidFrame& frame, int mode, std::size_t m, float* const* in, float* val, float* gx,
                        float* gy, float* gz) {
  const SolidFrame F = frame;
#define GT_SOLID(M) \
  GT_BLOCKED(solidTermsLoop, M, (F, m, in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], in[8], val, gx, gy, gz))
  if (mode == kSolidValue) GT_SOLID(kSolidValue);
  else if (mode == kSolidGrad) GT_SOLID(kSolidGrad);
  else if (mode == kSolidSlice) GT_SOLID(kSolidSlice);
  else if (mode == kSolidPhasor) GT_SOLID(kSolidPhasor);
  else GT_SOLID(kSolidSlicePhasor);
#undef GT_SOLID
}


#if GT_X86
// ---- passes 1 and 2 in one (AVX2) ---------------------------------------------------------
// The cull of surfaceOffsets / solidOffsets on 8 candidates at a time (the same operations
// in the same order, no FMA: the same bits), and the accepted ones' 4 offsets and kCopied
// neighbourhood fields left-packed straight into dst: no per-candidate arrays and no
// second pass over them (the separate passes moved 9 arrays of every candidate twice;
// ~4 in 5 are culled). The last block masks its lanes past n (they read padding).
#define GT_AVX2 __attribute__((target("avx2,popcnt")))

// The accepted lanes of the block of 8 at i as a bit mask, lanes past n (padding) dropped.
GT_AVX2 GT_INLINE unsigned liveMask(__m256 accept, std::size_t i, std::size_t n) {
  const unsigned mask = unsigned(_mm256_movemask_ps(accept));
  return n - i < 8 ? mask & ((1u << (n - i)) - 1u) : mask;
}

template <unsigned kCopied>
GT_AVX2 GT_INLINE std::size_t packBlockAvx2(std::size_t i, std::size_t n, std::size_t m, __m256 accept,
                                            const __m256 (&out)[4], const float* const (&copied)[kCopied],
                                            float* const (&dst)[4 + kCopied]) {
  const unsigned mask = liveMask(accept, i, n);
  const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLeftPack.perm[mask]));
  for (unsigned a = 0; a < 4; ++a) _mm256_storeu_ps(dst[a] + m, _mm256_permutevar8x32_ps(out[a], perm));
  for (unsigned c = 0; c < kCopied; ++c)
    _mm256_storeu_ps(dst[4 + c] + m, _mm256_permutevar8x32_ps(_mm256_loadu_ps(copied[c] + i), perm));
  return m + unsigned(__builtin_popcount(mask));
}

// What a fused loop reads (a candidate's cell and position in it; the kCopied kernel fields
// from kWK) and the arrays it packs into (4 offsets, then the copied fields).
template <unsigned kCopied>
struct PackStreams {
  const float* in[6];
  const float* copied[kCopied];
  float* dst[4 + kCopied];
  PackStreams(const Neighbourhood& nb, float* const* to) {
    for (unsigned a = 0; a < 6; ++a) in[a] = nb.field(kCi + a);
    for (unsigned c = 0; c < kCopied; ++c) copied[c] = nb.field(kWK + c);
    for (unsigned a = 0; a < 4 + kCopied; ++a) dst[a] = to[a];
  }
};

// Scalar twin: lanes::surfaceOffsets, then compactScalar.
template <unsigned kCopied>
GT_AVX2 std::size_t surfaceCullCompactAvx2(const SurfaceFrame& F, const Neighbourhood& nb, float* const* to) {
  const std::size_t n = nb.n;
  const PackStreams<kCopied> S(nb, to);
  const float *ci = S.in[0], *cj = S.in[1], *ck = S.in[2], *ux = S.in[3], *uy = S.in[4], *uz = S.in[5];
  const __m256 cell = _mm256_set1_ps(F.cell), p0 = _mm256_set1_ps(F.pc[0]), p1 = _mm256_set1_ps(F.pc[1]),
               p2 = _mm256_set1_ps(F.pc[2]);
  const __m256 n0 = _mm256_set1_ps(F.n[0]), n1 = _mm256_set1_ps(F.n[1]), n2 = _mm256_set1_ps(F.n[2]);
  const __m256 t0 = _mm256_set1_ps(F.t[0]), t1 = _mm256_set1_ps(F.t[1]), t2 = _mm256_set1_ps(F.t[2]);
  const __m256 b0 = _mm256_set1_ps(F.b[0]), b1 = _mm256_set1_ps(F.b[1]), b2 = _mm256_set1_ps(F.b[2]);
  const __m256 r = _mm256_set1_ps(F.r), r2 = _mm256_set1_ps(F.r2), sign = _mm256_set1_ps(-0.0f);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 8) {
    const __m256 dx =
        _mm256_mul_ps(cell, _mm256_add_ps(_mm256_sub_ps(_mm256_loadu_ps(ci + i), p0), _mm256_loadu_ps(ux + i)));
    const __m256 dy =
        _mm256_mul_ps(cell, _mm256_add_ps(_mm256_sub_ps(_mm256_loadu_ps(cj + i), p1), _mm256_loadu_ps(uy + i)));
    const __m256 dz =
        _mm256_mul_ps(cell, _mm256_add_ps(_mm256_sub_ps(_mm256_loadu_ps(ck + i), p2), _mm256_loadu_ps(uz + i)));
    __m256 out[4];
    out[0] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, n0), _mm256_mul_ps(dy, n1)), _mm256_mul_ps(dz, n2));
    out[1] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, t0), _mm256_mul_ps(dy, t1)), _mm256_mul_ps(dz, t2));
    out[2] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, b0), _mm256_mul_ps(dy, b1)), _mm256_mul_ps(dz, b2));
    out[3] = _mm256_add_ps(_mm256_mul_ps(out[1], out[1]), _mm256_mul_ps(out[2], out[2]));
    const __m256 accept = _mm256_and_ps(_mm256_cmp_ps(_mm256_andnot_ps(sign, out[0]), r, _CMP_LT_OQ),
                                        _mm256_cmp_ps(out[3], r2, _CMP_LT_OQ));
    m = packBlockAvx2<kCopied>(i, n, m, accept, out, S.copied, S.dst);
  }
  return m;
}

// Scalar twin: lanes::solidOffsets, then compactScalar.
GT_AVX2 std::size_t solidCullCompactAvx2(const SolidFrame& F, const Neighbourhood& nb, float* const* to) {
  constexpr unsigned kCopied = 5;
  const std::size_t n = nb.n;
  const PackStreams<kCopied> S(nb, to);
  const float *ci = S.in[0], *cj = S.in[1], *ck = S.in[2], *ux = S.in[3], *uy = S.in[4], *uz = S.in[5];
  const __m256 cell = _mm256_set1_ps(F.cell), p0 = _mm256_set1_ps(F.pc[0]), p1 = _mm256_set1_ps(F.pc[1]),
               p2 = _mm256_set1_ps(F.pc[2]), r2 = _mm256_set1_ps(F.r2);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 8) {
    __m256 out[4];
    out[0] = _mm256_mul_ps(cell, _mm256_sub_ps(_mm256_sub_ps(p0, _mm256_loadu_ps(ci + i)), _mm256_loadu_ps(ux + i)));
    out[1] = _mm256_mul_ps(cell, _mm256_sub_ps(_mm256_sub_ps(p1, _mm256_loadu_ps(cj + i)), _mm256_loadu_ps(uy + i)));
    out[2] = _mm256_mul_ps(cell, _mm256_sub_ps(_mm256_sub_ps(p2, _mm256_loadu_ps(ck + i)), _mm256_loadu_ps(uz + i)));
    out[3] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(out[0], out[0]), _mm256_mul_ps(out[1], out[1])),
                           _mm256_mul_ps(out[2], out[2]));
    m = packBlockAvx2<kCopied>(i, n, m, _mm256_cmp_ps(out[3], r2, _CMP_LT_OQ), out, S.copied, S.dst);
  }
  return m;
}
// ---- passes 1 and 2 in one (AVX-512) ------------------------------------------------------
// The AVX2 loops above on 16 lanes: the same operations in the same order (no FMA), the
// accepted lanes compressed in a register and stored whole (dst has kPad floats of room
// past m; vcompressps to memory is microcoded on Intel cores). On the study's reference
// the separate cull and compact passes were 13 % of the process (AVX-512 host).
#define GT_AVX512 __attribute__((target("avx512f,popcnt")))

template <unsigned kCopied>
GT_AVX512 GT_INLINE std::size_t packBlockAvx512(std::size_t i, std::size_t m, __mmask16 mask, const __m512 (&out)[4],
                                                const float* const (&copied)[kCopied],
                                                float* const (&dst)[4 + kCopied]) {
  for (unsigned a = 0; a < 4; ++a) _mm512_storeu_ps(dst[a] + m, _mm512_maskz_compress_ps(mask, out[a]));
  for (unsigned c = 0; c < kCopied; ++c)
    _mm512_storeu_ps(dst[4 + c] + m, _mm512_maskz_compress_ps(mask, _mm512_loadu_ps(copied[c] + i)));
  return m + unsigned(__builtin_popcount(unsigned(mask)));
}

// Scalar twin: lanes::surfaceOffsets, then compactScalar.
template <unsigned kCopied>
GT_AVX512 std::size_t surfaceCullCompactAvx512(const SurfaceFrame& F, const Neighbourhood& nb, float* const* to) {
  const std::size_t n = nb.n;
  const PackStreams<kCopied> S(nb, to);
  const float *ci = S.in[0], *cj = S.in[1], *ck = S.in[2], *ux = S.in[3], *uy = S.in[4], *uz = S.in[5];
  const __m512 cell = _mm512_set1_ps(F.cell), p0 = _mm512_set1_ps(F.pc[0]), p1 = _mm512_set1_ps(F.pc[1]),
               p2 = _mm512_set1_ps(F.pc[2]);
  const __m512 n0 = _mm512_set1_ps(F.n[0]), n1 = _mm512_set1_ps(F.n[1]), n2 = _mm512_set1_ps(F.n[2]);
  const __m512 t0 = _mm512_set1_ps(F.t[0]), t1 = _mm512_set1_ps(F.t[1]), t2 = _mm512_set1_ps(F.t[2]);
  const __m512 b0 = _mm512_set1_ps(F.b[0]), b1 = _mm512_set1_ps(F.b[1]), b2 = _mm512_set1_ps(F.b[2]);
  const __m512 r = _mm512_set1_ps(F.r), r2 = _mm512_set1_ps(F.r2);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 16) {
    const __m512 dx =
        _mm512_mul_ps(cell, _mm512_add_ps(_mm512_sub_ps(_mm512_loadu_ps(ci + i), p0), _mm512_loadu_ps(ux + i)));
    const __m512 dy =
        _mm512_mul_ps(cell, _mm512_add_ps(_mm512_sub_ps(_mm512_loadu_ps(cj + i), p1), _mm512_loadu_ps(uy + i)));
    const __m512 dz =
        _mm512_mul_ps(cell, _mm512_add_ps(_mm512_sub_ps(_mm512_loadu_ps(ck + i), p2), _mm512_loadu_ps(uz + i)));
    __m512 out[4];
    out[0] = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, n0), _mm512_mul_ps(dy, n1)), _mm512_mul_ps(dz, n2));
    out[1] = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, t0), _mm512_mul_ps(dy, t1)), _mm512_mul_ps(dz, t2));
    out[2] = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, b0), _mm512_mul_ps(dy, b1)), _mm512_mul_ps(dz, b2));
    out[3] = _mm512_add_ps(_mm512_mul_ps(out[1], out[1]), _mm512_mul_ps(out[2], out[2]));
    const __mmask16 inSlab = _mm512_mask_cmp_ps_mask(liveMask16(i, n), _mm512_abs_ps(out[0]), r, _CMP_LT_OQ);
    m = packBlockAvx512<kCopied>(i, m, _mm512_mask_cmp_ps_mask(inSlab, out[3], r2, _CMP_LT_OQ), out, S.copied, S.dst);
  }
  return m;
}

// Scalar twin: lanes::solidOffsets, then compactScalar.
GT_AVX512 std::size_t solidCullCompactAvx512(const SolidFrame& F, const Neighbourhood& nb, float* const* to) {
  constexpr unsigned kCopied = 5;
  const std::size_t n = nb.n;
  const PackStreams<kCopied> S(nb, to);
  const float *ci = S.in[0], *cj = S.in[1], *ck = S.in[2], *ux = S.in[3], *uy = S.in[4], *uz = S.in[5];
  const __m512 cell = _mm512_set1_ps(F.cell), p0 = _mm512_set1_ps(F.pc[0]), p1 = _mm512_set1_ps(F.pc[1]),
               p2 = _mm512_set1_ps(F.pc[2]), r2 = _mm512_set1_ps(F.r2);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 16) {
    __m512 out[4];
    out[0] = _mm512_mul_ps(cell, _mm512_sub_ps(_mm512_sub_ps(p0, _mm512_loadu_ps(ci + i)), _mm512_loadu_ps(ux + i)));
    out[1] = _mm512_mul_ps(cell, _mm512_sub_ps(_mm512_sub_ps(p1, _mm512_loadu_ps(cj + i)), _mm512_loadu_ps(uy + i)));
    out[2] = _mm512_mul_ps(cell, _mm512_sub_ps(_mm512_sub_ps(p2, _mm512_loadu_ps(ck + i)), _mm512_loadu_ps(uz + i)));
    out[3] = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(out[0], out[0]), _mm512_mul_ps(out[1], out[1])),
                           _mm512_mul_ps(out[2], out[2]));
    m = packBlockAvx512<kCopied>(i, m, _mm512_mask_cmp_ps_mask(liveMask16(i, n), out[3], r2, _CMP_LT_OQ), out,
                                 S.copied, S.dst);
  }
  return m;
}
#undef GT_AVX512

// A sub-box pre-cull (scalar twin: subCullScalar): the box's impulses whose position
// relative to the box's low corner, (ci - lo) + ux (small exact integers plus the position
// in the cell, so tests keep their precision however far the box is from the origin),
// passes reach(x, y, z) (a mask of 8 lanes), in order, every field, into out.
template <class Reach>
GT_AVX2 GT_INLINE std::size_t subCullAvx2(const Neighbourhood& box, Reach&& reach, Neighbourhood& out) {
  const std::size_t n = box.n;
  __m256 org[3];
  for (int a = 0; a < 3; ++a) org[a] = _mm256_set1_ps(float(box.lo[a]));
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 8) {
    __m256 x[3];
    for (int a = 0; a < 3; ++a)
      x[a] = _mm256_add_ps(_mm256_sub_ps(_mm256_loadu_ps(box.field(kCi + a) + i), org[a]),
                           _mm256_loadu_ps(box.field(kUx + a) + i));
    const unsigned mask = liveMask(reach(x), i, n);
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLeftPack.perm[mask]));
    for (unsigned k = 0; k < kFieldCount; ++k)
      _mm256_storeu_ps(out.f[k].data() + m, _mm256_permutevar8x32_ps(_mm256_loadu_ps(box.field(k) + i), perm));
    m += unsigned(__builtin_popcount(mask));
  }
  return m;
}

// lanes::boxDistance2(lo, hi, x) < reach2.
GT_AVX2 std::size_t solidSubCullAvx2(const Neighbourhood& box, const float* lo, const float* hi, float reach2,
                                     Neighbourhood& out) {
  const __m256 zero = _mm256_setzero_ps(), r2 = _mm256_set1_ps(reach2);
  __m256 l[3], h[3];
  for (int a = 0; a < 3; ++a) l[a] = _mm256_set1_ps(lo[a]), h[a] = _mm256_set1_ps(hi[a]);
  return subCullAvx2(box, [&](const __m256 (&x)[3]) GT_AVX2 {
    __m256 d2 = zero;
    for (int a = 0; a < 3; ++a) {
      const __m256 e = _mm256_max_ps(_mm256_max_ps(_mm256_sub_ps(l[a], x[a]), _mm256_sub_ps(x[a], h[a])), zero);
      d2 = _mm256_add_ps(d2, _mm256_mul_ps(e, e));
    }
    return _mm256_cmp_ps(d2, r2, _CMP_LT_OQ);
  }, out);
}

// lanes::surfaceSubReach(n, t, b, hReach, lReach2, x - centre).
GT_AVX2 std::size_t surfaceSubCullAvx2(const Neighbourhood& box, const SurfaceSubReach& R, Neighbourhood& out) {
  __m256 c[3], n[3], t[3], b[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = _mm256_set1_ps(R.centre[a]);
    n[a] = _mm256_set1_ps(R.n[a]), t[a] = _mm256_set1_ps(R.t[a]), b[a] = _mm256_set1_ps(R.b[a]);
  }
  const __m256 hReach = _mm256_set1_ps(R.hReach), lReach2 = _mm256_set1_ps(R.lReach2);
  const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  return subCullAvx2(box, [&](const __m256 (&x)[3]) GT_AVX2 {
    const __m256 d[3] = {_mm256_sub_ps(x[0], c[0]), _mm256_sub_ps(x[1], c[1]), _mm256_sub_ps(x[2], c[2])};
    const auto dot = [&](const __m256 (&w)[3]) GT_AVX2 {
      return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(d[0], w[0]), _mm256_mul_ps(d[1], w[1])), _mm256_mul_ps(d[2], w[2]));
    };
    const __m256 h = dot(n), u = dot(t), v = dot(b);
    const __m256 inSlab = _mm256_cmp_ps(_mm256_and_ps(h, absMask), hReach, _CMP_LT_OQ);
    const __m256 l2 = _mm256_add_ps(_mm256_mul_ps(u, u), _mm256_mul_ps(v, v));
    return _mm256_and_ps(inSlab, _mm256_cmp_ps(l2, lReach2, _CMP_LT_OQ));
  }, out);
}
#undef GT_AVX2
#endif

// ---- 2D noise ---------------------------------------------------------------------------
GT_CLONES
void plane2OffsetsLoop(std::size_t n, float lx, float ly, const float* __restrict x, const float* __restrict y,
                       const float* __restrict fx, const float* __restrict fy, float* __restrict d2,
                       float* __restrict phase) {
  for (std::size_t i = 0; i < n; ++i) {
    float dx, dy;
    plane2Offsets(lx, ly, x[i], y[i], fx[i], fy[i], dx, dy, d2[i], phase[i]);
  }
}

#if GT_X86
// plane2Offsets on 8 impulses (the same operations in the same order, no FMA: the same
// bits), left-packed by the comparison mask (kLeftPack); the tail as the scalar twin.
__attribute__((target("avx2,popcnt")))
std::size_t plane2CullAvx2(std::size_t n, float lx, float ly, float radius2, const float* x, const float* y,
                           const float* fx, const float* fy, const float* am, float* d2o, float* pho, float* ampo) {
  const __m256 vlx = _mm256_set1_ps(lx), vly = _mm256_set1_ps(ly), vr2 = _mm256_set1_ps(radius2);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 8) {  // the last block masks its lanes past n (padding)
    const __m256 dx = _mm256_sub_ps(vlx, _mm256_loadu_ps(x + i));
    const __m256 dy = _mm256_sub_ps(vly, _mm256_loadu_ps(y + i));
    const __m256 d2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy));
    const __m256 ph = _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(fx + i), dx), _mm256_mul_ps(_mm256_loadu_ps(fy + i), dy));
    const unsigned mask = liveMask(_mm256_cmp_ps(d2, vr2, _CMP_LT_OQ), i, n);
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLeftPack.perm[mask]));
    _mm256_storeu_ps(d2o + m, _mm256_permutevar8x32_ps(d2, perm));
    _mm256_storeu_ps(pho + m, _mm256_permutevar8x32_ps(ph, perm));
    _mm256_storeu_ps(ampo + m, _mm256_permutevar8x32_ps(_mm256_loadu_ps(am + i), perm));
    m += unsigned(__builtin_popcount(mask));
  }
  return m;
}
// Scalar twin: x = ox + ux, y = oy + uy and lanes::plane2RectDistance2 per impulse, then
// an always-write, advance-if-kept copy (plane2GatherCell). Masked loads for the last
// block: a cell's records need not be padded.
__attribute__((target("avx2,popcnt")))
std::size_t plane2GatherCellAvx2(std::size_t n, float ox, float oy, float y0, float y1, float reach2,
                                 const float* const* in, float* const* out) {
  const __m256 vox = _mm256_set1_ps(ox), voy = _mm256_set1_ps(oy), vy0 = _mm256_set1_ps(y0),
               vy1 = _mm256_set1_ps(y1), one = _mm256_set1_ps(1.0f), vr2 = _mm256_set1_ps(reach2),
               zero = _mm256_setzero_ps();
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 8) {
    const __m256i live = _mm256_cmpgt_epi32(_mm256_set1_epi32(int(std::min<std::size_t>(n - i, 8))), lane);
    __m256 f[5];
    for (unsigned a = 0; a < 5; ++a) f[a] = _mm256_maskload_ps(in[a] + i, live);
    f[0] = _mm256_add_ps(vox, f[0]);
    f[1] = _mm256_add_ps(voy, f[1]);
    const __m256 ex = _mm256_max_ps(_mm256_max_ps(_mm256_sub_ps(zero, f[0]), _mm256_sub_ps(f[0], one)), zero);
    const __m256 ey = _mm256_max_ps(_mm256_max_ps(_mm256_sub_ps(vy0, f[1]), _mm256_sub_ps(f[1], vy1)), zero);
    const __m256 d2 = _mm256_add_ps(_mm256_mul_ps(ex, ex), _mm256_mul_ps(ey, ey));
    const unsigned mask = unsigned(_mm256_movemask_ps(_mm256_and_ps(_mm256_cmp_ps(d2, vr2, _CMP_LT_OQ),
                                                                   _mm256_castsi256_ps(live))));
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLeftPack.perm[mask]));
    for (unsigned a = 0; a < 5; ++a) _mm256_storeu_ps(out[a] + m, _mm256_permutevar8x32_ps(f[a], perm));
    m += unsigned(__builtin_popcount(mask));
  }
  return m;
}
#endif

template <bool kWindow>
GT_INLINE void plane2TermsLoop(float piA2, float invRadius2, std::size_t n, const float* __restrict d2,
                               const float* __restrict phase, const float* __restrict amp, float* __restrict term) {
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
    for (std::size_t i = i0; i < i0 + kLanes; ++i) term[i] = plane2Value<kWindow>(piA2, invRadius2, amp[i], d2[i], phase[i]);
}

GT_CLONES
void plane2TermsDispatch(float piA2, float invRadius2, bool window, std::size_t n, const float* d2, const float* phase,
                         const float* amp, float* term) {
  if (window) plane2TermsLoop<true>(piA2, invRadius2, n, d2, phase, amp, term);
  else plane2TermsLoop<false>(piA2, invRadius2, n, d2, phase, amp, term);
}


template <bool kWindow>
GT_INLINE void plane2PhasorLoop(float piA2, float invRadius2, std::size_t n, const float* __restrict d2,
                                const float* __restrict phase, const float* __restrict amp, float* __restrict re,
                                float* __restrict im) {
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
    for (std::size_t i = i0; i < i0 + kLanes; ++i)
      plane2Phasor<kWindow>(piA2, invRadius2, amp[i], d2[i], phase[i], re[i], im[i]);
}

GT_CLONES
void plane2PhasorDispatch(float piA2, float invRadius2, bool window, std::size_t n, const float* d2,
                          const float* phase, const float* amp, float* re, float* im) {
  if (window) plane2PhasorLoop<true>(piA2, invRadius2, n, d2, phase, amp, re, im);
  else plane2PhasorLoop<false>(piA2, invRadius2, n, d2, phase, amp, re, im);
}

#if GT_X86
// plane2CullAvx2 on 16 lanes (the same operations in the same order: the same bits), the
// accepted lanes compressed in a register and stored whole (the scratch has 16 floats of
// room past m). Masked loads: the neighbourhood is padded by 8 floats only.
__attribute__((target("avx512f,popcnt")))
std::size_t plane2CullAvx512(std::size_t n, float lx, float ly, float radius2, const float* x, const float* y,
                             const float* fx, const float* fy, const float* am, float* d2o, float* pho, float* ampo) {
  const __m512 vlx = _mm512_set1_ps(lx), vly = _mm512_set1_ps(ly), vr2 = _mm512_set1_ps(radius2);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 live = liveMask16(i, n);
    const __m512 dx = _mm512_sub_ps(vlx, _mm512_maskz_loadu_ps(live, x + i));
    const __m512 dy = _mm512_sub_ps(vly, _mm512_maskz_loadu_ps(live, y + i));
    const __m512 d2 = _mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy));
    const __m512 ph = _mm512_add_ps(_mm512_mul_ps(_mm512_maskz_loadu_ps(live, fx + i), dx),
                                    _mm512_mul_ps(_mm512_maskz_loadu_ps(live, fy + i), dy));
    const __mmask16 mask = _mm512_mask_cmp_ps_mask(live, d2, vr2, _CMP_LT_OQ);
    _mm512_storeu_ps(d2o + m, _mm512_maskz_compress_ps(mask, d2));
    _mm512_storeu_ps(pho + m, _mm512_maskz_compress_ps(mask, ph));
    _mm512_storeu_ps(ampo + m, _mm512_maskz_compress_ps(mask, _mm512_maskz_loadu_ps(live, am + i)));
    m += unsigned(__builtin_popcount(unsigned(mask)));
  }
  return m;
}

// Sum8{}.addAll(v, n).total(), the eight partial sums in one register (GCC vector type,
// the caller's ISA) rather than in memory: the 2D pair runs' sums were a chain of
// store-forwarded scalar adds (2D batch, AVX-512 host: 75 -> 53 ns with the pair run).
// The last block adds +0 in its lanes past n: a partial sum is never -0 (it starts at +0,
// and x + y is -0 only if both are), so x + 0 is x, bit for bit. v needs 8 readable
// floats past n (the term loops' padding; never summed).
GT_INLINE float sum8Register(const float* v, std::size_t n) {
  using V8 = float __attribute__((vector_size(32)));
  using I8 = int32_t __attribute__((vector_size(32)));
  V8 acc{}, x;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::memcpy(&x, v + i, sizeof x);
    acc += x;
  }
  if (i < n) {
    std::memcpy(&x, v + i, sizeof x);
    const I8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
    acc += lane < int32_t(n - i) ? x : V8{};
  }
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

using Plane2CullFn = std::size_t (*)(std::size_t, float, float, float, const float*, const float*, const float*,
                                     const float*, const float*, float*, float*, float*);

// The 2D batch path's values (or phasors) for a run of points sharing one neighbourhood,
// two points at a time: each point's cull (kCull), the second point's accepted kernels
// right after the first's, one term pass over both (16-lane blocks: a pair computes ~8
// lanes of padding where two points alone compute ~16), then each point's Sum8 over its
// own terms (sum8Register). A term's bits do not depend on its lane, and Sum8 numbers a
// point's terms from its first, so every sum is the one point by point gives. No calls
// per point but the culls. Inlined into one function per ISA below, whose target the term
// loop takes.
// (Scalar twin: plane2Cull, the term loop and Sum8 per point.)
template <bool kPhasor, bool kWindow, Plane2CullFn kCull>
GT_INLINE void plane2RunPairs(const Plane2Run& r, std::size_t k, const float* lx, const float* ly, float* sums,
                              float* imag) {
  float *d2 = r.d2, *ph = r.phase, *am = r.amp, *term = r.term, *im = r.term2;
  for (std::size_t q = 0; q < k; q += 2) {
    const std::size_t mA = kCull(r.n, lx[q], ly[q], r.radius2, r.x, r.y, r.fx, r.fy, r.am, d2, ph, am);
    const bool pair = q + 1 < k;
    const std::size_t mB =
        pair ? kCull(r.n, lx[q + 1], ly[q + 1], r.radius2, r.x, r.y, r.fx, r.fy, r.am, d2 + mA, ph + mA, am + mA)
             : 0;
    if constexpr (kPhasor) plane2PhasorLoop<kWindow>(r.piA2, r.invRadius2, mA + mB, d2, ph, am, term, im);
    else plane2TermsLoop<kWindow>(r.piA2, r.invRadius2, mA + mB, d2, ph, am, term);
    for (unsigned s = 0; s < (pair ? 2u : 1u); ++s) {
      const std::size_t at = s ? mA : 0, m = s ? mB : mA;
      sums[q + s] = sum8Register(term + at, m);
      if constexpr (kPhasor) imag[q + s] = sum8Register(im + at, m);
    }
  }
}

// On AVX2 machines, or AVX-512 ones a test has asked for 8 lanes (useFusedCullLanes).
template <bool kPhasor, bool kWindow>
__attribute__((target("avx2,popcnt"))) void plane2RunAvx2(const Plane2Run& r, std::size_t k, const float* lx,
                                                         const float* ly, float* sums, float* imag) {
  plane2RunPairs<kPhasor, kWindow, plane2CullAvx2>(r, k, lx, ly, sums, imag);
}
// On AVX-512 machines: the 16-lane culls and 16-lane terms. (The AVX2 function measured
// slower here than the point-by-point path's 16-lane terms: 80-82 -> 86-87 ns.) The ISA
// kIsa checks, plus FMA (as the x86-64-v4 clones): with avx512f alone GCC left the term
// loop half scalar (93-95 ns).
template <bool kPhasor, bool kWindow>
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,fma,popcnt"))) void plane2RunAvx512(
    const Plane2Run& r, std::size_t k, const float* lx, const float* ly, float* sums, float* imag) {
  plane2RunPairs<kPhasor, kWindow, plane2CullAvx512>(r, k, lx, ly, sums, imag);
}
template <bool kPhasor, bool kWindow>
void plane2RunFused(const Plane2Run& r, std::size_t k, const float* lx, const float* ly, float* sums, float* imag) {
  if (fusedLanes == 16) plane2RunAvx512<kPhasor, kWindow>(r, k, lx, ly, sums, imag);
  else plane2RunAvx2<kPhasor, kWindow>(r, k, lx, ly, sums, imag);
}
#endif

template <bool kWindow>
GT_INLINE void plane2GradLoop(float piA2, float invRadius2, std::size_t n, const float* __restrict d2,
                              const float* __restrict dx, const float* __restrict dy, const float* __restrict amp,
                              const float* __restrict fx, const float* __restrict fy, float* __restrict term,
                              float* __restrict gx, float* __restrict gy) {
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes)
    for (std::size_t i = i0; i < i0 + kLanes; ++i) {
      float v, x, y;
      plane2ValueGrad<kWindow>(piA2, invRadius2, amp[i], d2[i], dx[i], dy[i], fx[i], fy[i], v, x, y);
      term[i] = v;
      gx[i] = x;
      gy[i] = y;
    }
}

GT_CLONES
void plane2GradDispatch(float piA2, float invRadius2, bool window, std::size_t n, const float* d2, const float* dx,
                        const float* dy, const float* amp, const float* fx, const float* fy, float* term, float* gx,
                        float* gy) {
  if (window) plane2GradLoop<true>(piA2, invRadius2, n, d2, dx, dy, amp, fx, fy, term, gx, gy);
  else plane2GradLoop<false>(piA2, invRadius2, n, d2, dx, dy, amp, fx, fy, term, gx, gy);
}

template <bool kWindow>
GT_INLINE void plane2SplatLoop(float* __restrict out, int n, const float* __restrict re, const float* __restrict im,
                               const float* __restrict dx2, float cr, float ci, float dy2, float r2, float invR2) {
  for (int q = 0; q < n; ++q) out[q] += plane2Splat<kWindow>(re[q], im[q], cr, ci, dx2[q], dy2, r2, invR2);
}

GT_CLONES
void plane2SplatDispatch(float* out, int n, const float* re, const float* im, const float* dx2, float cr, float ci,
                         float dy2, float r2, float invR2, bool window) {
  if (window) plane2SplatLoop<true>(out, n, re, im, dx2, cr, ci, dy2, r2, invR2);
  else plane2SplatLoop<false>(out, n, re, im, dx2, cr, ci, dy2, r2, invR2);
}

// Pass 2 after a cull loop: the first `arrays` of the offsets (s.all) and kernel fields.
std::size_t compactCulled(const Neighbourhood& nb, LaneScratch& s, unsigned arrays, float* const* dst) {
  const float* src[LaneScratch::kArrays] = {s.all[0].data(), s.all[1].data(), s.all[2].data(),
                                            s.all[3].data(), nb.field(kWK),   nb.field(kF0),
                                            nb.field(kO1),   nb.field(kO2),   nb.field(kO3)};
  return compact(nb.n, s.keep.data(), arrays, src, dst);
}

// Passes 1 and 2 apart: the cull loop (vectorised by the clones), then compact().
std::size_t surfaceCullThenCompact(const SurfaceFrame& F, unsigned arrays, const Neighbourhood& nb, LaneScratch& s,
                                   float* const* dst) {
  const std::size_t n = nb.n;
  surfaceCullLoop(F, n, nb.field(kCi), nb.field(kCj), nb.field(kCk), nb.field(kUx), nb.field(kUy), nb.field(kUz),
                  s.all[0].data(), s.all[1].data(), s.all[2].data(), s.all[3].data(), s.keep.data());
  return compactCulled(nb, s, arrays, dst);
}

std::size_t solidCullThenCompact(const SolidFrame& F, const Neighbourhood& nb, LaneScratch& s, float* const* dst) {
  const std::size_t n = nb.n;
  solidCullLoop(F, n, nb.field(kCi), nb.field(kCj), nb.field(kCk), nb.field(kUx), nb.field(kUy), nb.field(kUz),
                s.all[0].data(), s.all[1].data(), s.all[2].data(), s.all[3].data(), s.keep.data());
  return compactCulled(nb, s, LaneScratch::kArrays, dst);
}

}  // namespace

LeftPackTable::LeftPackTable() {
  for (unsigned mask = 0; mask < 256; ++mask) {
    unsigned k = 0;
    for (unsigned lane = 0; lane < 8; ++lane)
      if (mask & (1u << lane)) perm[mask][k++] = lane;
    for (; k < 8; ++k) perm[mask][k] = 0;
  }
}
const LeftPackTable kLeftPack;

void LaneScratch::reserve(std::size_t n) {
  const std::size_t need = n + Neighbourhood::kPad;
  if (keep.size() >= need) return;
  const std::size_t cap = 2 * need;
  for (auto& v : all) v.resize(cap);
  keep.resize(cap);
  for (auto& v : dense) v.resize(cap);
  for (auto* v : {&val, &g0, &g1, &g2}) v->resize(cap);
}

LaneScratch& threadLaneScratch() {
  thread_local LaneScratch s;
  return s;
}

void useFusedCull(bool on) {
  fusedCull = on;
  fusedLanes = on ? kHostFusedLanes : 0;
}

int useFusedCullLanes(int lanes) {
  fusedLanes = lanes >= 16 && kHostFusedLanes >= 16 ? 16 : lanes >= 8 && kHostFusedLanes >= 8 ? 8 : 0;
  return fusedLanes;
}

const char* simdTarget() {
#if GT_X86
  return kIsa == Isa::kAvx512 ? "avx512" : kIsa == Isa::kAvx2 ? "avx2" : "sse2";
#else
  return "scalar";
#endif
}

void generateImpulses(const ImpulseGen& G, uint32_t x0, std::size_t count, float* data, std::size_t stride) {
  generateLoop(G, x0, count, data, data + stride, data + 2 * stride, data + 3 * stride, data + 4 * stride,
               data + 5 * stride, data + 6 * stride, data + 7 * stride);
}

std::size_t surfaceTerms(const SurfaceFrame& F, int orient, bool filtered, int out, const Neighbourhood& nb,
                         LaneScratch& s, bool keep) {
  // With keep, each layer's last cull is kept (LaneScratch::culled), keyed by its inputs as
  // bits, the point first (it differs on a miss, ending the compare). One entry per layer id
  // (direct-mapped): a layer's next point overwrites it, so its arrays stay in L1 (a shared
  // round-robin set cost 12 % per evaluation). Without keep (no other noise object shares
  // the layer: the memo would only cost, ~5 %) the arrays are s.dense, one warm set.
  LaneScratch::Culled* c = nullptr;
  uint32_t key[LaneScratch::kKey];
  unsigned same = 0;
  if (keep) {
    const float in15[15] = {F.pc[0], F.pc[1], F.pc[2], F.cell, F.r,    F.r2,   F.n[0], F.n[1],
                            F.n[2],  F.t[0],  F.t[1],  F.t[2], F.b[0], F.b[1], F.b[2]};
    const int32_t box[8] = {nb.lo[0], nb.lo[1], nb.lo[2], nb.hi[0], nb.hi[1], nb.hi[2], int32_t(uint32_t(nb.id)),
                            int32_t(uint32_t(nb.id >> 32))};
    std::memcpy(key, in15, sizeof in15);
    std::memcpy(key + 15, box, sizeof box);
    key[23] = uint32_t(orient);  // a sub-box with projected directions gives kRandomW0 arrays
    c = &s.culled[nb.id % LaneScratch::kCulled];
    while (same < LaneScratch::kKey && c->key[same] == key[same]) ++same;
  }
  std::vector<float>* dense = c ? c->dense : s.dense;
  std::size_t m = c ? c->m : 0;
  if (same < LaneScratch::kKey) {  // passes 1 and 2
    const std::size_t n = nb.n, need = n + Neighbourhood::kPad;
    s.reserve(n);
    if (dense[0].size() < need)
      for (unsigned a = 0; a < LaneScratch::kArrays; ++a) dense[a].resize(2 * need);
    // Fixed orientations need no per-impulse direction: fewer arrays to move.
    const unsigned arrays = orient == kFixedW0 ? 6u : orient == kRandomW0 ? 8u : 9u;
    float* dst[LaneScratch::kArrays];
    for (unsigned a = 0; a < LaneScratch::kArrays; ++a) dst[a] = dense[a].data();
#if GT_X86
    if (fusedLanes == 16)
      m = arrays == 6u   ? surfaceCullCompactAvx512<2>(F, nb, dst)
          : arrays == 8u ? surfaceCullCompactAvx512<4>(F, nb, dst)
                         : surfaceCullCompactAvx512<5>(F, nb, dst);
    else if (fusedLanes == 8)
      m = arrays == 6u   ? surfaceCullCompactAvx2<2>(F, nb, dst)
          : arrays == 8u ? surfaceCullCompactAvx2<4>(F, nb, dst)
                         : surfaceCullCompactAvx2<5>(F, nb, dst);
    else
#endif
      m = surfaceCullThenCompact(F, arrays, nb, s, dst);
    if (c) {
      c->m = m;
      std::memcpy(c->key, key, sizeof key);
    }
  } else if (s.val.size() < m + Neighbourhood::kPad) {
    s.reserve(m);
  }
  float* in[LaneScratch::kArrays];
  for (unsigned a = 0; a < LaneScratch::kArrays; ++a) s.accepted[a] = in[a] = dense[a].data();
  surfaceTermsDispatch(F, orient, filtered, out, m, in, s.val.data(), s.g0.data(), s.g1.data());
  return m;
}

std::size_t solidTerms(const SolidFrame& F, int mode, const Neighbourhood& nb, LaneScratch& s) {
  s.reserve(nb.n);
  float* dst[LaneScratch::kArrays];
  for (unsigned a = 0; a < LaneScratch::kArrays; ++a) dst[a] = s.dense[a].data();
  std::size_t m;
#if GT_X86
  if (fusedLanes == 16) m = solidCullCompactAvx512(F, nb, dst);
  else if (fusedLanes == 8) m = solidCullCompactAvx2(F, nb, dst);
  else
#endif
    m = solidCullThenCompact(F, nb, s, dst);
  solidTermsDispatch(F, mode, m, dst, s.val.data(), s.g0.data(), s.g1.data(), s.g2.data());
  return m;
}

std::size_t plane2Cull(std::size_t n, float lx, float ly, float radius2, const float* x, const float* y,
                       const float* fx, const float* fy, const float* amp, float* allD2, float* allPhase, float* d2,
                       float* phase, float* ampOut) {
#if GT_X86
  if (kIsa != Isa::kSse2 && fusedCull) return plane2CullAvx2(n, lx, ly, radius2, x, y, fx, fy, amp, d2, phase, ampOut);
#endif
  plane2OffsetsLoop(n, lx, ly, x, y, fx, fy, allD2, allPhase);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {  // branch-free: always write, advance if inside
    d2[m] = allD2[i];
    phase[m] = allPhase[i];
    ampOut[m] = amp[i];
    m += allD2[i] < radius2 ? 1 : 0;
  }
  return m;
}

namespace {
// subCullAvx2's scalar twin: out's slots sized, the kept impulses copied, out's box set.
template <class Reach>
void subCullScalar(const Neighbourhood& box, Reach&& reach, Neighbourhood& out) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < box.n; ++i) {
    for (unsigned k = 0; k < kFieldCount; ++k) out.f[k][m] = box.field(k)[i];
    float x[3];
    for (int a = 0; a < 3; ++a) x[a] = (box.field(kCi + a)[i] - float(box.lo[a])) + box.field(kUx + a)[i];
    m += reach(x) ? 1 : 0;
  }
  out.n = m;
}

void prepareSub(const Neighbourhood& box, Neighbourhood& out) {
  for (auto& v : out.f)
    if (v.size() < box.n + Neighbourhood::kPad) v.resize(2 * (box.n + Neighbourhood::kPad), 0.0f);
  out.id = box.id;
  for (int a = 0; a < 3; ++a) out.lo[a] = box.lo[a], out.hi[a] = box.hi[a];
}
}  // namespace

void solidSubCull(const Neighbourhood& box, const float* lo, const float* hi, float reach2, Neighbourhood& out) {
  prepareSub(box, out);
#if GT_X86
  if (kIsa != Isa::kSse2 && fusedCull) {
    out.n = solidSubCullAvx2(box, lo, hi, reach2, out);
    return;
  }
#endif
  subCullScalar(box, [&](const float* x) { return boxDistance2(lo, hi, x[0], x[1], x[2]) < reach2; }, out);
}

void surfaceSubCull(const Neighbourhood& box, const SurfaceSubReach& R, Neighbourhood& out) {
  prepareSub(box, out);
#if GT_X86
  if (kIsa != Isa::kSse2 && fusedCull) {
    out.n = surfaceSubCullAvx2(box, R, out);
    return;
  }
#endif
  subCullScalar(box, [&](const float* x) {
    return surfaceSubReach(R.n, R.t, R.b, R.hReach, R.lReach2, x[0] - R.centre[0], x[1] - R.centre[1],
                           x[2] - R.centre[2]);
  }, out);
}

std::size_t plane2GatherCell(std::size_t n, float ox, float oy, float y0, float y1, float reach2,
                             const float* const* in, float* const* out) {
#if GT_X86
  if (kIsa != Isa::kSse2 && fusedCull) return plane2GatherCellAvx2(n, ox, oy, y0, y1, reach2, in, out);
#endif
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = ox + in[0][i], y = oy + in[1][i];
    out[0][m] = x, out[1][m] = y;
    for (unsigned a = 2; a < 5; ++a) out[a][m] = in[a][i];
    m += plane2RectDistance2(0.0f, 1.0f, y0, y1, x, y) < reach2 ? 1 : 0;
  }
  return m;
}

std::size_t plane2CullWithOffsets(std::size_t n, float lx, float ly, float radius2, const float* x, const float* y,
                                  const float* fx, const float* fy, const float* amp, float* d2, float* dx, float* dy,
                                  float* ampOut, float* fxOut, float* fyOut) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    float ph;
    plane2Offsets(lx, ly, x[i], y[i], 0.0f, 0.0f, dx[m], dy[m], d2[m], ph);
    ampOut[m] = amp[i];
    fxOut[m] = fx[i];
    fyOut[m] = fy[i];
    m += d2[m] < radius2 ? 1 : 0;
  }
  return m;
}

void plane2RunValues(const Plane2Run& r, std::size_t k, const float* lx, const float* ly, float* sums, float* imag) {
#if GT_X86
  if (fusedLanes != 0) {
    if (imag && r.window) plane2RunFused<true, true>(r, k, lx, ly, sums, imag);
    else if (imag) plane2RunFused<true, false>(r, k, lx, ly, sums, imag);
    else if (r.window) plane2RunFused<false, true>(r, k, lx, ly, sums, imag);
    else plane2RunFused<false, false>(r, k, lx, ly, sums, imag);
    return;
  }
#endif
  for (std::size_t q = 0; q < k; ++q) {
    const std::size_t m = plane2Cull(r.n, lx[q], ly[q], r.radius2, r.x, r.y, r.fx, r.fy, r.am, r.allD2, r.allPhase,
                                     r.d2, r.phase, r.amp);
    if (imag) plane2PhasorDispatch(r.piA2, r.invRadius2, r.window, m, r.d2, r.phase, r.amp, r.term, r.term2);
    else plane2TermsDispatch(r.piA2, r.invRadius2, r.window, m, r.d2, r.phase, r.amp, r.term);
    Sum8 sum;
    sum.addAll(r.term, m);
    sums[q] = sum.total();
    if (imag) {
      Sum8 i;
      i.addAll(r.term2, m);
      imag[q] = i.total();
    }
  }
}

void plane2TermsGrad(float piA2, float invRadius2, bool window, std::size_t m, const float* d2, const float* dx,
                     const float* dy, const float* amp, const float* fx, const float* fy, float* term, float* gx,
                     float* gy) {
  plane2GradDispatch(piA2, invRadius2, window, m, d2, dx, dy, amp, fx, fy, term, gx, gy);
}

void plane2SplatRow(float* out, int n, const float* re, const float* im, const float* dx2, float cr, float ci,
                    float dy2, float r2, float invR2, bool window) {
  plane2SplatDispatch(out, n, re, im, dx2, cr, ci, dy2, r2, invR2, window);
}

}  // namespace gabor::detail

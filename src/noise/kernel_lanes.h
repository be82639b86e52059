// The per-impulse arithmetic of surface, solid and 2D noise, one lane at a time: the
// scalar twin of kernel_loops.cpp. The reference evaluators call these functions impulse by
// impulse; kernel_loops.cpp calls the very same inline functions inside loops that GCC
// vectorises (cloned for AVX-512, AVX2 and SSE2, chosen at run time). Only +, *, /,
// sqrt, comparisons and selects (fast_math.h), compiled with -ffp-contract=off: every
// path gives the same bits, so a vectorised sum equals the scalar one exactly.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "noise/fast_math.h"
#include "noise/filter.h"
#include "noise/prng.h"

// Always inlined: the term loops vectorise only what is inlined into them, and GCC's
// heuristics left 11 of the 18 surfaceTerm variants as out-of-line scalar calls.
#if defined(__GNUC__)
#define GT_LANE inline __attribute__((always_inline))
#else
#define GT_LANE inline
#endif

namespace gabor::lanes {

constexpr float kTwoPi = 6.28318530717958648f;

// How a surface impulse is oriented in the tangent plane (the O1..O3 fields of its record).
enum Orient : int {
  kFixedW0 = 0,   // anisotropic: w0 from the layer, measured from t
  kRandomW0 = 1,  // sector: (cos w0, sin w0) drawn per impulse
  kDir3 = 2,      // isotropic: a random 3D unit direction, projected onto the plane
};

// Eq. 20-23 per kernel in float: the footprint part (PixelFilter) folded into a 2x2 map
// for the frequency and a quadratic form for the amplitude, so each kernel costs a few
// multiplies and one exp. u = M mu, K'/K = amp exp(-q / 2), q = mu^T Q mu.
struct FloatFilter {
  float m00 = 1, m01 = 0, m11 = 1;
  float q00 = 0, q01 = 0, q10 = 0, q11 = 0;
  float amp = 1;
  float piA2 = 0;  // pi a'^2 of the filtered kernels
  static FloatFilter from(const PixelFilter& f) {
    FloatFilter r;
    const PixelFilter::Matrices m = f.matrices();
    r.m00 = float(m.m00), r.m01 = float(m.m01), r.m11 = float(m.m11);
    r.q00 = float(m.q00), r.q01 = float(m.q01), r.q10 = float(m.q10), r.q11 = float(m.q11);
    r.amp = float(m.amp);
    r.piA2 = float(M_PI * f.a() * f.a());
    return r;
  }
  // Filtered frequency (cycles per unit) and amplitude factor of a kernel of frequency mu.
  GT_LANE void apply(float mx, float my, float& ux, float& uy, float& kScale) const {
    ux = m00 * mx + m01 * my;
    uy = m01 * mx + m11 * my;
    const float q = mx * (q00 * mx + q01 * my) + my * (q10 * mx + q11 * my);
    kScale = amp * fastmath::expNonPositive(-0.5f * q);
  }
};

// ---------------------------------------------------------------------------------------
// Generation of a cell's impulses (Sec. 4), for surface and solid noise. After the count,
// each impulse takes `draws` uniforms: position (3), weight, F0 when random, then up to
// two for its orientation. Draw d of impulse m is a pure function of the state x0 after
// the count: uniform(x0 a^(m draws + d + 1)) (the LCG is multiplicative), so impulses can
// be generated in parallel lanes; the reference draws the same uniforms one by one.
GT_LANE float uniformOf(uint32_t state) { return float(int32_t(state >> 8)) * (1.0f / 16777216.0f); }  // = Prng::uniform

enum OrientOut : int { kOutDir3 = 0, kOutCosSin = 1, kOutFixed = 2 };

struct ImpulseGen {
  float K, fast, F0min, F0range;
  float iso, randomW0, randomTh;  // 1 or 0 (floats, as SurfaceFrame::window)
  float w0min, w0range, zMin, zRange;
  float outDir3, outCosSin, fixedX, fixedY, fixedZ;  // scalars, not arrays: GCC vectorises
                                                    // loops that read scalar fields only
  unsigned draws, orientDraws;
  uint32_t mX, mY, mZ, mW, mF0, mA, mB;  // multipliers from the state before an impulse
  uint32_t lane[16], block;           // A^l and A^16, A = a^draws

  // iso: a direction uniform on the sphere (z = 2u - 1, phi = 2 pi u); otherwise phi from
  // [w0min, w0min + w0range) when randomW0 and z = cos(theta) from [zMin, zMin + zRange)
  // when randomTh. out: the 3D direction, (cos phi, sin phi, 0), or `fixed`.
  static ImpulseGen make(float K, bool fast, float F0min, float F0range, bool iso, bool randomW0, float w0min,
                         float w0range, bool randomTh, float zMin, float zRange, int out, const float fixedDir[3]) {
    ImpulseGen g{};
    g.K = K, g.fast = fast, g.F0min = F0min, g.F0range = F0range;
    g.iso = iso, g.randomW0 = randomW0, g.randomTh = randomTh;
    g.w0min = w0min, g.w0range = w0range, g.zMin = zMin, g.zRange = zRange;
    g.outDir3 = out == kOutDir3, g.outCosSin = out == kOutCosSin;
    g.fixedX = fixedDir[0], g.fixedY = fixedDir[1], g.fixedZ = fixedDir[2];
    g.orientDraws = iso ? 2u : unsigned(randomW0) + unsigned(randomTh);
    const unsigned dF0 = F0range > 0.0f ? 1u : 0u;
    g.draws = 4u + dF0 + g.orientDraws;
    g.mX = Prng::multiplierPower(1), g.mY = Prng::multiplierPower(2), g.mZ = Prng::multiplierPower(3);
    g.mW = Prng::multiplierPower(4);
    g.mF0 = Prng::multiplierPower(5);
    g.mA = Prng::multiplierPower(5 + dF0);
    g.mB = Prng::multiplierPower(6 + dF0);
    const uint32_t A = Prng::multiplierPower(g.draws);
    uint32_t p = 1;
    for (unsigned l = 0; l < 16; ++l, p *= A) g.lane[l] = p;
    g.block = p;
    return g;
  }
};

static_assert(sizeof(ImpulseGen) == 42 * 4, "no padding: its bytes are part of a cache key (LayerKey)");

// An impulse's weight times K, F0 and orientation from its uniforms (uF, ua, ub unused
// when the band does not draw them).
GT_LANE void impulseKernel(const ImpulseGen& G, float uw, float uF, float ua, float ub, float& wK, float& F0,
                          float& o1, float& o2, float& o3) {
  // Written as exact blends (flag * x + (1 - flag) * y with flags 0 or 1, ranges 0 when a
  // parameter is fixed) rather than selects on the layer's flags: GCC unswitches loops on
  // such selects and then does not vectorise them.
  // Classic: W uniform on [-1, 1] (E[W^2] = 1/3); fast: W = +-1 (E[W^2] = 1).
  const float sign = uw < 0.5f ? -1.0f : 1.0f;
  const float w = G.fast * sign + (1.0f - G.fast) * (2.0f * uw - 1.0f);
  wK = w * G.K;
  F0 = G.F0min + G.F0range * uF;
  const float zs = G.zMin + G.zRange * (G.randomW0 * ub + (1.0f - G.randomW0) * ua);
  const float z = G.iso * (2.0f * ua - 1.0f) + (1.0f - G.iso) * zs;
  const float phi = G.iso * (kTwoPi * ub) + (1.0f - G.iso) * (G.w0min + G.w0range * ua);
  const float rho = std::sqrt(std::max(0.0f, 1.0f - z * z));
  float sp, cp;
  fastmath::sinCos(phi, sp, cp);
  const float fixedOut = 1.0f - G.outDir3 - G.outCosSin;
  o1 = G.outDir3 * (rho * cp) + G.outCosSin * cp + fixedOut * G.fixedX;
  o2 = G.outDir3 * (rho * sp) + G.outCosSin * sp + fixedOut * G.fixedY;
  o3 = G.outDir3 * z + fixedOut * G.fixedZ;
}

// ---------------------------------------------------------------------------------------
// Setup-free surface noise (Sec. 5.1). Per layer and point:
struct SurfaceFrame {
  float pc[3];            // the point in cell units
  float cell, r, r2, invR, invR2;
  float n[3], t[3], b[3]; // orthonormal frame at the point, b = n x t
  float fixedCos, fixedSin;
  float piA2;             // pi a^2 (the layer's, unfiltered)
  float window;           // 1: the fast mode's C1 window (1 - d^2/r^2)^2, 0: none (a float:
                          // a bool field stops GCC vectorising the loops)
  FloatFilter filter;
};

// An impulse at cell (ci, cj, ck) + (ux, uy, uz) (cell units) relative to the point:
// height h over the tangent plane, tangent coordinates (u, v), d2 = u^2 + v^2. Accepted
// when inside the cylinder of radius r and half-height r along n.
GT_LANE bool surfaceOffsets(const SurfaceFrame& F, float ci, float cj, float ck, float ux, float uy, float uz,
                           float& h, float& u, float& v, float& d2) {
  const float dx = F.cell * ((ci - F.pc[0]) + ux);
  const float dy = F.cell * ((cj - F.pc[1]) + uy);
  const float dz = F.cell * ((ck - F.pc[2]) + uz);
  h = dx * F.n[0] + dy * F.n[1] + dz * F.n[2];
  u = dx * F.t[0] + dy * F.t[1] + dz * F.t[2];
  v = dx * F.b[0] + dy * F.b[1] + dz * F.b[2];
  d2 = u * u + v * v;
  return (std::abs(h) < F.r) & (d2 < F.r2);  // & not &&: no branch in the vector loop
}

// The kernel's direction (cos w, sin w) in the frame (t, b).
template <int kOrient>
GT_LANE void surfaceDirection(const SurfaceFrame& F, float o1, float o2, float o3, float& cw, float& sw) {
  if constexpr (kOrient == kFixedW0) {
    cw = F.fixedCos;
    sw = F.fixedSin;
  } else if constexpr (kOrient == kRandomW0) {
    cw = o1;
    sw = o2;
  } else {
    // A random 3D direction projected onto the plane: continuous in n, no frame seams.
    const float a1 = o1 * F.t[0] + o2 * F.t[1] + o3 * F.t[2];
    const float a2 = o1 * F.b[0] + o2 * F.b[1] + o3 * F.b[2];
    const float len = std::sqrt(a1 * a1 + a2 * a2);
    const bool ok = len > 1e-12f;
    const float inv = 1.0f / (ok ? len : 1.0f);
    cw = ok ? a1 * inv : 1.0f;
    sw = ok ? a2 * inv : 0.0f;
  }
}

// What a term loop writes per kernel: its value; value and gradient; or the phasor, the
// complex kernel's real part (the value) and imaginary part (Tricard et al. 2019, Eq. 2:
// the same envelope times sin of the same phase), for the phase and intensity outputs.
enum TermOut : int { kTermValue = 0, kTermGrad = 1, kTermPhasor = 2 };

// One kernel of Eq. 6 at p - q (tangent coordinates (-u, -v)), weighted by w K (wK) and
// by 1 - |h| / r; filtered by Eq. 22-23 when kFiltered; the C1 window in the fast mode.
// kTermGrad: gradient (gt, gb) along (t, b), world units. kTermPhasor: gt = imaginary part.
template <int kOrient, bool kFiltered, int kOut>
GT_LANE void surfaceTerm(const SurfaceFrame& F, float h, float u, float v, float d2, float wK, float F0, float o1,
                        float o2, float o3, float& val, float& gt, float& gb) {
  float cw, sw;
  surfaceDirection<kOrient>(F, o1, o2, o3, cw, sw);
  const float mx = F0 * cw, my = F0 * sw;
  float K = wK, fx, fy, piA2 = F.piA2;
  if constexpr (kFiltered) {
    float ux, uy, kScale;
    F.filter.apply(mx, my, ux, uy, kScale);
    K = wK * kScale;
    fx = kTwoPi * ux;
    fy = kTwoPi * uy;
    piA2 = F.filter.piA2;
  } else {
    fx = kTwoPi * mx;
    fy = kTwoPi * my;
  }
  const float dx = -u, dy = -v;
  float sn, cs;
  fastmath::sinCos(fx * dx + fy * dy, sn, cs);
  const float amp = K * (1.0f - std::abs(h) * F.invR);
  const float e = amp * fastmath::expNonPositive(-piA2 * d2);
  const float tt = 1.0f - d2 * F.invR2;
  const float win = F.window != 0.0f ? tt * tt : 1.0f;
  const float dwin = F.window != 0.0f ? -2.0f * tt * F.invR2 : 0.0f;
  val = e * cs * win;
  if constexpr (kOut == kTermGrad) {
    const float radial = -2.0f * piA2 * cs * win + 2.0f * cs * dwin;
    gt = e * (radial * dx - sn * fx * win);
    gb = e * (radial * dy - sn * fy * win);
  } else if constexpr (kOut == kTermPhasor) {
    (void)dwin;
    gt = e * sn * win;
  } else {
    (void)dwin;
  }
}

// ---------------------------------------------------------------------------------------
// Solid noise (3D kernels g(x) = K e^{-pi a^2 |x|^2} cos(2 pi F0 d.x)). Per layer and point:
struct SolidFrame {
  float pc[3];  // the point in cell units
  float cell, r2, invR2, piA2;
  float window;  // 1 or 0, as in SurfaceFrame
  float n[3], t[3], b[3];  // slice mode: the tangent frame at the point
  FloatFilter filter;      // slice mode
};

// d = p - q in world units; accepted inside the sphere of radius r.
GT_LANE bool solidOffsets(const SolidFrame& F, float ci, float cj, float ck, float ux, float uy, float uz, float& dx,
                         float& dy, float& dz, float& d2) {
  dx = F.cell * ((F.pc[0] - ci) - ux);
  dy = F.cell * ((F.pc[1] - cj) - uy);
  dz = F.cell * ((F.pc[2] - ck) - uz);
  d2 = dx * dx + dy * dy + dz * dz;
  return d2 < F.r2;
}

// Squared distance from (x, y, z) to the box [lo, hi] (0 inside): no point of the box is
// nearer. Solid noise's sub-box pre-cull keeps the impulses within r of a sub-box.
GT_LANE float boxDistance2(const float* lo, const float* hi, float x, float y, float z) {
  const float ex = std::max(std::max(lo[0] - x, x - hi[0]), 0.0f);
  const float ey = std::max(std::max(lo[1] - y, y - hi[1]), 0.0f);
  const float ez = std::max(std::max(lo[2] - z, z - hi[2]), 0.0f);
  return ex * ex + ey * ey + ez * ez;
}

// Surface noise's sub-box pre-cull: can a point of a sub-box, all of whose points have the
// frame (n, t, b), accept the impulse at offset (x, y, z) from the sub-box's centre (cell
// units)? Its cylinder (half-height r along n, radius r) is within the slab |n.x| <
// hReach and the cylinder (x.t)^2 + (x.b)^2 < lReach2 around the centre's axis, the
// reaches being r grown by the sub-box's extent along n and across it (surfaceSubCull).
GT_LANE bool surfaceSubReach(const float* n, const float* t, const float* b, float hReach, float lReach2, float x,
                            float y, float z) {
  const float h = x * n[0] + y * n[1] + z * n[2];
  const float u = x * t[0] + y * t[1] + z * t[2];
  const float v = x * b[0] + y * b[1] + z * b[2];
  return (std::abs(h) < hReach) & (u * u + v * v < lReach2);
}

// kSolidPhasor and kSolidSlicePhasor also write the imaginary part (gx), as kTermPhasor.
enum SolidMode : int { kSolidValue = 0, kSolidGrad = 1, kSolidSlice = 2, kSolidPhasor = 3, kSolidSlicePhasor = 4 };

// Value (and 3D gradient) of one 3D kernel with direction (Dx, Dy, Dz), or, in slice
// mode, the filtered restriction of the kernel to the tangent plane through p: amplitude
// K e^{-pi a^2 h^2}, in-plane frequency F0 (D.t, D.b), phase 2 pi F0 (D.n) h, filtered by
// Eq. 22-23.
template <int kMode>
GT_LANE void solidTerm(const SolidFrame& F, float dx, float dy, float dz, float d2, float wK, float F0, float Dx,
                      float Dy, float Dz, float& val, float& gx, float& gy, float& gz) {
  const float tt = 1.0f - d2 * F.invR2;
  const float win = F.window != 0.0f ? tt * tt : 1.0f;
  if constexpr (kMode == kSolidSlice || kMode == kSolidSlicePhasor) {
    const float h = dx * F.n[0] + dy * F.n[1] + dz * F.n[2];
    const float ex = dx * F.t[0] + dy * F.t[1] + dz * F.t[2];
    const float ey = dx * F.b[0] + dy * F.b[1] + dz * F.b[2];
    const float mt = Dx * F.t[0] + Dy * F.t[1] + Dz * F.t[2];
    const float mb = Dx * F.b[0] + Dy * F.b[1] + Dz * F.b[2];
    const float mn = Dx * F.n[0] + Dy * F.n[1] + Dz * F.n[2];
    const float phase0 = kTwoPi * F0 * mn * h;
    const float K2 = wK * fastmath::expNonPositive(-F.piA2 * h * h);
    float ux, uy, kScale;
    F.filter.apply(F0 * mt, F0 * mb, ux, uy, kScale);
    const float fx = kTwoPi * ux, fy = kTwoPi * uy;
    float sn, cs;
    fastmath::sinCos(fx * ex + fy * ey + phase0, sn, cs);
    const float e = K2 * kScale * fastmath::expNonPositive(-F.filter.piA2 * (ex * ex + ey * ey));
    val = e * cs * win;
    if constexpr (kMode == kSolidSlicePhasor) gx = e * sn * win;
  } else {
    const float w2pi = kTwoPi * F0;
    const float fx = w2pi * Dx, fy = w2pi * Dy, fz = w2pi * Dz;
    float sn, cs;
    fastmath::sinCos(fx * dx + fy * dy + fz * dz, sn, cs);
    const float e = wK * fastmath::expNonPositive(-F.piA2 * d2);
    val = e * cs * win;
    if constexpr (kMode == kSolidPhasor) gx = e * sn * win;
    if constexpr (kMode == kSolidGrad) {
      const float dwin = F.window != 0.0f ? -2.0f * tt * F.invR2 : 0.0f;
      const float radial = -2.0f * F.piA2 * cs * win + 2.0f * cs * dwin;
      gx = e * (radial * dx - sn * fx * win);
      gy = e * (radial * dy - sn * fy * win);
      gz = e * (radial * dz - sn * fz * win);
    }
  }
}

// ---------------------------------------------------------------------------------------
// 2D noise (Sec. 2-4), in the units of the cell holding the point (GaborNoise2D). An
// impulse at (x, y) seen from the point (lx, ly): offset, squared distance, and the phase
// of its kernel of angular frequency (fx, fy).
GT_LANE void plane2Offsets(float lx, float ly, float x, float y, float fx, float fy, float& dx, float& dy, float& d2,
                          float& phase) {
  dx = lx - x;
  dy = ly - y;
  d2 = dx * dx + dy * dy;
  phase = fx * dx + fy * dy;
}

// Squared distance from an impulse at (x, y) to the rectangle [x0, x1] x [y0, y1] (0
// inside): no point of the rectangle is nearer. The batch neighbourhoods keep the impulses
// that can reach some point of a strip of their cell.
GT_LANE float plane2RectDistance2(float x0, float x1, float y0, float y1, float x, float y) {
  const float ex = std::max(std::max(x0 - x, x - x1), 0.0f);
  const float ey = std::max(std::max(y0 - y, y - y1), 0.0f);
  return ex * ex + ey * ey;
}

// One kernel term (Eq. 6): K w exp(-pi a^2 d^2) cos(phase) [* window], d2 in cell units.
// The optional C1 window (1 - d^2/r^2)^2 vanishes with its derivative at r.
template <bool kWindow>
GT_LANE float plane2Value(float piA2, float invRadius2, float amp, float d2, float phase) {
  float s, c;
  fastmath::sinCos(phase, s, c);
  float v = amp * fastmath::expNonPositive(-piA2 * d2) * c;
  if constexpr (kWindow) {
    const float t = 1.0f - d2 * invRadius2;
    v *= t * t;
  }
  return v;
}

// The complex kernel (Tricard et al. 2019): re as plane2Value, im with sin for cos.
template <bool kWindow>
GT_LANE void plane2Phasor(float piA2, float invRadius2, float amp, float d2, float phase, float& re, float& im) {
  float s, c;
  fastmath::sinCos(phase, s, c);
  const float e = amp * fastmath::expNonPositive(-piA2 * d2);
  re = e * c;
  im = e * s;
  if constexpr (kWindow) {
    const float t = 1.0f - d2 * invRadius2;
    re *= t * t;
    im *= t * t;
  }
}

// Value and gradient with respect to the point, in cell units (the caller divides by the
// cell size): d/dx [e(d2) cos(phase) W(d2)] = e W (-2 pi a^2 dx cos - fx sin) + e cos W' 2 dx.
template <bool kWindow>
GT_LANE void plane2ValueGrad(float piA2, float invRadius2, float amp, float d2, float dx, float dy, float fx, float fy,
                            float& v, float& gx, float& gy) {
  float s, c;
  fastmath::sinCos(fx * dx + fy * dy, s, c);
  const float e = amp * fastmath::expNonPositive(-piA2 * d2);
  float win = 1.0f, dwin = 0.0f;  // W and dW/d(d2)
  if constexpr (kWindow) {
    const float t = 1.0f - d2 * invRadius2;
    win = t * t;
    dwin = -2.0f * t * invRadius2;
  }
  const float radial = -2.0f * piA2 * c * win + 2.0f * c * dwin;
  v = e * c * win;
  gx = e * (radial * dx - s * fx * win);
  gy = e * (radial * dy - s * fy * win);
}

// Rasterisation (GaborNoise2D::rasterize): one pixel of a separable kernel, Re[(re + i im)
// (cr + i ci)] where the pixel (squared offsets dx2 + dy2) is within r, times the window.
template <bool kWindow>
GT_LANE float plane2Splat(float re, float im, float cr, float ci, float dx2, float dy2, float r2, float invR2) {
  const float d2 = dx2 + dy2;
  float v = re * cr - im * ci;
  if constexpr (kWindow) {
    const float t = 1.0f - d2 * invR2;
    v = v * t * t;
  }
  return d2 < r2 ? v : 0.0f;
}

}  // namespace gabor::lanes

#include "noise/gabor_noise2d.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "noise/evaluation_common.h"
#include "noise/fast_math.h"
#include "noise/impulse_cache.h"
#include "noise/impulses.h"
#include "noise/kernel_loops.h"
#include "noise/spectrum.h"

namespace gabor {
namespace {

using detail::layerOffset;
using detail::Sum8;

constexpr float kTwoPi = 6.28318530717958648f;

// Compact's padding: kernel_loops.cpp's term loops run in whole blocks of 16 lanes.
constexpr std::size_t kLanes = 16;

// Per-call constants of one layer in cell units (the evaluator works in the frame of the
// cell holding the point, which keeps precision far from the origin).
struct LayerFrame {
  float piA2;       // pi a^2 cell^2
  float radius2;    // r^2 / cell^2
  float invRadius2;
  float fx, fy;     // 2 pi F0 cell (cos w0, sin w0) when F0 and w0 are fixed
  float twoPiCell;  // 2 pi cell
  uint32_t skipMul;
  bool fixedFrequency;
  bool window;

  explicit LayerFrame(const Layer2D& L) {
    const float c = L.cellSize;
    piA2 = L.piA2 * c * c;
    radius2 = L.radius2 * L.invCellSize * L.invCellSize;
    invRadius2 = 1.0f / radius2;
    twoPiCell = kTwoPi * c;
    fixedFrequency = !(L.flags & (GaborNoise2D::kFlagRandomF0 | GaborNoise2D::kFlagRandomW0));
    fx = twoPiCell * L.F0min * std::cos(L.w0min);
    fy = twoPiCell * L.F0min * std::sin(L.w0min);
    skipMul = Prng::multiplierPower(detail::drawsAfterPosition(L.flags));
    window = (L.flags & GaborNoise2D::kFlagWindow) != 0;
  }

  void frequency(float F0, float w0, float& ox, float& oy) const {
    if (fixedFrequency) {
      ox = fx;
      oy = fy;
    } else {
      ox = twoPiCell * F0 * std::cos(w0);
      oy = twoPiCell * F0 * std::sin(w0);
    }
  }
};

inline float kernelValue(const LayerFrame& F, float amp, float d2, float phase) {
  return F.window ? lanes::plane2Value<true>(F.piA2, F.invRadius2, amp, d2, phase)
                  : lanes::plane2Value<false>(F.piA2, F.invRadius2, amp, d2, phase);
}

// Strips per cell for the batch neighbourhoods: a point in strip s of its cell (ly in
// [s, s + 1] / kStrips) needs only the impulses of the 3x3 cells within r of the strip.
// With cells of side r that is (1/4 + 2.5 + pi) / 9 = 65 % of them, which the cull then
// tests for every point; rows of points (the images and design tool) stay in one strip
// for a whole cell, so a neighbourhood is still built once per cell a row enters.
constexpr int kStrips = 4;

// The strip of a point at cell-local height ly (which may round to 1).
inline int32_t stripOf(float ly) { return std::min(int32_t(ly * kStrips), int32_t(kStrips - 1)); }

// The impulses of the 3x3 cells around (ci, cj) that can reach a point of strip `strip`
// of cell (ci, cj), struct-of-arrays, in generation order.
struct Neighbourhood {
  int32_t ci = 0, cj = 0, strip = 0;
  bool valid = false;
  std::size_t n = 0;  // impulses; the arrays keep their (larger) size, so rebuilds do not
                      // zero-fill them
  std::vector<float> x, y, amp, fx, fy;
};

// Impulses within the radius of one point, compacted so exp/cos run only on them.
struct Compact {
  std::vector<float> d2, phase, amp, dx, dy, fx, fy, term, gx, gy;
  std::vector<float> allD2, allPhase;  // value path: every impulse, before culling
  std::size_t size = 0;                 // of every array
  void reserve(std::size_t n) {
    if (n <= size) return;
    size = 2 * n;
    for (auto* v : {&d2, &phase, &amp, &dx, &dy, &fx, &fy, &term, &gx, &gy, &allD2, &allPhase}) v->resize(size);
  }
};

// The 3x3 cells around (ci, cj), each from the thread's CellCache (impulse_cache.h; a
// cell's records: position in the cell, K w, and the frequency fx, fy of Eq. 6 in the
// fields Ux, Uy, WK, F0, O1), generated on a miss: the rows of an image share cells, so
// most are generated once per image rather than once per row. x = di + (position in the
// cell) is the sum forEachImpulse forms, so the impulses are the same bits either way.
//
// Only the impulses within r of the strip are kept, and that keeps every one the cull
// could accept: the cull's float d2 is within a few ulps (relative 1e-6) of the exact
// squared distance to the point, which is at least that to the strip (ly lies in it
// exactly: it is v - floor(v), and the strip's ends are multiples of 1/kStrips); reach2
// adds 1e-4 relative. So the accepted impulses, their order and their sums are the same
// bits as with all of them.
void fill(Neighbourhood& h, const Layer2D& L, const LayerFrame& F, int32_t ci, int32_t cj, int32_t strip) {
  h.n = 0;
  const float y0 = float(strip) / kStrips, y1 = float(strip + 1) / kStrips, reach2 = F.radius2 * (1.0f + 1e-4f);
  detail::CellCache& cache = detail::threadCellCache();
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const detail::CellImpulses c = cache.get(L.id, ci + di, cj + dj, 0, [&](auto&& reserve) {
        detail::CellSink sink{nullptr, 0};
        std::size_t m = 0;
        detail::forEachImpulse(
            L, ci + di, cj + dj, 0.0f, 0.0f, F.skipMul, [](float, float) { return true; },
            [&](float x, float y, float w, float F0, float w0) {
              float fx, fy;
              F.frequency(F0, w0, fx, fy);
              sink.put(m++, x, y, 0.0f, L.K * w, fx, fy, 0.0f, 0.0f);
            },
            [&](unsigned count) { sink = reserve(count); });
      });
      const std::size_t n0 = h.n;
      if (h.x.size() < n0 + c.count + kLanes)  // the culls read and write a block of 8 past the end
        for (auto* v : {&h.x, &h.y, &h.amp, &h.fx, &h.fy}) v->resize(2 * (n0 + c.count) + kLanes);
      const float* in[5] = {c.data + (detail::kUx - detail::kUx) * c.stride,
                            c.data + (detail::kUy - detail::kUx) * c.stride,
                            c.data + (detail::kF0 - detail::kUx) * c.stride,
                            c.data + (detail::kO1 - detail::kUx) * c.stride,
                            c.data + (detail::kWK - detail::kUx) * c.stride};
      float* out[5] = {h.x.data() + n0, h.y.data() + n0, h.fx.data() + n0, h.fy.data() + n0, h.amp.data() + n0};
      h.n = n0 + detail::plane2GatherCell(c.count, float(di), float(dj), y0, y1, reach2, in, out);
    }
  h.ci = ci;
  h.cj = cj;
  h.strip = strip;
  h.valid = true;
}


// Passes 1-2 (cull, compaction) of the gradient batch, kernel_loops.cpp: the accepted
// impulses' offsets and frequencies too.
std::size_t cullWithOffsets(const Neighbourhood& h, const LayerFrame& F, float lx, float ly, Compact& c) {
  c.reserve(h.n + kLanes);
  return detail::plane2CullWithOffsets(h.n, lx, ly, F.radius2, h.x.data(), h.y.data(), h.fx.data(), h.fy.data(),
                                       h.amp.data(), c.d2.data(), c.dx.data(), c.dy.data(), c.amp.data(),
                                       c.fx.data(), c.fy.data());
}

inline void kernelValueGrad(const LayerFrame& F, float amp, float d2, float dx, float dy, float fx, float fy,
                            float& v, float& gx, float& gy) {
  if (F.window)
    lanes::plane2ValueGrad<true>(F.piA2, F.invRadius2, amp, d2, dx, dy, fx, fy, v, gx, gy);
  else
    lanes::plane2ValueGrad<false>(F.piA2, F.invRadius2, amp, d2, dx, dy, fx, fy, v, gx, gy);
}

void kernelTermsGrad(const LayerFrame& F, std::size_t n, const float* d2, const float* dx, const float* dy,
                     const float* amp, const float* fx, const float* fy, float* term, float* gx, float* gy) {
  detail::plane2TermsGrad(F.piA2, F.invRadius2, F.window, n, d2, dx, dy, amp, fx, fy, term, gx, gy);
}

inline void cellOf(const Layer2D& L, float x, float y, int32_t& ci, int32_t& cj, float& lx, float& ly) {
  const float u = x * L.invCellSize, v = y * L.invCellSize;
  const float fu = std::floor(u), fv = std::floor(v);
  ci = int32_t(fu);
  cj = int32_t(fv);
  lx = u - fu;
  ly = v - fv;
}

// Single-point evaluation of one layer, culling during generation. Terms are summed in
// the same (generation, mod-8) order as the batch path. kOut: 0 value, 1 value and
// gradient (gx, gy), 2 phasor (gx = imaginary part).
template <int kOut>
void evaluateLayerPoint(const Layer2D& L, float x, float y, float& v, float& gx, float& gy) {
  constexpr bool kGrad = kOut == 1;
  const LayerFrame F(L);
  int32_t ci, cj;
  float lx, ly;
  cellOf(L, x, y, ci, cj, lx, ly);
  Sum8 sv, sx, sy;
  unsigned index = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      float dxk = 0, dyk = 0, d2k = 0;
      detail::forEachImpulse(
          L, ci + di, cj + dj, float(di), float(dj), F.skipMul,
          [&](float px, float py) {
            dxk = lx - px;
            dyk = ly - py;
            d2k = dxk * dxk + dyk * dyk;
            return d2k < F.radius2;
          },
          [&](float, float, float w, float F0, float w0) {
            float fx, fy;
            F.frequency(F0, w0, fx, fy);
            const float amp = L.K * w;
            if constexpr (kGrad) {
              float tv, tx, ty;
              kernelValueGrad(F, amp, d2k, dxk, dyk, fx, fy, tv, tx, ty);
              sv.add(index, tv);
              sx.add(index, tx);
              sy.add(index, ty);
            } else if constexpr (kOut == 2) {
              float re, im;
              if (F.window) lanes::plane2Phasor<true>(F.piA2, F.invRadius2, amp, d2k, fx * dxk + fy * dyk, re, im);
              else lanes::plane2Phasor<false>(F.piA2, F.invRadius2, amp, d2k, fx * dxk + fy * dyk, re, im);
              sv.add(index, re);
              sx.add(index, im);
            } else {
              sv.add(index, kernelValue(F, amp, d2k, fx * dxk + fy * dyk));
            }
            ++index;
          });
    }
  v = sv.total();
  gx = kOut == 2 ? sx.total() : sx.total() * L.invCellSize;
  gy = sy.total() * L.invCellSize;
}

}  // namespace

GaborNoise2D::GaborNoise2D(const NoiseParams& params) : params_(params) {
  validate(params_);
  const bool fast = params_.mode == EvalMode::Fast;
  for (std::size_t k = 0; k < params_.layers.size(); ++k) {
    const LayerParams& lp = params_.layers[k];
    const LayerGrid g = layerGrid(lp, params_, k);
    Layer2D L{};
    L.weight = lp.weight;
    L.K = lp.K;
    L.piA2 = float(M_PI * double(lp.a) * double(lp.a));
    L.radius2 = float(g.radius * g.radius);
    L.cellSize = float(g.cellSize);
    L.invCellSize = float(1.0 / g.cellSize);
    L.F0min = lp.band.F0min;
    L.F0range = lp.band.F0max - lp.band.F0min;
    L.w0min = lp.band.w0min;
    L.w0range = lp.band.w0max - lp.band.w0min;
    L.expNegMean = std::exp(-g.meanPerCell);  // > 0: layerGrid caps the mean at 700
    L.offset = layerOffset(params_.seed, k);
    L.period = g.period;
    L.fixedCount = uint16_t(g.fixedCount);
    L.strata = uint8_t(g.strata);
    L.flags = 0;
    L.id = uint32_t(detail::newLayerId());
    if (fast) L.flags |= kFlagFast;
    if (fast && params_.window) L.flags |= kFlagWindow;
    const BandType t = lp.band.type;
    if (t == BandType::Sector && L.F0range > 0.0f) L.flags |= kFlagRandomF0;
    if (t == BandType::Isotropic || (t == BandType::Sector && L.w0range > 0.0f)) L.flags |= kFlagRandomW0;
    if (t == BandType::Isotropic) {
      L.w0min = 0.0f;
      L.w0range = float(2.0 * M_PI);
    }
    if (t == BandType::Isotropic || t == BandType::Anisotropic) L.F0range = 0.0f;
    layers_.push_back(L);
  }
  variance_ = noiseVariance(params_);
}

double GaborNoise2D::sigma() const { return std::sqrt(variance_); }

float GaborNoise2D::evaluate(float x, float y) const {
  float total = 0.0f;
  for (const Layer2D& L : layers_) {
    float v, gx, gy;
    evaluateLayerPoint<0>(L, x, y, v, gx, gy);
    total += L.weight * v;
  }
  return total;
}

ValueGrad2 GaborNoise2D::evaluateGrad(float x, float y) const {
  ValueGrad2 r;
  for (const Layer2D& L : layers_) {
    float v, gx, gy;
    evaluateLayerPoint<1>(L, x, y, v, gx, gy);
    r.value += L.weight * v;
    r.dx += L.weight * gx;
    r.dy += L.weight * gy;
  }
  return r;
}

Phasor GaborNoise2D::evaluatePhasor(float x, float y) const {
  Phasor z;
  for (const Layer2D& L : layers_) {
    float v, im, unused;
    evaluateLayerPoint<2>(L, x, y, v, im, unused);
    z.re += L.weight * v;
    z.im += L.weight * im;
  }
  return z;
}

namespace {

// Value (or, with imag, phasor) batches layer by layer: each layer's points in runs that
// share a neighbourhood, whose sums kernel_loops.cpp computes in one call
// (plane2RunValues). A point's layers are added in order from 0 (value = 0 + w0 s0 + w1 s1
// ...), as a point-major loop would add them.
void evaluateValues(const std::vector<Layer2D>& layers, const float* xs, const float* ys, std::size_t n, float* out,
                    float* imag = nullptr) {
  std::fill(out, out + n, 0.0f);
  if (imag) std::fill(imag, imag + n, 0.0f);
  Neighbourhood h;
  Compact c;
  std::vector<float> lx(n), ly(n), sums(n), sumsIm(imag ? n : 0);
  for (const Layer2D& L : layers) {
    const LayerFrame F(L);
    h.valid = false;
    for (std::size_t p = 0; p < n;) {
      int32_t ci, cj;
      cellOf(L, xs[p], ys[p], ci, cj, lx[p], ly[p]);
      const int32_t strip = stripOf(ly[p]);
      if (!h.valid || h.ci != ci || h.cj != cj || h.strip != strip) fill(h, L, F, ci, cj, strip);
      std::size_t q = p + 1;  // the run: the following points in the same cell and strip
      for (; q < n; ++q) {
        int32_t cq, cr;
        cellOf(L, xs[q], ys[q], cq, cr, lx[q], ly[q]);
        if (cq != ci || cr != cj || stripOf(ly[q]) != strip) break;
      }
      c.reserve(2 * h.n + 2 * kLanes);
      const detail::Plane2Run run{h.n,           h.x.data(),     h.y.data(),       h.fx.data(),
                                  h.fy.data(),   h.amp.data(),   F.radius2,        F.piA2,
                                  F.invRadius2,  F.window,       c.allD2.data(),   c.allPhase.data(),
                                  c.d2.data(),   c.phase.data(), c.amp.data(),     c.term.data(),
                                  c.gx.data()};
      detail::plane2RunValues(run, q - p, lx.data() + p, ly.data() + p, sums.data() + p,
                              imag ? sumsIm.data() + p : nullptr);
      for (std::size_t k = p; k < q; ++k) out[k] += L.weight * sums[k];
      if (imag)
        for (std::size_t k = p; k < q; ++k) imag[k] += L.weight * sumsIm[k];
      p = q;
    }
  }
}

// Value-and-gradient batches point by point (their terms cost more than the values', so
// runs would gain less).
void evaluateGrads(const std::vector<Layer2D>& layers, const float* xs, const float* ys, std::size_t n,
                   ValueGrad2* out) {
  std::vector<Neighbourhood> hoods(layers.size());
  std::vector<LayerFrame> frames;
  frames.reserve(layers.size());
  for (const Layer2D& L : layers) frames.emplace_back(L);
  Compact c;
  for (std::size_t p = 0; p < n; ++p) {
    ValueGrad2 r;
    for (std::size_t k = 0; k < layers.size(); ++k) {
      const Layer2D& L = layers[k];
      const LayerFrame& F = frames[k];
      int32_t ci, cj;
      float lx, ly;
      cellOf(L, xs[p], ys[p], ci, cj, lx, ly);
      Neighbourhood& h = hoods[k];
      const int32_t strip = stripOf(ly);
      if (!h.valid || h.ci != ci || h.cj != cj || h.strip != strip) fill(h, L, F, ci, cj, strip);
      Sum8 sv, sx, sy;
      const std::size_t m = cullWithOffsets(h, F, lx, ly, c);
      kernelTermsGrad(F, m, c.d2.data(), c.dx.data(), c.dy.data(), c.amp.data(), c.fx.data(), c.fy.data(),
                      c.term.data(), c.gx.data(), c.gy.data());
      sv.addAll(c.term.data(), m);
      sx.addAll(c.gx.data(), m);
      sy.addAll(c.gy.data(), m);
      r.dx += L.weight * (sx.total() * L.invCellSize);
      r.dy += L.weight * (sy.total() * L.invCellSize);
      r.value += L.weight * sv.total();
    }
    out[p] = r;
  }
}

}  // namespace

void GaborNoise2D::rasterize(double ox, double oy, double scale, int W, int H, float* out) const {
  if (W <= 0 || H <= 0) return;
  // Splatting visits every cell reaching the image; when cells are far smaller than
  // pixels (large a) that is more work than evaluating the pixels, so evaluate them.
  const double pixels = double(W) * H;
  for (const Layer2D& L : layers_) {
    const double span = (std::max(W, H) * scale + 2.0 * std::sqrt(double(L.radius2))) / L.cellSize + 2.0;
    if (span * span > 4.0 * pixels + 64.0) {
      std::vector<float> xs(static_cast<std::size_t>(W)), ys(static_cast<std::size_t>(W));
      for (int i = 0; i < W; ++i) xs[i] = float(ox + (i + 0.5) * scale);
      for (int j = 0; j < H; ++j) {
        std::fill(ys.begin(), ys.end(), float(oy + (j + 0.5) * scale));
        evaluate(xs.data(), ys.data(), out + std::size_t(j) * W, std::size_t(W));
      }
      return;
    }
  }
  std::fill(out, out + std::size_t(W) * std::size_t(H), 0.0f);
  std::vector<float> rowRe, rowIm, rowD2, colRe, colIm, colD2;
  for (const Layer2D& L : layers_) {
    const LayerFrame F(L);
    const double c = L.cellSize, r2 = L.radius2, r = std::sqrt(r2);
    const bool window = (L.flags & kFlagWindow) != 0;
    // Cells whose kernels reach the image.
    const auto cellRange = [&](double o, int n, int32_t& lo, int32_t& hi) {
      lo = int32_t(std::floor((o - r) / c));
      hi = int32_t(std::floor((o + n * scale + r) / c));
    };
    int32_t ci0, ci1, cj0, cj1;
    cellRange(ox, W, ci0, ci1);
    cellRange(oy, H, cj0, cj1);
    for (int32_t cj = cj0; cj <= cj1; ++cj)
      for (int32_t ci = ci0; ci <= ci1; ++ci)
        detail::forEachImpulse(
            L, ci, cj, 0.0f, 0.0f, F.skipMul, [](float, float) { return true; },
            [&](float px, float py, float w, float F0, float w0) {
              // World position and frequency (2 pi F0 (cos w0, sin w0), Eq. 6).
              const double X = (ci + double(px)) * c, Y = (cj + double(py)) * c;
              const double fx = F.fixedFrequency ? 2.0 * M_PI * L.F0min * std::cos(double(L.w0min))
                                                 : 2.0 * M_PI * F0 * std::cos(double(w0));
              const double fy = F.fixedFrequency ? 2.0 * M_PI * L.F0min * std::sin(double(L.w0min))
                                                 : 2.0 * M_PI * F0 * std::sin(double(w0));
              // Pixels within the truncation radius along each axis.
              const int i0 = std::max(0, int(std::ceil((X - r - ox) / scale - 0.5)));
              const int i1 = std::min(W - 1, int(std::floor((X + r - ox) / scale - 0.5)));
              const int j0 = std::max(0, int(std::ceil((Y - r - oy) / scale - 0.5)));
              const int j1 = std::min(H - 1, int(std::floor((Y + r - oy) / scale - 0.5)));
              if (i0 > i1 || j0 > j1) return;
              const float amp = L.weight * L.K * w;
              const int nx = i1 - i0 + 1, ny = j1 - j0 + 1;
              rowRe.resize(nx), rowIm.resize(nx), rowD2.resize(nx);
              colRe.resize(ny), colIm.resize(ny), colD2.resize(ny);
              // e^{-pi a^2 d^2} e^{i f d} at d = d0 + k scale by recurrences (double, a few
              // dozen steps): the Gaussian's ratio between neighbours is itself geometric,
              // the phasor turns by e^{i f scale} per step.
              const double piA2 = double(L.piA2);
              const auto axis = [&](double d0, int n, double f, double gain, float* re, float* im, float* d2) {
                double g = gain * std::exp(-piA2 * d0 * d0);
                double q = std::exp(-piA2 * (2.0 * d0 * scale + scale * scale));
                const double qq = std::exp(-2.0 * piA2 * scale * scale);
                double zr = std::cos(f * d0), zi = std::sin(f * d0);
                const double rr = std::cos(f * scale), ri = std::sin(f * scale);
                for (int k = 0; k < n; ++k) {
                  const double d = d0 + k * scale;
                  re[k] = float(g * zr);
                  im[k] = float(g * zi);
                  d2[k] = float(d * d);
                  g *= q;
                  q *= qq;
                  const double t = zr * rr - zi * ri;
                  zi = zr * ri + zi * rr;
                  zr = t;
                }
              };
              axis(ox + (i0 + 0.5) * scale - X, nx, fx, amp, rowRe.data(), rowIm.data(), rowD2.data());
              axis(oy + (j0 + 0.5) * scale - Y, ny, fy, 1.0, colRe.data(), colIm.data(), colD2.data());
              const float rr = float(r2), invR2 = float(1.0 / r2);
              const double xFirst = ox + (i0 + 0.5) * scale - X;  // offset of pixel i0
              for (int k = 0; k < ny; ++k) {
                // Only the chord of the disk on this row (the mask decides its end pixels).
                const double half = std::sqrt(std::max(0.0, r2 - double(colD2[k])));
                const int q0 = std::max(0, int(std::floor((-half - xFirst) / scale)));
                const int q1 = std::min(nx - 1, int(std::ceil((half - xFirst) / scale)));
                if (q0 > q1) continue;
                detail::plane2SplatRow(out + std::size_t(j0 + k) * W + i0 + q0, q1 - q0 + 1, rowRe.data() + q0,
                                       rowIm.data() + q0, rowD2.data() + q0, colRe[k], colIm[k], colD2[k], rr,
                                       invR2, window);
              }
            });
  }
}

void GaborNoise2D::evaluate(const float* xs, const float* ys, float* out, std::size_t n) const {
  evaluateValues(layers_, xs, ys, n, out);
}

void GaborNoise2D::evaluatePhasor(const float* xs, const float* ys, Phasor* out, std::size_t n) const {
  std::vector<float> re(n), im(n);
  evaluateValues(layers_, xs, ys, n, re.data(), im.data());
  for (std::size_t p = 0; p < n; ++p) out[p] = Phasor{re[p], im[p]};
}

void GaborNoise2D::evaluateGrad(const float* xs, const float* ys, ValueGrad2* out, std::size_t n) const {
  evaluateGrads(layers_, xs, ys, n, out);
}

}  // namespace gabor

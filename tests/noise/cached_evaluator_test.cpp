// The cached, vectorised evaluators (impulse_cache.h, kernel_loops.h) against the scalar
// reference that generates every impulse per point, for surface and solid noise: value,
// gradient and filtered. Both visit a point's accepted impulses in the same order, add
// them with the same Sum8 lanes, and compute each term with the same kernel_lanes.h
// function without FP contraction, so the tolerance is zero: any difference is a bug
// (a missed or extra impulse, a stale cache record), not rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "noise/evaluation_common.h"
#include "noise/gabor_noise3d.h"
#include "noise/impulse_cache.h"
#include "noise/kernel_loops.h"
#include "noise/spectrum.h"
#include "noise/surface_noise.h"

using namespace gabor;

namespace {

struct Case {
  std::string name;
  Band band;
  EvalMode mode;
  bool window;
  int points;
};

// ctest listings show the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

NoiseParams params(const Case& c) {
  NoiseParams p;
  p.seed = 5u;
  p.mode = c.mode;
  p.window = c.window;
  p.layers[0].band = c.band;
  p.layers[0].impulses = 24;
  p.layers[0].a = 0.08f;
  // A second, coarser layer so the caches hold several layers at once.
  p.layers.push_back(p.layers[0]);
  p.layers[1].a = 0.03f;
  p.layers[1].weight = 0.5f;
  return p;
}

struct Point {
  SurfacePoint s;
  Footprint f;
};

// Runs of 32 neighbouring points (coherent: caches hit) separated by random jumps
// (incoherent: caches miss), random normals, and footprints from 0 to a few kernel radii.
// In every other run the normal wobbles from point to point (a curved surface), so the
// surface noise's boxes grow and shrink and are served by larger cached boxes.
std::vector<Point> points(int n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Point> out;
  out.reserve(std::size_t(n));
  while (int(out.size()) < n) {
    const Vec3 base{400.0f * u(rng), 400.0f * u(rng), 400.0f * u(rng)};
    const Vec3 nrm = normalize({u(rng), u(rng), u(rng)});
    const Vec3 helper = std::abs(nrm.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 t = normalize(helper - dot(helper, nrm) * nrm);
    const float step = 0.5f + 2.0f * (u(rng) + 1.0f), foot = (u(rng) + 1.0f) * 12.0f;
    const bool wobble = (out.size() / 32) % 2 == 1;
    for (int k = 0; k < 32 && int(out.size()) < n; ++k) {
      const Vec3 nk = wobble ? normalize(nrm + 0.3f * Vec3{u(rng), u(rng), u(rng)}) : nrm;
      const Vec3 tk = normalize(t - dot(t, nk) * nk);
      out.push_back({{base + float(k) * step * t, nk, tk}, {foot * tk, 0.3f * foot * cross(nk, tk)}});
    }
  }
  return out;
}

const Case kCases[] = {
    {"isotropic_classic", Band::isotropic(0.06f), EvalMode::Classic, false, 100000},
    {"anisotropic_classic", Band::anisotropic(0.06f, 0.5f), EvalMode::Classic, false, 20000},
    {"sector_fast_window", Band::sector(0.03f, 0.09f, 0.2f, 1.4f), EvalMode::Fast, true, 20000},
};

class CachedEvaluator : public ::testing::TestWithParam<Case> {};

// Counts points where the two evaluators differ in any bit; reports the first.
template <class F>
void expectSame(const std::vector<Point>& pts, F&& eval, const char* what) {
  int differ = 0, nonzero = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const float a = eval(pts[k], Evaluator::Cached), b = eval(pts[k], Evaluator::Reference);
    nonzero += b != 0.0f;
    if (!(a == b) && differ++ == 0) ADD_FAILURE() << what << " at point " << k << ": cached " << a << " reference " << b;
  }
  EXPECT_EQ(differ, 0) << what;
  EXPECT_GT(nonzero, int(pts.size()) / 2) << what << ": the points must see impulses";
}

// The cell indices of every evaluator: floorToInt is int32_t(std::floor(x)) for floats in
// range: integers and their float neighbours, halves, signed zeros, and random magnitudes
// from 1e-8 to 2e9 of both signs.
TEST(CachedEvaluator, FloorToIntIsFloor) {
  std::vector<float> xs = {0.0f, -0.0f, 0.5f, -0.5f, 1e-30f, -1e-30f, 2147483520.0f, -2147483648.0f};
  for (int k = -70000; k <= 70000; k += 7) {
    const float x = float(k) * 0.25f;
    xs.insert(xs.end(), {x, std::nextafter(x, 1e9f), std::nextafter(x, -1e9f)});
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> e(-8.0f, 9.3f), sign(-1.0f, 1.0f);
  for (int k = 0; k < 200000; ++k) xs.push_back(std::copysign(std::pow(10.0f, e(rng)), sign(rng)));
  for (const float x : xs) ASSERT_EQ(gabor::detail::floorToInt(x), int32_t(std::floor(x))) << x;
}

TEST_P(CachedEvaluator, SurfaceNoiseEqualsReference) {
  const SurfaceGaborNoise noise(params(GetParam()));
  const std::vector<Point> pts = points(GetParam().points);
  expectSame(pts, [&](const Point& p, Evaluator e) { return noise.evaluate(p.s, e); }, "value");
  expectSame(pts, [&](const Point& p, Evaluator e) { return noise.evaluateFiltered(p.s, p.f, 0.5f, e); }, "filtered");
  expectSame(pts, [&](const Point& p, Evaluator e) { return noise.evaluateGrad(p.s, nullptr, 0.0f, e).gradient.x; },
             "gradient.x");
  expectSame(pts, [&](const Point& p, Evaluator e) { return noise.evaluateGrad(p.s, &p.f, 0.5f, e).gradient.y; },
             "filtered gradient.y");
}

TEST_P(CachedEvaluator, SolidNoiseEqualsReference) {
  const GaborNoise3D noise(params(GetParam()));
  const std::vector<Point> pts = points(GetParam().points);
  expectSame(pts, [&](const Point& p, Evaluator e) { return noise.evaluate(p.s.p, e); }, "value");
  expectSame(pts, [&](const Point& p, Evaluator e) { return noise.evaluateFiltered(p.s, p.f, 0.5f, e); }, "filtered");
  expectSame(pts,
             [&](const Point& p, Evaluator e) {
               Vec3 g;
               noise.evaluateGrad(p.s.p, g, e);
               return g.z;
             },
             "gradient.z");
}

// Every width of the cull this machine runs: the fused AVX-512 loop (16 lanes), the fused
// AVX2 loop (8), and the two passes (cull loop, compaction) that SSE2 machines take. The
// default run above checks only the machine's own.
TEST_P(CachedEvaluator, EveryCullWidthEqualsReference) {
  struct Restore {
    ~Restore() { detail::useFusedCull(true); }
  } restore;
  const SurfaceGaborNoise surface(params(GetParam()));
  const GaborNoise3D solid(params(GetParam()));
  const std::vector<Point> pts = points(4000);
  std::vector<int> widths;
  for (int lanes : {16, 8, 0}) {
    const int w = detail::useFusedCullLanes(lanes);
    if (!widths.empty() && widths.back() == w) continue;  // not on this machine
    widths.push_back(w);
    std::thread([&] {  // fresh caches and kept culls
      const std::string at = " (" + std::to_string(w) + " lanes)";
      expectSame(pts, [&](const Point& p, Evaluator e) { return surface.evaluate(p.s, e); },
                 ("surface" + at).c_str());
      expectSame(pts, [&](const Point& p, Evaluator e) { return surface.evaluateFiltered(p.s, p.f, 0.5f, e); },
                 ("surface filtered" + at).c_str());
      expectSame(pts, [&](const Point& p, Evaluator e) { return solid.evaluateFiltered(p.s, p.f, 0.5f, e); },
                 ("solid filtered" + at).c_str());
    }).join();
  }
  EXPECT_EQ(widths.back(), 0);  // the two passes always run
}

// Solid noise culls a run of points in one half-cell sub-box against only the impulses
// within r of it (threadSubNeighbourhood). Runs on and beside the sub-boxes' faces (an
// impulse just inside r across a face is then just inside r of the sub-box too) must still
// see every impulse the reference sums; with the AVX2 pre-cull and its scalar twin.
TEST(CachedEvaluator, SolidSubBoxesKeepEveryImpulse) {
  struct Restore {
    ~Restore() { detail::useFusedCull(true); }
  } restore;
  NoiseParams p = params(kCases[0]);
  p.layers.resize(1);
  const GaborNoise3D noise(p);
  const float cell = float(truncationRadius(p.layers[0].a, p.cutoff));  // solid cells are r wide
  std::vector<Vec3> pts;
  for (int face = 0; face < 4; ++face)         // faces at 0 and 1/2 of a cell
    for (float nudge : {-2e-6f, 0.0f, 2e-6f})  // just below, on, just above
      for (int axis = 0; axis < 3; ++axis)
        for (int run = 0; run < 12; ++run) {
          const float at = (float(run % 4 - 2) + 0.5f * float(face % 2) + nudge) * cell;
          for (int k = 0; k < 64; ++k) {  // along another axis, through several sub-boxes
            float q[3] = {(0.31f + 0.071f * run) * cell, (0.17f + 0.053f * run) * cell,
                          (0.43f + 0.029f * run) * cell};
            q[(axis + 1) % 3] += 0.037f * float(k) * cell;
            q[axis] = at;
            if (face >= 2) q[(axis + 2) % 3] = at;  // on an edge: two faces at once
            pts.push_back({q[0], q[1], q[2]});
          }
        }
  for (bool vector : {true, false}) {
    detail::useFusedCull(vector);
    int differ = 0, nonzero = 0;
    std::thread([&] {  // fresh caches
      for (const Vec3& q : pts) {
        const float a = noise.evaluate(q, Evaluator::Cached), b = noise.evaluate(q, Evaluator::Reference);
        differ += !(a == b);
        nonzero += b != 0.0f;
      }
    }).join();
    EXPECT_EQ(differ, 0) << (vector ? "AVX2" : "scalar twin");
    EXPECT_GT(nonzero, int(pts.size()) / 2);
  }
}

// Surface noise culls a run of points of one plane (the same frame, bit for bit) in one
// quarter-cell sub-box against the impulses of its box that the plane's cylinders can
// reach from that sub-box (surfaceSubCull), and an isotropic layer's terms there read
// directions projected once. Runs along sub-box faces and edges, just below, on and just
// above them, on an axis-aligned and two tilted planes, for each band (fixed, random and
// 3D directions): value, gradient and filtered value get the reference's bits, with the
// AVX2 pre-cull and its scalar twin.
TEST(CachedEvaluator, SurfaceSubBoxesKeepEveryImpulse) {
  struct Restore {
    ~Restore() { detail::useFusedCull(true); }
  } restore;
  const Vec3 normals[] = {{0, 0, 1}, normalize(Vec3{1, 2, 3}), normalize(Vec3{0.6f, -0.05f, 0.8f})};
  for (const Case& c : kCases) {
    NoiseParams p = params(c);
    p.layers.resize(1);
    const SurfaceGaborNoise noise(p);
    const float cell = float(truncationRadius(p.layers[0].a, p.cutoff));  // surface cells are r wide
    std::vector<Point> pts;
    for (const Vec3& n : normals) {
      const Vec3 helper = std::abs(n.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      const Vec3 t = normalize(helper - dot(helper, n) * n);
      for (int axis = 0; axis < 3; ++axis) {
        const Vec3 e{axis == 0 ? 1.0f : 0.0f, axis == 1 ? 1.0f : 0.0f, axis == 2 ? 1.0f : 0.0f};
        const Vec3 d = e - dot(e, n) * n;  // in the plane, with a component along the axis
        const Vec3 w = cross(n, e);         // in the plane, none along the axis (n = e: none)
        if (!(length(w) > 0.1f)) continue;
        const Vec3 along = normalize(w);
        for (int face = 0; face < 8; ++face)         // faces at quarters of a cell
          for (float nudge : {-2e-6f, 0.0f, 2e-6f})  // just below, on, just above
            for (int run = 0; run < 3; ++run) {
              Vec3 q = (0.37f + 0.61f * run) * cell * t;  // a point of the plane through 0
              const float target = (float(face - 4) * 0.25f + nudge) * cell;
              const float qa = axis == 0 ? q.x : axis == 1 ? q.y : q.z, da = axis == 0 ? d.x : axis == 1 ? d.y : d.z;
              q = q + ((target - qa) / da) * d;
              for (int k = 0; k < 24; ++k) {  // along the face, through other sub-boxes
                Point pt;
                pt.s = {q + (0.029f * float(k) * cell) * along, n, t};
                pt.f = {0.3f * cell * t, 0.2f * cell * cross(n, t)};
                pts.push_back(pt);
              }
            }
      }
    }
    for (bool vector : {true, false}) {
      detail::useFusedCull(vector);
      int differ = 0, nonzero = 0;
      std::thread([&] {  // fresh caches
        for (const Point& q : pts) {
          const float a = noise.evaluate(q.s, Evaluator::Cached), b = noise.evaluate(q.s, Evaluator::Reference);
          const float fa = noise.evaluateFiltered(q.s, q.f, 0.5f, Evaluator::Cached);
          const float fb = noise.evaluateFiltered(q.s, q.f, 0.5f, Evaluator::Reference);
          const SurfaceValueGrad ga = noise.evaluateGrad(q.s, nullptr, 0.0f, Evaluator::Cached);
          const SurfaceValueGrad gb = noise.evaluateGrad(q.s, nullptr, 0.0f, Evaluator::Reference);
          differ += !(a == b) + !(fa == fb) + !(ga.value == gb.value && ga.gradient.x == gb.gradient.x &&
                                                 ga.gradient.y == gb.gradient.y && ga.gradient.z == gb.gradient.z);
          nonzero += b != 0.0f;
        }
      }).join();
      EXPECT_EQ(differ, 0) << c.name << (vector ? ", AVX2" : ", scalar twin");
      EXPECT_GT(nonzero, int(pts.size()) / 2) << c.name;
    }
  }
}

// Values never depend on what a thread's caches hold: a fresh thread (empty caches),
// visiting the points backwards, gets the same bits.
TEST_P(CachedEvaluator, ValuesDoNotDependOnCacheState) {
  const SurfaceGaborNoise noise(params(GetParam()));
  const std::vector<Point> pts = points(4000);
  std::vector<float> here(pts.size()), there(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) here[k] = noise.evaluateFiltered(pts[k].s, pts[k].f, 0.5f);
  std::thread([&] {
    for (std::size_t k = pts.size(); k-- > 0;) there[k] = noise.evaluateFiltered(pts[k].s, pts[k].f, 0.5f);
  }).join();
  for (std::size_t k = 0; k < pts.size(); ++k) ASSERT_EQ(here[k], there[k]) << "point " << k;
}

INSTANTIATE_TEST_SUITE_P(Bands, CachedEvaluator, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

// Layers with the same cells share one cache id across noise objects (a scene's colour and
// bump textures often share layers), and while two live layers share an id, surface noise
// keeps each layer's last cull for the other: neither may merge layers whose records differ
// or reuse a cull at another point. Each variant of a layer, evaluated interleaved with the
// base noise at the same points (shared caches, memo hits for the identical variants),
// gets the reference's bits (the scalar path: no caches at all).
TEST(CachedEvaluator, LayersSharedAcrossNoisesKeepTheirValues) {
  const Case base{"base", Band::isotropic(0.06f), EvalMode::Classic, false, 3000};
  const NoiseParams a = params(base);
  std::vector<NoiseParams> variants(7, a);
  variants[1].layers.resize(1);           // the first layer only: the same cells
  variants[2].layers[0].K = 2.0f;         // weights differ
  variants[3].mode = EvalMode::Fast;      // counts differ
  variants[4].period = 8;                 // seeds differ
  variants[5].layers[0].band = Band::anisotropic(0.06f, 0.5f);  // fewer fields copied
  variants[6].layers[0].a *= 2.0f;  // radius / 2 exactly: the same mean count, so the same cells (one
                                    // id), but another radius and filter
  const std::vector<Point> pts = points(base.points);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    for (bool solid : {false, true}) {
      const SurfaceGaborNoise sa(a), sb(variants[v]);
      const GaborNoise3D va(a), vb(variants[v]);
      auto eval = [&](bool second, const Point& p, Evaluator e) {
        if (solid) return (second ? vb : va).evaluateFiltered(p.s, p.f, 0.5f, e);
        return (second ? sb : sa).evaluateFiltered(p.s, p.f, 0.5f, e);
      };
      auto grad = [&](bool second, const Point& p, bool filtered, Evaluator e) {  // the bump slot's call
        if (solid) return 0.0f;
        const SurfaceValueGrad g = (second ? sb : sa).evaluateGrad(p.s, filtered ? &p.f : nullptr, 0.5f, e);
        return g.value + 3.0f * g.gradient.x;
      };
      int differ = 0;
      std::thread([&] {
        for (std::size_t k = 0; k < pts.size(); ++k) {
          // Colour, the variant's colour, its bump (a value-only pass must not serve a
          // gradient), colour again (the bump's value-and-gradient pass serves it), the
          // colour wider, an unfiltered bump.
          const float x = eval(false, pts[k], Evaluator::Cached);
          const float x2 = eval(true, pts[k], Evaluator::Cached);  // the variant right after the base
          const float y = grad(true, pts[k], true, Evaluator::Cached);
          const float z = eval(true, pts[k], Evaluator::Cached);
          // The same point with a wider footprint and filter: kept sums must not serve it.
          const Point wide{pts[k].s, {2.0f * pts[k].f.dpdx, 2.0f * pts[k].f.dpdy}};
          const float u = solid ? vb.evaluateFiltered(wide.s, wide.f, 0.7f, Evaluator::Cached)
                                : sb.evaluateFiltered(wide.s, wide.f, 0.7f, Evaluator::Cached);
          const float w = grad(true, pts[k], false, Evaluator::Cached);
          const float uRef = solid ? vb.evaluateFiltered(wide.s, wide.f, 0.7f, Evaluator::Reference)
                                   : sb.evaluateFiltered(wide.s, wide.f, 0.7f, Evaluator::Reference);
          differ += !(u == uRef);
          differ += !(x == eval(false, pts[k], Evaluator::Reference));
          differ += !(x2 == eval(true, pts[k], Evaluator::Reference));
          differ += !(y == grad(true, pts[k], true, Evaluator::Reference));
          differ += !(z == eval(true, pts[k], Evaluator::Reference));
          differ += !(w == grad(true, pts[k], false, Evaluator::Reference));
        }
        // One slot alone, point after point: kept sums must not outlive their point.
        for (std::size_t k = 0; k < pts.size(); ++k)
          differ += !(eval(true, pts[k], Evaluator::Cached) == eval(true, pts[k], Evaluator::Reference));
      }).join();
      EXPECT_EQ(differ, 0) << "variant " << v << (solid ? " solid" : " surface");
    }
  }
}

TEST(CachedEvaluator, SharedLayerIdsFollowTheirKeys) {
  const auto key = [](uint32_t offset, float K) { return detail::LayerKey('S').add(offset).add(K).bytes; };
  const detail::SharedLayer first(key(7, 1.0f));
  EXPECT_FALSE(first.shared()) << "one live layer with this key";
  {
    const detail::SharedLayer second(key(7, 1.0f));
    EXPECT_EQ(first.id(), second.id());
    EXPECT_TRUE(first.shared());
    const detail::SharedLayer copy = second;  // a copied noise holds the id too
    EXPECT_EQ(copy.id(), first.id());
  }
  EXPECT_FALSE(first.shared()) << "the other holders are gone";
  EXPECT_NE(first.id(), detail::SharedLayer(key(8, 1.0f)).id());
  EXPECT_NE(first.id(), detail::SharedLayer(key(7, 2.0f)).id());
  EXPECT_NE(detail::SharedLayer(detail::LayerKey('S').add(7u).bytes).id(),
            detail::SharedLayer(detail::LayerKey('V').add(7u).bytes).id());
}

TEST(CachedEvaluator, ReportsItsInstructionSet) {
  const std::string isa = detail::simdTarget();
  EXPECT_TRUE(isa == "avx512" || isa == "avx2" || isa == "sse2" || isa == "scalar") << isa;
}

}  // namespace

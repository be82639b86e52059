// Implicit surfaces: sphere-tracing hits on the surface (against analytic intersections),
// analytic gradients against finite differences, the metaball segment tracer on a thin
// neck that fixed stepping misses, keyframed blobs, bad parameters, the polygoniser.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "geometry/implicit_surface.h"
#include "geometry/implicit_tessellate.h"

namespace gt::geom {
namespace {

using Imath::V3f;
using T = SdfNode::Type;

ImplicitSurface single(SdfNode n) { return ImplicitSurface::makeSdf("s", {n}); }

// A few surfaces of every kind of node.
std::vector<ImplicitSurface> zoo() {
  std::vector<ImplicitSurface> z;
  z.push_back(single(SdfNode::sphere(0.8f, V3f(0.1f, 0.2f, -0.1f))));
  z.push_back(single(SdfNode::box(V3f(1.2f, 0.6f, 0.9f))));
  z.push_back(single(SdfNode::roundedBox(V3f(1.2f, 0.8f, 1.0f), 0.2f)));
  z.push_back(single(SdfNode::torus(0.7f, 0.25f)));
  z.push_back(single(SdfNode::capsule(V3f(-0.5f, 0, 0), V3f(0.5f, 0.3f, 0.2f), 0.3f)));
  z.push_back(ImplicitSurface::makeSdf("union", {SdfNode::sphere(0.5f, V3f(-0.4f, 0, 0)),
                                                 SdfNode::box(V3f(0.7f), V3f(0.4f, 0.1f, 0)),
                                                 SdfNode::op(T::Union, 0.3f, {0, 1})}));
  z.push_back(ImplicitSurface::makeSdf("subtraction", {SdfNode::roundedBox(V3f(1.4f), 0.1f),
                                                       SdfNode::sphere(0.6f, V3f(0.5f, 0.5f, 0.5f)),
                                                       SdfNode::op(T::Subtraction, 0.15f, {0, 1})}));
  z.push_back(ImplicitSurface::makeSdf("cut", {SdfNode::sphere(0.8f), SdfNode::plane(V3f(0.3f, 1, 0.2f), 0.3f),
                                               SdfNode::op(T::Intersection, 0.1f, {0, 1})}));
  return z;
}

TEST(ImplicitSurface, SphereTracedHitsLieOnTheSurface) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0;
  for (const ImplicitSurface& s : zoo()) {
    float worst = 0.0f;
    for (int i = 0; i < 400; ++i) {
      // Rays from a sphere of radius 4 towards random points near the object.
      V3f o(u(rng), u(rng), u(rng));
      o = o.normalized() * 4.0f;
      const V3f target(0.6f * u(rng), 0.6f * u(rng), 0.6f * u(rng));
      const V3f d = (target - o) * (0.5f + 0.5f * std::abs(u(rng)));  // not unit on purpose
      float t;
      if (!s.intersect(o, d, 0.0f, 1e30f, t)) continue;
      ++hits;
      worst = std::max(worst, std::abs(s.value(o + d * t)));
      // No earlier crossing: dense sampling before the hit stays outside.
      for (int k = 1; k < 64; ++k) ASSERT_GT(s.value(o + d * (t * float(k) / 64.0f)), 0.0f) << s.name;
    }
    // L = 1: |f| <= distance along the ray from the root, which the refinement brings
    // within refineTolerance (1e-7 of the size) or float resolution of t (~1e-7 * 4):
    // a few 1e-7; 2e-6 leaves room for the evaluation's own rounding.
    EXPECT_LE(worst, 2e-6f) << s.name;
  }
  EXPECT_GT(hits, 1000);
}

TEST(ImplicitSurface, AgreesWithAnalyticSphereAndBoxIntersections) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const V3f c(0.1f, 0.2f, -0.1f);
  const float r = 0.8f;
  const ImplicitSurface sphere = single(SdfNode::sphere(r, c));
  const V3f half(0.6f, 0.3f, 0.45f);
  const ImplicitSurface box = single(SdfNode::box(half * 2.0f));
  int sphereHits = 0, boxHits = 0;
  for (int i = 0; i < 2000; ++i) {
    const V3f o = V3f(u(rng), u(rng), u(rng)).normalized() * 3.0f;
    const V3f d = (V3f(0.9f * u(rng), 0.9f * u(rng), 0.9f * u(rng)) - o).normalized();
    // Ray-sphere: t^2 + 2 b t + cc = 0.
    const V3f oc = o - c;
    const float b = oc.dot(d), cc = oc.dot(oc) - r * r, disc = b * b - cc;
    float t;
    const bool hit = sphere.intersect(o, d, 0.0f, 100.0f, t);
    // Rays within 1e-3 of tangency may go either way (hit tolerance, grazing).
    if (std::abs(disc) > 1e-3f) {
      ASSERT_EQ(hit, disc > 0.0f);
      if (hit) {
        // The field's error (<= 2e-6, as above) becomes an error along the ray of that
        // over the cosine of incidence, sqrt(disc) / r.
        EXPECT_NEAR(t, -b - std::sqrt(disc), 2e-6f * r / std::sqrt(disc) + 1e-6f);
        ++sphereHits;
      }
    }
    // Ray-box: slabs.
    float t0 = 0.0f, t1 = 100.0f;
    for (int a = 0; a < 3; ++a) {
      float ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    const bool boxHit = box.intersect(o, d, 0.0f, 100.0f, t);
    if (std::abs(t1 - t0) > 1e-3f) {
      ASSERT_EQ(boxHit, t0 < t1);
      if (boxHit) {
        EXPECT_NEAR(t, t0, 2e-5f);
        ++boxHits;
      }
    }
  }
  EXPECT_GT(sphereHits, 300);
  EXPECT_GT(boxHits, 300);
}

TEST(ImplicitSurface, RaysFromInsideFindTheExit) {
  const ImplicitSurface s = single(SdfNode::sphere(1.0f));
  float t;
  ASSERT_TRUE(s.intersect(V3f(0.2f, 0, 0), V3f(1, 0, 0), 0.0f, 10.0f, t));
  EXPECT_NEAR(t, 0.8f, 1e-5f);
  EXPECT_FALSE(s.intersect(V3f(0.2f, 0, 0), V3f(1, 0, 0), 0.0f, 0.7f, t));  // tFar respected
  EXPECT_FALSE(s.intersect(V3f(3, 0, 0), V3f(1, 0, 0), 0.0f, 10.0f, t));    // pointing away
}

V3f centralDifference(const ImplicitSurface& s, const V3f& p, float h) {
  return V3f(s.value(p + V3f(h, 0, 0)) - s.value(p - V3f(h, 0, 0)), s.value(p + V3f(0, h, 0)) - s.value(p - V3f(0, h, 0)),
             s.value(p + V3f(0, 0, h)) - s.value(p - V3f(0, 0, h))) /
         (2.0f * h);
}

std::vector<Metaball> twoBalls(float separation, float radius = 1.0f) {
  Metaball a, b;
  a.center = V3f(-separation / 2, 0, 0), b.center = V3f(separation / 2, 0, 0);
  a.radius = b.radius = radius;
  return {a, b};
}

TEST(ImplicitSurface, AnalyticGradientsMatchFiniteDifferences) {
  std::vector<ImplicitSurface> all = zoo();
  auto balls = twoBalls(1.0f);
  Metaball c;
  c.center = V3f(0, 0.5f, 0.2f), c.radius = 0.7f, c.strength = -0.4f;  // a negative blob
  balls.push_back(c);
  all.push_back(ImplicitSurface::makeMetaballs("blobs", balls, 0.4f));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.2f, 1.2f);
  const float h = 1e-3f;
  for (const ImplicitSurface& s : all) {
    int compared = 0;
    for (int i = 0; i < 500; ++i) {
      const V3f p(u(rng), u(rng), u(rng));
      const V3f fd = centralDifference(s, p, h);
      const V3f g = s.gradient(p);
      // Skip the creases (box edges/centre planes, the axis of a torus, hard CSG
      // switches): there the one-sided derivatives differ and differences straddle them.
      const V3f fd2 = centralDifference(s, p, h / 4);
      if ((fd - fd2).length() > 1e-3f) continue;
      ++compared;
      // Central differences err by O(h^2 f''') ~ 1e-6 plus float rounding of the values
      // (1e-7 / 2h ~ 1e-4): 1e-3 is a tenth of a percent of a unit gradient.
      EXPECT_NEAR((g - fd).length(), 0.0f, 1e-3f) << s.name << " at " << p;
    }
    EXPECT_GT(compared, 300) << s.name;
  }
}

TEST(ImplicitSurface, SmoothCsgIsOneLipschitz) {
  // The documented bound L = 1: no pair of points has |f(a) - f(b)| > |a - b|.
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  for (const ImplicitSurface& s : zoo())
    for (int i = 0; i < 2000; ++i) {
      const V3f a(u(rng), u(rng), u(rng)), b = a + V3f(u(rng), u(rng), u(rng)) * 0.1f;
      EXPECT_LE(std::abs(s.value(a) - s.value(b)), (a - b).length() * (1.0f + 1e-4f) + 1e-6f) << s.name;
    }
}

TEST(ImplicitSurface, MetaballSegmentBoundHoldsAlongRays) {
  auto balls = twoBalls(1.3f, 0.9f);
  const ImplicitSurface s = ImplicitSurface::makeMetaballs("m", balls, 0.3f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  for (int i = 0; i < 300; ++i) {
    const V3f o(u(rng), u(rng), u(rng)), d(u(rng), u(rng), u(rng));
    const float lambda = s.metaballLipschitz(o, d, 0.0f, 0.5f);
    for (int k = 0; k < 50; ++k) {
      const float ta = 0.01f * k, tb = ta + 0.01f;
      EXPECT_LE(std::abs(s.value(o + d * tb) - s.value(o + d * ta)), lambda * 0.01f * (1 + 1e-3f) + 1e-6f);
    }
  }
}

// Where a fixed-step march (the naive way to trace a field that is not a distance)
// detects a crossing: sign changes between samples `step` apart.
bool fixedStepHit(const ImplicitSurface& s, const V3f& o, const V3f& d, float t0, float t1, float step) {
  float prev = s.value(o + d * t0);
  for (float t = t0 + step; t <= t1; t += step) {
    const float f = s.value(o + d * t);
    if ((f < 0) != (prev < 0)) return true;
    prev = f;
  }
  return false;
}

TEST(ImplicitSurface, ThinMetaballNeckIsHitWhereFixedSteppingMissesIt) {
  // Two unit blobs 1.2 apart: at the midpoint each kernel is (1 - 0.36)^3 = 0.262144,
  // the sum 0.524288. With threshold 0.524 the neck is the set where the sum exceeds it:
  // around the midpoint 2 (0.64 - y^2)^3 > 0.5242 <=> y^2 < 0.64 - (0.2621)^(1/3), a
  // neck of radius ~0.006 (computed below), a 160th of the blobs' radius.
  const float threshold = 0.5242f;
  const ImplicitSurface s = ImplicitSurface::makeMetaballs("neck", twoBalls(1.2f), threshold);
  const float neck = std::sqrt(0.64f - std::cbrt(threshold / 2.0f));
  ASSERT_GT(neck, 0.004f);
  ASSERT_LT(neck, 0.008f);
  ASSERT_LT(s.value(V3f(0, 0, 0)), 0.0f);  // the neck exists
  int robust = 0, fixed = 0, rays = 0;
  for (int i = 0; i < 21; ++i) {
    // Vertical rays through the neck, offset in x and z within 60% of its radius.
    const float x = 0.6f * neck * (float(i % 7) / 3.0f - 1.0f), z = 0.6f * neck * (float(i / 7) - 1.0f);
    // Starting heights spread over one fixed step, so the march's samples fall at
    // different phases relative to the neck.
    const float phase = std::fmod(0.618034f * float(i), 1.0f);
    const V3f o(x, 3.0f + 0.05f * phase, z), d(0, -1, 0);
    ++rays;
    float t;
    if (s.intersect(o, d, 0.0f, 10.0f, t)) {
      ++robust;
      const V3f p = o + d * t;
      EXPECT_NEAR(s.value(p), 0.0f, 1e-6f);
      // On the neck, not somewhere else (off the axis the neck is a little wider: the
      // field is a saddle there, rising towards the blobs).
      EXPECT_LT(std::abs(p.y), 2.0f * neck);
    }
    // A march with steps of 0.05 (a twentieth of a blob radius) finds the neck only when
    // a sample happens to fall inside it: on a chord of at most 2 * 0.006, about a
    // quarter of the phases.
    if (fixedStepHit(s, o, d, 0.0f, 10.0f, 0.05f)) ++fixed;
  }
  RecordProperty("fixed_step_hits", fixed);
  EXPECT_EQ(robust, rays);
  EXPECT_LT(fixed, rays / 2);
  // A ray passing just beside the neck (1.5 neck radii off) does not report a hit.
  float t;
  EXPECT_FALSE(s.intersect(V3f(0, 3, 1.5f * neck), V3f(0, -1, 0), 0.0f, 10.0f, t));
}

TEST(ImplicitSurface, KeyframedBlobsMoveAndInitialStateIsTimeZero) {
  auto balls = twoBalls(3.0f, 1.0f);
  balls[0].centerKeys.times = {0.0f, 1.0f};
  balls[0].centerKeys.values = {V3f(-1.5f, 0, 0), V3f(1.5f, 2.0f, 0)};
  balls[1].radiusKeys.times = {0.5f, 1.0f};
  balls[1].radiusKeys.values = {1.0f, 2.0f};
  ImplicitSurface s = ImplicitSurface::makeMetaballs("anim", balls, 0.5f);
  ASSERT_TRUE(s.animated());
  const Imath::Box3f b0 = s.bounds();
  EXPECT_NEAR(b0.min.x, -2.5f, 1e-6f);
  EXPECT_LT(s.value(V3f(-1.5f, 0, 0)), 0.0f);
  s.setTime(1.0f);
  EXPECT_GT(s.value(V3f(-1.5f, 0, 0)), 0.0f);  // the blob left
  EXPECT_LT(s.value(V3f(1.5f, 2.0f, 0)), 0.0f);  // and arrived
  EXPECT_NEAR(s.bounds().max.x, 3.5f, 1e-6f);  // ball 1 radius 2 at x = 1.5
  EXPECT_NEAR(s.bounds().max.y, 3.0f, 1e-6f);
  s.setTime(0.0f);
  EXPECT_EQ(s.bounds().min, b0.min);
  EXPECT_EQ(s.bounds().max, b0.max);
  EXPECT_FALSE(single(SdfNode::sphere(1)).animated());
}

TEST(ImplicitSurface, BadParametersAreRejected) {
  EXPECT_THROW(single(SdfNode::sphere(0.0f)), std::invalid_argument);
  EXPECT_THROW(single(SdfNode::sphere(NAN)), std::invalid_argument);
  EXPECT_THROW(single(SdfNode::box(V3f(1, -1, 1))), std::invalid_argument);
  EXPECT_THROW(single(SdfNode::roundedBox(V3f(1), 0.6f)), std::invalid_argument);
  EXPECT_THROW(single(SdfNode::plane(V3f(0, 1, 0), 0)), std::invalid_argument);  // unbounded
  EXPECT_THROW(ImplicitSurface::makeSdf("u", {SdfNode::sphere(1), SdfNode::plane(V3f(0, 1, 0), 0),
                                              SdfNode::op(T::Union, 0, {0, 1})}),
               std::invalid_argument);  // union with a half-space is unbounded
  EXPECT_THROW(ImplicitSurface::makeSdf("e", {SdfNode::op(T::Union, 0, {})}), std::invalid_argument);
  EXPECT_THROW(ImplicitSurface::makeSdf("f", {SdfNode::op(T::Union, 0, {1}), SdfNode::sphere(1)}), std::invalid_argument);
  EXPECT_THROW(ImplicitSurface::makeSdf("k", {SdfNode::sphere(1), SdfNode::op(T::Union, -1, {0})}), std::invalid_argument);
  EXPECT_THROW(ImplicitSurface::makeSdf("x", {SdfNode::sphere(1), SdfNode::sphere(1, V3f(5, 0, 0)),
                                              SdfNode::op(T::Intersection, 0, {0, 1})}),
               std::invalid_argument);  // empty intersection
  EXPECT_THROW(ImplicitSurface::makeMetaballs("m", {}, 0.5f), std::invalid_argument);
  EXPECT_THROW(ImplicitSurface::makeMetaballs("m", twoBalls(1), 0.0f), std::invalid_argument);
  auto neg = twoBalls(1);
  neg[0].strength = neg[1].strength = -1;
  EXPECT_THROW(ImplicitSurface::makeMetaballs("m", neg, 0.5f), std::invalid_argument);
  auto keys = twoBalls(1);
  keys[0].radiusKeys.times = {0, 0};
  keys[0].radiusKeys.values = {1, 2};
  EXPECT_THROW(ImplicitSurface::makeMetaballs("m", keys, 0.5f), std::invalid_argument);
  // A plane cut down by an intersection is fine, and its box is the sphere's.
  const ImplicitSurface cut = ImplicitSurface::makeSdf(
      "c", {SdfNode::sphere(1), SdfNode::plane(V3f(0, 1, 0), 0.5f), SdfNode::op(T::Intersection, 0, {0, 1})});
  EXPECT_NEAR(cut.bounds().max.y, 0.5f, 1e-6f);
  EXPECT_NEAR(cut.bounds().min.y, -1.0f, 1e-6f);
}

TEST(ImplicitSurface, BoundsContainTheSurface) {
  std::vector<ImplicitSurface> all = zoo();
  all.push_back(ImplicitSurface::makeMetaballs("m", twoBalls(1.3f), 0.2f));
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  for (const ImplicitSurface& s : all) {
    const Imath::Box3f b = s.bounds();
    for (int i = 0; i < 20000; ++i) {
      const V3f p(u(rng), u(rng), u(rng));
      if (s.value(p) <= 0.0f) {
        EXPECT_TRUE(b.intersects(p)) << s.name << " " << p;
      }
    }
  }
}

TEST(Tessellate, SphereMeshIsClosedOnTheSurfaceWithOutwardWinding) {
  const ImplicitSurface s = single(SdfNode::sphere(1.0f));
  const TriangleMesh m = tessellate(s, 40);
  ASSERT_GT(m.triangleCount(), 1000u);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    // Newton-projected vertices lie on the sphere to float accuracy.
    EXPECT_NEAR(m.positions[i].length(), 1.0f, 1e-5f);
    EXPECT_NEAR(m.normals[i].dot(m.positions[i].normalized()), 1.0f, 1e-5f);
  }
  // Closed 2-manifold: every directed edge appears once and its reverse once.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  double area = 0.0, volume = 0.0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t* tri = &m.indices[3 * t];
    for (int e = 0; e < 3; ++e) ++edges[{tri[e], tri[(e + 1) % 3]}];
    const V3f &a = m.positions[tri[0]], &b = m.positions[tri[1]], &c = m.positions[tri[2]];
    area += 0.5 * ((b - a) % (c - a)).length();
    volume += a.dot(b % c) / 6.0;  // positive for outward (counter-clockwise) winding
  }
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
  // Inscribed polyhedron: area and volume slightly below the sphere's (4 pi, 4/3 pi);
  // with cells of 2/40 the chordal error is well under 1%.
  EXPECT_NEAR(area / (4 * M_PI), 1.0, 0.01);
  EXPECT_NEAR(volume / (4.0 / 3.0 * M_PI), 1.0, 0.01);
  EXPECT_THROW(tessellate(s, 1), std::invalid_argument);
}

}  // namespace
}  // namespace gt::geom

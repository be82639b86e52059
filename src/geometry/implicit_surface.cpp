// Fields, gradients, bounds and ray tracing of implicit surfaces (see the header for the
// tracing scheme).
//
// Lipschitz bound of SDF trees, L = 1:
// - The primitives (sphere, box, rounded box, torus, capsule, plane) are exact signed
//   distances (Quilez, "distance functions", iquilezles.org), hence 1-Lipschitz.
// - Smooth union is Quilez's polynomial smooth min, smin(a, b) = mix(b, a, h) - k h (1-h)
//   with h = clamp(1/2 + (b - a) / (2k), 0, 1). Its partial derivatives are exactly
//   d/da = h and d/db = 1 - h (the h-terms cancel because a - b = k (1 - 2h) where h is
//   not clamped), so grad smin = h grad a + (1 - h) grad b is a convex combination of
//   vectors of length <= 1: smin of 1-Lipschitz fields is 1-Lipschitz (and continuous
//   across the clamp). Smooth max = -smin(-a, -b), smooth subtraction = smax(a, -b), the
//   same argument. Translation preserves the bound; scaling is done by the shape's
//   transform (an Embree instance), so the object-space field is what is traced, and a
//   non-unit ray direction d makes the bound along t equal to |d|.
// The blends are not exact distances (|f| <= distance), which only makes steps shorter.
//
// Bounds of SDF trees: every node keeps a box B and a constant c in (0, 1] with
// f(x) >= c dist(x, B) outside B. Primitives: their bounding box, c = 1 (the plane: the
// whole space, or a half-space when its normal is an axis). Union: the union of the
// boxes, expanded by k / (4c) for a smooth union (smin >= min - k/4). Intersection: the
// intersection of the boxes (per axis the gap to an intersection of intervals is the
// larger gap, so dist(x, Ba & Bb)^2 <= da^2 + db^2 and c becomes min(ca, cb) / sqrt 2;
// smax >= max). Subtraction: the first child's box (smax(a, -b) >= a).
//
// Metaball kernel: (1 - r^2/R^2)^3 (the compactly supported polynomial family of Wyvill,
// McPheeters & Wyvill 1986, "Data structure for soft objects", in its cubic form). Its
// slope along r, 6 r/R^2 (1 - r^2/R^2)^2, is unimodal with maximum 96 / (25 sqrt 5 R)
// at r = R / sqrt 5.
#include "geometry/implicit_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gt::geom {

using Imath::Box3f;
using Imath::V3f;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

inline float dot3(const V3f& a, const V3f& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float len3(const V3f& v) { return std::sqrt(dot3(v, v)); }
bool finite3(const V3f& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Quilez polynomial smooth min with its partial derivative w.r.t. a (1 - wa w.r.t. b).
inline float smin(float a, float b, float k, float& wa) {
  if (k <= 0.0f) {
    wa = a <= b ? 1.0f : 0.0f;
    return std::min(a, b);
  }
  const float h = std::clamp(0.5f + 0.5f * (b - a) / k, 0.0f, 1.0f);
  wa = h;
  return b + (a - b) * h - k * h * (1.0f - h);
}
inline float smax(float a, float b, float k, float& wa) { return -smin(-a, -b, k, wa); }

float boxDistance(const V3f& p, const V3f& half, V3f* grad) {
  const V3f q(std::abs(p.x) - half.x, std::abs(p.y) - half.y, std::abs(p.z) - half.z);
  const V3f s(p.x < 0 ? -1.0f : 1.0f, p.y < 0 ? -1.0f : 1.0f, p.z < 0 ? -1.0f : 1.0f);
  const float qmax = std::max(q.x, std::max(q.y, q.z));
  if (qmax > 0.0f) {
    const V3f m(std::max(q.x, 0.0f), std::max(q.y, 0.0f), std::max(q.z, 0.0f));
    const float l = len3(m);
    if (grad) *grad = V3f(s.x * m.x, s.y * m.y, s.z * m.z) / l;
    return l;
  }
  if (grad) *grad = q.x == qmax ? V3f(s.x, 0, 0) : q.y == qmax ? V3f(0, s.y, 0) : V3f(0, 0, s.z);
  return qmax;
}

float primitive(const SdfNode& n, const V3f& p, V3f* grad) {
  switch (n.type) {
    case SdfNode::Type::Sphere: {
      const float l = len3(p);
      if (grad) *grad = l > 0.0f ? p / l : V3f(0, 1, 0);
      return l - n.radius;
    }
    case SdfNode::Type::Box: return boxDistance(p, n.size * 0.5f, grad);
    case SdfNode::Type::RoundedBox:
      return boxDistance(p, n.size * 0.5f - V3f(n.radius), grad) - n.radius;
    case SdfNode::Type::Torus: {
      const float rho = std::sqrt(p.x * p.x + p.z * p.z);
      const float qx = rho - n.majorRadius, qy = p.y;
      const float l = std::sqrt(qx * qx + qy * qy);
      if (grad) {
        if (l > 0.0f && rho > 0.0f)
          *grad = V3f(qx * p.x / rho, qy, qx * p.z / rho) / l;
        else
          *grad = l > 0.0f ? V3f(0, qy / l, 0) : V3f(0, 1, 0);
      }
      return l - n.radius;
    }
    case SdfNode::Type::Capsule: {
      const V3f pa = p - n.from, ba = n.to - n.from;
      const float bb = dot3(ba, ba);
      const float h = bb > 0.0f ? std::clamp(dot3(pa, ba) / bb, 0.0f, 1.0f) : 0.0f;
      const V3f v = pa - ba * h;
      const float l = len3(v);
      if (grad) *grad = l > 0.0f ? v / l : V3f(0, 1, 0);
      return l - n.radius;
    }
    case SdfNode::Type::Plane:
      if (grad) *grad = n.normal;
      return dot3(p, n.normal) - n.offset;
    default: break;
  }
  return kInf;
}

// Largest slope of (1 - r^2/R^2)^3 over r in [r0, r1].
float kernelSlope(float r0, float r1, float R) {
  r0 = std::min(r0, R);
  r1 = std::min(r1, R);
  auto g = [R](float r) {
    const float q = 1.0f - (r * r) / (R * R);
    return 6.0f * r / (R * R) * q * q;
  };
  const float peak = R / std::sqrt(5.0f);
  if (r0 <= peak && peak <= r1) return 96.0f / (25.0f * std::sqrt(5.0f) * R);
  return std::max(g(r0), g(r1));
}

bool boxFinite(const Box3f& b) { return finite3(b.min) && finite3(b.max) && !b.isEmpty(); }

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

void checkLength(float v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0f) bad(std::string(what) + " must be positive and finite");
}

}  // namespace

SdfNode SdfNode::sphere(float r, V3f at) {
  SdfNode n;
  n.type = Type::Sphere;
  n.radius = r;
  n.translate = at;
  return n;
}
SdfNode SdfNode::box(V3f size, V3f at) {
  SdfNode n;
  n.type = Type::Box;
  n.size = size;
  n.translate = at;
  return n;
}
SdfNode SdfNode::roundedBox(V3f size, float r, V3f at) {
  SdfNode n = box(size, at);
  n.type = Type::RoundedBox;
  n.radius = r;
  return n;
}
SdfNode SdfNode::torus(float major, float minor, V3f at) {
  SdfNode n;
  n.type = Type::Torus;
  n.majorRadius = major;
  n.radius = minor;
  n.translate = at;
  return n;
}
SdfNode SdfNode::capsule(V3f a, V3f b, float r) {
  SdfNode n;
  n.type = Type::Capsule;
  n.from = a;
  n.to = b;
  n.radius = r;
  return n;
}
SdfNode SdfNode::plane(V3f normal, float offset) {
  SdfNode n;
  n.type = Type::Plane;
  n.normal = normal;
  n.offset = offset;
  return n;
}
SdfNode SdfNode::op(Type type, float k, std::vector<int> children) {
  SdfNode n;
  n.type = type;
  n.k = k;
  n.children = std::move(children);
  return n;
}

ImplicitSurface ImplicitSurface::makeSdf(std::string name, std::vector<SdfNode> nodes) {
  if (nodes.empty()) bad("an SDF tree needs at least one node");
  std::vector<Box3f> box(nodes.size());
  std::vector<float> c(nodes.size(), 1.0f);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    SdfNode& n = nodes[i];
    if (!finite3(n.translate)) bad("translate must be finite");
    Box3f b;
    switch (n.type) {
      case SdfNode::Type::Sphere:
        checkLength(n.radius, "sphere radius");
        b = Box3f(V3f(-n.radius), V3f(n.radius));
        break;
      case SdfNode::Type::Box:
      case SdfNode::Type::RoundedBox:
        checkLength(n.size.x, "box size");
        checkLength(n.size.y, "box size");
        checkLength(n.size.z, "box size");
        if (n.type == SdfNode::Type::RoundedBox) {
          checkLength(n.radius, "rounded box radius");
          if (2.0f * n.radius > std::min({n.size.x, n.size.y, n.size.z}))
            bad("rounded box radius must be at most half the smallest size");
        }
        b = Box3f(-n.size * 0.5f, n.size * 0.5f);
        break;
      case SdfNode::Type::Torus:
        checkLength(n.majorRadius, "torus major radius");
        checkLength(n.radius, "torus minor radius");
        b = Box3f(V3f(-n.majorRadius - n.radius, -n.radius, -n.majorRadius - n.radius),
                  V3f(n.majorRadius + n.radius, n.radius, n.majorRadius + n.radius));
        break;
      case SdfNode::Type::Capsule:
        checkLength(n.radius, "capsule radius");
        if (!finite3(n.from) || !finite3(n.to)) bad("capsule ends must be finite");
        b = Box3f(n.from);
        b.extendBy(n.to);
        b.min -= V3f(n.radius);
        b.max += V3f(n.radius);
        break;
      case SdfNode::Type::Plane: {
        const float l = len3(n.normal);
        if (!std::isfinite(l) || !(l > 0.0f)) bad("plane normal must be finite and non-zero");
        if (!std::isfinite(n.offset)) bad("plane offset must be finite");
        n.normal /= l;
        b = Box3f(V3f(-kInf), V3f(kInf));
        // An axis-aligned normal bounds one side: the solid is dot(p, n) < offset.
        for (int a = 0; a < 3; ++a) {
          const int o1 = (a + 1) % 3, o2 = (a + 2) % 3;
          if (n.normal[o1] == 0.0f && n.normal[o2] == 0.0f) {
            if (n.normal[a] > 0.0f)
              b.max[a] = n.offset;
            else
              b.min[a] = -n.offset;
          }
        }
        break;
      }
      case SdfNode::Type::Union:
      case SdfNode::Type::Subtraction:
      case SdfNode::Type::Intersection: {
        if (n.children.empty()) bad("an operation needs at least one child");
        if (!std::isfinite(n.k) || n.k < 0.0f) bad("blend k must be finite and >= 0");
        for (int ch : n.children)
          if (ch < 0 || std::size_t(ch) >= i) bad("child index must refer to an earlier node");
        b = box[n.children[0]];
        float cc = c[n.children[0]];
        for (std::size_t j = 1; j < n.children.size(); ++j) {
          const int ch = n.children[j];
          if (n.type == SdfNode::Type::Union) {
            cc = std::min(cc, c[ch]);
            b.extendBy(box[ch]);
            b.min -= V3f(n.k / (4.0f * cc));
            b.max += V3f(n.k / (4.0f * cc));
          } else if (n.type == SdfNode::Type::Intersection) {
            cc = std::min(cc, c[ch]) / std::sqrt(2.0f);
            for (int a = 0; a < 3; ++a) {
              b.min[a] = std::max(b.min[a], box[ch].min[a]);
              b.max[a] = std::min(b.max[a], box[ch].max[a]);
            }
            if (b.isEmpty()) bad("intersection of shapes that do not overlap is empty");
          }
          // Subtraction keeps the first child's box and constant.
        }
        c[i] = cc;
        break;
      }
    }
    b.min += n.translate;
    b.max += n.translate;
    box[i] = b;
  }
  if (!boxFinite(box.back()))
    bad("the surface is unbounded: a plane must be cut down by an intersection (or be the first child of a "
        "subtraction inside one) with a bounded shape");
  const V3f ext = box.back().size();
  if (std::max({ext.x, ext.y, ext.z}) > 1e7f) bad("the surface is absurdly large (bounds over 1e7)");
  ImplicitSurface s;
  s.name = std::move(name);
  s.kind_ = Kind::Sdf;
  s.nodes_ = std::move(nodes);
  s.bounds_ = box.back();
  s.updateBounds();
  return s;
}

ImplicitSurface ImplicitSurface::makeMetaballs(std::string name, std::vector<Metaball> balls, float threshold) {
  if (balls.empty()) bad("metaballs need at least one ball");
  if (!std::isfinite(threshold) || threshold <= 0.0f) bad("metaball threshold must be positive and finite");
  bool positive = false;
  for (const Metaball& b : balls) {
    if (!finite3(b.center)) bad("ball centre must be finite");
    checkLength(b.radius, "ball radius");
    if (!std::isfinite(b.strength) || b.strength == 0.0f) bad("ball strength must be finite and non-zero");
    positive = positive || b.strength > 0.0f;
    if (b.centerKeys.times.size() != b.centerKeys.values.size() || b.radiusKeys.times.size() != b.radiusKeys.values.size())
      bad("keyframe tracks need one value per time");
    for (std::size_t i = 0; i < b.centerKeys.times.size(); ++i) {
      if (!std::isfinite(b.centerKeys.times[i]) || !finite3(b.centerKeys.values[i])) bad("centre keys must be finite");
      if (i > 0 && !(b.centerKeys.times[i] > b.centerKeys.times[i - 1])) bad("key times must increase strictly");
    }
    for (std::size_t i = 0; i < b.radiusKeys.times.size(); ++i) {
      if (!std::isfinite(b.radiusKeys.times[i])) bad("radius key times must be finite");
      checkLength(b.radiusKeys.values[i], "ball radius key");
      if (i > 0 && !(b.radiusKeys.times[i] > b.radiusKeys.times[i - 1])) bad("key times must increase strictly");
    }
  }
  if (!positive) bad("at least one ball must have a positive strength");
  ImplicitSurface s;
  s.name = std::move(name);
  s.kind_ = Kind::Metaballs;
  s.threshold_ = threshold;
  for (const Metaball& b : balls) {
    s.baseCenters_.push_back(b.center);
    s.baseRadii_.push_back(b.radius);
  }
  s.balls_ = std::move(balls);
  s.setTime(0.0f);
  return s;
}

Box3f ImplicitSurface::bounds() const { return bounds_; }

void ImplicitSurface::updateBounds() {
  if (kind_ == Kind::Metaballs) {
    // The surface lies where the field reaches threshold > 0: inside the supports of
    // the positive balls.
    bounds_ = Box3f();
    for (const Metaball& b : balls_)
      if (b.strength > 0.0f) {
        bounds_.extendBy(b.center - V3f(b.radius));
        bounds_.extendBy(b.center + V3f(b.radius));
      }
  }
  const float diag = boxFinite(bounds_) ? len3(bounds_.size()) : 1.0f;
  // ~ 1e-5 of the object: below the renderer's ray offset (2e-5 of the position's
  // magnitude) for objects of unit size, far above float resolution.
  hitTol_ = 1e-5f * std::max(diag, 1e-3f);
  refineTol_ = 1e-7f * std::max(diag, 1e-3f);
}

void ImplicitSurface::setTime(float seconds) {
  if (kind_ != Kind::Metaballs) return;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    balls_[i].center = balls_[i].centerKeys.at(seconds, baseCenters_[i]);
    balls_[i].radius = balls_[i].radiusKeys.at(seconds, baseRadii_[i]);
  }
  updateBounds();
}

bool ImplicitSurface::animated() const {
  for (const Metaball& b : balls_)
    if (!b.centerKeys.empty() || !b.radiusKeys.empty()) return true;
  return false;
}

float ImplicitSurface::evalNode(int i, const V3f& pIn, V3f* grad) const {
  const SdfNode& n = nodes_[i];
  const V3f p = pIn - n.translate;
  if (n.children.empty()) return primitive(n, p, grad);
  V3f g;
  float f = evalNode(n.children[0], p, grad ? &g : nullptr);
  for (std::size_t j = 1; j < n.children.size(); ++j) {
    V3f gb;
    float b = evalNode(n.children[j], p, grad ? &gb : nullptr);
    float wa = 1.0f;
    switch (n.type) {
      case SdfNode::Type::Union: f = smin(f, b, n.k, wa); break;
      case SdfNode::Type::Intersection: f = smax(f, b, n.k, wa); break;
      default:  // subtraction: smax(a, -b)
        f = smax(f, -b, n.k, wa);
        gb = -gb;
        break;
    }
    if (grad) g = g * wa + gb * (1.0f - wa);  // chain rule of the smooth min
  }
  if (grad) *grad = g;
  return f;
}

float ImplicitSurface::evalMetaballs(const V3f& p, V3f* grad) const {
  float sum = 0.0f;
  V3f g(0, 0, 0);  // gradient of the value threshold - sum
  for (const Metaball& b : balls_) {
    const V3f d = p - b.center;
    const float r2 = dot3(d, d), R2 = b.radius * b.radius;
    if (r2 >= R2) continue;
    const float w = 1.0f - r2 / R2;
    sum += b.strength * w * w * w;
    if (grad) g += d * (6.0f * b.strength * w * w / R2);
  }
  if (grad) *grad = g;
  return threshold_ - sum;
}

float ImplicitSurface::valueAndGradient(const V3f& p, V3f& grad) const {
  switch (kind_) {
    case Kind::Sdf: return evalNode(int(nodes_.size()) - 1, p, &grad);
    case Kind::Metaballs: return evalMetaballs(p, &grad);
    default: grad = V3f(0, 0, 1); return 1.0f;
  }
}

float ImplicitSurface::value(const V3f& p) const {
  switch (kind_) {
    case Kind::Sdf: return evalNode(int(nodes_.size()) - 1, p, nullptr);
    case Kind::Metaballs: return evalMetaballs(p, nullptr);
    default: return 1.0f;
  }
}

V3f ImplicitSurface::gradient(const V3f& p) const {
  V3f g;
  valueAndGradient(p, g);
  return g;
}

float ImplicitSurface::metaballLipschitz(const V3f& o, const V3f& d, float t0, float t1) const {
  const V3f a = o + d * t0, seg = d * (t1 - t0);
  const float ss = dot3(seg, seg), dl = len3(d);
  float lambda = 0.0f;
  for (const Metaball& b : balls_) {
    const V3f ac = b.center - a;
    const float h = ss > 0.0f ? std::clamp(dot3(ac, seg) / ss, 0.0f, 1.0f) : 0.0f;
    const float rmin = len3(ac - seg * h);
    if (rmin >= b.radius) continue;
    const float rmax = std::max(len3(ac), len3(ac - seg));
    lambda += std::abs(b.strength) * kernelSlope(rmin, rmax, b.radius);
  }
  return lambda * dl;
}

void ImplicitSurface::refine(const V3f& o, const V3f& d, float ta, float fa, float tb, float fb, float& t) const {
  // Illinois false position on a bracket with a sign change; each step keeps the bracket.
  const float tolT = refineTol_ / len3(d);
  int side = 0;
  for (int it = 0; it < 60 && tb - ta > tolT; ++it) {
    float tm = (ta * fb - tb * fa) / (fb - fa);
    if (!(tm > ta && tm < tb)) tm = 0.5f * (ta + tb);
    if (tm <= ta || tm >= tb) break;  // float resolution reached
    const float fm = value(o + d * tm);
    if (fm == 0.0f) {
      ta = tb = tm;
      break;
    }
    if ((fm < 0.0f) == (fa < 0.0f)) {
      ta = tm, fa = fm;
      if (side == -1) fb *= 0.5f;
      side = -1;
    } else {
      tb = tm, fb = fm;
      if (side == 1) fa *= 0.5f;
      side = 1;
    }
  }
  t = 0.5f * (ta + tb);
}

// One primitive for the whole field, also for metaballs: per-ball boxes (tried) overlap
// where blobs merge, and every box a ray crosses then traces the field again (the
// benchmark's merged blobs ran at 0.6x); the segment tracer already crosses empty space
// in a few doubling steps.
bool ImplicitSurface::intersect(const V3f& o, const V3f& d, float tNear, float tFar, float& tHit) const {
  if (kind_ == Kind::Empty) return false;
  const float dl = len3(d);
  if (!(dl > 0.0f) || !std::isfinite(dl)) return false;
  // Clip to the bounds (slabs), expanded by the hit tolerance.
  float t0 = tNear, t1 = tFar;
  for (int a = 0; a < 3; ++a) {
    const float lo = bounds_.min[a] - hitTol_, hi = bounds_.max[a] + hitTol_;
    if (d[a] == 0.0f) {
      if (o[a] < lo || o[a] > hi) return false;
      continue;
    }
    float ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return false;

  const bool blobs = kind_ == Kind::Metaballs;
  const float probe = hitTol_ / dl;  // the hit tolerance in units of t
  float t = t0;
  float f = value(o + d * t);
  float segment = t1 - t0;  // segment tracing: candidate length, adapted as we go
  for (int step = 0; step < kMaxSteps; ++step) {
    if (f == 0.0f && t > tNear) {
      tHit = t;
      return true;
    }
    float dt;
    if (!blobs) {
      dt = std::abs(f) / (sdfLipschitz * dl);
    } else {
      segment = std::min(segment, t1 - t);
      const float lambda = metaballLipschitz(o, d, t, t + segment);
      dt = lambda > 0.0f ? std::min(segment, std::abs(f) / lambda) : segment;
      segment = dt >= segment ? 2.0f * segment : std::max(2.0f * dt, probe);
    }
    if (dt < probe) {
      // Close to the surface (or grazing it): look one tolerance ahead for a sign change.
      const float tn = std::min(t + probe, t1);
      const float fn = value(o + d * tn);
      if ((fn < 0.0f) != (f < 0.0f) || fn == 0.0f) {
        refine(o, d, t, f, tn, fn, tHit);
        return tHit > tNear && tHit < tFar;
      }
      if (tn >= t1) return false;
      t = tn;
      f = fn;
      continue;
    }
    const float tPrev = t, fPrev = f;
    t += dt;
    if (t > t1) return false;
    f = value(o + d * t);
    // A safe step cannot cross the surface, but float rounding can land it just past a
    // root (a step of exactly |f| at normal incidence): bracket and refine that root.
    if ((f < 0.0f) != (fPrev < 0.0f)) {
      refine(o, d, tPrev, fPrev, t, f, tHit);
      return tHit > tNear && tHit < tFar;
    }
  }
  return false;
}

}  // namespace gt::geom

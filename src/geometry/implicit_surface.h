// An implicit surface in object space: signed-distance primitives combined by smooth
// CSG, or a blobby (metaball) field. Value < 0 inside, > 0 outside, surface at 0.
//
// Tracing (intersect):
// - SDF trees are sphere traced (Hart 1996, "Sphere tracing: a geometric method for the
//   antialiased ray tracing of implicit surfaces"). Every node is 1-Lipschitz (see
//   sdfLipschitz below), so from a point where the field is f no surface lies closer than
//   |f| and the step is t += |f| / (L |d|) with L = 1.
// - Metaball fields are not distances: they are traced by segment tracing (Galin et al.
//   2020, "Segment tracing using local Lipschitz bounds"): over a candidate segment
//   [t, t + S] a local Lipschitz bound lambda of the field is computed from the kernels
//   whose support the segment touches (each kernel's largest slope over the range of
//   distances the segment spans), and the step is min(S, |f| / lambda). The step never
//   jumps over a root, however thin the region where the field exceeds the threshold.
// Both stop stepping when the distance bound falls below hitTolerance() (object units);
// they then probe one hitTolerance() further and, if the sign changed, refine the root
// in that bracket by safeguarded false position (Illinois) to refineTolerance() — the
// returned hit is within refineTolerance() of the root along the ray. Features thinner
// than hitTolerance() along a ray can be missed; a ray needing more than kMaxSteps steps
// (grazing a surface for a long way) reports a miss.
#pragma once
#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/keyframes.h"

namespace gt::geom {

// One node of an SDF tree. Primitives are centred at the origin (before `translate`);
// operations combine their children in order (subtraction: the first child minus the
// others). k is the blend width of the smooth operations (0: hard min/max).
struct SdfNode {
  enum class Type : uint8_t { Sphere, Box, RoundedBox, Torus, Capsule, Plane, Union, Subtraction, Intersection };
  Type type = Type::Sphere;
  Imath::V3f translate{0, 0, 0};  // the node's field is evaluated at p - translate
  float radius = 1.0f;   // sphere; rounded box corner radius; torus tube radius; capsule
  float majorRadius = 1.0f;       // torus: distance of the tube's centre from the Y axis
  Imath::V3f size{1, 1, 1};       // box, rounded box: full edge lengths
  Imath::V3f from{0, 0, 0}, to{0, 1, 0};  // capsule segment ends
  Imath::V3f normal{0, 1, 0};     // plane: unit normal; the solid is dot(p, n) < offset
  float offset = 0.0f;
  float k = 0.0f;                 // smooth operations: blend width (object units)
  std::vector<int> children;      // operations: indices of child nodes (< this node's index)

  static SdfNode sphere(float r, Imath::V3f at = {0, 0, 0});
  static SdfNode box(Imath::V3f size, Imath::V3f at = {0, 0, 0});
  static SdfNode roundedBox(Imath::V3f size, float r, Imath::V3f at = {0, 0, 0});
  static SdfNode torus(float major, float minor, Imath::V3f at = {0, 0, 0});
  static SdfNode capsule(Imath::V3f a, Imath::V3f b, float r);
  static SdfNode plane(Imath::V3f normal, float offset);
  static SdfNode op(Type type, float k, std::vector<int> children);
};

// A metaball: kernel strength * (1 - r^2/R^2)^3 for r < R (0 beyond). Centre and radius
// may be keyframed (seconds); empty tracks keep the base values.
struct Metaball {
  Imath::V3f center{0, 0, 0};
  float radius = 1.0f;
  float strength = 1.0f;
  Track<Imath::V3f> centerKeys;
  Track<float> radiusKeys;
};

class ImplicitSurface {
 public:
  std::string name;  // for messages

  // The Lipschitz bound used by sphere tracing SDF trees (documented in the .cpp).
  static constexpr float sdfLipschitz = 1.0f;
  static constexpr int kMaxSteps = 4096;

  ImplicitSurface() = default;
  // An SDF tree; the last node is the root, children come before their parents. Throws
  // std::invalid_argument for bad parameters (non-positive sizes, NaN, empty children,
  // forward references) and for unbounded trees (a plane not cut down by an
  // intersection or subtraction with a bounded shape).
  static ImplicitSurface makeSdf(std::string name, std::vector<SdfNode> nodes);
  // A metaball field: value = threshold - sum of kernels. Throws std::invalid_argument
  // for no balls, non-positive threshold or radii, NaN, or no ball of positive strength.
  // The initial state is setTime(0).
  static ImplicitSurface makeMetaballs(std::string name, std::vector<Metaball> balls, float threshold);

  bool isMetaballs() const { return kind_ == Kind::Metaballs; }
  const std::vector<SdfNode>& nodes() const { return nodes_; }
  const std::vector<Metaball>& balls() const { return balls_; }
  float threshold() const { return threshold_; }

  // Object-space box containing the surface at the current time.
  Imath::Box3f bounds() const;
  // The field at p (< 0 inside) and its gradient (points outwards, not normalised;
  // analytic for every primitive, operation and kernel).
  float value(const Imath::V3f& p) const;
  Imath::V3f gradient(const Imath::V3f& p) const;
  float valueAndGradient(const Imath::V3f& p, Imath::V3f& grad) const;
  // The first surface crossing of o + t d with t in (tNear, tFar) (d need not be unit);
  // false when there is none.
  bool intersect(const Imath::V3f& o, const Imath::V3f& d, float tNear, float tFar, float& t) const;

  // Animated parameters (keyframed blob centres, radii, ...) take their values at time t
  // (seconds); animated() says whether there are any.
  void setTime(float seconds);
  bool animated() const;

  // Tolerances of intersect, in object units (scaled with the size of the bounds).
  float hitTolerance() const { return hitTol_; }
  float refineTolerance() const { return refineTol_; }

  // Local Lipschitz bound of the metaball field along o + t d for t in [t0, t1] (per
  // unit of t); exposed for tests.
  float metaballLipschitz(const Imath::V3f& o, const Imath::V3f& d, float t0, float t1) const;

 private:
  enum class Kind : uint8_t { Empty, Sdf, Metaballs };
  float evalNode(int i, const Imath::V3f& p, Imath::V3f* grad) const;
  float evalMetaballs(const Imath::V3f& p, Imath::V3f* grad) const;
  void refine(const Imath::V3f& o, const Imath::V3f& d, float ta, float fa, float tb, float fb, float& t) const;
  void updateBounds();

  Kind kind_ = Kind::Empty;
  std::vector<SdfNode> nodes_;
  std::vector<Metaball> balls_;  // current values in center/radius
  std::vector<Imath::V3f> baseCenters_;
  std::vector<float> baseRadii_;
  float threshold_ = 0.5f;
  Imath::Box3f bounds_;
  float hitTol_ = 1e-5f, refineTol_ = 1e-7f;
};

}  // namespace gt::geom

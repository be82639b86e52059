// The "implicit" shape of the scene format: an SDF tree ("sdf") or a metaball field
// ("metaballs"); syntax in docs/SCENE_FORMAT.md (section "Implicit surfaces").
#include <stdexcept>

#include "scene/json_keys.h"
#include "scene/json_sections.h"

namespace gt::scene {

namespace {

using json = nlohmann::json;
using geom::SdfNode;

constexpr float kMinSize = 1e-6f, kMaxSize = 1e6f;  // lengths: positive, bounded
constexpr int kMaxDepth = 64, kMaxNodes = 10000, kMaxBalls = 10000;

struct SdfParser {
  const JsonReader& r;
  std::vector<SdfNode> nodes;

  float length(const json& body, const char* key, const std::string& ptr) const {
    return r.number(r.required(body, key, ptr), JsonReader::child(ptr, key), kMinSize, kMaxSize);
  }
  Imath::V3f point(const json& j, const std::string& ptr) const {
    const auto v = r.numbers(j, ptr, 3, -kMaxSize, kMaxSize);
    return {v[0], v[1], v[2]};
  }

  // Returns the index of the node parsed from j (children first: post-order).
  int parse(const json& j, const std::string& ptr, int depth) {
    r.requireObject(j, ptr);
    if (depth > kMaxDepth) r.fail(ptr, "SDF tree is nested deeper than " + std::to_string(kMaxDepth) + " levels");
    static const char* kinds[] = {"sphere", "box", "rounded_box", "torus", "capsule", "plane",
                                  "union", "subtraction", "intersection"};
    r.checkKeys(j, ptr, {"sphere", "box", "rounded_box", "torus", "capsule", "plane", "union", "subtraction",
                         "intersection", "translate"});
    std::string kind;
    for (const char* k : kinds)
      if (j.contains(k)) {
        if (!kind.empty()) r.fail(ptr, "a node has exactly one of sphere, box, rounded_box, torus, capsule, plane, "
                                      "union, subtraction, intersection (got '" + kind + "' and '" + k + "')");
        kind = k;
      }
    if (kind.empty())
      r.fail(ptr, "a node needs one of sphere, box, rounded_box, torus, capsule, plane, union, subtraction, "
                  "intersection");
    const std::string bp = JsonReader::child(ptr, kind);
    const json& body = j[kind];
    r.requireObject(body, bp);
    SdfNode n;
    if (kind == "sphere") {
      r.checkKeys(body, bp, {"radius"});
      n = SdfNode::sphere(length(body, "radius", bp));
    } else if (kind == "box" || kind == "rounded_box") {
      const bool rounded = kind == "rounded_box";
      if (rounded)
        r.checkKeys(body, bp, {"size", "radius"});
      else
        r.checkKeys(body, bp, {"size"});
      const auto s = r.numbers(r.required(body, "size", bp), bp + "/size", 3, kMinSize, kMaxSize);
      n = SdfNode::box({s[0], s[1], s[2]});
      if (rounded) {
        n.type = SdfNode::Type::RoundedBox;
        n.radius = length(body, "radius", bp);
        if (2.0f * n.radius > std::min({s[0], s[1], s[2]}))
          r.fail(bp + "/radius", "rounded box radius must be at most half the smallest size");
      }
    } else if (kind == "torus") {
      r.checkKeys(body, bp, {"major_radius", "minor_radius"});
      n = SdfNode::torus(length(body, "major_radius", bp), length(body, "minor_radius", bp));
    } else if (kind == "capsule") {
      r.checkKeys(body, bp, {"from", "to", "radius"});
      n = SdfNode::capsule(point(r.required(body, "from", bp), bp + "/from"), point(r.required(body, "to", bp), bp + "/to"),
                           length(body, "radius", bp));
    } else if (kind == "plane") {
      r.checkKeys(body, bp, {"normal", "offset"});
      n = SdfNode::plane(r.direction(r.required(body, "normal", bp), bp + "/normal"),
                         r.number(body, "offset", bp, 0.0f, -kMaxSize, kMaxSize));
    } else {
      r.checkKeys(body, bp, {"k", "children"});
      const float k = r.number(body, "k", bp, 0.0f, 0.0f, kMaxSize);
      const json& ch = r.required(body, "children", bp);
      r.requireArray(ch, bp + "/children");
      if (ch.empty()) r.fail(bp + "/children", "must not be empty");
      std::vector<int> children;
      for (std::size_t i = 0; i < ch.size(); ++i)
        children.push_back(parse(ch[i], bp + "/children/" + std::to_string(i), depth + 1));
      const auto type = kind == "union" ? SdfNode::Type::Union
                        : kind == "subtraction" ? SdfNode::Type::Subtraction
                                                : SdfNode::Type::Intersection;
      n = SdfNode::op(type, k, std::move(children));
    }
    if (j.contains("translate")) n.translate = point(j["translate"], ptr + "/translate");
    if (nodes.size() >= std::size_t(kMaxNodes)) r.fail(ptr, "SDF tree has more than " + std::to_string(kMaxNodes) + " nodes");
    nodes.push_back(std::move(n));
    return int(nodes.size()) - 1;
  }
};

geom::ImplicitSurface parseMetaballs(const JsonReader& r, const json& m, const std::string& ptr, const std::string& name,
                                     float fps) {
  r.requireObject(m, ptr);
  r.checkKeys(m, ptr, {"threshold", "balls"});
  const float threshold = r.number(m, "threshold", ptr, 0.5f, 1e-6f, 1e6f);
  if (threshold <= 0.0f) r.fail(ptr + "/threshold", "must be positive");
  const json& balls = r.required(m, "balls", ptr);
  r.requireArray(balls, ptr + "/balls");
  if (balls.empty()) r.fail(ptr + "/balls", "must not be empty");
  if (balls.size() > std::size_t(kMaxBalls)) r.fail(ptr + "/balls", "more than " + std::to_string(kMaxBalls) + " balls");
  std::vector<geom::Metaball> out;
  bool positive = false;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    const std::string bp = ptr + "/balls/" + std::to_string(i);
    const json& b = balls[i];
    r.requireObject(b, bp);
    r.checkKeys(b, bp, {"center", "radius", "strength", "keys"});
    geom::Metaball ball;
    const auto c = r.numbers(r.required(b, "center", bp), bp + "/center", 3, -kMaxSize, kMaxSize);
    ball.center = {c[0], c[1], c[2]};
    ball.radius = r.number(r.required(b, "radius", bp), bp + "/radius", kMinSize, kMaxSize);
    ball.strength = r.number(b, "strength", bp, 1.0f, -1e6f, 1e6f);
    if (ball.strength == 0.0f) r.fail(bp + "/strength", "must not be 0");
    positive = positive || ball.strength > 0.0f;
    if (b.contains("keys")) {
      const std::string kp = bp + "/keys";
      const json& keys = b["keys"];
      r.requireObject(keys, kp);
      r.checkKeys(keys, kp, {"center", "radius", "interpolation"});
      const geom::Interpolation interp = parseInterpolation(r, keys, kp);
      if (!keys.contains("center") && !keys.contains("radius")) r.fail(kp, "needs \"center\" and/or \"radius\" keys");
      if (keys.contains("center"))
        ball.centerKeys = parseKeyArray<Imath::V3f>(r, keys["center"], kp + "/center", fps, [&](const json& v, const std::string& p) {
          const auto x = r.numbers(v, p, 3, -kMaxSize, kMaxSize);
          return Imath::V3f(x[0], x[1], x[2]);
        });
      if (keys.contains("radius"))
        ball.radiusKeys = parseKeyArray<float>(r, keys["radius"], kp + "/radius", fps,
                                            [&](const json& v, const std::string& p) { return r.number(v, p, kMinSize, kMaxSize); });
      ball.centerKeys.interpolation = ball.radiusKeys.interpolation = interp;
    }
    out.push_back(std::move(ball));
  }
  if (!positive) r.fail(ptr + "/balls", "at least one ball must have a positive strength");
  try {
    return geom::ImplicitSurface::makeMetaballs(name, std::move(out), threshold);
  } catch (const std::invalid_argument& e) {
    r.fail(ptr, e.what());
  }
}

}  // namespace

geom::ImplicitSurface parseImplicitShape(const JsonReader& r, const nlohmann::json& shape, const std::string& ptr,
                                         float fps) {
  r.checkKeys(shape, ptr, {"type", "name", "material", "transform", "sdf", "metaballs"});
  const std::string name = shape.contains("name") ? r.string(shape["name"], ptr + "/name") : std::string();
  const bool sdf = shape.contains("sdf"), blobs = shape.contains("metaballs");
  if (sdf == blobs) r.fail(ptr, "an implicit shape needs exactly one of \"sdf\" and \"metaballs\"");
  if (blobs) return parseMetaballs(r, shape["metaballs"], ptr + "/metaballs", name, fps);
  SdfParser p{r, {}};
  p.parse(shape["sdf"], ptr + "/sdf", 0);
  try {
    return geom::ImplicitSurface::makeSdf(name, std::move(p.nodes));
  } catch (const std::invalid_argument& e) {
    r.fail(ptr + "/sdf", e.what());
  }
}

}  // namespace gt::scene

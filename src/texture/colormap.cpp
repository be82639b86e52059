#include "texture/colormap.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gt::tex {

namespace {

bool finite(const Rgb& c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }

Rgb lerp(const Rgb& a, const Rgb& b, float w) {
  return {a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w};
}

// One built-in map: stops as published / chosen, in sRGB unless `linear`.
struct BuiltinStop {
  float position;
  float r, g, b;
};
struct Builtin {
  const char* name;
  bool linear;
  std::vector<BuiltinStop> stops;
};

// matplotlib's perceptually uniform maps (van der Walt & Smith 2015), 13 of the 256
// published sRGB entries: indices round(k * 255 / 12), at their exact positions i / 255,
// so the gradient passes through the published values.
// Material palettes for the paper's Fig. 7 textures: chosen by eye, sRGB, documented in
// docs/COLORMAPS.md. Gaussian noise puts most values near t = 0.5, so each palette's
// middle is its dominant colour and the rare tails carry veins, knots or speckles.
const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> kMaps = {
      {"gray", true, {{0.0f, 0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f, 1.0f}}},
      {"viridis", false, {{0.0f / 255, 0.267004f, 0.004874f, 0.329415f},
                          {21.0f / 255, 0.283229f, 0.120777f, 0.440584f},
                          {42.0f / 255, 0.267968f, 0.223549f, 0.512008f},
                          {64.0f / 255, 0.229739f, 0.322361f, 0.545706f},
                          {85.0f / 255, 0.190631f, 0.407061f, 0.556089f},
                          {106.0f / 255, 0.157729f, 0.485932f, 0.558013f},
                          {128.0f / 255, 0.127568f, 0.566949f, 0.550556f},
                          {149.0f / 255, 0.126326f, 0.644107f, 0.525311f},
                          {170.0f / 255, 0.208030f, 0.718701f, 0.472873f},
                          {191.0f / 255, 0.360741f, 0.785964f, 0.387814f},
                          {212.0f / 255, 0.555484f, 0.840254f, 0.269281f},
                          {234.0f / 255, 0.783315f, 0.879285f, 0.125405f},
                          {255.0f / 255, 0.993248f, 0.906157f, 0.143936f}}},
      {"inferno", false, {{0.0f / 255, 0.001462f, 0.000466f, 0.013866f},
                          {21.0f / 255, 0.066331f, 0.038504f, 0.186962f},
                          {42.0f / 255, 0.197297f, 0.038400f, 0.367535f},
                          {64.0f / 255, 0.341500f, 0.062325f, 0.429425f},
                          {85.0f / 255, 0.472328f, 0.110547f, 0.428334f},
                          {106.0f / 255, 0.603139f, 0.157151f, 0.395891f},
                          {128.0f / 255, 0.735683f, 0.215906f, 0.330245f},
                          {149.0f / 255, 0.846709f, 0.297559f, 0.244113f},
                          {170.0f / 255, 0.929644f, 0.411479f, 0.145367f},
                          {191.0f / 255, 0.977092f, 0.550850f, 0.039050f},
                          {212.0f / 255, 0.986694f, 0.705540f, 0.095694f},
                          {234.0f / 255, 0.956834f, 0.874129f, 0.323974f},
                          {255.0f / 255, 0.988362f, 0.998364f, 0.644924f}}},
      {"magma", false, {{0.0f / 255, 0.001462f, 0.000466f, 0.013866f},
                        {21.0f / 255, 0.060949f, 0.044794f, 0.176129f},
                        {42.0f / 255, 0.171713f, 0.067305f, 0.370771f},
                        {64.0f / 255, 0.316654f, 0.071690f, 0.485380f},
                        {85.0f / 255, 0.445163f, 0.122724f, 0.506901f},
                        {106.0f / 255, 0.575490f, 0.169530f, 0.503466f},
                        {128.0f / 255, 0.716387f, 0.214982f, 0.475290f},
                        {149.0f / 255, 0.846416f, 0.272473f, 0.421631f},
                        {170.0f / 255, 0.944006f, 0.377643f, 0.365136f},
                        {191.0f / 255, 0.985693f, 0.528148f, 0.379371f},
                        {212.0f / 255, 0.996925f, 0.682828f, 0.466526f},
                        {234.0f / 255, 0.994524f, 0.841387f, 0.598983f},
                        {255.0f / 255, 0.987053f, 0.991438f, 0.749504f}}},
      // Warm white stone; grey veins only in the tails (|n| > ~2 sigma).
      {"marble", false, {{0.00f, 0.30f, 0.30f, 0.33f},
                         {0.10f, 0.55f, 0.55f, 0.58f},
                         {0.22f, 0.84f, 0.83f, 0.82f},
                         {0.40f, 0.94f, 0.93f, 0.91f},
                         {0.60f, 0.96f, 0.95f, 0.93f},
                         {0.78f, 0.86f, 0.85f, 0.84f},
                         {0.90f, 0.62f, 0.62f, 0.65f},
                         {1.00f, 0.40f, 0.40f, 0.44f}}},
      // Earlywood (light) to latewood (dark) browns; the noise's bands become rings.
      {"wood", false, {{0.00f, 0.36f, 0.20f, 0.09f},
                       {0.30f, 0.52f, 0.31f, 0.15f},
                       {0.50f, 0.68f, 0.45f, 0.24f},
                       {0.70f, 0.80f, 0.60f, 0.36f},
                       {1.00f, 0.88f, 0.72f, 0.48f}}},
      // Speckled: black mica, grey quartz, pink feldspar, with short steep steps between
      // plateaus so grains have edges.
      {"granite", false, {{0.00f, 0.07f, 0.07f, 0.08f},
                          {0.28f, 0.16f, 0.16f, 0.17f},
                          {0.36f, 0.52f, 0.51f, 0.50f},
                          {0.58f, 0.60f, 0.58f, 0.57f},
                          {0.66f, 0.78f, 0.64f, 0.60f},
                          {0.85f, 0.84f, 0.73f, 0.69f},
                          {1.00f, 0.93f, 0.91f, 0.89f}}},
      // Dry straw: ochre shadows to pale gold highlights.
      {"straw", false, {{0.00f, 0.42f, 0.30f, 0.10f},
                        {0.35f, 0.72f, 0.57f, 0.27f},
                        {0.65f, 0.88f, 0.77f, 0.45f},
                        {1.00f, 0.97f, 0.91f, 0.66f}}},
      // Snake skin: dark olive scale borders, olive-yellow scales, cream highlights.
      {"snake", false, {{0.00f, 0.06f, 0.07f, 0.03f},
                        {0.38f, 0.22f, 0.25f, 0.09f},
                        {0.52f, 0.52f, 0.52f, 0.20f},
                        {0.70f, 0.74f, 0.69f, 0.34f},
                        {1.00f, 0.90f, 0.86f, 0.60f}}},
      // Rusted steel: dark oxide, orange rust, and bare grey metal at the top end.
      {"rust", false, {{0.00f, 0.22f, 0.09f, 0.04f},
                       {0.35f, 0.50f, 0.21f, 0.07f},
                       {0.60f, 0.72f, 0.36f, 0.13f},
                       {0.80f, 0.80f, 0.52f, 0.24f},
                       {1.00f, 0.62f, 0.56f, 0.50f}}},
  };
  return kMaps;
}

// Standard normal CDF and density, in double: the table is built once, accuracy first.
// Past |x| = 40 both are exactly what the library calls give there (the CDF 0 or 1,
// the density 0: erfc(28.3) and exp(-800) underflow, 2 - erfc(28.3) rounds to 2), so
// the table's narrow columns, whose stops are mostly hundreds of widths from the node,
// skip the calls and keep every bit (a table took ~8 ms of each scene load).
constexpr double kNormalTail = 40.0;
double normalCdf(double x) {
  if (x < -kNormalTail) return 0.0;
  if (x > kNormalTail) return 1.0;
  return 0.5 * std::erfc(-x * 0.70710678118654752440);
}
double normalPdf(double x) {
  if (!(std::abs(x) <= kNormalTail)) return std::isnan(x) ? x : 0.0;
  return 0.39894228040143267794 * std::exp(-0.5 * x * x);
}

}  // namespace

float srgbToLinear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

ColorMap::ColorMap(std::vector<ColorStop> stops) : stops_(std::move(stops)) {
  const auto fail = [](std::size_t i, const std::string& what) {
    std::ostringstream os;
    os << "colour map stop " << i << ": " << what;
    throw std::invalid_argument(os.str());
  };
  if (stops_.size() < 2)
    throw std::invalid_argument("colour map needs at least 2 stops, got " + std::to_string(stops_.size()));
  for (std::size_t i = 0; i < stops_.size(); ++i) {
    const ColorStop& s = stops_[i];
    if (!std::isfinite(s.position)) fail(i, "position is not a finite number");
    if (!finite(s.color)) fail(i, "colour has a non-finite component");
    if (s.color.r < 0.0f || s.color.g < 0.0f || s.color.b < 0.0f) fail(i, "colour has a negative component");
    if (i > 0 && !(s.position > stops_[i - 1].position)) {
      std::ostringstream os;
      os << "position " << s.position << " is not greater than stop " << i - 1 << "'s " << stops_[i - 1].position
         << " (positions must strictly increase)";
      fail(i, os.str());
    }
  }
  if (stops_.front().position != 0.0f) fail(0, "first position must be 0, got " + std::to_string(stops_.front().position));
  if (stops_.back().position != 1.0f)
    fail(stops_.size() - 1, "last position must be 1, got " + std::to_string(stops_.back().position));
}

Rgb ColorMap::at(float t) const {
  if (std::isnan(t)) t = 0.5f;
  if (t <= 0.0f) return stops_.front().color;
  if (t >= 1.0f) return stops_.back().color;
  // First stop with position > t; exists and is not the first since 0 < t < 1.
  const auto hi = std::upper_bound(stops_.begin(), stops_.end(), t,
                                   [](float v, const ColorStop& s) { return v < s.position; });
  const ColorStop& b = *hi;
  const ColorStop& a = *(hi - 1);
  return lerp(a.color, b.color, (t - a.position) / (b.position - a.position));
}

ColorMap ColorMap::builtin(const std::string& name) {
  for (const Builtin& m : builtins()) {
    if (name != m.name) continue;
    std::vector<ColorStop> stops;
    stops.reserve(m.stops.size());
    for (const BuiltinStop& s : m.stops) {
      Rgb c{s.r, s.g, s.b};
      if (!m.linear) c = {srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b)};
      stops.push_back({s.position, c});
    }
    return ColorMap(std::move(stops));
  }
  std::string valid;
  for (const std::string& n : builtinNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown colour map \"" + name + "\" (built-in maps: " + valid + ")");
}

std::vector<std::string> ColorMap::builtinNames() {
  std::vector<std::string> names;
  for (const Builtin& m : builtins()) names.emplace_back(m.name);
  return names;
}

NoiseToT NoiseToT::fromSigma(double sigma, double range) {
  if (!std::isfinite(sigma) || sigma < 0.0)
    throw std::invalid_argument("noise-to-colour mapping: sigma must be finite and >= 0, got " + std::to_string(sigma));
  if (!std::isfinite(range) || range <= 0.0)
    throw std::invalid_argument("noise-to-colour mapping: range must be finite and > 0, got " + std::to_string(range));
  NoiseToT m;
  // A zero-variance noise is constant 0: put it at the middle of the map.
  m.scale = sigma > 0.0 ? float(0.5 / (range * sigma)) : 0.0f;
  m.offset = 0.5f;
  return m;
}

PrefilteredColorMap::PrefilteredColorMap(const ColorMap& map, NoiseToT mapping)
    : PrefilteredColorMap(map, mapping, Options{}) {}

PrefilteredColorMap::PrefilteredColorMap(const ColorMap& map, NoiseToT mapping, Options options)
    : map_(map), mapping_(mapping), options_(options) {
  const auto checkRes = [](int n, const char* what) {
    if (n < 2 || n > 8192)
      throw std::invalid_argument(std::string("prefiltered colour map: ") + what + " must be in [2, 8192], got " +
                                  std::to_string(n));
  };
  checkRes(options_.tResolution, "tResolution");
  checkRes(options_.sResolution, "sResolution");
  if (options_.sResolution < 3)
    throw std::invalid_argument("prefiltered colour map: sResolution must be >= 3 (0, minS and maxS), got " +
                                std::to_string(options_.sResolution));
  if (!(options_.minS > 0.0f && options_.minS < options_.maxS && options_.maxS <= 100.0f))
    throw std::invalid_argument("prefiltered colour map: need 0 < minS < maxS <= 100, got minS " +
                                std::to_string(options_.minS) + ", maxS " + std::to_string(options_.maxS));
  logRatio_ = std::log(double(options_.maxS) / double(options_.minS));
  if (!std::isfinite(mapping_.scale) || !std::isfinite(mapping_.offset))
    throw std::invalid_argument("prefiltered colour map: non-finite noise-to-t mapping");

  const int nt = options_.tResolution, ns = options_.sResolution;
  sNodes_.resize(std::size_t(ns));
  for (int j = 0; j < ns; ++j) sNodes_[std::size_t(j)] = sNode(j);
  table_.resize(std::size_t(nt) * std::size_t(ns));
  for (int j = 0; j < ns; ++j)
    for (int i = 0; i < nt; ++i) table_[std::size_t(j) * std::size_t(nt) + std::size_t(i)] = exact(tNode(i), sNodes_[std::size_t(j)]);
}

float PrefilteredColorMap::sNode(int j) const {
  if (j <= 0) return 0.0f;
  if (j >= options_.sResolution - 1) return options_.maxS;
  return float(options_.minS * std::exp(logRatio_ * double(j - 1) / double(options_.sResolution - 2)));
}

// E[map(clamp(X))], X ~ N(t, s^2): the clamp puts the mass below 0 on map(0) and above 1
// on map(1); on each segment [p, q] with colour c(x) = c_p + m (x - p),
//   E[c(X) 1{p <= X < q}] = c_p dPhi + m ((t - p) dPhi + s (phi(alpha) - phi(beta))),
// with alpha = (p - t) / s, beta = (q - t) / s, dPhi = Phi(beta) - Phi(alpha).
Rgb PrefilteredColorMap::exact(float tf, float sf) const {
  if (std::isnan(tf)) tf = 0.5f;
  tf = std::clamp(tf, 0.0f, 1.0f);
  if (!(sf > 0.0f)) return map_.at(tf);
  const double t = tf, s = sf;
  const std::vector<ColorStop>& st = map_.stops();
  double acc[3] = {0.0, 0.0, 0.0};
  const auto add = [&acc](const Rgb& c, double w) {
    acc[0] += c.r * w;
    acc[1] += c.g * w;
    acc[2] += c.b * w;
  };
  double alpha = (0.0 - t) / s;
  double cdfA = normalCdf(alpha), pdfA = normalPdf(alpha);
  add(st.front().color, cdfA);
  for (std::size_t k = 0; k + 1 < st.size(); ++k) {
    const double p = st[k].position, q = st[k + 1].position;
    const double beta = (q - t) / s;
    const double cdfB = normalCdf(beta), pdfB = normalPdf(beta);
    const double dPhi = cdfB - cdfA;
    const double firstMoment = (t - p) * dPhi + s * (pdfA - pdfB);  // E[(X - p) 1{p <= X < q}]
    const Rgb& a = st[k].color;
    const Rgb& b = st[k + 1].color;
    const double inv = 1.0 / (q - p);
    acc[0] += a.r * dPhi + (double(b.r) - a.r) * inv * firstMoment;
    acc[1] += a.g * dPhi + (double(b.g) - a.g) * inv * firstMoment;
    acc[2] += a.b * dPhi + (double(b.b) - a.b) * inv * firstMoment;
    cdfA = cdfB;
    pdfA = pdfB;
  }
  add(st.back().color, 1.0 - cdfA);
  return {float(acc[0]), float(acc[1]), float(acc[2])};
}

Rgb PrefilteredColorMap::lerpT(int j, int i0, float ft) const {
  return lerp(node(i0, j), node(i0 + 1, j), ft);
}

Rgb PrefilteredColorMap::at(float t, float sT) const {
  if (std::isnan(t)) t = 0.5f;
  t = std::clamp(t, 0.0f, 1.0f);
  if (!(sT > 0.0f)) return map_.at(t);  // also catches NaN

  const int nt = options_.tResolution, ns = options_.sResolution;
  const float x = t * float(nt - 1);
  const int i0 = std::min(int(x), nt - 2);
  const float ft = x - float(i0);

  // Fractional column: linear in s between column 0 (s = 0) and column 1 (minS), then
  // logarithmic (inverse of sNode).
  float u;
  if (sT >= options_.maxS)
    u = float(ns - 1);
  else if (sT <= options_.minS)
    u = sT / options_.minS;
  else
    u = 1.0f + float(std::log(double(sT) / double(options_.minS)) / logRatio_) * float(ns - 2);
  const int j0 = std::min(std::max(int(u), 0), ns - 2);
  // Within the cell, linear in s (not in log s): plain bilinear interpolation, whose
  // error bound (docs/COLORMAPS.md) needs only the second derivatives in t and s.
  const float sLo = sNodes_[std::size_t(j0)], sHi = sNodes_[std::size_t(j0) + 1];
  const float fs = std::clamp((sT - sLo) / (sHi - sLo), 0.0f, 1.0f);
  // Column 0 is the map itself, exactly, so small s joins the unfiltered colour smoothly
  // instead of through the t-sampled copy (which rounds off the stops' corners).
  const Rgb c0 = j0 == 0 ? map_.at(t) : lerpT(j0, i0, ft);
  const Rgb c1 = lerpT(j0 + 1, i0, ft);
  return lerp(c0, c1, fs);
}

}  // namespace gt::tex

#include "texture/colormap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

namespace gt::tex {
namespace {

// Constants of the table's error bound (docs/COLORMAPS.md, "Accuracy"). A piecewise-linear
// map with constant extension is c0 + sum_i k_i ramp(x - p_i), k_i the slope change at
// stop p_i (the ends included). Its Gaussian average is c0 + sum_i k_i B(t - p_i, s),
// B(x, s) = x Phi(x/s) + s phi(x/s), with |B_tt| <= phi(0)/s and |B_ss| <= max u^2 phi(u) / s.
constexpr double kPhi0 = 0.3989422804;     // phi(0)
constexpr double kMaxU2Phi = 0.2935253263;  // max_u u^2 phi(u), at u = sqrt 2
// For a step of height 1, F(t, s) = Phi((t - p)/s): |F_tt| <= max|u phi(u)| / s^2 and
// |F_ss| <= max|u phi(u) (2 - u^2)| / s^2.
constexpr double kMaxUPhi = 0.2419707245;
constexpr double kMaxStepSS = 0.3312972168;
// Float storage and float arithmetic in the lookup: a few ulps of values <= 1.
constexpr double kFloatSlack = 2e-6;

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double channel(const Rgb& c, int k) { return k == 0 ? c.r : k == 1 ? c.g : c.b; }

// Largest over channels of sum_i |k_i|.
double totalKink(const ColorMap& map) {
  const auto& st = map.stops();
  double worst = 0.0;
  for (int k = 0; k < 3; ++k) {
    double sum = 0.0, prevSlope = 0.0;
    for (std::size_t i = 0; i + 1 < st.size(); ++i) {
      const double slope = (channel(st[i + 1].color, k) - channel(st[i].color, k)) /
                           (double(st[i + 1].position) - st[i].position);
      sum += std::abs(slope - prevSlope);
      prevSlope = slope;
    }
    sum += std::abs(prevSlope);  // back to slope 0 beyond t = 1
    worst = std::max(worst, sum);
  }
  return worst;
}

// Bilinear error bound of the table at (t, s) for a piecewise-linear map with total kink K:
// (h_t^2 max|f_tt| + h_s^2 max|f_ss|) / 8 over the cell, the maxima taken at the cell's
// smallest s. In the first cell [0, minS] (exact map at s = 0): the s-blend of a convex
// B costs at most phi(0) minS per unit kink, and column 1's t interpolation at most
// min(h_t / 4, h_t^2 phi(0) / (8 minS)) (a ramp's corner, or the blurred one).
double tableBound(const PrefilteredColorMap& pf, double K, float s) {
  const auto& o = pf.options();
  const double ht = 1.0 / (o.tResolution - 1);
  if (s <= o.minS) {
    return K * (kPhi0 * o.minS + std::min(ht / 4.0, ht * ht * kPhi0 / (8.0 * o.minS))) + kFloatSlack;
  }
  int j = 1;
  while (j + 1 < o.sResolution - 1 && pf.sNode(j + 1) <= s) ++j;
  const double sLo = pf.sNode(j), hs = double(pf.sNode(j + 1)) - sLo;
  return K * (ht * ht * kPhi0 + hs * hs * kMaxU2Phi) / (8.0 * sLo) + kFloatSlack;
}

// Brute-force E[map(clamp(t + s Z))]: midpoint rule on z in [-10, 10], independent of the
// closed form. The integrand is Lipschitz and piecewise smooth; with dz = 1e-4 the rule's
// error (O(dz^2) per unit of curvature, O(dz^2 |jump in slope|) per kink) is < 1e-7.
Rgb bruteForce(const ColorMap& map, double t, double s) {
  const int n = 200000;
  const double dz = 20.0 / n;
  double acc[3] = {0, 0, 0}, wsum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = -10.0 + (i + 0.5) * dz;
    const double w = std::exp(-0.5 * z * z);
    const Rgb c = map.at(float(std::clamp(t + s * z, 0.0, 1.0)));
    acc[0] += w * c.r;
    acc[1] += w * c.g;
    acc[2] += w * c.b;
    wsum += w;
  }
  return {float(acc[0] / wsum), float(acc[1] / wsum), float(acc[2] / wsum)};
}

double maxDiff(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(double(a.r) - b.r), std::abs(double(a.g) - b.g), std::abs(double(a.b) - b.b)});
}

std::string errorOf(const std::vector<ColorStop>& stops) {
  try {
    ColorMap m(stops);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const Rgb kWhite{1, 1, 1}, kBlack{0, 0, 0}, kRed{1, 0, 0};

TEST(ColorMap, RejectsBadStopsNamingTheStop) {
  EXPECT_NE(errorOf({{0.0f, kWhite}}).find("at least 2 stops"), std::string::npos);
  EXPECT_NE(errorOf({{0.1f, kWhite}, {1.0f, kBlack}}).find("stop 0: first position must be 0"), std::string::npos);
  EXPECT_NE(errorOf({{0.0f, kWhite}, {0.5f, kRed}, {0.9f, kBlack}}).find("stop 2: last position must be 1"),
            std::string::npos);
  const std::string order = errorOf({{0.0f, kWhite}, {0.6f, kRed}, {0.6f, kRed}, {1.0f, kBlack}});
  EXPECT_NE(order.find("stop 2"), std::string::npos) << order;
  EXPECT_NE(order.find("strictly increase"), std::string::npos) << order;
  EXPECT_NE(errorOf({{0.0f, kWhite}, {0.7f, kRed}, {0.4f, kRed}, {1.0f, kBlack}}).find("stop 2"), std::string::npos);
  EXPECT_NE(errorOf({{0.0f, kWhite}, {std::nanf(""), kRed}, {1.0f, kBlack}}).find("stop 1: position is not a finite"),
            std::string::npos);
  EXPECT_NE(errorOf({{0.0f, kWhite}, {1.0f, {0.5f, -0.1f, 0.0f}}}).find("stop 1: colour has a negative"),
            std::string::npos);
  EXPECT_NE(errorOf({{0.0f, {INFINITY, 0, 0}}, {1.0f, kBlack}}).find("stop 0: colour has a non-finite"),
            std::string::npos);
  EXPECT_EQ(errorOf({{0.0f, kWhite}, {1.0f, kBlack}}), "");
}

TEST(ColorMap, InterpolatesBetweenStopsAndClamps) {
  const ColorMap m({{0.0f, {0.0f, 0.2f, 1.0f}}, {0.25f, {1.0f, 0.4f, 0.0f}}, {1.0f, {0.5f, 0.4f, 0.3f}}});
  const auto expectRgb = [](const Rgb& c, float r, float g, float b) {
    EXPECT_NEAR(c.r, r, 1e-6f);
    EXPECT_NEAR(c.g, g, 1e-6f);
    EXPECT_NEAR(c.b, b, 1e-6f);
  };
  expectRgb(m.at(0.0f), 0.0f, 0.2f, 1.0f);
  expectRgb(m.at(0.25f), 1.0f, 0.4f, 0.0f);
  expectRgb(m.at(1.0f), 0.5f, 0.4f, 0.3f);
  expectRgb(m.at(0.125f), 0.5f, 0.3f, 0.5f);     // midpoint of segment 0
  expectRgb(m.at(0.625f), 0.75f, 0.4f, 0.15f);   // midpoint of segment 1
  expectRgb(m.at(0.4375f), 0.875f, 0.4f, 0.075f);  // a quarter into segment 1
  expectRgb(m.at(-3.0f), 0.0f, 0.2f, 1.0f);
  expectRgb(m.at(7.0f), 0.5f, 0.4f, 0.3f);
  expectRgb(m.at(-INFINITY), 0.0f, 0.2f, 1.0f);
  expectRgb(m.at(std::nanf("")), m.at(0.5f).r, m.at(0.5f).g, m.at(0.5f).b);
}

TEST(ColorMap, SrgbToLinearKnownValues) {
  EXPECT_EQ(srgbToLinear(0.0f), 0.0f);
  EXPECT_NEAR(srgbToLinear(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5f);  // ((0.5 + 0.055) / 1.055)^2.4
  EXPECT_NEAR(srgbToLinear(0.04f), 0.04f / 12.92f, 1e-7f);  // linear toe
}

TEST(ColorMap, BuiltinsLoadWithIncreasingStops) {
  const auto names = ColorMap::builtinNames();
  for (const char* required :
       {"gray", "viridis", "inferno", "magma", "marble", "wood", "granite", "straw", "snake", "rust"})
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  for (const std::string& name : names) {
    const ColorMap m = ColorMap::builtin(name);
    const auto& st = m.stops();
    ASSERT_GE(st.size(), 2u) << name;
    EXPECT_EQ(st.front().position, 0.0f) << name;
    EXPECT_EQ(st.back().position, 1.0f) << name;
    for (std::size_t i = 1; i < st.size(); ++i) EXPECT_GT(st[i].position, st[i - 1].position) << name << " " << i;
    for (const auto& s : st) {
      EXPECT_GE(std::min({s.color.r, s.color.g, s.color.b}), 0.0f) << name;
      EXPECT_LE(std::max({s.color.r, s.color.g, s.color.b}), 1.0f) << name;
    }
  }
  // The matplotlib maps have a dozen stops from the 256-entry tables, made linear.
  for (const char* name : {"viridis", "inferno", "magma"}) EXPECT_GE(ColorMap::builtin(name).stops().size(), 12u);
  const ColorMap viridis = ColorMap::builtin("viridis");
  EXPECT_NEAR(viridis.at(0.0f).r, srgbToLinear(0.267004f), 1e-7f);
  EXPECT_NEAR(viridis.at(128.0f / 255.0f).g, srgbToLinear(0.566949f), 1e-6f);  // viridis(0.5)
  EXPECT_NEAR(viridis.at(1.0f).b, srgbToLinear(0.143936f), 1e-7f);
  // gray is the identity ramp in linear RGB.
  const ColorMap gray = ColorMap::builtin("gray");
  EXPECT_NEAR(gray.at(0.3f).g, 0.3f, 1e-6f);
}

TEST(ColorMap, UnknownBuiltinListsValidNames) {
  try {
    ColorMap::builtin("marbel");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("\"marbel\""), std::string::npos) << msg;
    for (const std::string& n : ColorMap::builtinNames()) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

TEST(NoiseToT, MatchesTheNoiseCommandMapping) {
  const NoiseToT m = NoiseToT::fromSigma(2.0);  // range 3: +-6 reaches the ends
  EXPECT_FLOAT_EQ(m.t(0.0f), 0.5f);
  EXPECT_FLOAT_EQ(m.t(6.0f), 1.0f);
  EXPECT_FLOAT_EQ(m.t(-6.0f), 0.0f);
  EXPECT_FLOAT_EQ(m.t(3.0f), 0.75f);
  EXPECT_FLOAT_EQ(m.sigmaToT(2.0f), 1.0f / 6.0f);  // s_t = s / (range sigma) * 0.5
  const NoiseToT wide = NoiseToT::fromSigma(0.5, 2.0);
  EXPECT_FLOAT_EQ(wide.t(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(NoiseToT::fromSigma(0.0).t(123.0f), 0.5f);  // constant noise
  EXPECT_THROW(NoiseToT::fromSigma(-1.0), std::invalid_argument);
  EXPECT_THROW(NoiseToT::fromSigma(std::nan("")), std::invalid_argument);
  EXPECT_THROW(NoiseToT::fromSigma(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(NoiseToT::fromSigma(1.0, INFINITY), std::invalid_argument);
}

TEST(PrefilteredColorMap, RejectsBadOptions) {
  const ColorMap m = ColorMap::builtin("gray");
  const NoiseToT n = NoiseToT::fromSigma(1.0);
  PrefilteredColorMap::Options o;
  o.tResolution = 1;
  EXPECT_THROW(PrefilteredColorMap(m, n, o), std::invalid_argument);
  o = {};
  o.sResolution = 2;
  EXPECT_THROW(PrefilteredColorMap(m, n, o), std::invalid_argument);
  o = {};
  o.minS = 2.0f;  // > maxS
  EXPECT_THROW(PrefilteredColorMap(m, n, o), std::invalid_argument);
  o = {};
  o.maxS = std::nanf("");
  EXPECT_THROW(PrefilteredColorMap(m, n, o), std::invalid_argument);
}

TEST(PrefilteredColorMap, ZeroWidthReproducesTheMap) {
  for (const std::string& name : ColorMap::builtinNames()) {
    const ColorMap m = ColorMap::builtin(name);
    const PrefilteredColorMap pf(m, NoiseToT::fromSigma(1.0));
    for (int i = 0; i <= 1000; ++i) {
      const float t = i / 1000.0f;
      EXPECT_LE(maxDiff(pf.at(t, 0.0f), m.at(t)), 1e-3) << name << " t=" << t;
      // Continuity: a width far below minS stays within the first cell's blend of it.
      EXPECT_LE(maxDiff(pf.at(t, 1e-6f), m.at(t)), 1e-3) << name << " t=" << t;
    }
    // Degenerate inputs fall back to the map rather than producing NaN.
    EXPECT_LE(maxDiff(pf.at(0.3f, std::nanf("")), m.at(0.3f)), 0.0) << name;
    EXPECT_LE(maxDiff(pf.at(0.3f, -1.0f), m.at(0.3f)), 0.0) << name;
    const Rgb huge = pf.at(std::nanf(""), INFINITY);
    EXPECT_TRUE(std::isfinite(huge.r) && std::isfinite(huge.g) && std::isfinite(huge.b)) << name;
  }
}

TEST(PrefilteredColorMap, LinearMapAveragesToItsCentre) {
  // Away from the clamps a linear map's Gaussian average is the map at the centre; the
  // clamp's share at distance d >= 0.3 from the ends with s <= 0.05 is below
  // |B - A| s phi(d / s) < 1e-9. The table is then exactly linear in t and constant in s,
  // so bilinear interpolation leaves only float rounding.
  const ColorMap m({{0.0f, {0.1f, 0.2f, 0.3f}}, {1.0f, {0.9f, 0.5f, 0.3f}}});
  const PrefilteredColorMap pf(m, NoiseToT::fromSigma(1.0));
  for (float t = 0.3f; t <= 0.7f; t += 0.0137f)
    for (float s : {0.0005f, 0.003f, 0.01f, 0.027f, 0.05f}) EXPECT_LE(maxDiff(pf.at(t, s), m.at(t)), 1e-5) << t << " " << s;
}

TEST(PrefilteredColorMap, WideBlursMatchBruteForceAndTendToTheEndsAverage) {
  const ColorMap m({{0.0f, {0.1f, 0.2f, 0.3f}}, {1.0f, {0.9f, 0.5f, 0.3f}}});
  const PrefilteredColorMap pf(m, NoiseToT::fromSigma(1.0));
  const double K = totalKink(m);
  for (float t : {0.05f, 0.2f, 0.5f, 0.77f})
    for (float s : {0.1f, 0.3f, 0.6f, 1.0f}) {
      const Rgb ref = bruteForce(m, t, s);
      EXPECT_LE(maxDiff(pf.at(t, s), ref), tableBound(pf, K, s) + 1e-7) << t << " " << s;
    }
  // Beyond maxS the last column is used.
  EXPECT_LE(maxDiff(pf.at(0.2f, 5.0f), pf.at(0.2f, pf.options().maxS)), 0.0);
  // With the clamp, half the mass ends up on each end as s grows: the limit is
  // (map(0) + map(1)) / 2, approached monotonically from an off-centre t.
  const Rgb ends{0.5f, 0.35f, 0.3f};
  double prev = 1e9;
  for (float s : {0.05f, 0.2f, 0.5f, 1.0f}) {
    const double d = maxDiff(pf.at(0.2f, s), ends);
    EXPECT_LT(d, prev) << s;
    prev = d;
  }
  // The distance itself: the map is A + (B - A) x, so it is max|B - A| |E[clamp(t + sZ)] - 1/2|,
  // with E read off the brute-force red channel (A.r = 0.1, B.r - A.r = 0.8).
  const double meanX = (double(bruteForce(m, 0.2, 1.0).r) - 0.1) / 0.8;
  EXPECT_NEAR(prev, 0.8 * std::abs(meanX - 0.5), tableBound(pf, K, 1.0f) + 1e-6);
}

TEST(PrefilteredColorMap, StepMapIsTheGaussianCdfBlend) {
  // A step from A to B at 0.5, as a ramp of width 2 eps. Against the step's closed form
  // A + (B - A) Phi((t - 0.5) / s) (the clamp changes nothing: the map is constant near
  // both ends), the tolerance is the ramp's difference, at most |B - A| (eps / 2) phi(0) / s,
  // plus the bilinear bound with the step's second derivatives at the cell's lowest s.
  const float eps = 1e-5f;
  const Rgb A{0.8f, 0.7f, 0.1f}, B{0.05f, 0.3f, 0.6f};
  const ColorMap m({{0.0f, A}, {0.5f - eps, A}, {0.5f + eps, B}, {1.0f, B}});
  const PrefilteredColorMap pf(m, NoiseToT::fromSigma(1.0));
  const auto& o = pf.options();
  const double ht = 1.0 / (o.tResolution - 1);
  const double jump = 0.75;  // largest |B - A| over channels
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ut(0.0f, 1.0f), ulogs(std::log(0.02f), 0.0f);
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const float t = k % 2 ? ut(rng) : 0.5f + 0.1f * (ut(rng) - 0.5f);  // half of them near the step
    const float s = std::exp(ulogs(rng));
    int j = 1;
    while (j + 1 < o.sResolution - 1 && pf.sNode(j + 1) <= s) ++j;
    const double sLo = pf.sNode(j), hs = double(pf.sNode(j + 1)) - sLo;
    const double tol = jump * (0.5 * eps * kPhi0 / s + (ht * ht * kMaxUPhi + hs * hs * kMaxStepSS) / (8 * sLo * sLo)) +
                       kFloatSlack;
    const double w = normalCdf((double(t) - 0.5) / s);
    const Rgb expect{float(A.r + (B.r - A.r) * w), float(A.g + (B.g - A.g) * w), float(A.b + (B.b - A.b) * w)};
    const double err = maxDiff(pf.at(t, s), expect);
    ASSERT_LE(err, tol) << "t=" << t << " s=" << s;
    worst = std::max(worst, err / tol);
  }
  // The bound is not vacuous: the worst case uses a sizeable part of it.
  std::printf("  step map: worst error / bound %.2f\n", worst);
  EXPECT_GT(worst, 0.05);
}

TEST(PrefilteredColorMap, BuiltinTablesWithinTheirDerivedBound) {
  // Random (t, s) against the closed form at that exact point (itself checked against
  // brute force above): the table's bilinear error stays under the derived bound.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> ut(0.0f, 1.0f), ulogs(std::log(1e-4f), 0.0f);
  for (const std::string& name : ColorMap::builtinNames()) {
    const ColorMap m = ColorMap::builtin(name);
    const PrefilteredColorMap pf(m, NoiseToT::fromSigma(1.0));
    const double K = totalKink(m);
    double worst = 0.0, worstRatio = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const float t = ut(rng), s = std::exp(ulogs(rng));
      const double err = maxDiff(pf.at(t, s), pf.exact(t, s)), bound = tableBound(pf, K, s);
      ASSERT_LE(err, bound) << name << " t=" << t << " s=" << s;
      worst = std::max(worst, err);
      worstRatio = std::max(worstRatio, err / bound);
    }
    RecordProperty(name + "_max_error", std::to_string(worst));
    std::printf("  %-8s total kink %6.2f, max |table - exact| %.2e (%.2f of the bound)\n", name.c_str(), K, worst,
                worstRatio);
  }
}

TEST(PrefilteredColorMap, ClosedFormMatchesBruteForce) {
  for (const char* name : {"marble", "viridis", "granite"}) {
    const ColorMap m = ColorMap::builtin(name);
    const PrefilteredColorMap pf(m, NoiseToT::fromSigma(1.0), {16, 3, 1e-3f, 1.0f});  // tiny table: only exact()
    for (float t : {0.0f, 0.11f, 0.5f, 0.93f})
      for (float s : {0.004f, 0.05f, 0.3f, 1.5f}) EXPECT_LE(maxDiff(pf.exact(t, s), bruteForce(m, t, s)), 1e-6) << name;
  }
}

// exact() without its tail shortcut: every CDF and density from the library calls. The
// shortcut (no calls past 40 standard deviations) is only a speed-up if no bit changes.
Rgb exactByLibraryCalls(const ColorMap& m, float tf, float sf) {
  const double t = std::clamp(tf, 0.0f, 1.0f), s = sf;
  const auto cdf = [](double x) { return 0.5 * std::erfc(-x * 0.70710678118654752440); };
  const auto pdf = [](double x) { return 0.39894228040143267794 * std::exp(-0.5 * x * x); };
  const auto& st = m.stops();
  double cdfA = cdf(-t / s), pdfA = pdf(-t / s);
  double acc[3];
  for (int k = 0; k < 3; ++k) acc[k] = channel(st.front().color, k) * cdfA;
  for (std::size_t i = 0; i + 1 < st.size(); ++i) {
    const double p = st[i].position, q = st[i + 1].position, beta = (q - t) / s;
    const double cdfB = cdf(beta), pdfB = pdf(beta), dPhi = cdfB - cdfA;
    const double moment = (t - p) * dPhi + s * (pdfA - pdfB), inv = 1.0 / (q - p);
    for (int k = 0; k < 3; ++k) {
      const double a = channel(st[i].color, k), b = channel(st[i + 1].color, k);
      acc[k] += a * dPhi + (b - a) * inv * moment;
    }
    cdfA = cdfB, pdfA = pdfB;
  }
  for (int k = 0; k < 3; ++k) acc[k] += channel(st.back().color, k) * (1.0 - cdfA);
  return {float(acc[0]), float(acc[1]), float(acc[2])};
}

TEST(PrefilteredColorMap, TailShortcutKeepsEveryBitOfTheTable) {
  // Every node of every built-in map's table (512 x 64), where narrow columns put most
  // stops hundreds of widths away, and widths straddling the 40-sigma cut-off.
  for (const std::string& name : ColorMap::builtinNames()) {
    const ColorMap m = ColorMap::builtin(name);
    const PrefilteredColorMap pf(m, NoiseToT::fromSigma(1.0), {16, 3, 1e-3f, 1.0f});  // exact() only
    const PrefilteredColorMap::Options o;
    const PrefilteredColorMap grid(m, NoiseToT::fromSigma(1.0), {2, o.sResolution, o.minS, o.maxS});
    std::vector<float> widths;
    for (int j = 1; j < o.sResolution; ++j) widths.push_back(grid.sNode(j));
    for (float s : {0.0249f, 0.025f, 0.0251f}) widths.push_back(s);  // |t - p| / s near 40
    int compared = 0;
    for (float s : widths)
      for (int i = 0; i < o.tResolution; ++i) {
        const float t = float(i) / float(o.tResolution - 1);
        const Rgb a = pf.exact(t, s), b = exactByLibraryCalls(m, t, s);
        ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b) << name << " t " << t << " s " << s;
        ++compared;
      }
    EXPECT_EQ(compared, (o.sResolution + 2) * o.tResolution);
  }
}

TEST(PrefilteredColorMap, NoiseUnitsGoThroughTheMapping) {
  const ColorMap m = ColorMap::builtin("wood");
  const NoiseToT n = NoiseToT::fromSigma(0.25);
  const PrefilteredColorMap pf(m, n);
  EXPECT_LE(maxDiff(pf.atNoise(0.3f, 0.1f), pf.at(n.t(0.3f), n.sigmaToT(0.1f))), 0.0);
  EXPECT_LE(maxDiff(pf.atNoise(0.3f, 0.0f), m.at(n.t(0.3f))), 0.0);
}

}  // namespace
}  // namespace gt::tex

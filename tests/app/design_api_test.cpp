// The design tool's request handling (src/app/design_api.h), called directly: what a
// valid request returns and how bad ones are refused (400 with a JSON pointer).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "app/design_api.h"
#include "app/noise_image.h"
#include "config/noise_json.h"
#include "noise/gabor_noise2d.h"
#include "test_env.h"

namespace {

using gt::app::design::DesignApi;
using gt::app::design::Reply;
using gt::app::design::WebFiles;
using nlohmann::json;

DesignApi api() { return DesignApi(gt::config::toJson(gabor::NoiseParams{})); }

std::string header(const Reply& r, const std::string& name) {
  for (const auto& [k, v] : r.headers)
    if (k == name) return v;
  return "";
}

json errorOf(const Reply& r) { return json::parse(r.body); }

std::vector<float> floats(const Reply& r) {
  std::vector<float> v(r.body.size() / 4);
  std::memcpy(v.data(), r.body.data(), v.size() * 4);
  return v;
}

TEST(DesignApi, NoiseIsTheNoiseCommandsImage) {
  const json spec = {{"type", "isotropic"}, {"F0", 0.08}, {"a", 0.04}, {"impulses", 30}, {"seed", 3}};
  const Reply r = api().noise(json{{"spec", spec}, {"size", json::array({64, 32})}}.dump());
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.contentType, "application/octet-stream");
  EXPECT_EQ(header(r, "X-Width"), "64");
  EXPECT_EQ(header(r, "X-Height"), "32");
  const std::vector<float> got = floats(r);
  ASSERT_EQ(got.size(), 64u * 32u);
  const gabor::GaborNoise2D noise(gt::config::parseNoiseSpec(spec));
  std::vector<float> want(got.size());
  gt::app::sampleNoiseImage(noise, 64, 32, 1.0, 0.0, 0.0, want.data());
  EXPECT_EQ(std::memcmp(got.data(), want.data(), want.size() * 4), 0);
  EXPECT_NEAR(std::stod(header(r, "X-Variance")), noise.variance(), 1e-6 * noise.variance());
  // The image's own (x, y): pixel (1, 0) is the noise at (1.5, 0.5).
  EXPECT_EQ(got[1], noise.evaluate(1.5f, 0.5f));
}

TEST(DesignApi, VarianceAddsOverLayers) {
  const json one = {{"layers", json::array({{{"type", "anisotropic"}}})}};
  const json two = {{"layers", json::array({{{"type", "anisotropic"}}, {{"type", "isotropic"}, {"weight", 0.5}}})}};
  const Reply a = api().noise(json{{"spec", one}, {"size", 16}}.dump());
  const Reply b = api().noise(json{{"spec", two}, {"size", 16}}.dump());
  ASSERT_EQ(a.status, 200);
  ASSERT_EQ(b.status, 200);
  EXPECT_GT(std::stod(header(b, "X-Variance")), std::stod(header(a, "X-Variance")));
}

TEST(DesignApi, LiveImageOfTinyCellsFinishes) {
  // a = 1e6: cells of 1e-6 units, so splatting would visit ~1e17 cells; it evaluates
  // the pixels instead (and the noise is ~0 at pixel centres anyway).
  const Reply r = api().noise(R"({"spec": {"a": 1000000, "F0": 0}, "size": 64, "exact": false})");
  ASSERT_EQ(r.status, 200) << r.body;
  const Reply e = api().noise(R"({"spec": {"a": 1000000, "F0": 0}, "size": 64, "exact": true})");
  EXPECT_EQ(r.body, e.body);
}

TEST(DesignApi, MalformedJsonIs400WithPosition) {
  const Reply r = api().noise("{\"spec\": {\"a\": 0.05,, }");
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(errorOf(r)["error"].get<std::string>().find("request:1:"), std::string::npos) << r.body;
}

TEST(DesignApi, BadSpecValueIs400WithPointer) {
  const Reply r = api().noise(R"({"spec": {"layers": [{"a": 0.05}, {"a": -2}]}})");
  EXPECT_EQ(r.status, 400);
  const json e = errorOf(r);
  EXPECT_EQ(e["pointer"], "/spec/layers/1/a") << r.body;
  EXPECT_NE(e["error"].get<std::string>().find("/spec/layers/1/a: "), std::string::npos) << r.body;
}

TEST(DesignApi, NanAndHugeNumbersAre400) {
  for (const char* body : {R"({"spec": {"a": NaN}})", R"({"spec": {"a": 1e400}})", R"({"spec": {"F0": 1e300}})",
                           R"({"spec": {}, "scale": -1})", R"({"spec": {}, "origin": [1e30, 0]})"}) {
    const Reply r = api().noise(body);
    EXPECT_EQ(r.status, 400) << body << " -> " << r.body;
    EXPECT_TRUE(errorOf(r).contains("error"));
  }
}

TEST(DesignApi, AbsurdSizesAre400) {
  for (const char* body : {R"({"spec": {}, "size": 100000})", R"({"spec": {}, "size": [512, 0]})",
                           R"({"spec": {}, "size": -5})", R"({"spec": {}, "size": 512.5})",
                           R"({"spec": {}, "size": [1, 2, 3]})"}) {
    const Reply r = api().noise(body);
    EXPECT_EQ(r.status, 400) << body;
    EXPECT_EQ(errorOf(r)["pointer"].get<std::string>().rfind("/size", 0), 0u) << r.body;
  }
  // Within the side limit but too much work: 2048^2 pixels x 64 layers of 2000 impulses.
  json layers = json::array();
  for (int i = 0; i < 64; ++i) layers.push_back({{"impulses", 2000}});
  const Reply r = api().noise(json{{"spec", {{"layers", layers}}}, {"size", 2048}}.dump());
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("more work"), std::string::npos) << r.body;
}

TEST(DesignApi, MissingSpecAndUnknownKeysAre400) {
  EXPECT_EQ(errorOf(api().noise("{}"))["pointer"], "/spec");
  EXPECT_EQ(errorOf(api().noise(R"({"spec": {}, "colour": 1})"))["pointer"], "/colour");
  EXPECT_EQ(api().noise("[1, 2]").status, 400);
  EXPECT_EQ(api().noise("").status, 400);
  EXPECT_EQ(api().noise(std::string("\xff\xfe{", 3)).status, 400);
}

TEST(DesignApi, CanonicalSpecRoundTrips) {
  const Reply r = api().canonical(R"({"type": "sector", "F0": [0.04, 0.09], "omega0": [0, 1.5]})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json c = json::parse(r.body);
  EXPECT_EQ(c["layers"][0]["type"], "sector");
  EXPECT_EQ(gt::config::parseNoiseSpec(c).layers[0].band.F0max, 0.09f);
  const Reply bad = api().canonical(R"({"type": "isotropic", "omega0": 1})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(errorOf(bad)["pointer"], "/omega0");
}

TEST(DesignApi, SpectrumPeaksAtTheLobe) {
  // One anisotropic layer at F0 = 0.125 along +x: the analytic and the measured spectra
  // both peak in the cell of (+-0.125, 0).
  const json spec = {{"type", "anisotropic"}, {"F0", 0.125}, {"omega0", 0}, {"a", 0.03}, {"impulses", 30}};
  const Reply r = api().spectrum(json{{"spec", spec}, {"grid", 64}, {"fmax", 0.25}, {"size", 256}}.dump());
  ASSERT_EQ(r.status, 200) << r.body;
  const std::vector<float> v = floats(r);
  ASSERT_EQ(v.size(), 2u * 64 * 64);
  for (int part = 0; part < 2; ++part) {
    int best = 0;
    for (int i = 1; i < 64 * 64; ++i)
      if (v[part * 64 * 64 + i] > v[part * 64 * 64 + best]) best = i;
    const double df = 0.5 / 64, fx = -0.25 + (best % 64 + 0.5) * df, fy = -0.25 + (best / 64 + 0.5) * df;
    EXPECT_NEAR(std::fabs(fx), 0.125, 1.5 * df) << "part " << part;
    EXPECT_NEAR(fy, 0.0, 1.5 * df) << "part " << part;
  }
  EXPECT_EQ(api().spectrum(R"({"spec": {}, "fmax": 2})").status, 400);  // beyond Nyquist
  EXPECT_EQ(api().spectrum(R"({"spec": {}, "grid": 100000})").status, 400);
}

TEST(DesignApi, PreviewRendersAndRefusesBadRequests) {
  const json spec = {{"type", "isotropic"}, {"F0", 0.5}, {"a", 0.3}, {"impulses", 16}};
  const Reply r = api().preview(json{{"spec", spec}, {"width", 24}, {"height", 16}, {"spp", 1}, {"colormap", "marble"}}.dump());
  ASSERT_EQ(r.status, 200) << r.body;
  const std::vector<float> rgb = floats(r);
  ASSERT_EQ(rgb.size(), 24u * 16 * 3);
  double sum = 0.0;
  for (float x : rgb) {
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
  }
  EXPECT_GT(sum, 0.0);
  EXPECT_EQ(api().preview(json{{"spec", spec}, {"width", 4000}, {"height", 4000}}.dump()).status, 400);
  EXPECT_EQ(errorOf(api().preview(json{{"spec", spec}, {"scene", "teapot"}}.dump()))["pointer"], "/scene");
  EXPECT_EQ(errorOf(api().preview(json{{"spec", spec}, {"spp", 100000}}.dump()))["pointer"], "/spp");
  json heavy = json::array();
  for (int i = 0; i < 64; ++i) heavy.push_back({{"impulses", 2000}});
  const Reply tooMuch =
      api().preview(json{{"spec", {{"layers", heavy}}}, {"width", 480}, {"height", 360}, {"spp", 64}}.dump());
  EXPECT_EQ(tooMuch.status, 400);
  EXPECT_NE(tooMuch.body.find("more work"), std::string::npos) << tooMuch.body;
  const Reply badStops = api().preview(
      json{{"spec", spec}, {"colormap", {{"stops", json::array({json::array({0, {1, 1, 1}})})}}}}.dump());
  EXPECT_EQ(badStops.status, 400) << badStops.body;
  EXPECT_NE(errorOf(badStops)["error"].get<std::string>().find("colormap"), std::string::npos) << badStops.body;
}

TEST(DesignApi, PreviewPutsTheNoiseIntoTheScenesSlot) {
  const std::string path = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/granite.json";
  const DesignApi withScene(gt::config::toJson(gabor::NoiseParams{}), gt::config::readJsonFile(path), path);
  const json st = json::parse(withScene.state().body);
  ASSERT_EQ(st["scenes"].size(), 3u);
  EXPECT_EQ(st["scenes"][2]["slots"], json::array({"granite", "polish"}));
  const json spec = {{"type", "isotropic"}, {"F0", 0.8}, {"a", 0.9}, {"impulses", 8}};
  const Reply r = withScene.preview(
      json{{"spec", spec}, {"scene", "scene"}, {"slot", "granite"}, {"width", 16}, {"height", 12}, {"spp", 1}}.dump());
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.body.size(), 16u * 12 * 3 * 4);
  EXPECT_EQ(errorOf(withScene.preview(json{{"spec", spec}, {"scene", "scene"}, {"slot", "nope"}}.dump()))["pointer"],
            "/slot");
  // Without a scene on the command line there is no "scene" to preview.
  EXPECT_EQ(errorOf(api().preview(json{{"spec", spec}, {"scene", "scene"}}.dump()))["pointer"], "/scene");
}

TEST(DesignApi, StateListsColormapsAndScenes) {
  const Reply r = api().state();
  ASSERT_EQ(r.status, 200);
  const json s = json::parse(r.body);
  EXPECT_TRUE(s["colormaps"].contains("marble"));
  EXPECT_EQ(s["scenes"].size(), 2u);
  EXPECT_EQ(s["spec"], gt::config::toJson(gabor::NoiseParams{}));
}

TEST(WebFiles, ServesOnlyItsOwnFilesByName) {
  const WebFiles files = WebFiles::load(std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/src/app/design_web");
  EXPECT_EQ(files.serve("/").status, 200);
  EXPECT_NE(files.serve("/").body.find("<canvas id=\"spectrum\""), std::string::npos);
  EXPECT_EQ(files.serve("/design.js").contentType, "text/javascript; charset=utf-8");
  for (const std::string& p : {std::string("/../CMakeLists.txt"), std::string("/design_web/../design.js"),
                               std::string("/%2e%2e/CMakeLists.txt"), std::string("/etc/passwd"),
                               std::string("//etc/passwd"), std::string("/index.html/"), std::string("/./index.html"),
                               std::string(""), std::string("index.html"), std::string("/design.js\0x", 12)})
    EXPECT_EQ(files.serve(p).status, 404) << p;
}

}  // namespace

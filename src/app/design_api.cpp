#include "app/design_api.h"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "app/noise_image.h"
#include "config/noise_json.h"
#include "imageio/image.h"
#include "imageio/periodogram.h"
#include "noise/gabor_noise2d.h"
#include "noise/spectrum.h"
#include "render/render_error.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"
#include "texture/colormap.h"

namespace gt::app::design {
namespace {

using nlohmann::json;

// A request the client got wrong; becomes a 400 with the JSON pointer of the bad value.
struct RequestError {
  std::string pointer, message;
};
[[noreturn]] void reject(const std::string& pointer, const std::string& message) {
  throw RequestError{pointer, message};
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

json parseBody(const std::string& body) {
  json j = config::parseJsonText(body, "request");  // ConfigError "request:l:c: syntax error..."
  if (!j.is_object()) reject("", "the request must be a JSON object");
  return j;
}

double number(const json& j, const char* key, double fallback, double lo, double hi) {
  if (!j.contains(key)) return fallback;
  const json& v = j[key];
  const std::string at = std::string("/") + key;
  if (!v.is_number()) reject(at, "must be a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi)
    reject(at, "must lie in [" + fmt(lo) + ", " + fmt(hi) + "], got " + v.dump());
  return d;
}

int integerAt(const std::string& at, const json& v, int lo, int hi) {
  if (!v.is_number_integer()) reject(at, "must be an integer, got " + v.dump());
  const long long d = v.get<long long>();
  if (d < lo || d > hi)
    reject(at, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
  return int(d);
}
int integer(const json& j, const char* key, int fallback, int lo, int hi) {
  if (!j.contains(key)) return fallback;
  return integerAt(std::string("/") + key, j[key], lo, hi);
}

bool boolean(const json& j, const char* key, bool fallback) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_boolean()) reject(std::string("/") + key, "must be true or false, got " + j[key].dump());
  return j[key].get<bool>();
}

const json& specOf(const json& j) {
  if (!j.contains("spec")) reject("/spec", "required (the noise spec, docs/NOISE_FORMAT.md)");
  return j["spec"];
}

gabor::NoiseParams parseSpec(const json& j) { return config::parseNoiseSpec(specOf(j), "/spec"); }

// Kernel evaluations are about 9/pi x impulses per pixel per layer (Sec. 4: a point sees
// the 3 x 3 cells of size r around it, N / pi impulses per cell).
void checkWork(const gabor::NoiseParams& p, double pixels, const Limits& limits, const char* what) {
  double impulses = 0.0;
  for (const gabor::LayerParams& L : p.layers) impulses += L.impulses;
  const double work = pixels * impulses;
  if (work > limits.maxNoiseWork)
    reject("/spec", std::string(what) + ": " + fmt(pixels) + " pixels x " + fmt(impulses) +
                        " impulses (summed over layers) is more work than one request may ask for (" +
                        fmt(limits.maxNoiseWork) + ")");
}

void sizeOf(const json& j, int maxSide, int& W, int& H) {
  W = H = 512;
  if (!j.contains("size")) return;
  const json& v = j["size"];
  if (v.is_array()) {
    if (v.size() != 2) reject("/size", "must be N or [W, H]");
    W = integerAt("/size/0", v[0], 16, maxSide);
    H = integerAt("/size/1", v[1], 16, maxSide);
  } else {
    W = H = integerAt("/size", v, 16, maxSide);
  }
}

std::string floatBytes(const float* data, std::size_t n) {
  static_assert(sizeof(float) == 4, "float32");
  std::string out(n * sizeof(float), '\0');
  std::memcpy(out.data(), data, out.size());  // x86-64: little-endian already
  return out;
}

Reply binary(std::string body) {
  Reply r;
  r.contentType = "application/octet-stream";
  r.body = std::move(body);
  return r;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json stopsJson(const std::vector<tex::ColorStop>& stops) {
  json a = json::array();
  for (const tex::ColorStop& s : stops) a.push_back({s.position, {s.color.r, s.color.g, s.color.b}});
  return a;
}

// The slots of a scene document: names in "textures" and "noises" that hold a "noise".
std::vector<std::string> sceneSlots(const json& scene) {
  std::vector<std::string> names;
  if (!scene.is_object()) return names;
  for (const char* section : {"textures", "noises"}) {
    if (!scene.contains(section) || !scene[section].is_object()) continue;
    for (auto it = scene[section].begin(); it != scene[section].end(); ++it)
      if (it.value().is_object() && it.value().contains("noise")) names.push_back(it.key());
  }
  return names;
}

// The built-in preview scenes: a sphere on a floor, or a plane seen at a grazing angle
// (where filtering matters most). The slot under design is "design".
json builtinPreviewScene(const std::string& which, const std::string& slot, const json& texture) {
  json materials = {{"floor", {{"type", "diffuse"}, {"color", {0.3, 0.3, 0.3}}}}};
  if (slot == "color")
    materials["design"] = {{"type", "plastic"}, {"roughness", 0.3}, {"slots", {{"color", "design"}}}};
  else if (slot == "roughness")
    materials["design"] = {{"type", "conductor"}, {"color", {0.9, 0.9, 0.92}}, {"slots", {{"roughness", "design"}}}};
  else
    materials["design"] = {{"type", "plastic"}, {"color", {0.7, 0.7, 0.7}}, {"roughness", 0.4},
                           {"slots", {{"bump", "design"}}}};
  json s = {{"render", {{"resolution", {192, 144}}, {"spp", 1}, {"max_depth", 4}}},
            {"environment", {{"color", {0.45, 0.48, 0.55}}}},
            {"textures", {{"design", texture}}},
            {"materials", materials},
            {"lights", json::array({{{"type", "directional"},
                                     {"direction", {-0.45, -1.0, -0.55}},
                                     {"irradiance", {2.6, 2.5, 2.35}}}})}};
  if (which == "sphere") {
    s["camera"] = {{"look_at", {{"from", {0, 1.3, 3.6}}, {"to", {0, 0.55, 0}}}}, {"fov", 36}};
    s["shapes"] = json::array(
        {{{"type", "quad"}, {"size", {20, 20}}, {"material", "floor"},
          {"transform", json::array({{{"rotate", {{"angle", -90}, {"axis", {1, 0, 0}}}}}})}},
         {{"type", "sphere"}, {"radius", 0.7}, {"segments", 96}, {"material", "design"},
          {"transform", json::array({{{"translate", {0, 0.7, 0}}}})}}});
  } else {
    s["camera"] = {{"look_at", {{"from", {0, 0.9, 3.2}}, {"to", {0, 0, -2}}}}, {"fov", 45}};
    s["shapes"] = json::array(
        {{{"type", "quad"}, {"size", {12, 12}}, {"material", "design"},
          {"transform", json::array({{{"rotate", {{"angle", -90}, {"axis", {1, 0, 0}}}}}})}}});
  }
  return s;
}

template <class F>
Reply guarded(F&& f) {
  try {
    return f();
  } catch (const RequestError& e) {
    return badRequest(e.pointer.empty() ? e.message : e.pointer + ": " + e.message, e.pointer);
  } catch (const config::ConfigError& e) {
    return badRequest(e.what(), e.pointer());
  } catch (const gabor::ParamError& e) {
    return badRequest(std::string("/spec") + e.what(), "/spec" + e.field());
  } catch (const scene::SceneError& e) {
    return badRequest(e.what());
  } catch (const render::RenderError& e) {
    return badRequest(e.what());
  } catch (const std::bad_alloc&) {
    return Reply{503, "application/json", json{{"error", "not enough memory for this request"}}.dump(), {}};
  } catch (const std::length_error&) {
    return Reply{500, "application/json", json{{"error", "internal error while handling the request"}}.dump(), {}};
  } catch (const std::out_of_range&) {
    return Reply{500, "application/json", json{{"error", "internal error while handling the request"}}.dump(), {}};
  } catch (const json::exception&) {
    return badRequest("malformed request");
  } catch (const std::invalid_argument& e) {  // our own validation messages (colour maps, ...)
    return badRequest(e.what());
  } catch (const std::runtime_error& e) {
    return badRequest(e.what());
  } catch (...) {
    return Reply{500, "application/json", json{{"error", "internal error while handling the request"}}.dump(), {}};
  }
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("design: cannot read the web page file '" + p.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

Reply badRequest(const std::string& message, const std::string& pointer) {
  Reply r;
  r.status = 400;
  // Messages may quote the request's bytes; invalid UTF-8 in them becomes U+FFFD.
  r.body = json{{"error", message}, {"pointer", pointer}}.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

WebFiles WebFiles::load(const std::string& dir) {
  WebFiles w;
  const std::filesystem::path d(dir);
  w.add("index.html", "text/html; charset=utf-8", readFile(d / "index.html"));
  w.add("design.js", "text/javascript; charset=utf-8", readFile(d / "design.js"));
  w.add("design.css", "text/css; charset=utf-8", readFile(d / "design.css"));
  return w;
}

void WebFiles::add(const std::string& name, std::string contentType, std::string body) {
  files_[name] = {std::move(contentType), std::move(body)};
}

Reply WebFiles::serve(const std::string& path) const {
  const std::string name = path == "/" ? "index.html" : (path.size() > 1 && path[0] == '/' ? path.substr(1) : "");
  const auto it = files_.find(name);
  if (it == files_.end()) return Reply{404, "text/plain; charset=utf-8", "not found\n", {}};
  return Reply{200, it->second.first, it->second.second, {{"Cache-Control", "no-store"}}};
}

DesignApi::DesignApi(json startSpec, json sceneJson, std::string scenePath, Limits limits)
    : startSpec_(std::move(startSpec)), sceneJson_(std::move(sceneJson)), scenePath_(std::move(scenePath)),
      limits_(limits) {}

Reply DesignApi::state() const {
  return guarded([&] {
    json maps = json::object();
    for (const std::string& name : tex::ColorMap::builtinNames()) maps[name] = stopsJson(tex::ColorMap::builtin(name).stops());
    json scenes = json::array({{{"id", "sphere"}, {"name", "sphere on a floor"}, {"slots", {"color", "roughness", "bump"}}},
                               {{"id", "plane"}, {"name", "grazing plane"}, {"slots", {"color", "roughness", "bump"}}}});
    if (!scenePath_.empty())
      scenes.push_back({{"id", "scene"}, {"name", scenePath_}, {"slots", sceneSlots(sceneJson_)}});
    json limits = {{"maxNoiseSide", limits_.maxNoiseSide}, {"maxPreviewPixels", limits_.maxPreviewPixels},
                   {"maxPreviewSpp", limits_.maxPreviewSpp}};
    Reply r;
    r.body = json{{"spec", startSpec_}, {"colormaps", maps}, {"scenes", scenes}, {"limits", limits}}.dump(
        -1, ' ', false, json::error_handler_t::replace);
    return r;
  });
}

Reply DesignApi::canonical(const std::string& body) const {
  return guarded([&] {
    const json spec = config::parseJsonText(body, "spec");
    Reply r;
    r.body = config::toJson(config::parseNoiseSpec(spec)).dump(-1, ' ', false, json::error_handler_t::replace);
    return r;
  });
}

Reply DesignApi::noise(const std::string& body) const {
  return guarded([&] {
    const auto t0 = std::chrono::steady_clock::now();
    const json j = parseBody(body);
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "spec" && it.key() != "size" && it.key() != "scale" && it.key() != "origin" &&
          it.key() != "exact")
        reject("/" + config::pointerToken(it.key()),
               "unknown key (a noise request has: spec, size, scale, origin, exact)");
    const bool exact = boolean(j, "exact", true);
    const gabor::NoiseParams params = parseSpec(j);
    int W = 0, H = 0;
    sizeOf(j, limits_.maxNoiseSide, W, H);
    const double scale = number(j, "scale", 1.0, 1e-6, 1e4);
    double ox = 0.0, oy = 0.0;
    if (j.contains("origin")) {
      const json& o = j["origin"];
      if (!o.is_array() || o.size() != 2 || !o[0].is_number() || !o[1].is_number()) reject("/origin", "must be [x, y]");
      ox = o[0].get<double>(), oy = o[1].get<double>();
    }
    const double extent = std::max(std::fabs(ox), std::fabs(oy)) + double(std::max(W, H)) * scale;
    if (!(extent <= 1e7)) reject("/origin", "sample positions reach " + fmt(extent) + " units; keep them within +-1e7");
    checkWork(params, double(W) * H, limits_, "/size");
    const gabor::GaborNoise2D noise(params);
    std::vector<float> image(std::size_t(W) * H);
    if (exact)
      sampleNoiseImage(noise, W, H, scale, ox, oy, image.data());
    else
      rasterizeNoiseImage(noise, W, H, scale, ox, oy, image.data());
    const SampleMoments m = sampleMoments(image.data(), image.size());
    Reply r = binary(floatBytes(image.data(), image.size()));
    r.headers = {{"X-Width", std::to_string(W)},          {"X-Height", std::to_string(H)},
                 {"X-Variance", fmt(noise.variance())},   {"X-Sample-Mean", fmt(m.mean)},
                 {"X-Sample-Variance", fmt(m.variance)}, {"X-Seconds", fmt(secondsSince(t0))},
                 {"X-Exact", exact ? "1" : "0"}};
    return r;
  });
}

Reply DesignApi::spectrum(const std::string& body) const {
  return guarded([&] {
    const auto t0 = std::chrono::steady_clock::now();
    const json j = parseBody(body);
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "spec" && it.key() != "grid" && it.key() != "fmax" && it.key() != "size" && it.key() != "scale" &&
          it.key() != "exact")
        reject("/" + config::pointerToken(it.key()),
               "unknown key (a spectrum request has: spec, grid, fmax, size, scale, exact)");
    const bool exact = boolean(j, "exact", true);
    const gabor::NoiseParams params = parseSpec(j);
    const int N = integer(j, "grid", 128, 16, limits_.maxSpectrumGrid);
    const int S = integer(j, "size", 512, 64, 1024);
    const double scale = number(j, "scale", 1.0, 1e-6, 1e4);
    const double nyquist = 0.5 / scale;
    const double fmax = number(j, "fmax", std::min(0.25, nyquist), 1e-9, nyquist);
    checkWork(params, double(S) * S, limits_, "/size");

    // Analytic S(f): Eq. 10 (anisotropic), Eq. 13 (isotropic), the sector average of
    // Sec. 3.2; layers add with weight^2 (independent realisations). Gaussian closed form
    // of the kernel spectrum (Eq. 7), as the paper draws Fig. 3c/4c.
    const gabor::AnalyticSpectrum analytic(params, /*exact=*/false);
    std::vector<float> out(std::size_t(2) * N * N, 0.0f);
    const double df = 2.0 * fmax / N;
    analytic.grid(-fmax, df, N, out.data());

    // Measured: the periodogram of a S x S image of the noise, each cell the mean of the
    // periodogram samples whose frequency falls in it.
    const gabor::GaborNoise2D noise(params);
    io::Image image(S, S, {"Y"});
    if (exact)
      sampleNoiseImage(noise, S, S, scale, 0.0, 0.0, image.pixels.data());
    else
      rasterizeNoiseImage(noise, S, S, scale, 0.0, 0.0, image.pixels.data());
    const io::Image psd = io::periodogram(image, scale);
    std::vector<double> sum(std::size_t(N) * N, 0.0);
    std::vector<int> count(std::size_t(N) * N, 0);
    for (int py = 0; py < psd.height; ++py) {
      const double fy = (py - psd.height / 2) / (psd.height * scale);
      const int cy = int(std::floor((fy + fmax) / df));
      if (cy < 0 || cy >= N) continue;
      for (int px = 0; px < psd.width; ++px) {
        const double fx = (px - psd.width / 2) / (psd.width * scale);
        const int cx = int(std::floor((fx + fmax) / df));
        if (cx < 0 || cx >= N) continue;
        sum[std::size_t(cy) * N + cx] += psd.at(px, py, 0);
        ++count[std::size_t(cy) * N + cx];
      }
    }
    // Cells finer than the periodogram's frequency step get their nearest sample.
    for (int cy = 0; cy < N; ++cy)
      for (int cx = 0; cx < N; ++cx) {
        const std::size_t c = std::size_t(cy) * N + cx;
        float v = 0.0f;
        if (count[c] > 0) {
          v = float(sum[c] / count[c]);
        } else {
          const double fx = -fmax + (cx + 0.5) * df, fy = -fmax + (cy + 0.5) * df;
          const int px = std::clamp(int(std::lround(fx * psd.width * scale)) + psd.width / 2, 0, psd.width - 1);
          const int py = std::clamp(int(std::lround(fy * psd.height * scale)) + psd.height / 2, 0, psd.height - 1);
          v = psd.at(px, py, 0);
        }
        out[std::size_t(N) * N + c] = v;
      }
    Reply r = binary(floatBytes(out.data(), out.size()));
    r.headers = {{"X-Grid", std::to_string(N)},
                 {"X-Fmax", fmt(fmax)},
                 {"X-Variance", fmt(noise.variance())},
                 {"X-Seconds", fmt(secondsSince(t0))}};
    return r;
  });
}

Reply DesignApi::preview(const std::string& body) const {
  return guarded([&] {
    const auto t0 = std::chrono::steady_clock::now();
    const json j = parseBody(body);
    static const char* const kKeys[] = {"spec",  "scene",  "slot",  "colormap", "prefilter", "filter",
                                        "scale", "width",  "height", "spp",     "seed"};
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return it.key() == k; }) ==
          std::end(kKeys))
        reject("/" + config::pointerToken(it.key()),
               "unknown key (a preview request has: spec, scene, slot, colormap, prefilter, filter, scale, width, "
               "height, spp, seed)");
    const json spec = config::toJson(parseSpec(j));  // validated, with /spec pointers
    const std::string which = j.value("scene", std::string("sphere"));
    if (which != "sphere" && which != "plane" && !(which == "scene" && !scenePath_.empty()))
      reject("/scene", std::string("must be \"sphere\" or \"plane\"") +
                           (scenePath_.empty() ? "" : " or \"scene\"") + ", got " + j["scene"].dump());
    const int W = integer(j, "width", 192, 8, 640), H = integer(j, "height", 144, 8, 480);
    if (W * H > limits_.maxPreviewPixels)
      reject("/width", std::to_string(W) + "x" + std::to_string(H) + " is more than the preview's " +
                           std::to_string(limits_.maxPreviewPixels) + " pixels");
    const int spp = integer(j, "spp", 4, 1, limits_.maxPreviewSpp);
    const int seed = integer(j, "seed", 0, 0, 1 << 30);
    checkWork(parseSpec(j), double(W) * H * spp, limits_, "/spp");
    const bool prefilter = boolean(j, "prefilter", true), filter = boolean(j, "filter", true);
    const double scale = number(j, "scale", 100.0, 1e-4, 1e5);
    if (j.contains("colormap") && !j["colormap"].is_string() && !j["colormap"].is_object())
      reject("/colormap", "must be a built-in name or {\"stops\": [...]}");

    json sceneDoc;
    std::string source = "design preview", baseDir = ".";
    if (which == "scene") {
      const std::vector<std::string> slots = sceneSlots(sceneJson_);
      if (slots.empty()) reject("/slot", "the scene '" + scenePath_ + "' has no noise slots");
      const std::string slot = j.contains("slot") && j["slot"].is_string() ? j["slot"].get<std::string>() : slots[0];
      if (std::find(slots.begin(), slots.end(), slot) == slots.end())
        reject("/slot", "the scene has no noise slot named " + json(slot).dump());
      sceneDoc = sceneJson_;
      json& tex = sceneDoc.contains("textures") && sceneDoc["textures"].contains(slot) ? sceneDoc["textures"][slot]
                                                                                      : sceneDoc["noises"][slot];
      tex["noise"] = spec;
      if (j.contains("colormap") && !tex.contains("values")) tex["colormap"] = j["colormap"];
      tex["prefilter"] = prefilter;
      tex["filter"] = filter;
      source = scenePath_;
      baseDir = std::filesystem::path(scenePath_).parent_path().string();
      if (baseDir.empty()) baseDir = ".";
    } else {
      const std::string slot = j.value("slot", std::string("color"));
      if (slot != "color" && slot != "roughness" && slot != "bump")
        reject("/slot", "must be \"color\", \"roughness\" or \"bump\", got " + j["slot"].dump());
      json tex = {{"noise", spec}, {"scale", scale}, {"filter", filter}, {"prefilter", prefilter}};
      if (slot == "color") tex["colormap"] = j.contains("colormap") ? j["colormap"] : json("marble");
      if (slot == "roughness") tex["values"] = {0.08, 0.6};
      if (slot == "bump") tex["bump"] = 0.004;  // world units per noise sigma
      sceneDoc = builtinPreviewScene(which, slot, tex);
    }
    sceneDoc["render"]["resolution"] = {W, H};
    sceneDoc["render"]["spp"] = spp;
    const scene::Scene scene = scene::parseJsonScene(sceneDoc.dump(), source, baseDir);
    render::RenderOptions options = render::optionsFromScene(scene);
    options.width = W, options.height = H, options.spp = spp, options.seed = uint32_t(seed);
    options.maxDepth = std::min(options.maxDepth, 5);
    options.progress = false;
    options.crop = {};
    const render::RenderResult result = render::render(scene, options);
    std::vector<float> rgb(std::size_t(W) * H * 3);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < 3; ++c) rgb[(std::size_t(y) * W + x) * 3 + c] = result.image.at(x, y, c);
    Reply r = binary(floatBytes(rgb.data(), rgb.size()));
    r.headers = {{"X-Width", std::to_string(W)}, {"X-Height", std::to_string(H)}, {"X-Spp", std::to_string(spp)},
                 {"X-Seconds", fmt(secondsSince(t0))}};
    return r;
  });
}

}  // namespace gt::app::design

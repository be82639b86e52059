// The request handling of `gabortrace design` (docs/DESIGN_TOOL.md), apart from any
// socket: each endpoint is a function from a request body to a Reply, so tests call it
// directly and the server (design_server.h) only routes. Bad requests give status 400
// and {"error": "<json pointer>: <what>", "pointer": "..."}; nothing throws out of here.
#pragma once
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gt::app::design {

struct Reply {
  int status = 200;
  std::string contentType = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

// Limits on what one request may ask for. Work is bounded so that no request ties the
// server up for more than a few seconds on two cores.
struct Limits {
  int maxNoiseSide = 2048;        // /api/noise: each side in [16, maxNoiseSide]
  int maxSpectrumGrid = 512;      // /api/spectrum: grid N in [16, maxSpectrumGrid]
  int maxPreviewPixels = 480 * 360;  // /api/preview: width x height
  int maxPreviewSpp = 64;
  // Sum over layers of impulses-per-kernel-area times pixels: the kernel evaluations of a
  // 2D image are about 9/pi of this (the 3 x 3 cells around a point, Sec. 4).
  double maxNoiseWork = 512.0 * 512.0 * 4096.0;
};

// The web page's files, read once at start-up: request paths are looked up by name in
// this table, never joined to a directory, so nothing else can be served.
class WebFiles {
 public:
  // Reads index.html, design.js and design.css from `dir`; throws std::runtime_error
  // naming the missing file.
  static WebFiles load(const std::string& dir);
  // "/" and "/index.html" -> index.html; "/design.js", "/design.css"; anything else 404.
  Reply serve(const std::string& path) const;
  void add(const std::string& name, std::string contentType, std::string body);

 private:
  std::map<std::string, std::pair<std::string, std::string>> files_;  // name -> (type, body)
};

class DesignApi {
 public:
  // `startSpec`: the noise the page starts with (canonical JSON). `sceneJson`/`scenePath`:
  // the scene given on the command line (empty: none), whose texture slots the preview
  // can put the current noise into.
  DesignApi(nlohmann::json startSpec, nlohmann::json sceneJson = nullptr, std::string scenePath = "",
            Limits limits = {});

  // GET /api/state: the start spec, the built-in colour maps (name -> stops), the preview
  // scenes and their slots.
  Reply state() const;
  // POST /api/spec: body = spec JSON text; 200 with its canonical form (config::toJson).
  Reply canonical(const std::string& body) const;
  // POST /api/noise: {"spec", "size": N | [W, H] (512), "scale" (1), "origin" ([0, 0]),
  // "exact" (true: the image `gabortrace noise` writes, bit for bit; false: the same noise
  // splatted by GaborNoise2D::rasterize, equal up to rounding and several times faster,
  // for live updates while dragging)}.
  // 200: W x H little-endian float32, row 0 at the top; headers X-Width, X-Height,
  // X-Variance (analytic, Eq. 9 summed over layers), X-Sample-Mean, X-Sample-Variance,
  // X-Seconds.
  Reply noise(const std::string& body) const;
  // POST /api/spectrum: {"spec", "grid": N (128), "fmax" (0.25, cycles per unit), "size"
  // (512: the noise image the periodogram is measured on), "scale" (1), "exact" (true; as
  // for /api/noise)}. 200: two N x N
  // float32 arrays, the analytic power spectrum (Eq. 10/12 per layer, weight^2 summed)
  // then the measured periodogram averaged into the same cells; cell (i, j) is centred on
  // f = (-fmax + (i + 0.5) 2 fmax / N, -fmax + (j + 0.5) 2 fmax / N), y as in the image.
  Reply spectrum(const std::string& body) const;
  // POST /api/preview: {"spec", "scene": "sphere" | "plane" | "scene", "slot" ("color",
  // "roughness" or "bump" for the built-in scenes; a slot name of the scene),
  // "colormap" (name or {"stops"}), "prefilter" (true), "filter" (true), "scale" (noise
  // units per world unit, 100: the sphere spans about a quarter of the 512-unit 2D
  // view), "width", "height" (192 x 144), "spp" (4), "seed" (0)}.
  // 200: width x height x 3 float32 linear RGB (the beauty), row 0 at the top.
  Reply preview(const std::string& body) const;

  const Limits& limits() const { return limits_; }

 private:
  nlohmann::json startSpec_;
  nlohmann::json sceneJson_;
  std::string scenePath_;
  Limits limits_;
};

// A 400 reply: {"error": message, "pointer": pointer}.
Reply badRequest(const std::string& message, const std::string& pointer = "");

}  // namespace gt::app::design

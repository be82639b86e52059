#include "render/part_metadata.h"

#include <algorithm>
#include <cstdio>

#include "render/film.h"

#ifndef GABORTRACE_VERSION
#error "GABORTRACE_VERSION is set by src/render/CMakeLists.txt"
#endif

namespace gt::render {
namespace {

// Text that reads back as the same float (%.9g round-trips any float).
std::string exact(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", double(v));
  return buf;
}

}  // namespace

const std::vector<std::string>& identityAttributeNames() {
  static const std::vector<std::string> names = {
      "gabortrace:version", "gabortrace:scene_hash", "gabortrace:spp",     "gabortrace:seed",
      "gabortrace:frame",   "gabortrace:options",    "gabortrace:exposure"};
  return names;
}

Attributes renderAttributes(const RenderOptions& o, const RenderIdentity& id) {
  const std::string options = "res=" + std::to_string(o.width) + "x" + std::to_string(o.height) +
                              " spp=" + std::to_string(o.spp) + " max_depth=" + std::to_string(o.maxDepth) +
                              " seed=" + std::to_string(o.seed) + " pixel_sigma=" + exact(o.pixelFilterSigma) +
                              " jitter=" + (o.jitter ? "1" : "0");
  return {{"gabortrace:version", GABORTRACE_VERSION},
          {"gabortrace:scene_hash", id.sceneHash},
          {"gabortrace:options", options},
          {"gabortrace:spp", std::to_string(o.spp)},
          {"gabortrace:seed", std::to_string(o.seed)},
          {"gabortrace:frame", std::to_string(id.frame)},
          {"gabortrace:exposure", exact(id.exposure)},
          {"gabortrace:scene", id.sceneName}};
}

std::string identityMismatch(const io::Image& image, const Attributes& expected) {
  if (image.attribute("gabortrace:version").empty()) return "it is not a gabortrace render (no gabortrace attributes)";
  for (const std::string& name : identityAttributeNames()) {
    std::string want;
    for (const auto& a : expected)
      if (a.first == name) want = a.second;
    const std::string have = image.attribute(name);
    if (have != want) {
      const std::string key = name.substr(name.find(':') + 1);
      return key + " is '" + have + "', expected '" + want + "'";
    }
  }
  return {};
}

std::string outputMismatch(const io::Image& existing, const Attributes& expected, const PixelWindow& window,
                           int width, int height) {
  if (std::string why = identityMismatch(existing, expected); !why.empty()) return why;
  std::vector<std::string> have = existing.channelNames, want = filmChannelNames();
  std::sort(have.begin(), have.end());
  std::sort(want.begin(), want.end());
  if (have != want) return "its channels are not a render's";
  const PixelWindow w = window.empty() ? PixelWindow{0, width, 0, height} : window;
  const bool whole = w.x0 == 0 && w.y0 == 0 && w.x1 == width && w.y1 == height;
  const int fullW = existing.isPart() ? existing.fullWidth : existing.width;
  const int fullH = existing.isPart() ? existing.fullHeight : existing.height;
  if (fullW != width || fullH != height || existing.originX != w.x0 || existing.originY != w.y0 ||
      existing.width != w.x1 - w.x0 || existing.height != w.y1 - w.y0 || existing.isPart() == whole)
    return "it holds pixels [" + std::to_string(existing.originX) + "," +
           std::to_string(existing.originX + existing.width) + ")x[" + std::to_string(existing.originY) + "," +
           std::to_string(existing.originY + existing.height) + ") of a " + std::to_string(fullW) + "x" +
           std::to_string(fullH) + " image, expected [" + std::to_string(w.x0) + "," + std::to_string(w.x1) + ")x[" +
           std::to_string(w.y0) + "," + std::to_string(w.y1) + ") of " + std::to_string(width) + "x" +
           std::to_string(height);
  return {};
}

}  // namespace gt::render

#include "render/part_metadata.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "render/film.h"
#include "render/render_error.h"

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
                           int width, int height, bool allowIncomplete) {
  if (std::string why = identityMismatch(existing, expected); !why.empty()) return why;
  if (!allowIncomplete && isIncomplete(existing))
    return "it is an incomplete render (" + existing.attribute("gabortrace:tiles_done_count") +
           " tiles; --resume continues it)";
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

Attributes incompleteAttributes(const TileProgress& t) {
  std::string ranges;
  const int n = int(t.done.size());
  for (int i = 0; i < n;) {
    if (!t.done[i]) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < n && t.done[j + 1]) ++j;
    ranges += (ranges.empty() ? "" : ",") + std::to_string(i) + (j > i ? "-" + std::to_string(j) : "");
    i = j + 1;
  }
  return {{"gabortrace:incomplete", "1"},
          {"gabortrace:tile_size", std::to_string(t.tileSize)},
          {"gabortrace:tiles", std::to_string(t.tilesX) + "x" + std::to_string(t.tilesY)},
          {"gabortrace:tiles_done", ranges},
          {"gabortrace:tiles_done_count", std::to_string(t.count()) + " of " + std::to_string(n)}};
}

bool isIncomplete(const io::Image& image) { return !image.attribute("gabortrace:incomplete").empty(); }

TileProgress tilesOf(const io::Image& image) {
  auto bad = [](const std::string& what) { throw RenderError("incomplete render: malformed " + what); };
  auto number = [&](const std::string& text, const std::string& what) {
    if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) bad(what);
    return std::stoi(text);
  };
  TileProgress t;
  t.tileSize = number(image.attribute("gabortrace:tile_size"), "tile size");
  const std::string grid = image.attribute("gabortrace:tiles");
  const std::size_t x = grid.find('x');
  if (x == std::string::npos) bad("tile grid");
  t.tilesX = number(grid.substr(0, x), "tile grid");
  t.tilesY = number(grid.substr(x + 1), "tile grid");
  if (t.tileSize < 1 || t.tilesX < 1 || t.tilesY < 1 || int64_t(t.tilesX) * t.tilesY > (int64_t(1) << 26))
    bad("tile grid");
  t.done.assign(std::size_t(t.tilesX) * t.tilesY, 0);
  const std::string ranges = image.attribute("gabortrace:tiles_done");
  std::size_t start = 0;
  while (start < ranges.size()) {
    std::size_t comma = ranges.find(',', start);
    if (comma == std::string::npos) comma = ranges.size();
    const std::string item = ranges.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    const int a = number(item.substr(0, dash), "tile list");
    const int b = dash == std::string::npos ? a : number(item.substr(dash + 1), "tile list");
    if (a > b || b >= int(t.done.size())) bad("tile list");
    for (int i = a; i <= b; ++i) t.done[i] = 1;
    start = comma + 1;
  }
  return t;
}

}  // namespace gt::render

#include "imageio/assemble.h"

#include <algorithm>
#include <cstdint>

namespace gt::io {
namespace {

std::string windowText(const Image& p) {
  return std::to_string(p.width) + "x" + std::to_string(p.height) + " at (" + std::to_string(p.originX) + "," +
         std::to_string(p.originY) + ")";
}

std::vector<std::string> sortedChannels(const Image& p) {
  std::vector<std::string> c = p.channelNames;
  std::sort(c.begin(), c.end());
  return c;
}

// A part's pixels [x0,x1) x [y0,y1) in the full image.
struct Rect {
  int64_t x0, y0, x1, y1;
  std::size_t part;
};

}  // namespace

Image assembleParts(const std::vector<Image>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw IoError("assemble: no parts given");
  if (names.size() != parts.size()) throw IoError("assemble: " + std::to_string(parts.size()) + " parts but " +
                                                  std::to_string(names.size()) + " names");
  const Image& first = parts[0];
  // A whole image (data window = display window) is a valid single part.
  auto fullW = [](const Image& p) { return p.isPart() ? p.fullWidth : p.width; };
  auto fullH = [](const Image& p) { return p.isPart() ? p.fullHeight : p.height; };
  const int W = fullW(first), H = fullH(first);
  const std::vector<std::string> channels = sortedChannels(first);
  std::vector<Rect> rects;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Image& p = parts[i];
    if (fullW(p) != W || fullH(p) != H)
      throw IoError("assemble: '" + names[i] + "' belongs to a " + std::to_string(fullW(p)) + "x" +
                    std::to_string(fullH(p)) + " image but '" + names[0] + "' to a " + std::to_string(W) + "x" +
                    std::to_string(H) + " one");
    if (sortedChannels(p) != channels)
      throw IoError("assemble: '" + names[i] + "' has different channels from '" + names[0] + "'");
    if (p.originX < 0 || p.originY < 0 || int64_t(p.originX) + p.width > W || int64_t(p.originY) + p.height > H)
      throw IoError("assemble: '" + names[i] + "': data window " + windowText(p) + " lies outside the " +
                    std::to_string(W) + "x" + std::to_string(H) + " display window");
    rects.push_back({p.originX, p.originY, int64_t(p.originX) + p.width, int64_t(p.originY) + p.height, i});
  }
  // No overlaps (pairwise; part counts are small) and total area = W*H: an exact cover.
  for (std::size_t a = 0; a < rects.size(); ++a)
    for (std::size_t b = a + 1; b < rects.size(); ++b) {
      const Rect &r = rects[a], &s = rects[b];
      if (std::max(r.x0, s.x0) < std::min(r.x1, s.x1) && std::max(r.y0, s.y0) < std::min(r.y1, s.y1))
        throw IoError("assemble: '" + names[r.part] + "' (" + windowText(parts[r.part]) + ") and '" +
                      names[s.part] + "' (" + windowText(parts[s.part]) + ") overlap");
    }
  int64_t area = 0;
  for (const Rect& r : rects) area += (r.x1 - r.x0) * (r.y1 - r.y0);
  if (area != int64_t(W) * H) {
    // Find a pixel no part covers, to say where the gap is.
    std::string where;
    for (int y = 0; y < H && where.empty(); ++y) {
      std::vector<std::pair<int64_t, int64_t>> spans;
      for (const Rect& r : rects)
        if (r.y0 <= y && y < r.y1) spans.push_back({r.x0, r.x1});
      std::sort(spans.begin(), spans.end());
      int64_t x = 0;
      for (const auto& s : spans) {
        if (s.first > x) break;
        x = std::max(x, s.second);
      }
      if (x < W) where = " (pixel " + std::to_string(x) + "," + std::to_string(y) + " is in none)";
    }
    throw IoError("assemble: the parts cover " + std::to_string(area) + " of the " + std::to_string(int64_t(W) * H) +
                  " pixels of the " + std::to_string(W) + "x" + std::to_string(H) + " image" + where +
                  "; a part is missing");
  }
  Image out(W, H, first.channelNames);
  out.attributes = first.attributes;
  for (const Image& part : parts) {
    const Image p = withChannels(part, first.channelNames);
    for (int y = 0; y < p.height; ++y)
      std::copy(p.pixels.begin() + std::ptrdiff_t(std::size_t(y) * p.width * p.channels),
                p.pixels.begin() + std::ptrdiff_t(std::size_t(y + 1) * p.width * p.channels),
                out.pixels.begin() + std::ptrdiff_t((std::size_t(p.originY + y) * W + p.originX) * out.channels));
  }
  return out;
}

}  // namespace gt::io

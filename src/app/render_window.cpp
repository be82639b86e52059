#include "app/render_window.h"

#include <cmath>
#include <vector>

#include "app/cli_parse.h"
#include "app/commands.h"

namespace gt::app {
namespace {

[[noreturn]] void fail(const std::string& message) { throw CommandError(message); }

std::vector<std::string> fourFields(const std::string& flag, const std::string& text, const std::string& usage) {
  std::vector<std::string> v = splitCommas(text);
  if (v.size() != 4) fail(flag + ": " + usage + ", got '" + text + "'");
  return v;
}

std::string imageSize(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

render::PixelWindow parseCrop(const std::string& text, int w, int h) {
  const std::string usage = "expected x0,x1,y0,y1 as fractions of the image in [0,1]";
  std::vector<double> v;
  for (const std::string& f : fourFields("--crop", text, usage)) v.push_back(parseReal("--crop", f));
  for (double f : v)
    if (f < 0.0 || f > 1.0) fail("--crop: " + usage + ", got '" + text + "'");
  if (!(v[0] < v[1]) || !(v[2] < v[3])) fail("--crop: needs x0 < x1 and y0 < y1, got '" + text + "'");
  render::PixelWindow win{int(std::ceil(w * v[0])), int(std::ceil(w * v[1])), int(std::ceil(h * v[2])),
                          int(std::ceil(h * v[3]))};
  if (win.empty()) fail("--crop: '" + text + "' covers no pixel of a " + imageSize(w, h) + " image");
  return win;
}

render::PixelWindow parsePixelBounds(const std::string& text, int w, int h) {
  const std::string usage = "expected x0,x1,y0,y1 in pixels";
  const std::vector<std::string> f = fourFields("--pixelbounds", text, usage);
  render::PixelWindow win{int(parseInt("--pixelbounds", f[0], 0, w)), int(parseInt("--pixelbounds", f[1], 0, w)),
                          int(parseInt("--pixelbounds", f[2], 0, h)), int(parseInt("--pixelbounds", f[3], 0, h))};
  if (win.empty())
    fail("--pixelbounds: needs x0 < x1 and y0 < y1 inside the " + imageSize(w, h) + " image, got '" + text + "'");
  return win;
}

render::PixelWindow parseTile(const std::string& text, int w, int h) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) fail("--tile: expected I/N (tile I of N, 0 <= I < N), got '" + text + "'");
  const long n = parseInt("--tile", text.substr(slash + 1), 1, h);
  const long i = parseInt("--tile", text.substr(0, slash), 0, 1 << 20);
  if (i >= n)
    fail("--tile: tile " + std::to_string(i) + " of " + std::to_string(n) + " does not exist (I runs from 0 to " +
         std::to_string(n - 1) + ")");
  const long long y0 = (long long)i * h / n, y1 = (long long)(i + 1) * h / n;
  return render::PixelWindow{0, w, int(y0), int(y1)};
}

}  // namespace gt::app

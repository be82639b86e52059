#include "app/cli_parse.h"

#include <cmath>
#include <cstdlib>

#include "app/commands.h"

namespace gt::app {

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parts;
}

long parseInt(const std::string& flag, const std::string& text, long lo, long hi) {
  const std::string usage =
      flag + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + text + "'";
  if (text.empty() || text.size() > 10 || text.find_first_not_of("0123456789") != std::string::npos)
    throw CommandError(usage);
  const long long v = std::stoll(text);
  if (v < lo || v > hi) throw CommandError(usage);
  return long(v);
}

double parseReal(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw CommandError(flag + ": expected a finite number, got '" + text + "'");
  return v;
}

void parseResolution(const std::string& flag, const std::string& text, int& w, int& h) {
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) throw CommandError(flag + ": expected WxH (e.g. 640x480), got '" + text + "'");
  w = int(parseInt(flag, text.substr(0, x), 1, 16384));
  h = int(parseInt(flag, text.substr(x + 1), 1, 16384));
}

std::vector<int> parseIntList(const std::string& flag, const std::string& text, long lo, long hi) {
  std::vector<int> out;
  for (const std::string& part : splitCommas(text)) out.push_back(int(parseInt(flag, part, lo, hi)));
  return out;
}

std::vector<double> parseRealList(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  for (const std::string& part : splitCommas(text)) out.push_back(parseReal(flag, part));
  return out;
}

}  // namespace gt::app

#include "geometry/mesh_normalise.h"

#include <cctype>
#include <cmath>
#include <limits>
#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "geometry/mesh_error.h"

namespace gt::geom::detail {
namespace {

// The lines of `text` without their '\n' (a final line without one included).
std::vector<std::string_view> splitLines(const std::string& text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.emplace_back(text.data() + start, end - start);
    start = end + 1;
  }
  return lines;
}

bool isSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

std::string_view trimRight(std::string_view s) {
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

void appendUtf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += char(cp);
  } else if (cp < 0x800) {
    out += char(0xC0 | (cp >> 6));
    out += char(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += char(0xE0 | (cp >> 12));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  } else {
    out += char(0xF0 | (cp >> 18));
    out += char(0x80 | ((cp >> 12) & 0x3F));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  }
}

}  // namespace

std::string decodeText(const std::string& path, std::string bytes) {
  auto at = [&](size_t i) { return static_cast<unsigned char>(bytes[i]); };
  if (bytes.size() >= 3 && at(0) == 0xEF && at(1) == 0xBB && at(2) == 0xBF) {
    bytes.erase(0, 3);
    return bytes;
  }
  const bool le = bytes.size() >= 2 && at(0) == 0xFF && at(1) == 0xFE;
  const bool be = bytes.size() >= 2 && at(0) == 0xFE && at(1) == 0xFF;
  if (!le && !be) return bytes;
  size_t line = 1;
  auto fail = [&](const std::string& what) {
    throw MeshError(path + ":" + std::to_string(line) + ": UTF-16 file (" + (le ? "little" : "big") +
                    " endian): " + what);
  };
  if (bytes.size() % 2) {
    line = 0;
    for (size_t i = 2; i + 1 < bytes.size(); i += 2) line += (le ? at(i) == '\n' && !at(i + 1) : !at(i) && at(i + 1) == '\n');
    ++line;
    fail("odd number of bytes, the last character is cut (truncated file?)");
  }
  std::string out;
  out.reserve(bytes.size() / 2);
  auto unit = [&](size_t i) -> uint32_t { return le ? at(i) | (at(i + 1) << 8) : (at(i) << 8) | at(i + 1); };
  for (size_t i = 2; i < bytes.size(); i += 2) {
    uint32_t cp = unit(i);
    if (cp >= 0xD800 && cp < 0xDC00) {  // a high surrogate: the low one must follow
      const uint32_t lo = i + 2 < bytes.size() ? unit(i + 2) : 0;
      if (lo < 0xDC00 || lo >= 0xE000) fail("a high surrogate without its low surrogate");
      cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
      i += 2;
    } else if (cp >= 0xDC00 && cp < 0xE000) {
      fail("a low surrogate without its high surrogate");
    }
    if (cp == '\n') ++line;
    appendUtf8(out, cp);
  }
  return out;
}

std::string normaliseObj(std::string text) {
  for (char& c : text)
    if (c == '\v' || c == '\f') c = ' ';
  if (text.find('\\') == std::string::npos) return text;
  const std::vector<std::string_view> lines = splitLines(text);
  std::string out;
  out.reserve(text.size());
  // A continued line: its last non-blank character is '\' and no comment starts before it.
  auto continues = [](std::string_view l) {
    l = trimRight(l);
    return !l.empty() && l.back() == '\\' && l.find('#') == std::string_view::npos;
  };
  for (size_t i = 0; i < lines.size();) {
    size_t absorbed = 0;
    std::string_view l = lines[i];
    while (continues(l)) {
      l = trimRight(l);
      out.append(l.data(), l.size() - 1);
      out += ' ';
      if (i + absorbed + 1 >= lines.size()) {  // '\' on the last line: nothing follows
        l = {};
        break;
      }
      l = lines[i + ++absorbed];
    }
    out.append(l.data(), l.size());
    out += '\n';
    out.append(absorbed, '\n');  // the absorbed lines stay, empty, so line numbers hold
    i += absorbed + 1;
  }
  return out;
}

std::string fixObjTexcoords(const std::string& path, std::string text, size_t texcoords,
                            size_t facesWithUv, size_t facesWithoutUv, size_t firstFaceWithoutUvLine,
                            std::vector<std::string>* warnings) {
  if (texcoords == 0 || facesWithoutUv == 0) return text;
  const bool blankVt = facesWithUv == 0;
  const std::string extra = std::to_string(texcoords + 1);  // the appended `vt 0 0`
  if (!blankVt && warnings)
    warnings->push_back(path + ":" + std::to_string(firstFaceWithoutUvLine) + ": " +
                        std::to_string(facesWithoutUv) + " face(s) have no texture coordinates while " +
                        std::to_string(facesWithUv) + " have; their corners get uv (0, 0)");
  const std::vector<std::string_view> lines = splitLines(text);
  std::string out;
  out.reserve(text.size() + (blankVt ? 0 : facesWithoutUv * 16));
  for (std::string_view l : lines) {
    size_t k = 0;
    while (k < l.size() && isSpace(l[k])) ++k;
    auto keyword = [&](std::string_view key) {
      return l.compare(k, key.size(), key) == 0 && k + key.size() < l.size() && isSpace(l[k + key.size()]);
    };
    if (blankVt && keyword("vt")) {
      out += '\n';
      continue;
    }
    if (!blankVt && keyword("f")) {
      // Rewrite "v" as "v/N" and "v//n" as "v/N/n" unless the face has uvs (the pre-scan
      // refused faces giving uvs for only some corners, so the first reference decides).
      std::string_view code = l.substr(0, l.find('#'));
      std::vector<std::string_view> refs;
      for (size_t i = k + 1; i < code.size();) {
        while (i < code.size() && isSpace(code[i])) ++i;
        const size_t s = i;
        while (i < code.size() && !isSpace(code[i])) ++i;
        if (i > s) refs.push_back(code.substr(s, i - s));
      }
      const size_t slash = refs.empty() ? std::string_view::npos : refs[0].find('/');
      const bool hasUv = slash != std::string_view::npos && slash + 1 < refs[0].size() && refs[0][slash + 1] != '/';
      if (!hasUv) {
        out += 'f';
        for (std::string_view r : refs) {
          const size_t s = r.find('/');
          out += ' ';
          out.append(r.substr(0, s));
          out += '/';
          out += extra;
          if (s != std::string_view::npos && s + 1 < r.size() && r[s + 1] == '/') out.append(r.substr(s + 1));
        }
        out += '\n';
        continue;
      }
    }
    out.append(l.data(), l.size());
    out += '\n';
  }
  if (!blankVt) out += "vt 0 0\n";
  return out;
}

bool isBinaryOff(const std::string& text) {
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + start, end - start);
    l = l.substr(0, l.find('#'));
    size_t i = 0;
    while (i < l.size() && isSpace(l[i])) ++i;
    if (i < l.size()) {
      while (i < l.size() && !isSpace(l[i])) ++i;  // the keyword
      while (i < l.size() && isSpace(l[i])) ++i;
      return l.substr(i, 6) == "BINARY";
    }
    start = end + 1;
  }
  return false;
}

std::string normaliseOff(const std::string& text) {
  const bool comments = text.find('#') != std::string::npos;
  std::vector<std::string_view> lines = splitLines(text);
  // Comments out first: everything from '#' to the end of the line.
  for (auto& l : lines) l = l.substr(0, l.find('#'));
  auto blank = [](std::string_view l) {
    for (char c : l)
      if (!isSpace(c)) return false;
    return true;
  };
  auto tokensOf = [](std::string_view l) {
    std::vector<std::string_view> t;
    for (size_t i = 0; i < l.size();) {
      while (i < l.size() && isSpace(l[i])) ++i;
      const size_t s = i;
      while (i < l.size() && !isSpace(l[i])) ++i;
      if (i > s) t.push_back(l.substr(s, i - s));
    }
    return t;
  };
  // Header: keyword line, counts line, then one vertex per non-blank line.
  size_t i = 0;
  auto nextNonBlank = [&]() {
    while (i < lines.size() && blank(lines[i])) ++i;
    return i < lines.size();
  };
  auto withoutComments = [&]() {
    std::string out;
    out.reserve(text.size());
    for (std::string_view l : lines) {
      out.append(l.data(), l.size());
      out += '\n';
    }
    return out;
  };
  if (!nextNonBlank()) return comments ? withoutComments() : text;
  if (isBinaryOff(text)) return text;  // bytes, not text
  ++i;
  if (!nextNonBlank()) return withoutComments();
  const std::vector<std::string_view> counts = tokensOf(lines[i]);
  char* end = nullptr;
  const std::string nvText(counts[0]);
  const long nv = std::strtol(nvText.c_str(), &end, 10);
  if (counts.size() < 2 || *end != '\0' || nv < 0) return withoutComments();
  const std::string nfText(counts[1]);
  const long nf = std::strtol(nfText.c_str(), &end, 10);
  if (*end != '\0' || nf < 0) return withoutComments();
  ++i;
  for (long v = 0; v < nv && nextNonBlank(); ++v) ++i;
  // Faces: a count k, then k indices that may run over several lines; values after the
  // last index on its line (a colour) belong to the face. Each face is rewritten onto its
  // first line.
  std::string out;
  out.reserve(text.size());
  size_t emitted = 0;  // lines [0, emitted) are in `out`
  auto emitUpTo = [&](size_t n) {
    for (; emitted < n && emitted < lines.size(); ++emitted) {
      out.append(lines[emitted].data(), lines[emitted].size());
      out += '\n';
    }
  };
  std::vector<std::string_view> toks;
  size_t tokLine = i, tokPos = 0;
  auto fill = [&]() {  // the tokens of the next non-blank line from tokLine on
    toks.clear();
    tokPos = 0;
    while (tokLine < lines.size() && toks.empty()) {
      toks = tokensOf(lines[tokLine]);
      if (toks.empty()) ++tokLine;
    }
    return !toks.empty();
  };
  for (long f = 0; f < nf; ++f) {
    if (!fill()) break;
    const size_t first = tokLine;
    const std::string kText(toks[0]);
    const long k = std::strtol(kText.c_str(), &end, 10);
    if (*end != '\0' || k < 0) break;  // the pre-scan reports it
    std::string record(toks[0]);
    size_t taken = 0;
    tokPos = 1;
    while (true) {
      while (tokPos < toks.size() && taken < size_t(k)) {
        record += ' ';
        record.append(toks[tokPos++]);
        ++taken;
      }
      if (taken == size_t(k)) break;
      ++tokLine;
      if (!fill()) break;
    }
    while (tokPos < toks.size()) {  // the rest of the last line: the face's colour
      record += ' ';
      record.append(toks[tokPos++]);
    }
    const size_t last = std::min(tokLine, lines.size() - 1);
    emitUpTo(first);
    out += record;
    out.append(last - first + 1, '\n');  // absorbed lines stay, empty
    emitted = last + 1;
    tokLine = last + 1;
  }
  emitUpTo(lines.size());
  return out;
}

std::string offToPly(const std::string& path, const std::string& text) {
  std::string_view rest(text);
  size_t lineNo = 0;
  std::vector<std::string_view> toks;
  auto next = [&]() {  // the tokens of the next non-blank line
    while (!rest.empty()) {
      const size_t end = std::min(rest.find('\n'), rest.size());
      std::string_view l = rest.substr(0, end);
      rest.remove_prefix(std::min(end + 1, rest.size()));
      ++lineNo;
      toks.clear();
      for (size_t i = 0; i < l.size();) {
        while (i < l.size() && isSpace(l[i])) ++i;
        const size_t s = i;
        while (i < l.size() && !isSpace(l[i])) ++i;
        if (i > s) toks.push_back(l.substr(s, i - s));
      }
      if (!toks.empty()) return true;
    }
    return false;
  };
  auto failAt = [&](const std::string& what) {
    throw MeshError(path + ":" + std::to_string(lineNo) + ": " + what);
  };
  // The pre-scan checked the keyword, counts, coordinates and face indices.
  if (!next()) failAt("empty file");
  const std::string keyword(toks[0]);
  std::string flags = keyword.substr(0, keyword.size() - 3);  // [ST][C][N][4][n]
  const bool st = flags.compare(0, 2, "ST") == 0;
  if (st) flags.erase(0, 2);
  const bool colours = !flags.empty() && flags[0] == 'C';
  if (colours) flags.erase(0, 1);
  const bool normals = !flags.empty() && flags[0] == 'N';
  if (normals) flags.erase(0, 1);
  if (!flags.empty())
    failAt("'" + keyword + "': " +
           (flags[0] == '4' || flags[0] == 'n' ? "homogeneous (4) or n-dimensional (n) vertices are not supported"
                                               : "unknown OFF keyword"));
  next();
  const long nv = std::strtol(std::string(toks[0]).c_str(), nullptr, 10);
  const long nf = std::strtol(std::string(toks[1]).c_str(), nullptr, 10);
  std::string out = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(nv) +
                    "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (st) out += "property float u\nproperty float v\n";
  out += "element face " + std::to_string(nf) + "\nproperty list int int vertex_indices\nend_header\n";
  out.reserve(text.size() + out.size());
  auto put = [&](std::string_view t, char after) {
    out.append(t.data(), t.size());
    out += after;
  };
  auto checkValue = [&](std::string_view t, long v, const char* what) {
    const std::string s(t);
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end || s.find_first_of("xX") != std::string::npos || !std::isfinite(x) ||
        std::abs(x) > double(std::numeric_limits<float>::max()))
      failAt("vertex " + std::to_string(v) + " has an invalid " + what + " '" + s.substr(0, 40) + "'");
  };
  for (long v = 0; v < nv; ++v) {
    next();
    // x y z [nx ny nz] [colour: 1, 3 or 4 values] [u v]
    const size_t need = 3 + (normals ? 3 : 0) + (st ? 2 : 0);
    if (toks.size() < need)
      failAt("vertex " + std::to_string(v) + " has " + std::to_string(toks.size()) + " values, '" + keyword +
             "' needs " + std::to_string(need) + (normals ? " (x y z nx ny nz" : " (x y z") + (st ? " ... u v)" : ")"));
    for (size_t k = 0; k < 3; ++k) put(toks[k], ' ');
    for (size_t k = 3; normals && k < 6; ++k) {
      checkValue(toks[k], v, "normal");
      put(toks[k], ' ');
    }
    if (st) {  // after the colour, if any: the last two values
      const size_t u = colours ? toks.size() - 2 : (normals ? 6 : 3);
      checkValue(toks[u], v, "texture coordinate");
      checkValue(toks[u + 1], v, "texture coordinate");
      put(toks[u], ' ');
      put(toks[u + 1], ' ');
    }
    out.back() = '\n';
  }
  for (long f = 0; f < nf; ++f) {
    next();  // one record per line after normaliseOff; colour values after the indices dropped
    const long k = std::strtol(std::string(toks[0]).c_str(), nullptr, 10);
    for (long j = 0; j <= k; ++j) put(toks[size_t(j)], j == k ? '\n' : ' ');
  }
  return out;
}

}  // namespace gt::geom::detail

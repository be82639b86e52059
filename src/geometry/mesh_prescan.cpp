#include "geometry/mesh_prescan.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include "geometry/mesh_error.h"
#include "geometry/ply_scalar.h"

namespace gt::geom::detail {
namespace {

[[noreturn]] void failAt(const std::string& path, size_t line, const std::string& what) {
  throw MeshError(path + ":" + std::to_string(line) + ": " + what);
}
[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw MeshError(path + ": " + what);
}

std::ifstream openOrThrow(const std::string& path, std::ios::openmode mode = std::ios::in) {
  std::ifstream in(path, mode);
  if (!in) fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  return in;
}

// Whitespace-separated tokens; the reusing overload keeps big files fast (these scans
// read every line of files with millions of lines).
void tokens(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  const size_t n = line.size();
  size_t i = 0;
  while (i < n) {
    while (i < n && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < n && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.emplace_back(line, start, i - start);
  }
}
std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  tokens(line, out);
  return out;
}

// Parses a whole token as a double; strtod accepts "nan" and "inf" so they can be
// reported as non-finite rather than as garbage. Hexadecimal is refused: OpenMesh's
// stream reads "0x10" as 0 and fails on the rest, so the two would disagree.
bool parseNumber(const std::string& tok, double& value) {
  if (tok.find_first_of("xX") != std::string::npos) return false;
  const char* begin = tok.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  return end != begin && end == begin + tok.size();  // also refuses a NUL inside the token
}

bool parseInt(const std::string& tok, long& value) {
  const char* begin = tok.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtol(begin, &end, 10);
  return end != begin && end == begin + tok.size() && errno == 0;
}

// Reads `count` numbers from toks[first...] for element `what()` (e.g. "vertex 3");
// the name is built only for a message, since this runs once per vertex.
template <class Name>
void checkCoordinates(const std::string& path, size_t line, const std::vector<std::string>& toks,
                      size_t first, size_t count, const Name& what) {
  if (toks.size() < first + count)
    failAt(path, line, what() + " has " + std::to_string(toks.size() - first) + " coordinates, expected " +
                           std::to_string(count));
  for (size_t k = first; k < first + count; ++k) {
    double v;
    if (!parseNumber(toks[k], v)) failAt(path, line, what() + ": cannot parse '" + toks[k] + "' as a number");
    if (!std::isfinite(v)) failAt(path, line, what() + " has a non-finite coordinate (" + toks[k] + ")");
    // OpenMesh reads floats: a value beyond float's range fails its stream and drops the
    // vertex, so faces then index vertices it never made (fuzzing: a heap overflow).
    if (std::abs(v) > double(std::numeric_limits<float>::max()))
      failAt(path, line, what() + " has a coordinate beyond float range (" + toks[k].substr(0, 40) + ")");
  }
}

// getline over a string (the text already in memory) instead of a file.
class TextLines {
 public:
  explicit TextLines(const std::string& text) : text_(text) {}
  bool next(std::string& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string::npos) end = text_.size();
    line.assign(text_, pos_, end - pos_);
    pos_ = end + 1;
    return true;
  }

 private:
  const std::string& text_;
  size_t pos_ = 0;
};

std::string stripComment(std::string line) {
  const size_t hash = line.find('#');
  if (hash != std::string::npos) line.erase(hash);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

}  // namespace

// Text formats hold no NUL bytes. OpenMesh's readers stop a line at one (C strings)
// while these scans would not, so the two would count different vertices (found by
// fuzzing: an OBJ whose 'v' lines held NULs overflowed OpenMesh's texcoord array).
static void requireText(const std::string& path, size_t lineNo, const std::string& line) {
  const size_t nul = line.find('\0');
  if (nul == std::string::npos) return;
  // ASCII text as UTF-16 has a NUL beside every character; with a byte-order mark the
  // loader decodes it, without one it cannot know.
  size_t nuls = 0;
  for (char c : line) nuls += c == '\0';
  const bool utf16 = line.size() >= 4 && nuls * 2 + 2 >= line.size();
  failAt(path, lineNo, utf16 ? "NUL bytes between the characters: UTF-16 text without a byte-order mark? (save as "
                               "UTF-8, or as UTF-16 with a BOM)"
                             : "a NUL byte in a text file (binary data?)");
}

FileCounts prescanObj(const std::string& path, const std::string& text) {
  TextLines in(text);
  FileCounts counts;
  size_t texcoords = 0, normals = 0, lineNo = 0;
  // Resolves an OBJ index (1-based, negative = relative to the end so far) or fails.
  auto resolve = [&](const std::string& tok, size_t defined, const char* kind) -> long {
    long idx;
    if (!parseInt(tok, idx)) failAt(path, lineNo, std::string("face: cannot parse ") + kind + " index '" + tok + "'");
    const long resolved = idx < 0 ? long(defined) + idx + 1 : idx;
    if (idx == 0 || resolved < 1 || resolved > long(defined))
      failAt(path, lineNo, "face " + std::to_string(counts.faces + 1) + " references " + kind + " " + tok +
                               " but only " + std::to_string(defined) + " " +
                               (std::string(kind) == "vertex" ? "vertices" : std::string(kind) + "s") + " are defined");
    return resolved;
  };
  std::vector<std::string> toks;
  std::vector<long> seen;
  for (std::string raw; in.next(raw);) {
    ++lineNo;
    requireText(path, lineNo, raw);
    tokens(stripComment(raw), toks);
    if (toks.empty()) continue;
    const std::string& key = toks[0];
    if (key == "v") {
      ++counts.vertices;
      checkCoordinates(path, lineNo, toks, 1, 3, [&] { return "vertex " + std::to_string(counts.vertices); });
    } else if (key == "vt") {
      ++texcoords;
      checkCoordinates(path, lineNo, toks, 1, 2, [&] { return "texture coordinate " + std::to_string(texcoords); });
    } else if (key == "vn") {
      ++normals;
      checkCoordinates(path, lineNo, toks, 1, 3, [&] { return "normal " + std::to_string(normals); });
    } else if (key == "f") {
      if (toks.size() < 4)
        failAt(path, lineNo, "face " + std::to_string(counts.faces + 1) + " has fewer than 3 vertices");
      seen.clear();
      size_t withUv = 0;
      for (size_t k = 1; k < toks.size(); ++k) {
        // v, v/vt, v//vn or v/vt/vn
        const std::string& ref = toks[k];
        const size_t s1 = ref.find('/');
        const size_t s2 = s1 == std::string::npos ? std::string::npos : ref.find('/', s1 + 1);
        if (s2 != std::string::npos && ref.find('/', s2 + 1) != std::string::npos)
          failAt(path, lineNo, "face: malformed vertex reference '" + ref + "'");
        const long v = resolve(ref.substr(0, s1), counts.vertices, "vertex");
        if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
        if (s1 != std::string::npos) {
          const std::string vt = ref.substr(s1 + 1, s2 == std::string::npos ? std::string::npos : s2 - s1 - 1);
          if (!vt.empty()) {
            resolve(vt, texcoords, "texture coordinate");
            ++withUv;
          }
          if (s2 != std::string::npos) {
            const std::string vn = ref.substr(s2 + 1);
            if (!vn.empty()) resolve(vn, normals, "normal");
          }
        }
      }
      // OpenMesh would leave the corners without one uninitialised.
      if (withUv != 0 && withUv != toks.size() - 1)
        failAt(path, lineNo, "face " + std::to_string(counts.faces + 1) + " gives texture coordinates for " +
                                 std::to_string(withUv) + " of its " + std::to_string(toks.size() - 1) +
                                 " corners (all or none)");
      if (withUv) {
        ++counts.facesWithUv;
      } else {
        if (!counts.facesWithoutUv) counts.firstFaceWithoutUvLine = lineNo;
        ++counts.facesWithoutUv;
      }
      ++counts.faces;
      if (seen.size() < toks.size() - 1) ++counts.degenerateFaces;
    }
    // Other statements (o, g, s, usemtl, mtllib, l, p, ...) carry no geometry we use.
  }
  counts.texcoords = texcoords;
  return counts;
}

FileCounts prescanOff(const std::string& path, const std::string& text) {
  TextLines in(text);
  FileCounts counts;
  size_t lineNo = 0;
  auto nextTokens = [&](std::vector<std::string>& toks) {
    for (std::string raw; in.next(raw);) {
      ++lineNo;
      requireText(path, lineNo, raw);
      toks = tokens(stripComment(raw));
      if (!toks.empty()) return true;
    }
    return false;
  };
  std::vector<std::string> toks;
  if (!nextTokens(toks)) fail(path, "empty file");
  // The keyword: [ST][C][N][4][n]OFF, optionally followed by BINARY, alone on its line.
  const std::string keyword = toks[0];
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0)
    failAt(path, lineNo, "not an OFF file (first keyword '" + keyword + "')");
  size_t next = 1;
  if (toks.size() > 1 && toks[1] == "BINARY")
    fail(path, "binary OFF: the keyword line must be the file's first line, '[ST][N]OFF BINARY'");
  // OpenMesh reads the counts from the line after the keyword: counts on the keyword
  // line leave its counters uninitialised (found by fuzzing: "OFF 0 0 0" asked for
  // std::bad_alloc, and hung under the sanitizers).
  if (toks.size() > next)
    failAt(path, lineNo, "the vertex/face counts must be on the line after '" + keyword + "', not on it");
  if (!nextTokens(toks)) fail(path, "truncated: missing vertex/face counts");
  next = 0;
  long nv, nf;
  if (toks.size() < next + 2 || !parseInt(toks[next], nv) || !parseInt(toks[next + 1], nf) || nv < 0 || nf < 0)
    failAt(path, lineNo, "malformed counts line (expected '<vertices> <faces> <edges>')");
  counts.vertices = size_t(nv);
  counts.faces = size_t(nf);
  for (long i = 0; i < nv; ++i) {
    if (!nextTokens(toks))
      fail(path, "truncated: header declares " + std::to_string(nv) + " vertices, file ends after " +
                     std::to_string(i));
    // Positions only: colour fields vary in width; normals/uvs are checked after reading.
    checkCoordinates(path, lineNo, toks, 0, 3, [&] { return "vertex " + std::to_string(i); });
  }
  for (long f = 0; f < nf; ++f) {
    if (!nextTokens(toks))
      fail(path, "truncated: header declares " + std::to_string(nf) + " faces, file ends after " +
                     std::to_string(f));
    long k;
    if (!parseInt(toks[0], k) || k < 3)
      failAt(path, lineNo, "face " + std::to_string(f) + ": vertex count '" + toks[0] + "' is not an integer >= 3");
    if (toks.size() < size_t(k) + 1)
      failAt(path, lineNo, "face " + std::to_string(f) + " lists " + std::to_string(toks.size() - 1) +
                               " indices, expected " + std::to_string(k));
    std::set<long> seen;
    for (long j = 1; j <= k; ++j) {
      long idx;
      if (!parseInt(toks[j], idx))
        failAt(path, lineNo, "face " + std::to_string(f) + ": cannot parse index '" + toks[j] + "'");
      if (idx < 0 || idx >= nv)
        failAt(path, lineNo, "face " + std::to_string(f) + " references vertex " + toks[j] + " but only " +
                                 std::to_string(nv) + " vertices are defined");
      seen.insert(idx);
    }
    if (seen.size() < size_t(k)) ++counts.degenerateFaces;
  }
  return counts;
}

// OpenMesh reads binary OFF (little endian, like its writer) trusting the counts: a face
// count of 10^9 in a short file looped that often past the end (found by mutating the
// variant fixtures). Everything is checked against the file size first.
FileCounts prescanOffBinary(const std::string& path, const std::string& data) {
  const size_t eol = data.find('\n');
  std::string first = data.substr(0, eol);
  if (!first.empty() && first.back() == '\r') first.pop_back();
  const std::vector<std::string> head = tokens(first);
  if (head.size() < 2 || head[1] != "BINARY" || head[0].size() < 3 ||
      head[0].compare(head[0].size() - 3, 3, "OFF") != 0)
    failAt(path, 1, "binary OFF: the first line must be '[ST][N]OFF BINARY'");
  std::string flags = head[0].substr(0, head[0].size() - 3);
  const bool st = flags.compare(0, 2, "ST") == 0;
  if (st) flags.erase(0, 2);
  const bool normals = flags == "N";
  if (!flags.empty() && !normals)
    failAt(path, 1, "binary OFF: '" + head[0] + "' is not supported (colours, 4 or n dimensions; only [ST][N]OFF)");
  if (eol == std::string::npos) fail(path, "binary OFF: truncated after the keyword line");
  size_t pos = eol + 1;
  auto left = [&] { return data.size() - pos; };
  auto u32 = [&](const std::string& where) {
    if (left() < 4) fail(path, "binary OFF: truncated: file ends in " + where);
    uint32_t v;
    std::memcpy(&v, &data[pos], 4);  // little-endian, as on every platform we build on
    pos += 4;
    return v;
  };
  FileCounts counts;
  const uint32_t nv = u32("the counts"), nf = u32("the counts");
  u32("the counts");  // edges, unused
  const size_t vertexBytes = 4 * (3 + (normals ? 3 : 0) + (st ? 2 : 0));
  if (nv > left() / vertexBytes)
    fail(path, "binary OFF: header declares " + std::to_string(nv) + " vertices of " + std::to_string(vertexBytes) +
                   " bytes, but only " + std::to_string(left()) + " bytes follow (truncated or corrupt counts)");
  for (uint32_t v = 0; v < nv; ++v, pos += vertexBytes) {
    float p[3];
    std::memcpy(p, &data[pos], sizeof p);
    for (float c : p)
      if (!std::isfinite(c)) fail(path, "binary OFF: vertex " + std::to_string(v) + " has a non-finite coordinate");
  }
  if (nf > left() / 16)  // a count and at least 3 indices
    fail(path, "binary OFF: header declares " + std::to_string(nf) + " faces of at least 16 bytes, but only " +
                   std::to_string(left()) + " bytes follow (truncated or corrupt counts)");
  std::vector<uint32_t> face;
  for (uint32_t f = 0; f < nf; ++f) {
    const std::string where = "face " + std::to_string(f);
    const uint32_t k = u32(where);
    if (k < 3) fail(path, "binary OFF: " + where + " has " + std::to_string(k) + " vertices (at least 3)");
    if (k > left() / 4) fail(path, "binary OFF: truncated: " + where + " lists " + std::to_string(k) + " vertices but the file ends first");
    face.clear();
    for (uint32_t j = 0; j < k; ++j) {
      const uint32_t idx = u32(where);
      if (idx >= nv)
        fail(path, "binary OFF: " + where + " references vertex " + std::to_string(idx) + " but only " +
                       std::to_string(nv) + " vertices are defined");
      face.push_back(idx);
    }
    std::sort(face.begin(), face.end());
    if (std::unique(face.begin(), face.end()) != face.end()) ++counts.degenerateFaces;
  }
  counts.vertices = nv;
  counts.faces = nf;
  return counts;
}

namespace {

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Invalid, countType = PlyType::Invalid;  // countType valid for lists
  size_t headerLine = 0;
  bool list() const { return countType != PlyType::Invalid; }
};
struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
  size_t headerLine = 0;  // of its "element" line, for messages
};

// Checks the declared element counts against the body size before anything loops over
// them. An element without properties takes no bytes per item, so no size check can
// bound its count: a loop over its items reads nothing (4e9 empty iterations hang),
// and in ASCII the spec's "one line per item" would be empty lines, which the token
// stream cannot see. No writer produces such elements with items, so they are refused.
// Otherwise every item takes at least its scalars (a list: its count) in binary, or a
// character and a separator per value in ASCII; the sum over all elements must fit.
void checkPlyElementSizes(const std::string& path, const std::vector<PlyElement>& elements, bool ascii,
                          size_t bodyBytes) {
  // ASCII: the last value needs no separator after it.
  size_t remaining = ascii ? bodyBytes + 1 : bodyBytes;
  for (const PlyElement& e : elements) {
    if (e.count == 0) continue;
    if (e.properties.empty())
      failAt(path, e.headerLine, "element '" + e.name + "' declares " + std::to_string(e.count) +
                                     " item(s) but has no properties");
    size_t minBytes = 0;
    for (const PlyProperty& p : e.properties)
      minBytes += ascii ? 2 : plyTypeSize(p.list() ? p.countType : p.type);
    // Division, not multiplication: counts up to 2^63 would overflow.
    if (e.count > remaining / minBytes)
      failAt(path, e.headerLine, "header declares " + std::to_string(e.count) + " '" + e.name +
                                     "' item(s) of at least " + std::to_string(minBytes) + " bytes each, but the file has " +
                                     std::to_string(bodyBytes) + " bytes of data in all (truncated or corrupt header)");
    remaining -= e.count * minBytes;
  }
}

}  // namespace

namespace {

// The canonical type names, which OpenMesh's reader knows.
const char* plyTypeName(PlyType t) {
  switch (t) {
    case PlyType::I8: return "char";
    case PlyType::U8: return "uchar";
    case PlyType::I16: return "short";
    case PlyType::U16: return "ushort";
    case PlyType::I32: return "int";
    case PlyType::U32: return "uint";
    case PlyType::F32: return "float";
    case PlyType::F64: return "double";
    default: return "?";
  }
}

}  // namespace

// OpenMesh's PLY reader trusts the header and the data and can crash on malformed
// files, so the whole file is checked here: header grammar, then every element,
// property and list against the file size (binary) or the token stream (ASCII),
// vertex coordinates finite, face indices in range. For meshes (`canonical` given) the
// walk also writes the canonical file described at prescanPlyMesh in mesh_prescan.h.
static FileCounts scanPly(const std::string& path, const std::string& data, std::string* canonical,
                          std::vector<std::string>* warnings) {
  const bool mesh = canonical != nullptr;
  FileCounts counts;
  size_t pos = 0, lineNo = 0;
  auto nextLine = [&](std::string& line) {
    if (pos >= data.size()) return false;
    size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    line.assign(data, pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = std::min(end + 1, data.size());
    ++lineNo;
    return true;
  };
  std::string line;
  if (!nextLine(line) || line != "ply") fail(path, "not a PLY file (no 'ply' magic)");
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (nextLine(line)) {
    const std::vector<std::string> toks = tokens(line);
    if (toks.empty()) continue;
    const std::string& key = toks[0];
    if (key == "end_header") { ended = true; break; }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      // Version too: OpenMesh's reader loops forever on some malformed format lines.
      if (toks.size() != 3 || toks[2] != "1.0" ||
          (toks[1] != "ascii" && toks[1] != "binary_little_endian" && toks[1] != "binary_big_endian"))
        failAt(path, lineNo, "malformed format line '" + line + "'");
      format = toks[1];
    } else if (key == "element") {
      long n;
      if (toks.size() != 3 || !parseInt(toks[2], n) || n < 0) failAt(path, lineNo, "malformed element line '" + line + "'");
      elements.push_back({toks[1], size_t(n), {}, lineNo});
    } else if (key == "property") {
      if (elements.empty()) failAt(path, lineNo, "property before any element");
      PlyProperty prop;
      if (toks.size() == 5 && toks[1] == "list" && plyTypeSize(plyType(toks[2])) && plyTypeSize(plyType(toks[3]))) {
        prop = {toks[4], plyType(toks[3]), plyType(toks[2]), lineNo};
      } else if (toks.size() == 3 && plyTypeSize(plyType(toks[1]))) {
        prop = {toks[2], plyType(toks[1]), PlyType::Invalid, lineNo};
      } else {
        failAt(path, lineNo, "malformed property line '" + line + "'");
      }
      elements.back().properties.push_back(prop);
    } else {
      failAt(path, lineNo, "unexpected header line '" + line + "'");
    }
  }
  if (!ended) fail(path, "truncated header (no end_header)");
  if (format.empty()) fail(path, "header has no format line");
  const bool ascii = format == "ascii";
  checkPlyElementSizes(path, elements, ascii, data.size() - pos);

  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  const PlyElement* strips = nullptr;  // tristrips: only meshes read them
  for (const auto& e : elements) {
    if (e.name == "vertex") vertex = &e;
    if (e.name == "face") face = &e;
    if (e.name == "tristrips" && mesh) strips = &e;
  }
  if (!vertex) fail(path, "no vertex element");
  int coordIndex[3] = {-1, -1, -1};
  for (size_t i = 0; i < vertex->properties.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (vertex->properties[i].name == std::string(1, char('x' + c)) && !vertex->properties[i].list()) coordIndex[c] = int(i);
  if (coordIndex[0] < 0 || coordIndex[1] < 0 || coordIndex[2] < 0) fail(path, "vertex element lacks x, y, z properties");
  auto indexList = [](const PlyElement& e) {
    for (size_t i = 0; i < e.properties.size(); ++i)
      if ((e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index") && e.properties[i].list())
        return int(i);
    return -1;
  };
  const int indexProp = face ? indexList(*face) : -1;
  if (face && indexProp < 0) fail(path, "face element lacks a vertex_indices list");
  const int stripProp = strips ? indexList(*strips) : -1;
  if (strips && stripProp < 0) failAt(path, strips->headerLine, "tristrips element lacks a vertex_indices list");
  if (strips && strips->count > 0 && face && face->count > 0)
    failAt(path, strips->headerLine, "both 'face' and 'tristrips' elements have items (one or the other)");
  if (strips && strips->count == 0) strips = nullptr;
  if (strips) face = nullptr;  // an empty face element beside the strips: dropped
  counts.vertices = vertex->count;
  counts.faces = face ? face->count : 0;

  const bool bigEndian = format == "binary_big_endian";
  // ASCII: a token cursor over the body (items may run over lines; for meshes, values
  // left on an item's last line are extra values, ignored with a warning).
  size_t bodyLine = lineNo + 1, tokenLine = bodyLine;
  std::string tok;
  auto nextToken = [&]() -> bool {
    while (pos < data.size() && std::isspace(static_cast<unsigned char>(data[pos]))) bodyLine += data[pos++] == '\n';
    if (pos >= data.size()) return false;
    const size_t start = pos;
    while (pos < data.size() && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    tok.assign(data, start, pos - start);
    tokenLine = bodyLine;
    return true;
  };
  // Every call consumes a token or the scalar's bytes, or fails at the end of the data,
  // so the loops below cannot spin. The item's name is built only for a message.
  const PlyElement* current = nullptr;
  size_t item = 0;
  auto what = [&] { return current->name + " " + std::to_string(item); };
  auto failHere = [&](const std::string& msg) {
    if (ascii) failAt(path, tokenLine, msg);
    fail(path, msg);
  };
  size_t valueStart = 0;  // binary: where the last value's bytes begin
  // Extra values on an item's line, per element: count and first line.
  struct Extra { size_t items = 0, line = 0; };
  std::vector<Extra> extras(elements.size());
  auto value = [&](PlyType type) -> double {
    if (ascii) {
      if (!nextToken()) {
        size_t skipped = 0;
        for (const Extra& x : extras) skipped += x.items;
        fail(path, "truncated: file ends in " + what() +
                       (skipped ? " (" + std::to_string(skipped) + " item(s) had more values on their line than "
                                  "declared, which were skipped: PLY wants one item per line)"
                                : ""));
      }
      double v;
      if (!parseNumber(tok, v)) failAt(path, tokenLine, what() + ": cannot parse '" + tok + "' as a number");
      return v;
    }
    const size_t n = plyTypeSize(type);
    if (n > data.size() - pos) fail(path, "truncated: file ends in " + what());
    const double v = readPlyScalar(reinterpret_cast<const unsigned char*>(&data[pos]), type, bigEndian);
    valueStart = pos;
    pos += n;
    return v;
  };

  // The canonical body, written while walking (meshes only).
  std::string body;
  bool firstInItem = true;
  auto copyValue = [&](PlyType type) {  // the value just read, as it is in the file
    if (ascii) {
      if (!firstInItem) body += ' ';
      body += tok;
    } else {
      body.append(data, valueStart, plyTypeSize(type));
    }
    firstInItem = false;
  };
  auto writeInt = [&](long v) {
    if (ascii) {
      if (!firstInItem) body += ' ';
      body += std::to_string(v);
    } else {
      const int32_t i = int32_t(v);
      unsigned char b[4];
      std::memcpy(b, &i, 4);  // little-endian host, as everywhere we build
      if (bigEndian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      body.append(reinterpret_cast<const char*>(b), 4);
    }
    firstInItem = false;
  };
  auto endItem = [&] {
    if (ascii) body += '\n';
    firstInItem = true;
  };
  auto skipExtras = [&](size_t element) {
    size_t p = pos;
    while (p < data.size() && data[p] != '\n' && std::isspace(static_cast<unsigned char>(data[p]))) ++p;
    if (p >= data.size() || data[p] == '\n') return;
    Extra& x = extras[element];
    if (!x.items++) x.line = tokenLine;
    while (pos < data.size() && data[pos] != '\n') ++pos;
  };

  std::vector<char> keep;  // per property of the current element: copied to the canonical file
  size_t triangles = 0;
  std::string vertexBody, faceBody;  // OpenMesh wants the vertices first: kept apart
  for (size_t ei = 0; ei < elements.size(); ++ei) {
    const PlyElement& e = elements[ei];
    const bool isVertex = &e == vertex, isFace = &e == face, isStrips = &e == strips;
    const bool out = mesh && (isVertex || isFace || isStrips);
    keep.assign(e.properties.size(), 0);
    body.clear();
    for (size_t pi = 0; pi < e.properties.size(); ++pi) keep[pi] = out && !e.properties[pi].list();
    current = &e;
    for (item = 0; item < e.count; ++item) {
      // Faces: the index list goes first in the canonical file, so the scalars wait.
      std::string faceScalars;
      long strip[2] = {-1, -1};
      size_t stripLength = 0;
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const PlyProperty& prop = e.properties[pi];
        if (!prop.list()) {
          const double v = value(prop.type);
          if (isVertex && (int(pi) == coordIndex[0] || int(pi) == coordIndex[1] || int(pi) == coordIndex[2])) {
            if (!std::isfinite(v)) failHere("vertex " + std::to_string(item) + " has a non-finite coordinate");
            // OpenMesh reads floats; an ASCII value beyond their range fails its stream.
            if (std::abs(v) > double(std::numeric_limits<float>::max()))
              failHere("vertex " + std::to_string(item) + " has a coordinate beyond float range");
          }
          if (keep[pi]) {
            if (isFace) {
              std::swap(body, faceScalars);
              copyValue(prop.type);
              std::swap(body, faceScalars);
            } else {
              copyValue(prop.type);
            }
          }
          continue;
        }
        const bool indices = (isFace && int(pi) == indexProp) || (isStrips && int(pi) == stripProp);
        const double n = value(prop.countType);
        // A strip may hold a whole scan; the file size bounds it (OpenMesh never sees it).
        if (!(n >= 0) || n != std::floor(n) || n > (isStrips ? 4e9 : 1e6)) failHere(what() + ": invalid list length");
        // Binary: a list longer than the rest of the file fails now, not after reading it.
        if (!ascii && n * double(plyTypeSize(prop.type)) > double(data.size() - pos))
          fail(path, "truncated: " + what() + " lists " + std::to_string(size_t(n)) +
                         " values but the file ends first");
        if (isFace && indices && n < 3) failHere("face " + std::to_string(item) + " has fewer than 3 vertices");
        if (isFace && indices && mesh) writeInt(long(n));
        std::set<double> seen;
        for (size_t k = 0; k < size_t(n); ++k) {
          const double v = value(prop.type);
          if (!indices) continue;
          if (isStrips && v == -1) {  // restart: a new strip begins
            stripLength = 0;
            continue;
          }
          if (!(v >= 0 && v < double(vertex->count) && v == std::floor(v))) {
            std::ostringstream os;
            os << what() << " references vertex " << v << " but only " << vertex->count << " vertices are defined";
            failHere(os.str());
          }
          if (isFace) {
            seen.insert(v);
            if (mesh) writeInt(long(v));
            continue;
          }
          // Strip (s0 s1 s2 s3 ...) -> triangles (s0 s1 s2), (s2 s1 s3), ...: every second
          // one reversed so all keep the strip's winding. Repeated indices (degenerate
          // triangles that stitch strips together) make no triangle.
          const long c = long(v);
          if (stripLength >= 2) {
            long a = strip[0], b = strip[1];
            if (stripLength % 2) std::swap(a, b);
            if (a != b && b != c && a != c) {
              writeInt(3);
              writeInt(a);
              writeInt(b);
              writeInt(c);
              endItem();
              ++triangles;
            }
          }
          strip[0] = strip[1];
          strip[1] = c;
          ++stripLength;
        }
        if (isFace && indices && seen.size() < size_t(n)) ++counts.degenerateFaces;
      }
      if (mesh && ascii) skipExtras(ei);
      if (isFace && mesh) {
        if (ascii && !faceScalars.empty()) body += ' ';
        body += faceScalars;
      }
      if (out && !isStrips) endItem();
    }
    if (isVertex) vertexBody = std::move(body);
    if (isFace || isStrips) faceBody = std::move(body);
  }
  if (!mesh) return counts;

  // Warnings, each once with the first line concerned.
  if (warnings) {
    for (const PlyElement* e : {vertex, face, strips}) {
      if (!e) continue;
      for (const PlyProperty& p : e->properties)
        if (p.list() && !(e != vertex && (&p - e->properties.data()) == (e == face ? indexProp : stripProp)))
          warnings->push_back(path + ":" + std::to_string(p.headerLine) + ": ignored list property '" + p.name +
                              "' of element '" + e->name + "' (a mesh reads only scalars besides the face indices)");
    }
    for (size_t ei = 0; ei < elements.size(); ++ei)
      if (extras[ei].items)
        warnings->push_back(path + ":" + std::to_string(extras[ei].line) + ": " + std::to_string(extras[ei].items) +
                            " '" + elements[ei].name + "' item(s) have more values on their line than the header "
                            "declares; the extra values are ignored");
  }
  if (strips) counts.faces = triangles;
  // The canonical header: vertex and face elements only, in this order, LF line ends,
  // the index list first.
  std::string& c = *canonical;
  c = "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertex->count) + "\n";
  for (const PlyProperty& p : vertex->properties)
    if (!p.list()) c += std::string("property ") + plyTypeName(p.type) + " " + p.name + "\n";
  if (face || strips) {
    c += "element face " + std::to_string(face ? face->count : triangles) + "\n";
    c += "property list int int vertex_indices\n";
    if (face)
      for (const PlyProperty& p : face->properties)
        if (!p.list()) c += std::string("property ") + plyTypeName(p.type) + " " + p.name + "\n";
  }
  c += "end_header\n";
  c.reserve(c.size() + vertexBody.size() + faceBody.size());
  c += vertexBody;
  vertexBody = std::string();
  c += faceBody;
  return counts;
}

FileCounts prescanPly(const std::string& path) {
  std::ifstream in = openOrThrow(path, std::ios::in | std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return scanPly(path, data, nullptr, nullptr);
}

FileCounts prescanPlyMesh(const std::string& path, const std::string& data, std::string& canonical,
                          std::vector<std::string>* warnings) {
  return scanPly(path, data, &canonical, warnings);
}

FileCounts prescanStl(const std::string& path) {
  std::ifstream in = openOrThrow(path, std::ios::in | std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  FileCounts counts;
  if (size >= 84) {
    char header[84];
    in.read(header, 84);
    uint32_t n;
    std::memcpy(&n, header + 80, 4);  // little-endian, as on every platform we build on
    if (std::streamoff(84) + std::streamoff(50) * n == size) {
      counts.faces = n;
      std::vector<char> facet(50);
      for (uint32_t f = 0; f < n; ++f) {
        in.read(facet.data(), 50);
        float v[9];
        std::memcpy(v, facet.data() + 12, sizeof v);  // skip the facet normal
        for (int k = 0; k < 9; ++k)
          if (!std::isfinite(v[k]))
            fail(path, "facet " + std::to_string(f) + " vertex " + std::to_string(k / 3) +
                           " has a non-finite coordinate");
      }
      counts.vertices = 3 * size_t(n);
      return counts;
    }
    in.seekg(0);
  }
  std::string first;
  in >> first;
  if (first != "solid") {
    if (size >= 84) {
      char header[84];
      in.seekg(0);
      in.read(header, 84);
      uint32_t n;
      std::memcpy(&n, header + 80, 4);
      fail(path, "binary STL of " + std::to_string(n) + " triangles should be " +
                     std::to_string(84 + 50 * uint64_t(n)) + " bytes, file has " + std::to_string(size) +
                     " (truncated?)");
    }
    fail(path, "not an STL file (too short for binary, no 'solid' keyword)");
  }
  // ASCII: facet normal ... outer loop vertex x y z (x3) endloop endfacet ... endsolid
  in.seekg(0);
  size_t lineNo = 0, begun = 0, ended = 0, vertsInFacet = 0;
  bool endSolid = false;
  for (std::string raw; std::getline(in, raw);) {
    ++lineNo;
    requireText(path, lineNo, raw);
    const std::vector<std::string> toks = tokens(raw);
    if (toks.empty()) continue;
    if (toks[0] == "facet") {
      ++begun;
      vertsInFacet = 0;
    } else if (toks[0] == "vertex") {
      ++vertsInFacet;
      checkCoordinates(path, lineNo, toks, 1, 3, [&] {
        return "facet " + std::to_string(begun - 1) + " vertex " + std::to_string(vertsInFacet - 1);
      });
    } else if (toks[0] == "endfacet") {
      if (vertsInFacet != 3)
        failAt(path, lineNo, "facet " + std::to_string(begun - 1) + " has " + std::to_string(vertsInFacet) +
                                 " vertices, expected 3");
      ++ended;
    } else if (toks[0] == "endsolid") {
      endSolid = true;
    }
  }
  if (begun != ended || !endSolid)
    fail(path, "truncated ASCII STL: " + std::to_string(begun) + " facets begun, " + std::to_string(ended) +
                   " complete" + (endSolid ? "" : ", no 'endsolid'"));
  counts.faces = ended;
  counts.vertices = 3 * ended;
  return counts;
}

}  // namespace gt::geom::detail

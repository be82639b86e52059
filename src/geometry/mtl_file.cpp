#include "geometry/mtl_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "geometry/mesh_error.h"

namespace gt::geom {
namespace {

namespace fs = std::filesystem;

bool isSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && isSpace(s[b])) ++b;
  while (e > b && isSpace(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// The line without its comment, split into keyword and the (trimmed) rest.
bool statement(const std::string& raw, std::string& key, std::string& rest) {
  std::string line = raw.substr(0, raw.find('#'));
  line = trim(line);
  if (line.empty()) return false;
  size_t k = 0;
  while (k < line.size() && !isSpace(line[k])) ++k;
  key = line.substr(0, k);
  rest = trim(line.substr(k));
  return true;
}

std::vector<std::string> split(const std::string& s) {
  std::istringstream is(s);
  return {std::istream_iterator<std::string>(is), std::istream_iterator<std::string>()};
}

bool parseNumber(const std::string& tok, float& out) {
  errno = 0;
  char* end = nullptr;
  const float v = std::strtof(tok.c_str(), &end);
  if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

[[noreturn]] void failAt(const std::string& path, size_t line, const std::string& what) {
  throw MeshError(path + ":" + std::to_string(line) + ": " + what);
}

// map_Kd options and how many values each takes (-o, -s and -t take 1 to 3 numbers).
int optionArgs(const std::string& opt) {
  if (opt == "-o" || opt == "-s" || opt == "-t") return 3;
  if (opt == "-mm") return 2;
  if (opt == "-blendu" || opt == "-blendv" || opt == "-boost" || opt == "-texres" || opt == "-clamp" ||
      opt == "-bm" || opt == "-imfchan" || opt == "-type" || opt == "-cc")
    return 1;
  return -1;
}

// The file of a map statement: known options and their values are skipped, the rest (which
// may hold spaces) is the file name. An unknown option makes the last token the file.
std::string mapFile(const std::string& rest, std::set<std::string>& options) {
  const std::vector<std::string> toks = split(rest);
  size_t i = 0, pos = 0;  // token index and its position in `rest`
  auto advance = [&] {
    pos = rest.find(toks[i], pos) + toks[i].size();
    ++i;
  };
  while (i < toks.size() && toks[i].size() > 1 && toks[i][0] == '-') {
    const int n = optionArgs(toks[i]);
    options.insert(toks[i]);
    if (n < 0) return toks.back();
    advance();
    float v;
    if (n == 3) {
      for (int k = 0; k < 3 && i + 1 < toks.size() && parseNumber(toks[i], v); ++k) advance();
    } else {
      for (int k = 0; k < n && i + 1 < toks.size(); ++k) advance();
    }
  }
  return i < toks.size() ? trim(rest.substr(pos)) : std::string();
}

std::string readText(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  ok = in && !fs::is_directory(path, ec);
  if (!ok) return {};
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ok = !in.bad();
  return s;
}

std::string join(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<MtlMaterial> parseMtl(const std::string& path, const std::string& text,
                                  std::vector<std::string>* warnings) {
  std::vector<MtlMaterial> out;
  std::set<std::string> ignored, options;
  std::vector<bool> haveD;  // per material: d given (it wins over Tr)
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  std::istringstream in(text);
  size_t lineNo = 0;
  std::string key, rest;
  for (std::string raw; std::getline(in, raw);) {
    ++lineNo;
    if (!statement(raw, key, rest)) continue;
    if (key == "newmtl") {
      if (rest.empty()) failAt(path, lineNo, "newmtl without a name");
      out.emplace_back();
      out.back().name = rest;
      haveD.push_back(false);
      continue;
    }
    if (out.empty()) {  // statements before the first newmtl belong to no material
      ignored.insert(key + " (before newmtl)");
      continue;
    }
    MtlMaterial& m = out.back();
    if (key == "Kd") {
      const std::vector<std::string> t = split(rest);
      if (!t.empty() && (t[0] == "spectral" || t[0] == "xyz")) {
        ignored.insert("Kd " + t[0]);
        continue;
      }
      float c[3] = {0.0f, 0.0f, 0.0f};
      bool ok = (t.size() == 1 || t.size() == 3);
      for (size_t k = 0; ok && k < t.size(); ++k) ok = parseNumber(t[k], c[k]) && c[k] >= 0.0f;
      if (!ok) failAt(path, lineNo, "Kd: expected 1 or 3 non-negative numbers, got '" + rest + "'");
      if (t.size() == 1) c[1] = c[2] = c[0];
      m.kd = Imath::V3f(c[0], c[1], c[2]);
    } else if (key == "map_Kd") {
      const std::string file = mapFile(rest, options);
      if (file.empty()) failAt(path, lineNo, "map_Kd without a file name");
      std::string name = file;
      std::replace(name.begin(), name.end(), '\\', '/');  // Windows exporters
      const fs::path p(name);
      m.mapKd = (p.is_absolute() ? p : dir / p).lexically_normal().string();
      m.source = path + ":" + std::to_string(lineNo);
    } else if (key == "d" || key == "Tr") {
      std::vector<std::string> t = split(rest);
      if (!t.empty() && t[0] == "-halo") t.erase(t.begin());
      float v;
      if (t.size() != 1 || !parseNumber(t[0], v) || v < 0.0f || v > 1.0f)
        failAt(path, lineNo, key + ": expected one number in [0, 1], got '" + rest + "'");
      if (key == "d") {
        m.dissolve = v;
        haveD.back() = true;
      } else if (!haveD.back()) {
        m.dissolve = 1.0f - v;
      }
    } else {
      ignored.insert(key);
    }
  }
  if (warnings && !ignored.empty())
    warnings->push_back(path + ": ignored MTL statements: " + join(ignored) + " (only Kd, map_Kd, d and Tr are used)");
  if (warnings && !options.empty())
    warnings->push_back(path + ": ignored map_Kd options: " + join(options));
  return out;
}

ObjMaterials scanObjMaterials(const std::string& objPath, const std::string& text,
                              std::vector<std::string>* warnings) {
  ObjMaterials r;
  const fs::path dir = fs::absolute(fs::path(objPath)).parent_path();
  std::set<std::string> unknown;
  int current = -1;
  size_t lineNo = 0, vertices = 0;
  std::string key, rest;
  std::istringstream in(text);
  std::vector<long> seen;
  auto readLib = [&](const fs::path& file, size_t line) {
    const std::string path = (file.is_absolute() ? file : dir / file).lexically_normal().string();
    bool ok = false;
    const std::string mtl = readText(path, ok);
    if (!ok) {
      if (warnings)
        warnings->push_back(objPath + ":" + std::to_string(line) + ": mtllib: cannot read " + path +
                            " (its materials are missing: the shape's material is used)");
      return;
    }
    r.files.push_back(path);
    for (MtlMaterial& m : parseMtl(path, mtl, warnings)) {
      const bool dup = std::any_of(r.materials.begin(), r.materials.end(), [&](const MtlMaterial& o) { return o.name == m.name; });
      if (!dup) r.materials.push_back(std::move(m));
    }
  };
  for (std::string raw; std::getline(in, raw);) {
    ++lineNo;
    if (!statement(raw, key, rest)) continue;
    if (key == "v") {
      ++vertices;
    } else if (key == "mtllib") {
      std::error_code ec;
      if (rest.empty()) continue;
      if (fs::is_regular_file(dir / fs::path(rest), ec) || fs::path(rest).is_absolute()) {
        readLib(fs::path(rest), lineNo);  // one name, perhaps with spaces
      } else {
        for (const std::string& f : split(rest)) readLib(fs::path(f), lineNo);
      }
    } else if (key == "usemtl") {
      auto it = std::find_if(r.materials.begin(), r.materials.end(), [&](const MtlMaterial& m) { return m.name == rest; });
      current = it == r.materials.end() ? -1 : int(it - r.materials.begin());
      if (current < 0 && !r.materials.empty() && unknown.insert(rest).second && warnings)
        warnings->push_back(objPath + ":" + std::to_string(lineNo) + ": usemtl '" + rest +
                            "': no such material in the mtllib files (the shape's material is used)");
    } else if (key == "f") {
      // OpenMesh drops faces that repeat a vertex (the pre-scan counts them the same way).
      seen.clear();
      const std::vector<std::string> refs = split(rest);
      for (const std::string& ref : refs) {
        const long idx = std::strtol(ref.c_str(), nullptr, 10);
        const long v = idx < 0 ? long(vertices) + idx + 1 : idx;
        if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
      }
      if (seen.size() == refs.size()) r.faceMaterial.push_back(current);
    }
  }
  return r;
}

}  // namespace gt::geom

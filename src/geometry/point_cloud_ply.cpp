#include "geometry/point_cloud_ply.h"
#include "geometry/input_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "geometry/mesh_prescan.h"
#include "geometry/ply_scalar.h"

namespace gt::geom {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw MeshError(path + ": " + what); }

using detail::PlyType;
using detail::plyType;
using detail::plyTypeSize;

// Largest value of an unsigned/signed integer type: colours are normalised by it.
double integerMax(PlyType t) {
  switch (t) {
    case PlyType::I8: return 127.0;
    case PlyType::U8: return 255.0;
    case PlyType::I16: return 32767.0;
    case PlyType::U16: return 65535.0;
    case PlyType::I32: return 2147483647.0;
    case PlyType::U32: return 4294967295.0;
    default: return 0.0;  // floating point: already 0..1
  }
}

struct Property {
  std::string name;
  PlyType type = PlyType::Invalid, countType = PlyType::Invalid;  // countType valid for lists
  bool list() const { return countType != PlyType::Invalid; }
};
struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linearToSrgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

}  // namespace

bool plyIsPointCloud(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" || !notARegularFile(path).empty()) return false;
  std::ifstream in(path, std::ios::in | std::ios::binary);
  std::string line;
  size_t read = 0, vertices = 0;
  bool first = true;
  constexpr size_t kMaxHeader = size_t(1) << 20;
  while (read < kMaxHeader && std::getline(in, line)) {
    read += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      if (line != "ply") return false;
      first = false;
      continue;
    }
    std::istringstream ls(line);
    std::string key, name;
    size_t count = 0;
    if (!(ls >> key)) continue;
    if (key == "end_header") return vertices > 0;
    if (key != "element") continue;
    if (!(ls >> name >> count)) return false;
    if (name == "vertex") vertices = count;
    else if ((name == "face" || name == "tristrips") && count > 0) return false;
  }
  return false;
}

PointCloud readPointCloudPly(const std::string& path, std::vector<std::string>* warnings) {
  if (const std::string why = notARegularFile(path); !why.empty()) fail(path, why);
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  const std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  // Validates the whole file: after this, the header is well formed, the declared counts
  // fit the file (checked before any loop, so absurd counts fail at once), every declared
  // value is present and x, y, z are finite.
  detail::prescanPly(path);
  size_t pos = 0;
  auto nextLine = [&](std::string& line) {
    size_t end = pos;
    while (end < data.size() && data[end] != '\n') ++end;
    line.assign(reinterpret_cast<const char*>(data.data()) + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = std::min(end + 1, data.size());
    return end < data.size();
  };
  std::string line, format;
  std::vector<Element> elements;
  nextLine(line);  // "ply"
  while (nextLine(line)) {
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (key == "end_header") break;
    if (key == "format") {
      ls >> format;
    } else if (key == "element") {
      Element e;
      ls >> e.name >> e.count;
      elements.push_back(e);
    } else if (key == "property") {
      Property p;
      std::string a, b, c;
      ls >> a;
      if (a == "list") {
        ls >> b >> c >> p.name;
        p.countType = plyType(b);
        p.type = plyType(c);
      } else {
        ls >> p.name;
        p.type = plyType(a);
      }
      elements.back().properties.push_back(p);
    }
  }
  const bool ascii = format == "ascii", bigEndian = format == "binary_big_endian";

  const Element* vertex = nullptr;
  for (const auto& e : elements) {
    if (e.name == "vertex") vertex = &e;
    else if (e.count > 0 && warnings)
      warnings->push_back(path + ": ignored " + std::to_string(e.count) + " '" + e.name +
                          "' element(s): a point cloud uses only the vertices");
  }
  if (vertex->count == 0) fail(path, "no points (the vertex element is empty)");

  // Property slots: x y z nx ny nz radius red green blue.
  enum Slot { X, Y, Z, NX, NY, NZ, R, RED, GREEN, BLUE, kSlots };
  const char* names[kSlots] = {"x", "y", "z", "nx", "ny", "nz", "radius", "red", "green", "blue"};
  std::vector<int> slotOf(vertex->properties.size(), -1);
  bool present[kSlots] = {};
  for (size_t i = 0; i < vertex->properties.size(); ++i) {
    const Property& p = vertex->properties[i];
    for (int s = 0; s < kSlots; ++s)
      if (p.name == names[s] || (s >= RED && p.name == std::string("diffuse_") + names[s])) {
        if (p.list()) fail(path, "vertex property '" + p.name + "' is a list, expected a scalar");
        if (present[s]) fail(path, "vertex property '" + p.name + "' appears twice");
        slotOf[i] = s;
        present[s] = true;
      }
  }
  auto all = [&](int a, int b, int c) { return present[a] && present[b] && present[c]; };
  auto any = [&](int a, int b, int c) { return present[a] || present[b] || present[c]; };
  if (any(NX, NY, NZ) && !all(NX, NY, NZ)) fail(path, "vertex has some but not all of nx, ny, nz");
  if (any(RED, GREEN, BLUE) && !all(RED, GREEN, BLUE)) fail(path, "vertex has some but not all of red, green, blue");
  const bool hasNormals = present[NX], hasRadius = present[R], hasColors = present[RED];

  PointCloud cloud;
  cloud.name = path;
  const size_t n = vertex->count;  // the pre-scan checked the file holds all of them
  cloud.positions.resize(n);
  if (hasNormals) cloud.normals.resize(n);
  if (hasRadius) cloud.radii.resize(n);
  if (hasColors) cloud.colors.resize(n);

  std::istringstream body(ascii ? std::string(data.begin() + pos, data.end()) : std::string());
  auto value = [&](PlyType type) -> double {
    if (ascii) {
      std::string tok;
      body >> tok;
      return std::strtod(tok.c_str(), nullptr);
    }
    const double v = detail::readPlyScalar(&data[pos], type, bigEndian);
    pos += plyTypeSize(type);
    return v;
  };
  auto skipElement = [&](const Element& e) {
    for (size_t item = 0; item < e.count; ++item)
      for (const Property& p : e.properties) {
        if (!p.list()) {
          value(p.type);
          continue;
        }
        const size_t len = size_t(value(p.countType));
        for (size_t k = 0; k < len; ++k) value(p.type);
      }
  };
  for (const auto& e : elements) {
    if (&e != vertex) {
      // Elements after the vertices carry nothing we use; skip those before them.
      if (&e < vertex) skipElement(e);
      continue;
    }
    double v[kSlots] = {};
    for (size_t item = 0; item < n; ++item) {
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& p = e.properties[pi];
        if (p.list()) {
          const size_t len = size_t(value(p.countType));
          for (size_t k = 0; k < len; ++k) value(p.type);
          continue;
        }
        const double x = value(p.type);
        if (slotOf[pi] < 0) continue;
        v[slotOf[pi]] = x;
        if (!std::isfinite(x))
          fail(path, "vertex " + std::to_string(item) + ": property '" + p.name + "' is not finite");
        if (slotOf[pi] >= RED) {
          const double m = integerMax(p.type);
          const double c = m > 0.0 ? x / m : x;
          if (c < 0.0 || c > 1.0)
            fail(path, "vertex " + std::to_string(item) + ": colour '" + p.name + "' = " + std::to_string(x) +
                           " is outside 0..1" + (m > 0.0 ? "" : " (float colours are 0..1)"));
          v[slotOf[pi]] = c;
        }
      }
      cloud.positions[item] = Imath::V3f{float(v[X]), float(v[Y]), float(v[Z])};
      if (!std::isfinite(cloud.positions[item].x) || !std::isfinite(cloud.positions[item].y) ||
          !std::isfinite(cloud.positions[item].z))
        fail(path, "vertex " + std::to_string(item) + ": position overflows float");
      if (hasNormals) {
        const Imath::V3f nrm{float(v[NX]), float(v[NY]), float(v[NZ])};
        const float len = nrm.length();
        if (!(len > 1e-12f) || !std::isfinite(len))
          fail(path, "vertex " + std::to_string(item) +
                         ": normal is zero (use \"normals\": \"estimate\" to estimate normals from the points)");
        cloud.normals[item] = nrm / len;
      }
      if (hasRadius) {
        if (!(v[R] > 0.0) || !std::isfinite(float(v[R])))
          fail(path, "vertex " + std::to_string(item) + ": radius " + std::to_string(v[R]) + " is not > 0");
        cloud.radii[item] = float(v[R]);
      }
      if (hasColors)
        cloud.colors[item] = Imath::V3f(srgbToLinear(float(v[RED])), srgbToLinear(float(v[GREEN])),
                                        srgbToLinear(float(v[BLUE])));
    }
    break;  // nothing after the vertices is needed
  }
  return cloud;
}

void writePointCloudPly(const PointCloud& cloud, const std::string& path) {
  const size_t n = cloud.size();
  const bool normals = !cloud.normals.empty(), radii = !cloud.radii.empty(), colors = cloud.hasColors();
  if ((normals && cloud.normals.size() != n) || (radii && cloud.radii.size() != n) ||
      (colors && cloud.colors.size() != n))
    fail(path, "cannot write point cloud '" + cloud.name + "': attribute counts differ from the point count");
  std::ofstream out(path, std::ios::out | std::ios::binary | std::ios::trunc);
  if (!out) fail(path, std::string("cannot create file (") + std::strerror(errno) + ")");
  out << "ply\nformat binary_little_endian 1.0\ncomment written by gabortrace\n"
      << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out << "property float nx\nproperty float ny\nproperty float nz\n";
  if (radii) out << "property float radius\n";
  if (colors) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "end_header\n";
  std::vector<char> record;
  // Little-endian floats: every platform this builds on (x86-64, aarch64) is little-endian.
  auto put = [&](float f) {
    char b[4];
    std::memcpy(b, &f, 4);
    record.insert(record.end(), b, b + 4);
  };
  for (size_t i = 0; i < n; ++i) {
    record.clear();
    const auto& p = cloud.positions[i];
    put(p.x), put(p.y), put(p.z);
    if (normals) put(cloud.normals[i].x), put(cloud.normals[i].y), put(cloud.normals[i].z);
    if (radii) put(cloud.radii[i]);
    if (colors)
      for (float c : {cloud.colors[i].x, cloud.colors[i].y, cloud.colors[i].z})
        record.push_back(char(uint8_t(std::lround(linearToSrgb(c) * 255.0f))));
    out.write(record.data(), std::streamsize(record.size()));
  }
  out.flush();
  if (!out) fail(path, "write error");
}

}  // namespace gt::geom

#include "geometry/mesh_loader.h"
#include "geometry/input_file.h"

// OpenMesh wants its IO headers before the kernel headers.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "geometry/mesh_normalise.h"
#include "geometry/mesh_prescan.h"
#include "geometry/srgb.h"
#include "geometry/mesh_validate.h"

namespace gt::geom {
namespace {

struct OmTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3f;
  using Normal = OpenMesh::Vec3f;
  using TexCoord2D = OpenMesh::Vec2f;
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<OmTraits>;

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// OpenMesh reports problems only on its own log streams (std::cerr by default).
// Redirect them into a string while reading so the messages end up in our error
// text instead of interleaved on stderr. The streams are global: one reader at a time.
class OpenMeshLogCapture {
 public:
  // OpenMesh's streams are redirected by swapping their stream buffers, not with
  // connect()/disconnect(): disconnect() forgets its target without deleting it, which
  // leaked four allocations per mesh load under LeakSanitizer.
  OpenMeshLogCapture() : lock_(mutex()) {
    errBuf_ = omerr().rdbuf(text_.rdbuf());
    logBuf_ = omlog().rdbuf(text_.rdbuf());
  }
  ~OpenMeshLogCapture() {
    omerr().flush();
    omlog().flush();
    omerr().rdbuf(errBuf_);
    omlog().rdbuf(logBuf_);
  }
  // The captured messages on one line, de-duplicated ("a; b").
  std::string text() {
    omerr().flush();
    omlog().flush();
    std::istringstream is(text_.str());
    std::vector<std::string> lines;
    for (std::string l; std::getline(is, l);) {
      while (!l.empty() && std::isspace(static_cast<unsigned char>(l.back()))) l.pop_back();
      if (!l.empty() && std::find(lines.begin(), lines.end(), l) == lines.end()) lines.push_back(l);
    }
    std::string out;
    for (const auto& l : lines) out += (out.empty() ? "" : "; ") + l;
    return out;
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::ostringstream text_;
  std::streambuf* errBuf_ = nullptr;
  std::streambuf* logBuf_ = nullptr;
};

[[noreturn]] void fail(const std::string& path, const std::string& what, const std::string& log) {
  throw MeshError(path + ": " + what + (log.empty() ? "" : " (OpenMesh: " + log + ")"));
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) throw MeshError(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw MeshError(path + ": read error");
  return bytes;
}

// An input stream over a string in memory without copying it (istringstream would), with
// the seeking OpenMesh's readers use (the OBJ reader reads twice, the PLY reader seeks to
// the binary body).
class MemoryStreamBuf : public std::streambuf {
 public:
  explicit MemoryStreamBuf(std::string& s) { setg(s.data(), s.data(), s.data() + s.size()); }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override {
    if (!(which & std::ios_base::in)) return pos_type(off_type(-1));
    const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
    const off_type target = base + off;
    if (target < 0 || target > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + target, egptr());
    return pos_type(target);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }
};

// Per-corner uvs of each polygon, recorded before triangulation: OpenMesh's
// triangulate() copies face properties to the new triangles but fills the new
// halfedges' texcoords from an arbitrary neighbour, so corner uvs are looked up by
// (original polygon, vertex) instead.
struct CornerUvs {
  OpenMesh::FPropHandleT<int> polygon;
  std::vector<std::vector<std::pair<int, OpenMesh::Vec2f>>> uvs;  // per polygon: (vertex, uv)

  void record(OmMesh& om) {
    om.add_property(polygon);
    uvs.resize(om.n_faces());
    for (auto fh : om.faces()) {
      om.property(polygon, fh) = fh.idx();
      for (auto heh : om.fh_range(fh))
        uvs[fh.idx()].emplace_back(om.to_vertex_handle(heh).idx(), om.texcoord2D(heh));
    }
  }
  OpenMesh::Vec2f lookup(const OmMesh& om, OpenMesh::FaceHandle fh, OpenMesh::VertexHandle vh) const {
    for (const auto& c : uvs[om.property(polygon, fh)])
      if (c.first == vh.idx()) return c.second;
    return OpenMesh::Vec2f(0.0f, 0.0f);  // unreachable: triangles only reuse polygon corners
  }
};

// Converts the triangulated OpenMesh mesh, splitting vertices whose corners carry
// different uvs (OBJ and PLY may store uvs per face corner).
TriangleMesh convert(const OmMesh& om, const CornerUvs* cornerUvs, bool vertexUvs, bool normals, bool colors) {
  TriangleMesh m;
  m.positions.reserve(om.n_vertices());
  // For each OpenMesh vertex: the output vertices made from it, with their uv.
  std::vector<std::vector<std::pair<OpenMesh::Vec2f, uint32_t>>> copies(om.n_vertices());
  auto emit = [&](OpenMesh::VertexHandle vh, const OpenMesh::Vec2f& uv) -> uint32_t {
    auto& list = copies[vh.idx()];
    for (const auto& c : list)
      if (c.first == uv) return c.second;
    const uint32_t index = uint32_t(m.positions.size());
    const auto& p = om.point(vh);
    m.positions.emplace_back(p[0], p[1], p[2]);
    if (normals) {
      const auto& n = om.normal(vh);
      m.normals.emplace_back(n[0], n[1], n[2]);
    }
    // Files store OpenGL-style uvs (v up); the renderer uses glTF's (v down).
    if (cornerUvs || vertexUvs) m.uvs.emplace_back(uv[0], 1.0f - uv[1]);
    if (colors) {  // 8-bit sRGB-encoded, as exporters (and Blender) write them
      const auto& c = om.color(vh);
      m.colors.emplace_back(srgbToLinear(c[0] / 255.0f), srgbToLinear(c[1] / 255.0f), srgbToLinear(c[2] / 255.0f), 1.0f);
    }
    list.emplace_back(uv, index);
    return index;
  };
  m.indices.reserve(om.n_faces() * 3);
  for (auto fh : om.faces()) {
    for (auto heh : om.fh_range(fh)) {
      const auto vh = om.to_vertex_handle(heh);
      OpenMesh::Vec2f uv(0.0f, 0.0f);
      if (cornerUvs) uv = cornerUvs->lookup(om, fh, vh);
      else if (vertexUvs) uv = om.texcoord2D(vh);
      m.indices.push_back(emit(vh, uv));
    }
  }
  return m;
}

}  // namespace

bool isMeshFileExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl";
}

TriangleMesh loadMesh(const std::string& path, const MeshLoadOptions& options,
                      std::vector<std::string>* warnings) {
  return loadMeshFile(path, options, warnings).mesh;
}

MeshFile loadMeshFile(const std::string& path, const MeshLoadOptions& options,
                      std::vector<std::string>* warnings) {
  const std::string ext = lowerExtension(path);
  if (!isMeshFileExtension(path))
    throw MeshError(path + ": unknown mesh file extension '" + ext + "' (expected .obj, .ply, .off or .stl)");
  if (const std::string why = notARegularFile(path); !why.empty()) throw MeshError(path + ": " + why);

  // Text formats are normalised in memory (mesh_normalise.h, and the PLY scan's canonical
  // file) and OpenMesh reads that (ASCII OFF as PLY, see offToPly); STL and binary OFF
  // are read from the file (OpenMesh detects binary OFF only when it opens the file).
  bool fromFile = ext == ".stl";
  std::string readAs = ext.substr(1);  // the format OpenMesh reads from memory
  const bool stl = fromFile;
  std::string content;
  detail::FileCounts declared;
  ObjMaterials objMaterials;
  if (stl) {
    declared = detail::prescanStl(path);
  } else {
    std::string bytes = readFile(path);
    if (ext == ".obj") {
      std::string text = detail::normaliseObj(detail::decodeText(path, std::move(bytes)));
      declared = detail::prescanObj(path, text);
      content = detail::fixObjTexcoords(path, std::move(text), declared.texcoords, declared.facesWithUv,
                                        declared.facesWithoutUv, declared.firstFaceWithoutUvLine, warnings);
      // (A second pass over the text: skipped for the many files without materials.)
      if (options.readMaterials && content.find("usemtl") != std::string::npos)
        objMaterials = scanObjMaterials(path, content, warnings);
    } else if (ext == ".off") {
      if (detail::isBinaryOff(bytes)) {
        declared = detail::prescanOffBinary(path, bytes);
        fromFile = true;
      } else {
        content = detail::normaliseOff(detail::decodeText(path, std::move(bytes)));
        declared = detail::prescanOff(path, content);
        content = detail::offToPly(path, content);
        readAs = "ply";
      }
    } else {
      declared = detail::prescanPlyMesh(path, bytes, content, warnings);
    }
  }

  OmMesh om;
  om.request_vertex_normals();
  om.request_vertex_texcoords2D();
  om.request_halfedge_texcoords2D();
  om.request_vertex_colors();
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexTexCoord | OpenMesh::IO::Options::FaceTexCoord |
                              OpenMesh::IO::Options::VertexColor;
  if (!options.faceted) opt += OpenMesh::IO::Options::VertexNormal;
  std::string log;
  {
    OpenMeshLogCapture capture;
    bool ok = false;
    try {
      if (fromFile) {
        ok = OpenMesh::IO::read_mesh(om, path, opt);
      } else {
        MemoryStreamBuf buf(content);
        std::istream in(&buf);
        ok = OpenMesh::IO::read_mesh(om, in, readAs, opt);
      }
    } catch (const std::bad_alloc&) {  // a count the prescan did not catch, taken at face value
      fail(path, "cannot read mesh: it claims more elements than fit in memory (corrupt counts?)", capture.text());
    } catch (const std::length_error&) {
      fail(path, "cannot read mesh: it claims an impossible number of elements (corrupt counts?)", capture.text());
    }
    log = capture.text();
    if (!ok) fail(path, "cannot read mesh (malformed or truncated file)", log);
  }
  content = std::string();
  // OpenMesh duplicates vertices to add non-manifold faces, so it may hold more
  // vertices than the file; fewer means it stopped early.
  const bool countsKnown = declared.vertices > 0 || declared.faces > 0;
  if (countsKnown && !stl && om.n_vertices() < declared.vertices)
    fail(path, "file declares " + std::to_string(declared.vertices) + " vertices but only " +
                   std::to_string(om.n_vertices()) + " could be read (truncated or malformed)", log);
  if (countsKnown) {
    const size_t expected = declared.faces - declared.degenerateFaces;
    if (om.n_faces() < expected && !stl)
      fail(path, "file declares " + std::to_string(declared.faces) + " faces but only " +
                     std::to_string(om.n_faces()) + " could be read (truncated file or invalid face indices)",
           log);
    if (warnings && declared.degenerateFaces)
      warnings->push_back(path + ": dropped " + std::to_string(declared.degenerateFaces) +
                          " face(s) that repeat a vertex");
    if (warnings && stl && om.n_faces() < declared.faces)
      warnings->push_back(path + ": dropped " + std::to_string(declared.faces - om.n_faces()) +
                          " degenerate facet(s)");
  }
  if (om.n_faces() == 0) fail(path, om.n_vertices() == 0 ? "empty mesh (no vertices, no faces)" : "no triangles", log);
  if (warnings && om.n_vertices() > declared.vertices && declared.vertices > 0 && !stl)
    warnings->push_back(path + ": " + std::to_string(om.n_vertices() - declared.vertices) +
                        " vertices duplicated to add non-manifold faces");

  // STL stores only facet normals, and OpenMesh's STL reader reports options it did
  // not read; trust only what the other formats say they found.
  const bool fileNormals = !stl && opt.vertex_has_normal();
  const bool cornerUvs = !stl && opt.face_has_texcoord();
  const bool vertexUvs = !stl && !cornerUvs && opt.vertex_has_texcoord();
  CornerUvs corners;
  if (cornerUvs) corners.record(om);
  // Face materials: OpenMesh adds the faces in file order, so face i is the i-th face the
  // scan kept, provided the counts agree; the index survives triangulation as a property.
  const bool anyMaterial = std::any_of(objMaterials.faceMaterial.begin(), objMaterials.faceMaterial.end(),
                                       [](int m) { return m >= 0; });
  bool faceMaterials = anyMaterial && objMaterials.faceMaterial.size() == om.n_faces();
  if (anyMaterial && !faceMaterials && warnings)
    warnings->push_back(path + ": MTL materials ignored: OpenMesh kept " + std::to_string(om.n_faces()) +
                        " faces of the " + std::to_string(objMaterials.faceMaterial.size()) +
                        " the file has, so faces cannot be matched to their usemtl");
  OpenMesh::FPropHandleT<int> faceMaterial;
  if (faceMaterials) {
    om.add_property(faceMaterial);
    for (auto fh : om.faces()) om.property(faceMaterial, fh) = objMaterials.faceMaterial[fh.idx()];
  }
  om.triangulate();
  std::vector<int> triangleMaterial;
  if (faceMaterials) {
    triangleMaterial.reserve(om.n_faces());
    for (auto fh : om.faces()) triangleMaterial.push_back(om.property(faceMaterial, fh));
  }
  const bool normals = !options.faceted && fileNormals;
  const bool colors = !stl && opt.vertex_has_color();  // vertex colours become the albedo's tint
  TriangleMesh mesh = convert(om, cornerUvs ? &corners : nullptr, vertexUvs, normals, colors);
  mesh.name = path;
  // Averaging across a cube's edges would tilt its shading normals away from the
  // viewer and leave dark wedges: computed normals stay sharp beyond the crease angle.
  if (!options.faceted && !fileNormals && options.computeNormals && options.creaseAngle > 0.0f)
    computeCreaseNormals(mesh, options.creaseAngle);
  const std::vector<uint32_t> before = faceMaterials ? mesh.indices : std::vector<uint32_t>();
  validateMesh(mesh, warnings);
  MeshFile file;
  if (faceMaterials) {
    // validateMesh drops degenerate triangles and keeps the others in order; a dropped
    // triangle never equals a kept one (it repeats an index or has no area), so walking
    // both lists in step finds the survivors.
    size_t kept = 0;
    for (size_t t = 0; t < before.size() / 3; ++t)
      if (kept < mesh.triangleCount() && std::equal(&before[3 * t], &before[3 * t] + 3, &mesh.indices[3 * kept]))
        file.triangleMaterial.push_back(triangleMaterial[t]), ++kept;
    file.materials = std::move(objMaterials.materials);
  }
  file.materialFiles = std::move(objMaterials.files);
  file.mesh = std::move(mesh);
  return file;
}

}  // namespace gt::geom

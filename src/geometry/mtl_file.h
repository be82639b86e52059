// Wavefront MTL materials and the OBJ statements that use them (`mtllib`, `usemtl`):
// only what a path tracer's base colour needs (Kd, map_Kd, d / Tr); every other MTL
// statement is named in one warning per file.
#pragma once
#include <Imath/ImathVec.h>

#include <cstddef>
#include <string>
#include <vector>

namespace gt::geom {

struct MtlMaterial {
  std::string name;
  Imath::V3f kd{0.8f, 0.8f, 0.8f};  // diffuse colour as written (linear), 0.8 grey if absent
  std::string mapKd;                // absolute path of the map_Kd image, empty = none
  std::string source;               // "<mtl file>:<line>" of the map_Kd statement, for messages
  float dissolve = 1.0f;            // d (or 1 - Tr): opacity
};

// Parses the text of the MTL file `path` (texture paths are made relative to its folder).
// Throws MeshError ("<path>:<line>: ...") for a malformed Kd, d or Tr or a map_Kd without a
// file. Appends to `warnings`: one message naming the ignored statements, one naming the
// ignored map_Kd options (-s, -o, -bm, ...).
std::vector<MtlMaterial> parseMtl(const std::string& path, const std::string& text,
                                  std::vector<std::string>* warnings);

// The materials of an OBJ file and which one each face statement uses.
struct ObjMaterials {
  std::vector<MtlMaterial> materials;  // from every mtllib, in order (the first of a name wins)
  // Per face statement OpenMesh keeps (faces repeating a vertex are skipped, as OpenMesh
  // drops them), in file order: index into materials, or -1 (before any usemtl, or an
  // unknown name).
  std::vector<int> faceMaterial;
  std::vector<std::string> files;  // the MTL files read
};

// Scans OBJ text (normalised: one statement per line, line numbers the user's) for
// mtllib (paths relative to the OBJ's folder; a name with spaces is tried whole first),
// usemtl and f. A missing MTL file or an unknown usemtl name is a warning naming the OBJ
// line; malformed MTL content throws MeshError.
ObjMaterials scanObjMaterials(const std::string& objPath, const std::string& text,
                              std::vector<std::string>* warnings);

}  // namespace gt::geom

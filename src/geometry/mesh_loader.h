// Triangle meshes from OBJ, PLY, OFF and STL files through OpenMesh: polygons are
// triangulated by OpenMesh, vertex normals computed with a crease angle when the file
// has none (geometry/crease_normals.h), uvs kept when present (per-corner uvs split
// vertices along seams).
#pragma once
#include <string>
#include <vector>

#include "geometry/crease_normals.h"
#include "geometry/mesh_error.h"
#include "geometry/mtl_file.h"
#include "geometry/triangle_mesh.h"

namespace gt::geom {

struct MeshLoadOptions {
  bool faceted = false;  // drop vertex normals (the file's and computed ones): flat shading
  bool computeNormals = true;  // compute normals when the file has none
  // Faces meeting at more than this (degrees) keep a sharp edge in the computed normals;
  // <= 0 computes none (faceted). Normals stored in the file are used as they are.
  float creaseAngle = kDefaultCreaseAngle;
  bool readMaterials = true;  // OBJ: read mtllib / usemtl (loadMeshFile)
};

// True for the extensions loadMesh reads: .obj .ply .off .stl (case-insensitive).
bool isMeshFileExtension(const std::string& path);

// Reads a mesh file. Throws MeshError with a message naming the file and, where
// known, the line / vertex / face at fault: unreadable or missing file, unknown
// extension, malformed or truncated data, out-of-range indices, non-finite values,
// no triangles. Recoverable problems (degenerate faces dropped, non-manifold faces
// split off by OpenMesh, repaired normals) append a message to `warnings` if given.
// The result has passed validateMesh; its name is `path`.
TriangleMesh loadMesh(const std::string& path, const MeshLoadOptions& options = {},
                      std::vector<std::string>* warnings = nullptr);

// A mesh file with its OBJ materials (mtl_file.h): `triangleMaterial` gives, per triangle
// of `mesh`, an index into `materials` or -1 (no material: the shape's). Both are empty
// for other formats and for an OBJ without usable materials (when OpenMesh kept a
// different number of faces than the OBJ has, a warning says the materials are ignored).
struct MeshFile {
  TriangleMesh mesh;
  std::vector<MtlMaterial> materials;
  std::vector<int> triangleMaterial;
  std::vector<std::string> materialFiles;  // MTL files read
};
MeshFile loadMeshFile(const std::string& path, const MeshLoadOptions& options = {},
                      std::vector<std::string>* warnings = nullptr);

}  // namespace gt::geom

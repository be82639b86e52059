// Checks every mesh before the renderer sees it, whatever produced it (files, glTF,
// built-in shapes): fatal problems throw MeshError, recoverable ones are repaired and
// reported as warnings.
#pragma once
#include <string>
#include <vector>

#include "geometry/mesh_error.h"
#include "geometry/triangle_mesh.h"

namespace gt::geom {

// Throws MeshError ("<mesh.name>: ...") for: index count not a multiple of 3, an index
// out of range, a non-finite position/normal/uv/tangent, attribute arrays whose size is
// neither 0 nor positions.size(), no triangles left.
// Repairs, with one warning per kind of repair appended to `warnings` (if given):
// degenerate triangles (repeated index or zero area) are dropped; normals are
// renormalised and zero-length ones replaced by the area-weighted face normal;
// tangents are renormalised and their handedness snapped to +-1.
void validateMesh(TriangleMesh& mesh, std::vector<std::string>* warnings = nullptr);

}  // namespace gt::geom

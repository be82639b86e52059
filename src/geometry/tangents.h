// Per-vertex tangents for normal mapping when a file has none, following the rules of
// MikkTSpace (Mikkelsen 2008), the algorithm glTF 2.0 (3.7.2.1) tells clients to use:
// each triangle's tangent is the direction of increasing u from its uv gradient,
// projected onto the vertex normal's plane and weighted by the corner angle; corners
// whose triangles disagree on the handedness (mirrored uvs) get separate vertices.
// This is our own implementation of those rules, not the reference code: results
// agree with MikkTSpace on ordinary meshes, and may differ in the last bits and where
// MikkTSpace merges degenerate-uv triangles with neighbours.
#pragma once
#include "geometry/triangle_mesh.h"

namespace gt::geom {

// Fills mesh.tangents (xyz unit, w = +-1 handedness with bitangent = w cross(n, t)
// pointing towards decreasing v, the glTF convention of TriangleMesh). Needs normals
// and uvs; does nothing without them. Vertices are split where handedness differs.
void generateTangents(TriangleMesh& mesh);

}  // namespace gt::geom

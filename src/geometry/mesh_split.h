// Splitting one mesh into several by a per-triangle group id (an OBJ's usemtl groups,
// one mesh per material), each keeping only the vertices its triangles use.
#pragma once
#include <utility>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace gt::geom {

// One (group, mesh) per distinct value of `group` (one per triangle), in increasing group
// order; every per-vertex attribute is carried over. A single group returns the mesh whole.
std::vector<std::pair<int, TriangleMesh>> splitByTriangleGroup(const TriangleMesh& mesh,
                                                               const std::vector<int>& group);

}  // namespace gt::geom

// Vertex normals for meshes whose file has none, kept sharp across creases: a corner's
// normal averages only the faces around its vertex whose normal lies within the crease
// angle of its own face's normal, so an 8-vertex cube gets its six face normals back
// instead of averaged corner normals that face away from the viewer.
#pragma once
#include "geometry/triangle_mesh.h"

namespace gt::geom {

// The default of the scene option `crease_angle`, in degrees (as Blender's auto smooth).
inline constexpr float kDefaultCreaseAngle = 30.0f;

// Fills mesh.normals (one per vertex, unit length) and splits vertices where corners of
// one vertex get different normals; positions, uvs and tangents are copied to the new
// vertices and indices rewritten. Vertices are matched by position (so uv seams do not
// break the smoothing). Face normals are weighted by the corner angle (Thürmer and
// Wüthrich 1998), which makes the result independent of how polygons were triangulated.
// creaseDegrees <= 0 gives every corner its face normal (faceted); >= 180 smooths
// everything. Degenerate (zero-area) triangles contribute nothing.
void computeCreaseNormals(TriangleMesh& mesh, float creaseDegrees);

}  // namespace gt::geom

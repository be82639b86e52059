// Built-in shapes as triangle meshes, in object space, with unit normals, uvs and
// tangents in the conventions of triangle_mesh.h (uv (0,0) = top-left of the image,
// a texture appears upright seen from the normal side; bitangent = w * cross(N, T)
// points towards decreasing v). Triangles wind counter-clockwise seen from the side the
// normal points to. Place them with Shape::objectToWorld.
#pragma once
#include "geometry/triangle_mesh.h"

namespace gt::geom {

// UV sphere centred at the origin, poles on the Y axis. `segments` >= 3 around the
// equator, segments/2 (>= 2) rings pole to pole. u = longitude / 2pi (from +X towards
// -Z), v = 0 at the north pole (+Y) to 1 at the south pole (-Y). Throws
// std::invalid_argument for radius <= 0, non-finite radius or segments < 3.
TriangleMesh makeSphere(float radius = 1.0f, int segments = 64);

// Rectangle in the XY plane centred at the origin, normal +Z, of size sx by sy
// (default: unit square [-0.5,0.5]^2). uv (0,0) at (-sx/2,+sy/2), (1,1) at (+sx/2,-sy/2).
TriangleMesh makeQuad(float sx = 1.0f, float sy = 1.0f);

// Axis-aligned box centred at the origin with edge lengths sx, sy, sz (default unit
// cube [-0.5,0.5]^3): 6 faces of 4 vertices each, so normals are flat per face and
// every face has its own uv square.
TriangleMesh makeBox(float sx = 1.0f, float sy = 1.0f, float sz = 1.0f);

// Disk in the XY plane centred at the origin, normal +Z, `segments` >= 3 around.
// Planar uvs as for the quad: (0,0) at (-r,+r), (1,1) at (r,-r).
TriangleMesh makeDisk(float radius = 1.0f, int segments = 64);

}  // namespace gt::geom

// Polygonising implicit surfaces: a triangle mesh of the zero set, for comparisons with
// the traced surface (tests, benchmark) and for export.
#pragma once
#include "geometry/implicit_surface.h"
#include "geometry/triangle_mesh.h"

namespace gt::geom {

// Marching tetrahedra over a regular grid covering surface.bounds() (plus one cell),
// `resolution` cells along its longest side (cubic cells). Each cube is split into six
// tetrahedra around its main diagonal (the Kuhn split, the same in every cube, so
// neighbouring cells share faces and the mesh is watertight without the ambiguous cases
// of marching cubes). Edge vertices are interpolated linearly, then moved onto the
// surface by up to two Newton steps along the gradient (limited to a cell); normals are
// the normalised field gradient; triangles wind counter-clockwise seen from outside.
// Throws std::invalid_argument for resolution outside [2, 1024] or an empty surface.
TriangleMesh tessellate(const ImplicitSurface& surface, int resolution);

}  // namespace gt::geom

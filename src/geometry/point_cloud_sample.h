// Point clouds sampled from triangle meshes: the input of the point-cloud example
// scenes and of the tests that compare a cloud with the mesh it came from.
#pragma once
#include <cstdint>

#include "geometry/mesh_error.h"
#include "geometry/point_cloud.h"
#include "geometry/triangle_mesh.h"

namespace gt::geom {

// `count` points spread evenly by area over `mesh` (blue noise): 4 x count stratified
// candidates -- the i-th in the triangle where the area CDF reaches (i + shift) / total
// (systematic sampling: each triangle gets its area's share within one), placed in it
// by a Kronecker (R2) sequence -- thinned to `count` by weighted sample elimination
// (Yuksel 2015), which removes the most crowded candidates first. Above 1 million
// points the candidates are returned as they are. Normals are the mesh's interpolated
// vertex normals (its face normals where it has none). Radii are left empty
// (estimateRadii). Deterministic for a given mesh, count and seed.
// Throws MeshError when count is 0 or the mesh has no area.
PointCloud samplePointCloud(const TriangleMesh& mesh, std::size_t count, uint64_t seed = 0);

}  // namespace gt::geom

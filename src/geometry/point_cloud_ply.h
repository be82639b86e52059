// PLY point clouds: reading oriented points (positions, optional normals, radii and
// colours) and writing them as binary PLY. Read by hand rather than through OpenMesh:
// OpenMesh's PLY reader reads custom properties such as the radius from ASCII files
// only (OpenMesh 9, IO::Options::Custom), and its writer cannot add them either. The
// file is first validated by the mesh pre-scan (detail::prescanPly: header grammar,
// every value against the file size or token stream, finite x/y/z), so the reader here
// never runs off the end of a malformed file.
#pragma once
#include <string>
#include <vector>

#include "geometry/mesh_error.h"
#include "geometry/point_cloud.h"

namespace gt::geom {

// Reads the vertices of a PLY file (ASCII or binary, either byte order) as points:
// x y z (required), nx ny nz (all three or none), radius (optional), red green blue
// (optional: integer types normalised by their maximum, floats taken as 0..1; all are
// sRGB-encoded and converted to linear). Faces are ignored with a warning. Normals and
// radii not in the file are left empty (see point_cloud_estimate.h to fill them).
// Throws MeshError naming the file (and the vertex) for a missing/unreadable file,
// malformed or truncated data, non-finite values, zero normals, radii <= 0, colours
// outside 0..1, or no points. The cloud's name is `path`.
PointCloud readPointCloudPly(const std::string& path, std::vector<std::string>* warnings = nullptr);

// True when `path` is named *.ply (any case) and has a PLY header declaring vertices and no faces (no "face" or
// "tristrips" element with items): such a file is a point cloud, and mesh-file callers
// (a mesh given to `gabortrace render`, a scene's "mesh" shape) render it as one. Reads
// only the header, up to 1 MiB; false for anything else, including a malformed header,
// which the mesh loader then reports.
bool plyIsPointCloud(const std::string& path);

// Writes `cloud` as binary little-endian PLY: float x y z, then float nx ny nz and
// float radius when present, then uchar red green blue (linear -> sRGB) when present.
// Writes `path` directly; callers wanting an atomic replacement write to a temporary
// file (gt::io::writeAtomically). Throws MeshError on an inconsistent cloud or I/O failure.
void writePointCloudPly(const PointCloud& cloud, const std::string& path);

}  // namespace gt::geom

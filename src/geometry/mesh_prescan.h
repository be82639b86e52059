// Pre-scans of mesh files before OpenMesh reads them. OpenMesh silently drops what it
// cannot parse (a "nan" coordinate, an out-of-range face index, a truncated tail) and
// only prints to its log, so these scans find such errors with the line and element
// at fault, and return the element counts the file declares so the loader can check
// that OpenMesh read all of it. They validate; they do not build meshes.
#pragma once
#include <cstddef>
#include <string>

namespace gt::geom::detail {

struct FileCounts {
  std::size_t vertices = 0;
  std::size_t faces = 0;            // polygons as written in the file
  std::size_t degenerateFaces = 0;  // faces repeating a vertex: OpenMesh drops them
};

// Each throws MeshError ("<path>:<line>: ..." or "<path>: ...") on malformed input.
FileCounts prescanObj(const std::string& path);
FileCounts prescanOff(const std::string& path);  // ASCII OFF; binary OFF: header counts only
// PLY (ASCII and binary): also refuses, before reading the body, elements with items but
// no properties and counts the file is too small to hold (shared by the point-cloud reader).
FileCounts prescanPly(const std::string& path);
FileCounts prescanStl(const std::string& path);  // ASCII or binary (size-checked)

}  // namespace gt::geom::detail

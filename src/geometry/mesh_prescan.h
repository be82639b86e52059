// Pre-scans of mesh files before OpenMesh reads them. OpenMesh silently drops what it
// cannot parse (a "nan" coordinate, an out-of-range face index, a truncated tail) and
// only prints to its log, so these scans find such errors with the line and element
// at fault, and return the element counts the file declares so the loader can check
// that OpenMesh read all of it. They validate; they do not build meshes.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace gt::geom::detail {

struct FileCounts {
  std::size_t vertices = 0;
  std::size_t faces = 0;            // polygons as written in the file
  std::size_t degenerateFaces = 0;  // faces repeating a vertex: OpenMesh drops them
  // OBJ: `vt` lines, faces with and without uvs (see fixObjTexcoords in mesh_normalise.h).
  std::size_t texcoords = 0, facesWithUv = 0, facesWithoutUv = 0, firstFaceWithoutUvLine = 0;
};

// Each throws MeshError ("<path>:<line>: ..." or "<path>: ...") on malformed input. The
// text scans read the file's text as normalised by mesh_normalise.h (same line numbers).
FileCounts prescanObj(const std::string& path, const std::string& text);
// ASCII OFF (refuses binary: see prescanOffBinary).
FileCounts prescanOff(const std::string& path, const std::string& text);
// Binary OFF as OpenMesh reads it: "[ST][N]OFF BINARY" on the first line, then little-
// endian uint32 counts, float vertices, uint32 faces; every count checked against the
// file size before any loop, indices in range. Colour variants are refused.
FileCounts prescanOffBinary(const std::string& path, const std::string& data);
// PLY (ASCII and binary): also refuses, before reading the body, elements with items but
// no properties and counts the file is too small to hold. This strict form, for the
// point-cloud reader, reads an ASCII body as one token stream.
FileCounts prescanPly(const std::string& path);
// PLY for meshes: the same checks on the file's bytes `data`, and `canonical` receives
// the file OpenMesh reads in its place:
//  - header: only the vertex element and the face element, vertices first, LF line ends
//    (OpenMesh finds a binary body by counting bytes after "end_header"), comments and
//    obj_info dropped;
//  - vertex: its scalar properties; list properties dropped with a warning (OpenMesh
//    reads one value of them and loses its place);
//  - face: `vertex_indices` (or `vertex_index`) first as `list int int`, then the scalar
//    properties; other lists dropped with a warning;
//  - `tristrips` (vertex_indices with -1 restarting a strip), when there is no face
//    element with items: converted to triangles, every second one reversed to keep the
//    winding, repeated-index triangles skipped;
//  - ASCII: one item per line. Values left on an item's line after all its declared
//    properties are extra values: ignored, with a warning naming the first such line.
FileCounts prescanPlyMesh(const std::string& path, const std::string& data, std::string& canonical,
                          std::vector<std::string>* warnings);
FileCounts prescanStl(const std::string& path);  // ASCII or binary (size-checked)

}  // namespace gt::geom::detail

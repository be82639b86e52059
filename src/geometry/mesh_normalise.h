// Rewrites of text mesh files (OBJ, OFF) into the plain form OpenMesh's readers and our
// pre-scans read, done in memory before either sees the file. Every rewrite keeps the
// file's line count and puts each record on the line where it starts in the original
// (lines it absorbed become empty), so line numbers in messages stay the user's.
#pragma once
#include <string>
#include <vector>

namespace gt::geom::detail {

// The file's bytes as UTF-8 text: a UTF-8 byte-order mark is dropped, UTF-16 with a BOM
// (little or big endian) is decoded. Throws MeshError ("<path>:<line>: ...") on a
// truncated or invalid UTF-16 sequence. Other bytes pass through unchanged.
std::string decodeText(const std::string& path, std::string bytes);

// OBJ: a line ending in '\' (outside a comment) continues on the next line; vertical
// tabs and form feeds become spaces (OpenMesh skips a line starting with one, the
// pre-scan did not: the two counted different vertices and OpenMesh wrote uvs past its
// arrays; found by mutating the variant fixtures).
std::string normaliseObj(std::string text);

// OBJ after the pre-scan, for OpenMesh: OpenMesh reports texture coordinates whenever the
// file has `vt` lines and leaves the corners of faces without `vt` indices uninitialised.
// With no face using them, the `vt` lines are blanked; with some faces using them, the
// others are pointed at one appended `vt 0 0` and a warning says so. Needs the counts of
// `vt` lines and of faces with and without uvs from prescanObj.
std::string fixObjTexcoords(const std::string& path, std::string text, std::size_t texcoords,
                            std::size_t facesWithUv, std::size_t facesWithoutUv, std::size_t firstFaceWithoutUvLine,
                            std::vector<std::string>* warnings);

// (Texts are taken and returned by value: when nothing changes, the same buffer is moved
// back, so a large file is not copied.)

// ASCII OFF: '#' comments removed (whole-line and trailing), face records wrapped over
// several lines joined onto their first line. Binary OFF and text whose header does not
// parse are returned unchanged (the pre-scan reports the latter).
std::string normaliseOff(const std::string& text);

// True if the OFF keyword line (the first non-blank, non-comment line) says BINARY.
bool isBinaryOff(const std::string& text);

// ASCII OFF after normaliseOff and prescanOff, as the ASCII PLY OpenMesh reads in its
// place: positions, normals (NOFF) and uvs (STOFF); colours and face colours dropped.
// OpenMesh's own OFF reader cannot be used on text in memory: it takes the keyword's
// flags (N, C, ST, BINARY) from the last file it opened, so a NOFF read before an OFF made
// it read the OFF as NOFF (std::bad_alloc), and a colour after a plain OFF face was taken
// as the next face's vertex count. Throws MeshError for 4OFF/nOFF and vertices lacking
// the values their keyword promises.
std::string offToPly(const std::string& path, const std::string& text);

}  // namespace gt::geom::detail

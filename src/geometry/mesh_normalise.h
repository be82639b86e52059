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
std::string decodeText(const std::string& path, const std::string& bytes);

// OBJ: a line ending in '\' (outside a comment) continues on the next line.
std::string joinObjContinuations(const std::string& text);

// OBJ after the pre-scan, for OpenMesh: OpenMesh reports texture coordinates whenever the
// file has `vt` lines and leaves the corners of faces without `vt` indices uninitialised.
// With no face using them, the `vt` lines are blanked; with some faces using them, the
// others are pointed at one appended `vt 0 0` and a warning says so. Needs the counts of
// `vt` lines and of faces with and without uvs from prescanObj.
std::string fixObjTexcoords(const std::string& path, const std::string& text, std::size_t texcoords,
                            std::size_t facesWithUv, std::size_t facesWithoutUv, std::size_t firstFaceWithoutUvLine,
                            std::vector<std::string>* warnings);

// ASCII OFF: '#' comments removed (whole-line and trailing), face records wrapped over
// several lines joined onto their first line. Binary OFF and text whose header does not
// parse are returned unchanged (the pre-scan reports the latter).
std::string normaliseOff(const std::string& text);

// True if the OFF keyword line (the first non-blank, non-comment line) says BINARY.
bool isBinaryOff(const std::string& text);

// Removes empty and all-blank lines in place: for OpenMesh's OFF reader, which wants the
// keyword on the first line and records on consecutive lines (after the pre-scan, which
// needs the line numbers).
void dropBlankLines(std::string& text);

}  // namespace gt::geom::detail

// A content hash of files (SHA-1 through OpenSSL's libcrypto), so render parts made on
// different machines, from copies at different paths, can tell they show the same scene.
#pragma once
#include <string>
#include <vector>

namespace gt::io {

// Hex SHA-1 over each file's size and bytes, in order; paths themselves do not count.
// A file that cannot be read contributes a marker and its name, so the hash still
// differs from the readable file's. Throws IoError only for read errors mid-file.
std::string hashFiles(const std::vector<std::string>& paths);

// Hex SHA-1 of a string (e.g. a built-in scene's identity).
std::string hashText(const std::string& text);

}  // namespace gt::io

// Every file gabortrace reads must be a regular file (after following symlinks): a
// device such as /dev/zero, a FIFO or a directory would be read forever or fail oddly.
#pragma once
#include <filesystem>
#include <string>

namespace gt::geom {

// "" if `path` is a regular file, else why not ("no such file", "is a directory", ...).
inline std::string notARegularFile(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) return "cannot open file (no such file)";
  if (std::filesystem::is_directory(st)) return "is a directory, not a file";
  if (!std::filesystem::is_regular_file(st)) return "is not a regular file (a device, FIFO or socket)";
  return "";
}

}  // namespace gt::geom

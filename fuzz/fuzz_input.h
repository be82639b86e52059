// Shared by the fuzz targets: the input as a file (loaders that read paths), in
// /dev/shm when it exists so each execution costs no disk I/O; and the rule that a
// loader may refuse input only with its own error type (anything else is a finding).
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace gt::fuzz {

// Writes data to a per-process file with the given extension and returns its path.
inline std::string inputFile(const uint8_t* data, size_t size, const std::string& ext) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/gt-fuzz-" + std::to_string(getpid()) + ext;
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace gt::fuzz

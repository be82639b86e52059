// libFuzzer target: OBJ, PLY, OFF and STL through OpenMesh and the prescans and
// validation of geometry/mesh_loader.cpp. The first byte picks the format, the rest is
// the file. Any input must load or fail with MeshError.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "geometry/mesh_error.h"
#include "geometry/mesh_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".obj", ".ply", ".off", ".stl"};
  const std::string path = gt::fuzz::inputFile(data + 1, size - 1, kExt[data[0] % 4]);
  std::vector<std::string> warnings;
  try {
    gt::geom::loadMesh(path, {}, &warnings);
  } catch (const gt::geom::MeshError&) {
  }
  return 0;
}

// libFuzzer target: the point-cloud PLY reader (geometry/point_cloud_ply.cpp) and the
// normal/radius estimation that completes a cloud. Any input must load or fail with
// MeshError (the geometry layer's one exception type).
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "geometry/mesh_error.h"
#include "geometry/point_cloud_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = gt::fuzz::inputFile(data, size, ".ply");
  std::vector<std::string> warnings;
  try {
    gt::geom::loadPointCloud(path, {}, &warnings);
  } catch (const gt::geom::MeshError&) {
  }
  return 0;
}

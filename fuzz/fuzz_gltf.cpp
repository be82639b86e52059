// libFuzzer target: glTF 2.0 and GLB through tinygltf and scene/gltf_loader.cpp. The
// first byte picks the container (even: .gltf JSON, odd: .glb binary), the rest is the
// file. Any input must load or fail with SceneError.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "scene/gltf_loader.h"
#include "scene/scene_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string path = gt::fuzz::inputFile(data + 1, size - 1, data[0] % 2 ? ".glb" : ".gltf");
  gt::scene::Scene scene;
  std::vector<std::string> warnings;
  try {
    gt::scene::appendGltf(scene, path, Imath::M44f(), true, &warnings);
  } catch (const gt::scene::SceneError&) {
  }
  return 0;
}

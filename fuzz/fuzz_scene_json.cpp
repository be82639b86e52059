// libFuzzer target: the scene JSON parser (scene/json_scene.cpp and its sections). Any
// input must parse or fail with SceneError; crashes, sanitizer reports, other exception
// types and hangs are findings. File references resolve in a directory that does not
// exist, so they fail fast without touching the disk.
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene_error.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> warnings;
  try {
    gt::scene::parseJsonScene(text, "fuzz.json", "/nonexistent-gt-fuzz", &warnings);
  } catch (const gt::scene::SceneError&) {
  }
  return 0;
}

// The one exception type of the scene layer. Messages start with the file and, for
// JSON scenes, the JSON pointer of the bad field: "scenes/x.json: /shapes/2/file: ...".
#pragma once
#include <stdexcept>
#include <string>

namespace gt::scene {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace gt::scene

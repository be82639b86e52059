// The one exception type of the geometry layer: a mesh (file or in memory) that cannot
// be used. The message names the mesh and the offending element.
#pragma once
#include <stdexcept>
#include <string>

namespace gt::geom {

struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace gt::geom

// The one exception type of the render layer: invalid options, scenes Embree rejects.
#pragma once
#include <stdexcept>

namespace gt::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gt::render

// A ray with optional ray differentials: the rays through the neighbouring pixels in x
// and y (Igehy 1999), carried so every hit can estimate its footprint dp/dx, dp/dy.
#pragma once
#include "render/math_util.h"

namespace gt::render {

struct Ray {
  V3f o{0, 0, 0};
  V3f d{0, 0, -1};  // unit length
};

struct RayDifferential : Ray {
  bool hasDifferentials = false;
  V3f rxOrigin{0, 0, 0}, rxDirection{0, 0, 0};  // ray one pixel to the right
  V3f ryOrigin{0, 0, 0}, ryDirection{0, 0, 0};  // ray one pixel down
};

}  // namespace gt::render

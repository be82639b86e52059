// Bilinear lookup of a scene texture with repeat wrap. uv (0,0) is the top-left corner
// of the image (the glTF convention; loaders of bottom-up formats flip v).
#pragma once
#include "render/math_util.h"
#include "scene/scene.h"

namespace gt::render {

C3f sampleBilinear(const scene::Texture& texture, const V2f& uv);
// The texel (x, y) with repeat wrap; 1- and 2-channel textures are read as grey.
C3f texel(const scene::Texture& texture, int x, int y);

}  // namespace gt::render

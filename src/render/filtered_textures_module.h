// The render layer's table in the OpenImageIO module (imageio/oiio_module.h): the
// TextureSystem behind FilteredTextures (filtered_textures_oiio.cpp).
#pragma once
#include <Imath/ImathVec.h>

#include "render/filtered_textures.h"

namespace gt::render {

// One scene's textures registered with a private TextureSystem; FilteredTextures::lookup's
// contract.
class TextureLookup {
 public:
  virtual ~TextureLookup() = default;
  virtual bool lookup(int index, const V2f& uv, const UvFootprint& d, scene::TextureWrap wrapS,
                      scene::TextureWrap wrapT, Imath::V4f& out) const = 0;
};

struct OiioFilteredTextures {
  TextureLookup* (*create)(const scene::Scene& scene);  // owned by the caller
};

}  // namespace gt::render

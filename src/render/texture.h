// Lookups of scene image textures. uv (0,0) is the top-left corner of the image (the
// glTF convention; loaders of bottom-up formats flip v).
#pragma once
#include <Imath/ImathVec.h>

#include "render/filtered_textures.h"
#include "render/math_util.h"
#include "scene/scene.h"

namespace gt::render {

// Bilinear lookup with repeat wrap (RGB).
C3f sampleBilinear(const scene::Texture& texture, const V2f& uv);
// The texel (x, y) with repeat wrap; 1- and 2-channel textures are read as grey.
C3f texel(const scene::Texture& texture, int x, int y);

// A material's texture at uv as glTF samples it: KHR_texture_transform applied to uv,
// then the sampler's wrap modes per axis and its magnification filter (nearest or
// bilinear). RGBA; alpha is 1 for textures without one. A missing texture is white.
Imath::V4f sampleTexture(const scene::Scene& scene, const scene::TextureRef& ref, const V2f& uv);
// The uv KHR_texture_transform maps `uv` to.
V2f transformUv(const scene::TextureRef& ref, const V2f& uv);
// The footprint in the transformed uv: the transform's linear part R(rotation) S(scale)
// applied to the derivatives (the offset drops out).
UvFootprint transformFootprint(const scene::TextureRef& ref, const UvFootprint& d);

// The same lookup filtered over the footprint `d` (in the mesh's uv, before the
// transform) through `filtered` (MIP maps, anisotropic filter); the plain lookup above
// when `filtered` is null, the sampler is NEAREST (nearest stays nearest), or OIIO fails.
Imath::V4f sampleTexture(const scene::Scene& scene, const scene::TextureRef& ref, const V2f& uv, const UvFootprint& d,
                         const FilteredTextures* filtered);

}  // namespace gt::render

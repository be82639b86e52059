// Filtered lookups of a scene's image textures through OpenImageIO's TextureSystem: MIP
// maps, its anisotropic (elliptical-footprint) filter and its tile cache, driven by the
// same uv footprint from ray differentials that filters the procedural noise.
//
// The textures are in memory (decoded and linearised by the scene loader), so each is
// registered with a private TextureSystem as a "file" read by our own ImageInput
// (ImageCache::add_file with a creator), which serves level 0 from scene::Texture and
// lower MIP levels built once, on first use, by box-filtering the level above. No file
// is written. OIIO stays out of this header.
#pragma once
#include <Imath/ImathVec.h>

#include <cstdint>
#include <memory>

#include "render/math_util.h"
#include "scene/scene.h"

namespace gt::render {

// The uv derivatives of a lookup's footprint with respect to the image (SurfaceHit's
// dudx ... dvdy): one pixel's offsets, as OIIO's texture() takes them.
struct UvFootprint {
  float dudx = 0, dvdx = 0, dudy = 0, dvdy = 0;
};

class FilteredTextures {
 public:
  // Registers every texture of `scene` (which must outlive this object). Cheap: MIP
  // levels are built only for textures that get looked up.
  explicit FilteredTextures(const scene::Scene& scene);
  ~FilteredTextures();
  FilteredTextures(const FilteredTextures&) = delete;
  FilteredTextures& operator=(const FilteredTextures&) = delete;

  // Texture `index` at uv over footprint `d` (both already in the texture's uv, i.e.
  // after KHR_texture_transform), with the sampler's wrap modes; bilinear interpolation
  // within a MIP level, as glTF's LINEAR filters ask. RGBA as render::sampleTexture
  // returns it. False if OIIO failed (the caller falls back to the bilinear lookup).
  // Thread-safe; deterministic (a pure function of its arguments and the texels).
  bool lookup(int index, const V2f& uv, const UvFootprint& d, scene::TextureWrap wrapS, scene::TextureWrap wrapT,
              Imath::V4f& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gt::render

// Procedural textures bound to material parameters (Scene::textureSlots, Material::slots):
// at each hit the renderer builds the texture layer's ShadingPoint (world and object
// space, the footprint from ray differentials) and reads colour, roughness, metallic,
// emission and bump from the slots. Filtering and colour-map prefiltering happen in the
// texture layer; this file only connects hits to it.
#pragma once
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/filtered_textures.h"
#include "render/math_util.h"
#include "render/surface_hit.h"
#include "scene/scene.h"
#include "texture/procedural_texture.h"

namespace gt::render {

struct MaterialParams;

class ProceduralMaterials {
 public:
  // Builds every slot's texture (throws std::invalid_argument / gabor::ParamError, which
  // the scene loader has already ruled out for parsed scenes).
  explicit ProceduralMaterials(const scene::Scene& scene);

  bool empty() const { return textures_.empty(); }

  // The texture layer's view of a hit. `spaces` (bits 1 << NoiseSpace) says which of the
  // object and rest fields to fill: the world ones always are, the others stay zero
  // (a world-space emitter's hit skips the object and rest transforms, ~2 % of a render).
  static constexpr unsigned kEverySpace = 7u;
  tex::ShadingPoint shadingPoint(const SurfaceHit& hit, unsigned spaces = kEverySpace) const;

  // Colour, roughness and metallic from the material's slots; a bump slot tilts the
  // shading normal (and frame) of `hit`.
  void apply(const scene::Material& m, SurfaceHit& hit, MaterialParams& p) const;

  // The emission slot's colour at a point (multiplies Material::emission); (1,1,1) when
  // the material has none. `sp` may lack a footprint (light sampling: unfiltered).
  C3f emissionScale(const scene::Material& m, const SurfaceHit& hit) const;
  bool hasEmissionSlot(const scene::Material& m) const { return slot(m, kEmission) != nullptr; }
  // The mask of a mix material at the hit, in [0, 1] (0.5 without a mask slot).
  float mask(const scene::Material& m, const SurfaceHit& hit) const;

  // The scene's image textures, filtered from the same footprint as the slots; null when
  // the scene has none or asks for "texture_filter": "bilinear" (render/texture.h).
  // Lives here because this is the per-render texture state every material and light
  // lookup already receives.
  const FilteredTextures* imageTextures() const { return images_.get(); }

 private:
  // The slots a material may have, and their textures per scene material, resolved once:
  // looking them up by name (two string-keyed maps) per hit and slot cost ~3 % of a render.
  enum Slot : unsigned { kBump, kBaseColor, kRoughness, kMetallic, kMask, kEmission, kSlots };
  const tex::ProceduralTexture* slot(const scene::Material& m, Slot which) const;
  const tex::ProceduralTexture* lookup(const scene::Material& m, Slot which) const;

  struct ObjectFrame {
    Imath::M44f worldToObject;   // points and directions (row-vector convention)
    Imath::M44f normalToObject;  // normals: n_o = n_w M^T
    float gradientToWorld[9];    // column-vector matrix: g_w = M3^-1 g_o
  };
  const scene::Scene& scene_;
  std::map<std::string, std::unique_ptr<tex::ProceduralTexture>> textures_;
  std::vector<ObjectFrame> frames_;  // per shape
  std::vector<std::array<const tex::ProceduralTexture*, kSlots>> slots_;  // per scene material
  std::unique_ptr<FilteredTextures> images_;
};

}  // namespace gt::render

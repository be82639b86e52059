// Materials as BSDFs at a hit. Evaluation and sampling happen in the local shading frame
// (z = shading normal); the public interface takes world-space directions pointing AWAY
// from the surface (wo towards the viewer, wi towards the light).
//
// Opaque materials are two-sided (a back-facing hit shades as if the frame were
// flipped); dielectrics keep the orientation so they know inside from outside. Rough
// lobes clamp GGX alpha to >= 1e-3 and stay non-delta; only Mirror and Glass are delta.
#pragma once
#include "render/ggx.h"
#include "render/surface_hit.h"
#include "scene/scene.h"

namespace gt::render {

struct BsdfSample {
  C3f f{0, 0, 0};      // BSDF value (without the cosine); for delta lobes f*|cos|/pdf is the weight
  V3f wi{0, 0, 0};              // world space
  float pdf = 0.0f;    // solid-angle density (delta lobes: the lobe's discrete probability)
  bool specular = false;
  bool transmission = false;
  float eta = 1.0f;    // relative IOR of the refraction taken (transmission only)
};

// Material parameters resolved at a hit (textures applied).
struct MaterialParams {
  scene::MaterialType type = scene::MaterialType::Diffuse;
  C3f baseColor{0.8f, 0.8f, 0.8f};
  float roughness = 0.5f, metallic = 0.0f, ior = 1.5f;
};

class ProceduralMaterials;
MaterialParams resolveMaterial(const scene::Scene& scene, const SurfaceHit& hit);
// With procedural textures: their slots override the constants, and a bump slot tilts
// the hit's shading normal.
// A mix material picks one of its two materials with the probability its mask gives,
// using uMix (a uniform sample; only drawn for mixes): the average over samples is the
// blend. hit.materialId is left as is.
MaterialParams resolveMaterial(const scene::Scene& scene, const ProceduralMaterials* procedural, SurfaceHit& hit,
                               float uMix = 0.5f);

class Bsdf {
 public:
  // wo: direction towards the viewer (decides the side of two-sided opaque materials).
  Bsdf(const MaterialParams& params, const SurfaceHit& hit, const V3f& wo);

  C3f eval(const V3f& wo, const V3f& wi) const;
  float pdf(const V3f& wo, const V3f& wi) const;
  // uLobe chooses among lobes, u the direction. False when no direction was produced.
  bool sample(const V3f& wo, float uLobe, const V2f& u, BsdfSample& out) const;

  // True if every lobe is a delta (no next-event estimation possible).
  bool isDelta() const;
  // True when eval() is zero for every pair of directions and sample() gives f = 0: a
  // black diffuse surface (an emitter that reflects nothing, the filtering study's
  // plane). Other materials keep a Fresnel or specular part even when black.
  bool reflectsNothing() const;
  const MaterialParams& params() const { return p_; }

 private:
  // Local frame with z flipped for back-facing hits on opaque materials.
  V3f toLocal(const V3f& w) const;
  V3f toWorld(const V3f& w) const;
  bool opaque() const;

  MaterialParams p_;
  Frame frame_;
  V3f ng_{0, 0, 0};
  Ggx ggx_;
  float flip_ = 1.0f;
};

}  // namespace gt::render

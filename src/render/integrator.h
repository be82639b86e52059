// Unidirectional path tracing with next-event estimation and multiple importance
// sampling (power heuristic) between light and BSDF sampling, Russian roulette after a
// few bounces, and a maximum depth (number of bounces; 1 = direct lighting only).
#pragma once
#include "render/bsdf.h"
#include "render/camera.h"
#include "render/lights.h"
#include "render/procedural_materials.h"
#include "render/sampler.h"

namespace gt::render {

// One camera sample: radiance and the first hit's AOVs (zero when the ray escapes).
struct PathSample {
  C3f L{0, 0, 0};
  bool hit = false;
  C3f albedo{0, 0, 0};
  V3f normal{0, 0, 0};    // shading normal
  float depth = 0;        // camera-space depth along the view axis
  V3f position{0, 0, 0};
  float footprint = 0;    // sqrt |dp/dx x dp/dy|
};

class Integrator {
 public:
  // `procedural` (may be null): the scene's procedural textures.
  Integrator(const scene::Scene& scene, const EmbreeScene& embree, const LightSet& lights,
             const Camera& camera, int maxDepth, const ProceduralMaterials* procedural = nullptr)
      : scene_(scene), embree_(embree), lights_(lights), camera_(camera), maxDepth_(maxDepth),
        procedural_(procedural) {}

  PathSample trace(RayDifferential ray, PixelSampler& rng) const;

  // The full hit record (geometry + differentials) for a ray; used by trace() and by
  // tests. Differentials come from the ray if it carries them, else from the camera,
  // widened to at least coneWidth (the path's ray cone after rough bounces, world units).
  SurfaceHit hitRecord(const RayDifferential& ray, const RayHit& h, float coneWidth = 0.0f) const;

 private:
  const scene::Scene& scene_;
  const EmbreeScene& embree_;
  const LightSet& lights_;
  const Camera& camera_;
  int maxDepth_;
  const ProceduralMaterials* procedural_;
};

// Offset of a spawned ray's origin along the geometric normal, to the side of `dir`:
// large enough to escape the surface's own floating-point error.
V3f offsetOrigin(const SurfaceHit& hit, const V3f& dir);

// The angle a non-specular bounce adds to the path's ray cone: the half-angle of the cone
// whose solid angle is 1 / pdf (the share of the lobe one sample stands for), at most
// kMaxConeSpread. A diffuse bounce at normal incidence (pdf 1/pi) adds 1 rad, a glossy
// direction of pdf 100 about 0.06 rad.
constexpr float kMaxConeSpread = 2.0f;
float lobeSpread(float pdf);

}  // namespace gt::render

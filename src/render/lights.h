// The lights of a scene, ready for next-event estimation: delta lights (point, spot,
// directional), area lights (one per emissive shape: its triangles sampled by area,
// emitting on the side of SurfaceHit::ng only) and the environment (constant radiance,
// or an equirectangular map importance-sampled by luminance x sin(theta)). Map
// convention, in map space (Environment::rotation takes world to map): +Y is up,
// v = theta / pi from the top row (+Y) down, u = 0.5 + atan2(x, -z) / 2pi, so the
// middle of the image looks towards -Z.
// Every estimate samples all delta lights (one shadow ray each: cheaper than the noise
// of choosing among them) and ONE of the area lights and environment, chosen with the
// environment and the group of area lights getting equal shares (see the constructor).
#pragma once
#include <memory>
#include <vector>

#include "render/distribution.h"
#include "render/embree_scene.h"

namespace gt::render {
class ProceduralMaterials;
}

namespace gt::render {

struct LightSample {
  C3f Li{0, 0, 0};       // radiance (area/environment) or irradiance-equivalent (delta)
  V3f wi{0, 0, 0};                // unit, from the shaded point to the light
  float distance = 0;    // to the sampled point; infinity for distant lights
  float pdf = 0;         // selection probability x solid-angle density (delta: selection only)
  bool delta = false;
  // A deferred area-light sample (LightSet::sample with deferTextures): Li lacks the
  // emission textures at the sampled point until LightSet::applyTextures.
  bool pendingTextures = false;
  int shape = -1, prim = -1;
  float b1 = 0, b2 = 0;  // barycentrics of the sampled point on triangle prim
  V3f y{0, 0, 0}, n{0, 0, 0};  // the sampled point and its emitting normal
};

class LightSet {
 public:
  // `procedural` (may be null): emission slots scale the emitters' radiance per point.
  LightSet(const scene::Scene& scene, const EmbreeScene& embree, const ProceduralMaterials* procedural = nullptr);

  bool empty() const { return kinds_.empty() && deltaLights_.empty(); }
  // Delta lights (point, spot, directional): sampled one by one, pdf 1.
  int deltaLightCount() const { return int(deltaLights_.size()); }
  bool sampleDeltaLight(int k, const V3f& p, LightSample& out) const;
  // One sample of the area lights and environment towards p; pdf includes the selection.
  // With deferTextures an area light's emission textures (a procedural emission slot is
  // a noise evaluation at a point anywhere on the emitter, never cached) are left for
  // applyTextures, which the caller runs only for a sample that reaches a non-black BSDF
  // unoccluded: the same estimate, without the texture work of samples that add nothing
  // (an emitter lit by itself, shadow rays that are blocked). Its false then means only
  // that the light's base radiance is black.
  bool sample(const V3f& p, float uSelect, const V2f& u, LightSample& out, bool deferTextures = false) const;
  // Multiplies a deferred sample's Li by its emission textures; false when that is black
  // (sample() without deferTextures would have returned false).
  bool applyTextures(LightSample& s) const;

  // Emitted radiance of an area light at a hit, towards -ray direction (0 on the back).
  C3f emitted(const SurfaceHit& hit) const;
  // False when emitted(hit) is black whatever the hit's material does to it (the shape
  // is no light and has no emission).
  bool mayEmit(const SurfaceHit& hit) const;
  // Density (selection x solid angle from `from`) with which sample() would have
  // produced the point of `hit` on its area light.
  float areaPdf(const V3f& from, const SurfaceHit& hit) const;

  bool hasEnvironment() const { return envIndex_ >= 0; }
  C3f environment(const V3f& dir) const;
  float environmentPdf(const V3f& dir) const;  // selection x solid angle

 private:
  enum class Kind : uint8_t { Area, Environment };
  struct AreaLight {
    int shape = -1;
    C3f radiance;
    float area = 0;
    std::vector<int> prims;
    Distribution1D triangles;  // by area
  };
  bool sampleDelta(const scene::Light& light, const V3f& p, LightSample& out) const;
  bool sampleArea(const AreaLight& light, const V3f& p, const V2f& u, LightSample& out, bool deferTextures) const;
  bool sampleEnvironment(const V2f& u, LightSample& out) const;
  V2f directionToUv(const V3f& dir) const;
  V3f uvToDirection(const V2f& uv) const;

  const scene::Scene& scene_;
  const EmbreeScene& embree_;
  const ProceduralMaterials* procedural_ = nullptr;
  std::vector<int> deltaLights_;   // indices into scene.lights
  std::vector<Kind> kinds_;
  std::vector<int> kindIndex_;      // index into areas_
  std::vector<AreaLight> areas_;
  std::vector<int> shapeToLight_;   // shape -> light index, -1
  std::vector<C3f> unsampledEmission_;  // by shape: emissive non-mesh shapes (hit, never sampled)
  Distribution1D select_;
  int envIndex_ = -1;
  // Environment.
  C3f envConstant_{0, 0, 0};
  std::shared_ptr<scene::Texture> envMap_;
  Imath::M44f envToMap_, mapToWorld_;
  Distribution2D envDistribution_;
  float sceneRadius_ = 1;
};

}  // namespace gt::render

#include "render/procedural_materials.h"
#include "render/shading_normal.h"

#include "render/bsdf.h"

#include <cstdint>

namespace gt::render {
namespace {

gabor::Vec3 toVec(const V3f& v) { return {v.x, v.y, v.z}; }
V3f fromVec(const gabor::Vec3& v) { return {v.x, v.y, v.z}; }
C3f fromRgb(const tex::Rgb& c) { return {c.r, c.g, c.b}; }
// The ShadingPoint fields a texture reads: those of its noise's space.
unsigned spaceBit(const tex::ProceduralTexture& t) { return 1u << unsigned(t.noise().desc().space); }

}  // namespace

ProceduralMaterials::ProceduralMaterials(const scene::Scene& scene) : scene_(scene) {
  for (const auto& [name, desc] : scene.textureSlots)
    textures_.emplace(name, std::make_unique<tex::ProceduralTexture>(desc));
  frames_.resize(scene.shapes.size());
  for (std::size_t s = 0; s < scene.shapes.size(); ++s) {
    const Imath::M44f& M = scene.shapes[s].objectToWorld;
    ObjectFrame& f = frames_[s];
    f.worldToObject = M.inverse();
    f.normalToObject = M.transposed();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.gradientToWorld[3 * r + c] = f.worldToObject[r][c];
  }
  if (!scene.textures.empty() && scene.settings.textureFilter == scene::TextureFilter::Anisotropic)
    images_ = std::make_unique<FilteredTextures>(scene);
  slots_.resize(scene.materials.size());
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    for (unsigned k = 0; k < kSlots; ++k) slots_[i][k] = lookup(scene.materials[i], Slot(k));
}

namespace {
const char* const kSlotNames[] = {"bump", "baseColor", "roughness", "metallic", "mask", "emission"};
}  // namespace

const tex::ProceduralTexture* ProceduralMaterials::lookup(const scene::Material& m, Slot which) const {
  auto it = m.slots.find(kSlotNames[which]);
  if (it == m.slots.end()) return nullptr;
  auto t = textures_.find(it->second);
  return t == textures_.end() ? nullptr : t->second.get();
}

const tex::ProceduralTexture* ProceduralMaterials::slot(const scene::Material& m, Slot which) const {
  // A scene material: its resolved slots; any other (a caller's copy): by name.
  const auto at = reinterpret_cast<std::uintptr_t>(&m), first = reinterpret_cast<std::uintptr_t>(scene_.materials.data());
  if (at >= first && at < first + scene_.materials.size() * sizeof(scene::Material)) {
    const std::size_t i = (at - first) / sizeof(scene::Material);
    if (i < slots_.size() && &scene_.materials[i] == &m) return slots_[i][which];
  }
  return lookup(m, which);
}

tex::ShadingPoint ProceduralMaterials::shadingPoint(const SurfaceHit& hit, unsigned spaces) const {
  tex::ShadingPoint sp;
  sp.p = toVec(hit.p);
  sp.n = toVec(hit.ns);
  sp.dpdx = toVec(hit.dpdx);
  sp.dpdy = toVec(hit.dpdy);
  // A mesh tangent only when the mesh defines one (glTF TANGENT, or uvs): the frame's s
  // is arbitrary otherwise, and DirectionField::MeshTangent falls back to the global one.
  bool meshTangent = false;
  if (hit.meshId >= 0 && hit.meshId < int(scene_.meshes.size()))
    meshTangent = scene_.meshes[hit.meshId].hasTangents() || scene_.meshes[hit.meshId].hasUvs();
  if (meshTangent) sp.tangent = toVec(hit.shading.s);
  const unsigned objectBit = 1u << unsigned(tex::NoiseSpace::Object), restBit = 1u << unsigned(tex::NoiseSpace::Rest);
  // Rest fields without a rest pose are the object ones.
  if ((spaces & objectBit) || ((spaces & restBit) && !hit.hasRest)) {
    if (hit.shapeId >= 0 && hit.shapeId < int(frames_.size())) {
      const ObjectFrame& f = frames_[hit.shapeId];
      V3f po;
      f.worldToObject.multVecMatrix(hit.p, po);
      sp.pObject = toVec(po);
      sp.nObject = toVec(normalize(xformDir(f.normalToObject, hit.ns)));
      sp.dpdxObject = toVec(xformDir(f.worldToObject, hit.dpdx));
      sp.dpdyObject = toVec(xformDir(f.worldToObject, hit.dpdy));
      if (meshTangent) sp.tangentObject = toVec(xformDir(f.worldToObject, hit.shading.s));
      std::copy(f.gradientToWorld, f.gradientToWorld + 9, sp.gradientToWorld);
    } else {
      sp.pObject = sp.p, sp.nObject = sp.n, sp.dpdxObject = sp.dpdx, sp.dpdyObject = sp.dpdy;
      sp.tangentObject = sp.tangent;
    }
  }
  if (spaces & restBit) {
    if (hit.hasRest) {
      // The hit triangle's world-to-rest map M carries the footprint and the tangent to the
      // undeformed mesh; gradients come back by its transpose (f_world(x) = f_rest(M x)).
      const float* M = hit.restFromWorld;
      auto toRest = [M](const V3f& w) {
        return gabor::Vec3{M[0] * w.x + M[1] * w.y + M[2] * w.z, M[3] * w.x + M[4] * w.y + M[5] * w.z,
                           M[6] * w.x + M[7] * w.y + M[8] * w.z};
      };
      sp.pRest = toVec(hit.pRest);
      sp.nRest = toVec(normalize(hit.nRest));
      sp.dpdxRest = toRest(hit.dpdx);
      sp.dpdyRest = toRest(hit.dpdy);
      if (meshTangent) sp.tangentRest = toRest(hit.shading.s);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) sp.restGradientToWorld[3 * r + c] = M[3 * c + r];
    } else {
      sp.pRest = sp.pObject, sp.nRest = sp.nObject, sp.dpdxRest = sp.dpdxObject, sp.dpdyRest = sp.dpdyObject;
      sp.tangentRest = sp.tangentObject;
      std::copy(sp.gradientToWorld, sp.gradientToWorld + 9, sp.restGradientToWorld);
    }
  }
  return sp;
}

void ProceduralMaterials::apply(const scene::Material& m, SurfaceHit& hit, MaterialParams& p) const {
  if (m.slots.empty()) return;
  const tex::ProceduralTexture *bump = slot(m, kBump), *base = slot(m, kBaseColor), *rough = slot(m, kRoughness),
                               *metal = slot(m, kMetallic);
  // An emitter whose only slot is its emission (the study's plane) needs no shading point
  // here: building one (world, object and rest frames) was ~3 % of the study's reference.
  if (!bump && !base && !rough && !metal) return;
  unsigned spaces = 0;
  for (const tex::ProceduralTexture* t : {bump, base, rough, metal})
    if (t) spaces |= spaceBit(*t);
  const tex::ShadingPoint sp = shadingPoint(hit, spaces);
  if (bump) {
    const V3f n = fromVec(bump->bumpedNormal(sp));
    if (std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && dot(n, n) > 0.0f) {
      setShadingNormal(hit, n);
    }
  }
  if (base) p.baseColor = fromRgb(base->color(sp));
  if (rough) p.roughness = std::clamp(rough->scalar(sp), 0.0f, 1.0f);
  if (metal) p.metallic = std::clamp(metal->scalar(sp), 0.0f, 1.0f);
}

float ProceduralMaterials::mask(const scene::Material& m, const SurfaceHit& hit) const {
  const auto* t = slot(m, kMask);
  return t ? std::clamp(t->scalar(shadingPoint(hit, spaceBit(*t))), 0.0f, 1.0f) : 0.5f;
}

C3f ProceduralMaterials::emissionScale(const scene::Material& m, const SurfaceHit& hit) const {
  const auto* t = slot(m, kEmission);
  return t ? fromRgb(t->color(shadingPoint(hit, spaceBit(*t)))) : C3f(1.0f);
}

}  // namespace gt::render

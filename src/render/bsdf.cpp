#include "render/bsdf.h"

#include "render/procedural_materials.h"
#include "render/shading_normal.h"
#include "render/texture.h"

namespace gt::render {

using scene::MaterialType;

namespace {

UvFootprint footprintOf(const SurfaceHit& hit) { return {hit.dudx, hit.dvdx, hit.dudy, hit.dvdy}; }

// Constants and image textures; `images` (null: bilinear) filters base colour and
// metallic-roughness over the hit's uv footprint.
MaterialParams resolveConstants(const scene::Scene& scene, const SurfaceHit& hit, const FilteredTextures* images) {
  MaterialParams p;
  if (hit.materialId < 0 || hit.materialId >= int(scene.materials.size())) return p;
  const scene::Material& m = scene.materials[hit.materialId];
  if (m.type == MaterialType::Mix) {  // without textures: the first material
    SurfaceHit first = hit;
    first.materialId = m.mixA;
    return resolveConstants(scene, first, images);
  }
  p.type = m.type;
  p.baseColor = m.baseColor;
  p.roughness = m.roughness;
  p.metallic = std::clamp(m.metallic, 0.0f, 1.0f);
  p.ior = m.ior > 0.0f ? m.ior : 1.5f;
  // glTF 2.0 (3.9.2): factors times textures; metallic in B, roughness in G.
  if (m.baseColorMap.present()) {
    const Imath::V4f c = sampleTexture(scene, m.baseColorMap, hit.uv, footprintOf(hit), images);
    p.baseColor = mul(p.baseColor, C3f(c.x, c.y, c.z));
  }
  if (m.metallicRoughnessMap.present()) {
    const Imath::V4f mr = sampleTexture(scene, m.metallicRoughnessMap, hit.uv, footprintOf(hit), images);
    p.roughness = std::clamp(p.roughness * mr.y, 0.0f, 1.0f);
    p.metallic = std::clamp(p.metallic * mr.z, 0.0f, 1.0f);
  }
  if (hit.hasVertexColor)  // point and vertex colours (COLOR_0) tint the base colour
    p.baseColor = mul(p.baseColor, scene::C3f(hit.vertexColor.x, hit.vertexColor.y, hit.vertexColor.z));
  return p;
}

}  // namespace

MaterialParams resolveMaterial(const scene::Scene& scene, const SurfaceHit& hit) {
  return resolveConstants(scene, hit, nullptr);
}

namespace {

// glTF 2.0 (3.9.3): the normal texture holds a tangent-space normal, xy scaled by
// normalTexture.scale, in the frame (tangent, bitangent = w cross(n, t), n). Looked up
// bilinearly, not filtered: averaging normals over a large footprint only flattens the
// bumps (the lost detail belongs in the roughness, Toksvig 2005 / LEAN, not done here).
void applyNormalMap(const scene::Scene& scene, const scene::Material& m, SurfaceHit& hit) {
  if (!m.normalMap.present() || !hit.hasUv) return;
  const Imath::V4f c = sampleTexture(scene, m.normalMap, hit.uv);
  const V3f local((2.0f * c.x - 1.0f) * m.normalScale, (2.0f * c.y - 1.0f) * m.normalScale, 2.0f * c.z - 1.0f);
  const V3f b = cross(hit.ns, hit.shading.s) * hit.tangentSign;
  const V3f n = hit.shading.s * local.x + b * local.y + hit.ns * local.z;
  if (dot(n, n) > 1e-12f && std::isfinite(n.x + n.y + n.z)) setShadingNormal(hit, normalize(n));
}

}  // namespace

MaterialParams resolveMaterial(const scene::Scene& scene, const ProceduralMaterials* procedural, SurfaceHit& hit,
                               float uMix) {
  if (hit.materialId < 0 || hit.materialId >= int(scene.materials.size())) return resolveMaterial(scene, hit);
  const scene::Material& m = scene.materials[hit.materialId];
  if (m.type == MaterialType::Mix) {
    const float mask = procedural ? procedural->mask(m, hit) : 0.5f;
    SurfaceHit chosen = hit;
    chosen.materialId = uMix < mask ? m.mixB : m.mixA;
    MaterialParams p = resolveMaterial(scene, procedural, chosen);
    hit.ns = chosen.ns;  // a bump of the chosen material
    hit.shading = chosen.shading;
    return p;
  }
  MaterialParams p = resolveConstants(scene, hit, procedural ? procedural->imageTextures() : nullptr);
  applyNormalMap(scene, m, hit);
  if (procedural) procedural->apply(m, hit, p);  // a bump slot tilts the mapped normal
  return p;
}

namespace {

constexpr float kMinAlpha = 1e-3f;
Ggx roughGgx(float roughness) { return Ggx(std::max(kMinAlpha, roughness * roughness)); }

bool sameHemisphere(const V3f& a, const V3f& b) { return a.z * b.z > 0.0f; }

// --- lobes in the local frame, wo.z > 0 for the reflective ones -------------------------

C3f diffuseF(const C3f& albedo, const V3f& wo, const V3f& wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return C3f(0.0f);
  return albedo * kInvPi;
}
float diffusePdf(const V3f& wo, const V3f& wi) {
  return (wo.z > 0.0f && wi.z > 0.0f) ? wi.z * kInvPi : 0.0f;
}

// Rough reflection of the microfacet model with a caller-supplied Fresnel term.
template <class FresnelFn>
C3f microfacetReflectF(const Ggx& ggx, const V3f& wo, const V3f& wi, FresnelFn fresnel) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return C3f(0.0f);
  V3f wm = wo + wi;
  if (dot(wm, wm) == 0.0f) return C3f(0.0f);
  wm = normalize(wm);
  return fresnel(std::abs(dot(wo, wm))) * (ggx.D(wm) * ggx.G(wo, wi) / (4.0f * wo.z * wi.z));
}
float microfacetReflectPdf(const Ggx& ggx, const V3f& wo, const V3f& wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  V3f wm = wo + wi;
  if (dot(wm, wm) == 0.0f) return 0.0f;
  wm = normalize(wm);
  return ggx.pdfVisible(wo, wm) / (4.0f * std::abs(dot(wo, wm)));
}
bool microfacetReflectSample(const Ggx& ggx, const V3f& wo, const V2f& u, V3f& wi) {
  V3f wm = ggx.sampleVisible(wo, u);
  wi = reflect(wo, wm);
  return wi.z > 0.0f;
}

// Plastic: GGX dielectric coat over a Lambertian base; the base is weighted by the
// light transmitted through the coat on the way in and out, (1-F(cos_o))(1-F(cos_i)).
// Internal reflections are not modelled, so the lobe loses (never gains) energy.
struct Plastic {
  C3f base;
  Ggx ggx;
  float ior;
  C3f specF(const V3f& wo, const V3f& wi) const {
    return microfacetReflectF(ggx, wo, wi, [&](float c) { return C3f(fresnelDielectric(c, ior)); });
  }
  C3f diffF(const V3f& wo, const V3f& wi) const {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return C3f(0.0f);
    float t = (1.0f - fresnelDielectric(wo.z, ior)) * (1.0f - fresnelDielectric(wi.z, ior));
    return base * (t * kInvPi);
  }
  float specProbability(const V3f& wo) const {
    float fo = fresnelDielectric(std::abs(wo.z), ior);
    float lum = luminance(base);
    if (lum <= 0.0f) return 1.0f;
    return std::clamp(fo / (fo + (1.0f - fo) * lum), 0.1f, 0.9f);
  }
  C3f f(const V3f& wo, const V3f& wi) const { return specF(wo, wi) + diffF(wo, wi); }
  float pdf(const V3f& wo, const V3f& wi) const {
    float ps = specProbability(wo);
    return ps * microfacetReflectPdf(ggx, wo, wi) + (1.0f - ps) * diffusePdf(wo, wi);
  }
  bool sample(const V3f& wo, float uLobe, const V2f& u, V3f& wi) const {
    if (uLobe < specProbability(wo)) return microfacetReflectSample(ggx, wo, u, wi);
    wi = sampleCosineHemisphere(u);
    return wi.z > 0.0f;
  }
};

struct Conductor {
  C3f f0;
  Ggx ggx;
  C3f f(const V3f& wo, const V3f& wi) const {
    return microfacetReflectF(ggx, wo, wi, [&](float c) { return fresnelSchlick(f0, c); });
  }
  float pdf(const V3f& wo, const V3f& wi) const { return microfacetReflectPdf(ggx, wo, wi); }
  bool sample(const V3f& wo, const V2f& u, V3f& wi) const {
    return microfacetReflectSample(ggx, wo, u, wi);
  }
};

// Rough dielectric (Walter et al. 2007) in pbrt-v4's formulation; wo may be on either
// side; eta = ior inside / outside (outside = +z).
struct RoughDielectric {
  Ggx ggx;
  float eta;
  // Generalised half vector, facing +z; false for configurations with no valid facet.
  bool halfVector(const V3f& wo, const V3f& wi, V3f& wm, float& etap, bool& isReflect) const {
    float co = wo.z, ci = wi.z;
    if (co == 0.0f || ci == 0.0f) return false;
    isReflect = co * ci > 0.0f;
    etap = isReflect ? 1.0f : (co > 0.0f ? eta : 1.0f / eta);
    wm = wi * etap + wo;
    if (dot(wm, wm) == 0.0f) return false;
    wm = normalize(wm);
    if (wm.z < 0.0f) wm = -wm;
    // Back-facing microfacets contribute nothing.
    if (dot(wm, wi) * ci < 0.0f || dot(wm, wo) * co < 0.0f) return false;
    return true;
  }
  C3f f(const V3f& wo, const V3f& wi) const {
    V3f wm;
    float etap;
    bool isReflect;
    if (!halfVector(wo, wi, wm, etap, isReflect)) return C3f(0.0f);
    float F = fresnelDielectric(dot(wo, wm), eta);
    if (isReflect)
      return C3f(ggx.D(wm) * ggx.G(wo, wi) * F / std::abs(4.0f * wi.z * wo.z));
    float denom = sqr(dot(wi, wm) + dot(wo, wm) / etap) * wi.z * wo.z;
    float ft = ggx.D(wm) * (1.0f - F) * ggx.G(wo, wi) * std::abs(dot(wi, wm) * dot(wo, wm) / denom);
    return C3f(ft / sqr(etap));  // radiance transport: scaled by 1/eta'^2
  }
  float pdf(const V3f& wo, const V3f& wi) const {
    V3f wm;
    float etap;
    bool isReflect;
    if (!halfVector(wo, wi, wm, etap, isReflect)) return 0.0f;
    float R = fresnelDielectric(dot(wo, wm), eta), T = 1.0f - R;
    if (isReflect) return ggx.pdfVisible(wo, wm) / (4.0f * std::abs(dot(wo, wm))) * R;
    float denom = sqr(dot(wi, wm) + dot(wo, wm) / etap);
    return ggx.pdfVisible(wo, wm) * std::abs(dot(wi, wm)) / denom * T;
  }
  bool sample(const V3f& wo, float uLobe, const V2f& u, V3f& wi, bool& transmitted, float& etaOut) const {
    if (wo.z == 0.0f) return false;
    V3f wm = ggx.sampleVisible(wo, u);  // in +z
    float R = fresnelDielectric(dot(wo, wm), eta);
    if (uLobe < R) {
      wi = reflect(wo, wm);
      transmitted = false;
      return sameHemisphere(wo, wi);
    }
    V3f n = dot(wo, wm) < 0.0f ? -wm : wm;
    float etap = dot(wo, wm) < 0.0f ? 1.0f / eta : eta;
    if (!refract(wo, n, etap, wi)) return false;
    transmitted = true;
    etaOut = etap;
    return !sameHemisphere(wo, wi) && wi.z != 0.0f;
  }
};

}  // namespace

Bsdf::Bsdf(const MaterialParams& params, const SurfaceHit& hit, const V3f& wo)
    : p_(params), frame_(hit.shading), ng_(hit.ng), ggx_(roughGgx(params.roughness)) {
  if (opaque() && dot(wo, frame_.n) < 0.0f) flip_ = -1.0f;
}

bool Bsdf::opaque() const {
  return p_.type != MaterialType::Dielectric && p_.type != MaterialType::Glass;
}

bool Bsdf::isDelta() const { return p_.type == MaterialType::Mirror || p_.type == MaterialType::Glass; }

bool Bsdf::reflectsNothing() const {
  return p_.type == MaterialType::Diffuse && p_.baseColor.x == 0.0f && p_.baseColor.y == 0.0f && p_.baseColor.z == 0.0f;
}

V3f Bsdf::toLocal(const V3f& w) const {
  V3f l = frame_.toLocal(w);
  l.z *= flip_;
  return l;
}
V3f Bsdf::toWorld(const V3f& w) const { return frame_.toWorld(V3f(w.x, w.y, w.z * flip_)); }

C3f Bsdf::eval(const V3f& woW, const V3f& wiW) const {
  if (isDelta()) return C3f(0.0f);
  // Geometric-normal check: reflection needs both directions on one side of the true
  // surface, transmission opposite sides (prevents light leaking through shading normals).
  bool geomReflect = dot(woW, ng_) * dot(wiW, ng_) > 0.0f;
  V3f wo = toLocal(woW), wi = toLocal(wiW);
  switch (p_.type) {
    case MaterialType::Diffuse:
      return geomReflect ? diffuseF(p_.baseColor, wo, wi) : C3f(0.0f);
    case MaterialType::Conductor:
      return geomReflect ? Conductor{p_.baseColor, ggx_}.f(wo, wi) : C3f(0.0f);
    case MaterialType::Plastic:
      return geomReflect ? Plastic{p_.baseColor, ggx_, p_.ior}.f(wo, wi) : C3f(0.0f);
    case MaterialType::PbrMetalRough: {
      if (!geomReflect) return C3f(0.0f);
      float m = p_.metallic;
      return Conductor{p_.baseColor, ggx_}.f(wo, wi) * m + Plastic{p_.baseColor, ggx_, p_.ior}.f(wo, wi) * (1 - m);
    }
    case MaterialType::Dielectric: {
      bool localReflect = wo.z * wi.z > 0.0f;
      if (localReflect != geomReflect) return C3f(0.0f);
      return RoughDielectric{ggx_, p_.ior}.f(wo, wi);
    }
    default:
      return C3f(0.0f);
  }
}

float Bsdf::pdf(const V3f& woW, const V3f& wiW) const {
  if (isDelta()) return 0.0f;
  V3f wo = toLocal(woW), wi = toLocal(wiW);
  switch (p_.type) {
    case MaterialType::Diffuse: return diffusePdf(wo, wi);
    case MaterialType::Conductor: return Conductor{p_.baseColor, ggx_}.pdf(wo, wi);
    case MaterialType::Plastic: return Plastic{p_.baseColor, ggx_, p_.ior}.pdf(wo, wi);
    case MaterialType::PbrMetalRough: {
      float m = p_.metallic;
      return Conductor{p_.baseColor, ggx_}.pdf(wo, wi) * m + Plastic{p_.baseColor, ggx_, p_.ior}.pdf(wo, wi) * (1 - m);
    }
    case MaterialType::Dielectric: return RoughDielectric{ggx_, p_.ior}.pdf(wo, wi);
    default: return 0.0f;
  }
}

bool Bsdf::sample(const V3f& woW, float uLobe, const V2f& u, BsdfSample& out) const {
  V3f wo = toLocal(woW), wi(0, 0, 0);
  out = BsdfSample{};
  switch (p_.type) {
    case MaterialType::Mirror: {
      if (wo.z <= 0.0f) return false;
      out.wi = toWorld(V3f(-wo.x, -wo.y, wo.z));
      out.pdf = 1.0f;
      out.f = p_.baseColor / wo.z;
      out.specular = true;
      return dot(out.wi, ng_) * dot(woW, ng_) > 0.0f;
    }
    case MaterialType::Glass: {
      if (wo.z == 0.0f) return false;
      float F = fresnelDielectric(wo.z, p_.ior);
      out.specular = true;
      if (uLobe < F) {
        wi = V3f(-wo.x, -wo.y, wo.z);
        out.pdf = F;
        out.f = C3f(F / std::abs(wi.z));
      } else {
        float etap = wo.z > 0.0f ? p_.ior : 1.0f / p_.ior;
        V3f n(0, 0, wo.z > 0.0f ? 1.0f : -1.0f);
        if (!refract(wo, n, etap, wi)) return false;
        out.pdf = 1.0f - F;
        out.f = C3f((1.0f - F) / (std::abs(wi.z) * etap * etap));
        out.transmission = true;
        out.eta = etap;
      }
      out.wi = toWorld(wi);
      return true;
    }
    case MaterialType::Diffuse:
      wi = sampleCosineHemisphere(u);
      if (wo.z <= 0.0f || wi.z <= 0.0f) return false;
      break;
    case MaterialType::Conductor:
      if (wo.z <= 0.0f || !Conductor{p_.baseColor, ggx_}.sample(wo, u, wi)) return false;
      break;
    case MaterialType::Plastic:
      if (wo.z <= 0.0f || !Plastic{p_.baseColor, ggx_, p_.ior}.sample(wo, uLobe, u, wi)) return false;
      break;
    case MaterialType::PbrMetalRough: {
      if (wo.z <= 0.0f) return false;
      float m = p_.metallic;
      bool ok = uLobe < m ? Conductor{p_.baseColor, ggx_}.sample(wo, u, wi)
                          : Plastic{p_.baseColor, ggx_, p_.ior}.sample(wo, (uLobe - m) / (1.0f - m), u, wi);
      if (!ok) return false;
      break;
    }
    case MaterialType::Dielectric: {
      bool transmitted = false;
      float eta = 1.0f;
      if (!RoughDielectric{ggx_, p_.ior}.sample(wo, uLobe, u, wi, transmitted, eta)) return false;
      out.transmission = transmitted;
      out.eta = eta;
      break;
    }
    case MaterialType::Mix:  // resolveMaterial always picks one of the mix's materials
      return false;
  }
  out.wi = toWorld(wi);
  out.f = eval(woW, out.wi);
  out.pdf = pdf(woW, out.wi);
  return out.pdf > 0.0f && !isBlack(out.f);
}

}  // namespace gt::render

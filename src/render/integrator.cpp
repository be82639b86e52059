#include "render/integrator.h"

#include "render/shading_normal.h"

namespace gt::render {

V3f offsetOrigin(const SurfaceHit& hit, const V3f& dir) {
  // ~170 float ulps of the position's magnitude: well above the error of the
  // barycentric hit point, small enough for centimetre-sized models in metres.
  float scale = std::max({1.0f, std::abs(hit.p.x), std::abs(hit.p.y), std::abs(hit.p.z)});
  float eps = 2e-5f * scale;
  return hit.p + hit.ng * (dot(dir, hit.ng) > 0.0f ? eps : -eps);
}

SurfaceHit Integrator::hitRecord(const RayDifferential& ray, const RayHit& h, float coneWidth) const {
  SurfaceHit hit = embree_.surfaceHit(ray, h);
  computeDifferentials(ray, hit);
  if (!hit.exactDifferentials) {
    // pbrt-v4's approximation after non-specular bounces: the footprint the point would
    // have if the camera saw it directly, widened (same shape) to the path's ray cone
    // (Akenine-Moller et al. 2021), which holds the spread the rough bounces added:
    // textures seen by indirect light are filtered over what the path stands for.
    camera_.approximateDpDxy(hit.p, hit.ng, hit.dpdx, hit.dpdy);
    const float w = hit.footprint();
    if (coneWidth > w && w > 0.0f && std::isfinite(coneWidth)) {
      const float s = coneWidth / w;
      hit.dpdx *= s, hit.dpdy *= s;
    }
    computeUvDerivatives(hit);
  }
  return hit;
}

float lobeSpread(float pdf) {
  if (!(pdf > 0.0f)) return kMaxConeSpread;
  return std::min(kMaxConeSpread, std::sqrt(1.0f / (float(M_PI) * pdf)));
}

PathSample Integrator::trace(RayDifferential ray, PixelSampler& rng) const {
  PathSample out;
  C3f beta(1.0f);
  float etaScale = 1.0f;   // product of eta^2 over refractions, so RR ignores 1/eta^2
  bool specularBounce = false;
  float prevPdf = 0.0f;
  V3f prevP(0, 0, 0);
  // The ray cone: its width at the last vertex (world units) and the angle it opens at.
  float coneWidth = 0.0f, coneSpread = 0.0f;
  for (int depth = 0;; ++depth) {
    RayHit rh;
    if (!embree_.intersect(ray, rh)) {
      if (lights_.hasEnvironment()) {
        C3f Le = lights_.environment(ray.d);
        float w = (depth == 0 || specularBounce) ? 1.0f
                                                 : powerHeuristic(prevPdf, lights_.environmentPdf(ray.d));
        out.L += mul(beta, Le) * w;
      }
      break;
    }
    if (depth > 0) coneWidth += coneSpread * rh.t;
    SurfaceHit hit = hitRecord(ray, rh, coneWidth);
    if (hit.exactDifferentials) coneWidth = hit.footprint();
    // A mix material draws one extra sample to choose between its two materials.
    const bool mix = hit.materialId >= 0 && hit.materialId < int(scene_.materials.size()) &&
                     scene_.materials[hit.materialId].type == scene::MaterialType::Mix;
    const float uMix = mix ? rng.uniform() : 0.5f;
    // The path's last vertex only adds its emission: a shape that cannot emit needs no
    // material (no noise evaluated). The same draws are made, so the image is unchanged.
    if (depth > 0 && depth >= maxDepth_ && !lights_.mayEmit(hit)) break;
    MaterialParams params = resolveMaterial(scene_, procedural_, hit, uMix);
    if (depth == 0) {
      out.hit = true;
      out.albedo = params.baseColor;
      out.normal = hit.ns;
      out.depth = hit.t * dot(ray.d, camera_.forward());
      out.position = hit.p;
      out.footprint = hit.footprint();
    }
    C3f Le = lights_.emitted(hit);
    if (!isBlack(Le)) {
      float w = (depth == 0 || specularBounce) ? 1.0f : powerHeuristic(prevPdf, lights_.areaPdf(prevP, hit));
      out.L += mul(beta, Le) * w;
    }
    if (depth >= maxDepth_) break;

    const V3f wo = -ray.d;
    // Opaque surfaces: a shading normal that hides wo would black out the pixel (the
    // cube-corner wedges); transmissive ones keep theirs, refraction decides the side.
    if (params.type != scene::MaterialType::Dielectric && params.type != scene::MaterialType::Glass)
      ensureValidShadingNormal(hit, wo);
    Bsdf bsdf(params, hit, wo);
    if (!bsdf.isDelta()) {
      auto addDirect = [&](LightSample& ls) {
        C3f f = bsdf.eval(wo, ls.wi) * std::abs(dot(ls.wi, hit.ns));
        if (isBlack(f)) return;
        V3f o = offsetOrigin(hit, ls.wi);
        float tFar = std::isinf(ls.distance) ? ls.distance
                                              : length(hit.p + ls.wi * ls.distance - o) * (1.0f - 1e-4f);
        if (embree_.occluded(o, ls.wi, tFar)) return;
        // The emitter's textures only now: a sample that got here contributes unless they
        // are black (where sample() without deferral would have dropped it).
        if (!lights_.applyTextures(ls)) return;
        float w = ls.delta ? 1.0f : powerHeuristic(ls.pdf, bsdf.pdf(wo, ls.wi));
        out.L += mul(mul(beta, f), ls.Li) * (w / ls.pdf);
      };
      // A surface that reflects nothing adds nothing from the lights: its samples skip
      // them (the same draws are made, so the path's later draws are unchanged).
      const bool black = bsdf.reflectsNothing();
      for (int k = 0; k < lights_.deltaLightCount() && !black; ++k) {
        LightSample ls;
        if (lights_.sampleDeltaLight(k, hit.p, ls)) addDirect(ls);
      }
      LightSample ls;
      float uSel = rng.uniform();
      V2f uLight = rng.uniform2();
      if (!black && lights_.sample(hit.p, uSel, uLight, ls, true)) addDirect(ls);
    }

    BsdfSample bs;
    float uLobe = rng.uniform();
    V2f uDir = rng.uniform2();
    if (!bsdf.sample(wo, uLobe, uDir, bs)) break;
    beta = mul(beta, bs.f) * (std::abs(dot(bs.wi, hit.ns)) / bs.pdf);
    // A zero throughput adds nothing more (finite radiance times 0): the path ends here,
    // without tracing the bounce (each sample has its own draws, so none shift).
    if (!isFinite(beta) || isBlack(beta)) break;
    if (bs.transmission) etaScale *= sqr(bs.eta);
    specularBounce = bs.specular;
    if (!bs.specular) coneSpread = std::min(kMaxConeSpread, coneSpread + lobeSpread(bs.pdf));
    prevPdf = bs.pdf;
    prevP = hit.p;

    V3f origin = offsetOrigin(hit, bs.wi);
    if (bs.specular && ray.hasDifferentials) {
      ray = bs.transmission ? refractDifferential(ray, hit, bs.wi, origin, bs.eta)
                            : reflectDifferential(ray, hit, bs.wi, origin);
    } else {
      ray = RayDifferential{};
      ray.o = origin;
      ray.d = bs.wi;
    }

    // Russian roulette (pbrt-v4): survival probability from the throughput with the
    // refraction scaling removed, after the first few bounces.
    C3f rrBeta = beta * etaScale;
    if (depth >= 2 && maxComponent(rrBeta) < 1.0f) {
      float q = std::max(0.0f, 1.0f - maxComponent(rrBeta));
      if (rng.uniform() < q) break;
      beta /= (1.0f - q);
    }
  }
  return out;
}

}  // namespace gt::render

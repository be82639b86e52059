#include "render/surface_hit.h"

namespace gt::render {

void computeUvDerivatives(SurfaceHit& hit) {
  // Least squares: dp/dx = dpdu du/dx + dpdv dv/dx  ->  (A^T A) [du dv]^T = A^T dp/dx.
  float ata00 = dot(hit.dpdu, hit.dpdu), ata01 = dot(hit.dpdu, hit.dpdv),
        ata11 = dot(hit.dpdv, hit.dpdv);
  float det = ata00 * ata11 - ata01 * ata01;
  if (!(std::abs(det) > 1e-20f)) {
    hit.dudx = hit.dvdx = hit.dudy = hit.dvdy = 0.0f;
    return;
  }
  float inv = 1.0f / det;
  auto solve = [&](const V3f& dp, float& du, float& dv) {
    float b0 = dot(hit.dpdu, dp), b1 = dot(hit.dpdv, dp);
    du = (ata11 * b0 - ata01 * b1) * inv;
    dv = (ata00 * b1 - ata01 * b0) * inv;
    if (!std::isfinite(du)) du = 0.0f;
    if (!std::isfinite(dv)) dv = 0.0f;
  };
  solve(hit.dpdx, hit.dudx, hit.dvdx);
  solve(hit.dpdy, hit.dudy, hit.dvdy);
}

void computeDifferentials(const RayDifferential& ray, SurfaceHit& hit) {
  hit.exactDifferentials = false;
  hit.dpdx = hit.dpdy = V3f(0, 0, 0);
  if (!ray.hasDifferentials) return;
  float dx = dot(hit.ng, ray.rxDirection), dy = dot(hit.ng, ray.ryDirection);
  if (std::abs(dx) < 1e-9f || std::abs(dy) < 1e-9f) return;
  float tx = dot(hit.ng, hit.p - ray.rxOrigin) / dx;
  float ty = dot(hit.ng, hit.p - ray.ryOrigin) / dy;
  if (!std::isfinite(tx) || !std::isfinite(ty)) return;
  hit.dpdx = ray.rxOrigin + ray.rxDirection * tx - hit.p;
  hit.dpdy = ray.ryOrigin + ray.ryDirection * ty - hit.p;
  hit.exactDifferentials = true;
  computeUvDerivatives(hit);
}

namespace {
V3f dndx(const SurfaceHit& h) { return h.dndu * h.dudx + h.dndv * h.dvdx; }
V3f dndy(const SurfaceHit& h) { return h.dndu * h.dudy + h.dndv * h.dvdy; }
}  // namespace

RayDifferential reflectDifferential(const RayDifferential& in, const SurfaceHit& hit,
                                    const V3f& wi, const V3f& origin) {
  RayDifferential out;
  out.o = origin;
  out.d = wi;
  if (!in.hasDifferentials) return out;
  // Igehy 1999 / pbrt-v3: wi = -wo + 2 (wo.n) n, differentiated with dwo = -(d' - d).
  V3f n = hit.ns, wo = -in.d;
  V3f dndX = dndx(hit), dndY = dndy(hit);
  V3f dwodx = -in.rxDirection - wo, dwody = -in.ryDirection - wo;
  float dDNdx = dot(dwodx, n) + dot(wo, dndX);
  float dDNdy = dot(dwody, n) + dot(wo, dndY);
  out.hasDifferentials = true;
  out.rxOrigin = origin + hit.dpdx;
  out.ryOrigin = origin + hit.dpdy;
  out.rxDirection = wi - dwodx + (dndX * dot(wo, n) + n * dDNdx) * 2.0f;
  out.ryDirection = wi - dwody + (dndY * dot(wo, n) + n * dDNdy) * 2.0f;
  return out;
}

RayDifferential refractDifferential(const RayDifferential& in, const SurfaceHit& hit,
                                    const V3f& wi, const V3f& origin, float eta) {
  RayDifferential out;
  out.o = origin;
  out.d = wi;
  if (!in.hasDifferentials) return out;
  // wi = -wo/eta + mu n with mu = cos_o/eta - cos_t and cos_t^2 = 1 - (1 - cos_o^2)/eta^2
  // (n on wo's side). Differentiating: dwi = -dwo/eta + mu dn + dmu n, with
  // dmu = (1/eta - cos_o / (eta^2 cos_t)) dcos_o and dcos_o = dwo.n + wo.dn.
  V3f wo = -in.d;
  V3f n = hit.ns, dndX = dndx(hit), dndY = dndy(hit);
  if (dot(wo, n) < 0.0f) {
    n = -n;
    dndX = -dndX;
    dndY = -dndY;
  }
  float cosO = dot(wo, n), cosT = std::abs(dot(wi, n));
  if (cosT < 1e-6f) return out;
  float mu = cosO / eta - cosT;
  float k = 1.0f / eta - cosO / (eta * eta * cosT);
  V3f dwodx = -in.rxDirection - wo, dwody = -in.ryDirection - wo;
  float dCosdx = dot(dwodx, n) + dot(wo, dndX);
  float dCosdy = dot(dwody, n) + dot(wo, dndY);
  out.hasDifferentials = true;
  out.rxOrigin = origin + hit.dpdx;
  out.ryOrigin = origin + hit.dpdy;
  out.rxDirection = wi - dwodx / eta + dndX * mu + n * (k * dCosdx);
  out.ryDirection = wi - dwody / eta + dndY * mu + n * (k * dCosdy);
  return out;
}

}  // namespace gt::render

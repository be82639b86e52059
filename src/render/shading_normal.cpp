#include "render/shading_normal.h"

namespace gt::render {

void setShadingNormal(SurfaceHit& hit, const V3f& n) {
  hit.ns = n;
  V3f s = hit.shading.s - n * dot(hit.shading.s, n);
  if (!(dot(s, s) > 1e-12f)) s = std::abs(n.x) < 0.9f ? cross(V3f(1, 0, 0), n) : cross(V3f(0, 1, 0), n);
  s = normalize(s);
  hit.shading.n = n;
  hit.shading.s = s;
  hit.shading.t = cross(n, s);
}

V3f validReflectionNormal(const V3f& ng, const V3f& wo, const V3f& ns) {
  const float iz = dot(wo, ng);
  const float h = std::min(0.9f * iz, 0.01f);  // the height the reflection must reach
  if (dot(reflect(wo, ns), ng) >= h) return ns;
  // Frame: z = ng, x = the part of ns orthogonal to ng. Candidates n = nx x + nz z with
  // nx >= 0, nx^2 + nz^2 = 1. The reflection's height 2 (n.wo) nz - iz = h, squared to
  // remove the root, is a quadratic in nz^2:
  //   a nz^4 - (a + h iz) nz^2 + (h + iz)^2 / 4 = 0,   a = ix^2 + iz^2,
  // whose roots are nz^2 = ((a + h iz) +- |ix| sqrt(a - h^2)) / (2a).
  V3f x = ns - ng * dot(ns, ng);
  const float xl = length(x);
  if (!(xl > 1e-7f)) return ng;
  x = x / xl;
  const float ix = dot(wo, x);
  const float a = ix * ix + iz * iz;
  if (!(a > 1e-12f)) return ng;
  const float root = std::abs(ix) * safeSqrt(a - h * h);
  const float c = a + h * iz;
  // Turning ns towards ng, the height rises from below h (at ns) to iz >= h (at ng),
  // so a root lies between them. Squaring admits a spurious root, and a true one may
  // lie beyond ns: keep roots whose reflection really reaches h and that lie between
  // ns and ng, and of those the one nearest ns (the least bending).
  const float nsz = dot(ns, ng);
  V3f best = ng;
  float bestNz = 2.0f;
  for (float z2 : {(c + root) / (2.0f * a), (c - root) / (2.0f * a)}) {
    if (!(z2 > 1e-5f && z2 <= 1.0f + 1e-5f)) continue;
    const float nz = std::sqrt(std::min(z2, 1.0f)), nx = safeSqrt(1.0f - z2);
    const float height = 2.0f * (nx * ix + nz * iz) * nz - iz;
    if (std::abs(height - h) > 1e-3f || nz < nsz - 1e-6f || nz >= bestNz) continue;
    bestNz = nz;
    best = x * nx + ng * nz;
  }
  return normalize(best);
}

void ensureValidShadingNormal(SurfaceHit& hit, const V3f& wo) {
  const float side = dot(wo, hit.ng) < 0.0f ? -1.0f : 1.0f;
  const V3f ng = hit.ng * side;
  V3f ns = hit.ns * side;
  if (dot(ns, ng) < 0.0f) ns = -ns;
  const V3f n = validReflectionNormal(ng, wo, ns) * side;
  if (n != hit.ns) setShadingNormal(hit, n);
}

}  // namespace gt::render

// Implicit surfaces as Embree user geometry: one primitive whose bounds are the surface's
// object-space bounds; the intersect/occluded callbacks trace the field
// (ImplicitSurface::intersect) on the ray Embree hands over, which for a surface placed by
// an instance is already in object space (its direction not normalised: t is the same
// parameter in both spaces).
#include "render/implicit_geometry.h"

#include <cmath>
#include <string>

namespace gt::render {

namespace {

void boundsFunction(const RTCBoundsFunctionArguments* args) {
  const auto* surface = static_cast<const geom::ImplicitSurface*>(args->geometryUserPtr);
  const Imath::Box3f b = surface->bounds();
  const float pad = surface->hitTolerance();  // intersect clips to the bounds plus this
  RTCBounds* o = args->bounds_o;
  o->lower_x = b.min.x - pad, o->lower_y = b.min.y - pad, o->lower_z = b.min.z - pad;
  o->upper_x = b.max.x + pad, o->upper_y = b.max.y + pad, o->upper_z = b.max.z + pad;
}

void intersectFunction(const RTCIntersectFunctionNArguments* args) {
  const auto* surface = static_cast<const geom::ImplicitSurface*>(args->geometryUserPtr);
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
  const unsigned N = args->N;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] != -1) continue;
    const V3f o(RTCRayN_org_x(rays, N, i), RTCRayN_org_y(rays, N, i), RTCRayN_org_z(rays, N, i));
    const V3f d(RTCRayN_dir_x(rays, N, i), RTCRayN_dir_y(rays, N, i), RTCRayN_dir_z(rays, N, i));
    float t;
    if (!surface->intersect(o, d, RTCRayN_tnear(rays, N, i), RTCRayN_tfar(rays, N, i), t)) continue;
    const V3f g = surface->gradient(o + d * t);
    RTCRayN_tfar(rays, N, i) = t;
    RTCHitN_Ng_x(hits, N, i) = g.x;
    RTCHitN_Ng_y(hits, N, i) = g.y;
    RTCHitN_Ng_z(hits, N, i) = g.z;
    RTCHitN_u(hits, N, i) = 0.0f;
    RTCHitN_v(hits, N, i) = 0.0f;
    RTCHitN_primID(hits, N, i) = args->primID;
    RTCHitN_geomID(hits, N, i) = args->geomID;
    for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l)
      RTCHitN_instID(hits, N, i, l) = args->context->instID[l];
  }
}

void occludedFunction(const RTCOccludedFunctionNArguments* args) {
  const auto* surface = static_cast<const geom::ImplicitSurface*>(args->geometryUserPtr);
  const unsigned N = args->N;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] != -1) continue;
    const V3f o(RTCRayN_org_x(args->ray, N, i), RTCRayN_org_y(args->ray, N, i), RTCRayN_org_z(args->ray, N, i));
    const V3f d(RTCRayN_dir_x(args->ray, N, i), RTCRayN_dir_y(args->ray, N, i), RTCRayN_dir_z(args->ray, N, i));
    float t;
    if (surface->intersect(o, d, RTCRayN_tnear(args->ray, N, i), RTCRayN_tfar(args->ray, N, i), t))
      RTCRayN_tfar(args->ray, N, i) = -std::numeric_limits<float>::infinity();
  }
}

}  // namespace

RTCScene newImplicitScene(RTCDevice device, const geom::ImplicitSurface& surface) {
  const Imath::Box3f b = surface.bounds();
  if (b.isEmpty() || !std::isfinite(b.min.x + b.min.y + b.min.z + b.max.x + b.max.y + b.max.z))
    throw RenderError("implicit surface '" + surface.name + "': bounds are empty or not finite");
  RTCScene scene = rtcNewScene(device);
  if (!scene) throw RenderError("embree: cannot create a scene for implicit surface '" + surface.name + "'");
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (!g) {
    rtcReleaseScene(scene);
    throw RenderError("embree: cannot create user geometry for implicit surface '" + surface.name + "'");
  }
  rtcSetGeometryUserPrimitiveCount(g, 1);
  // The callbacks only read the surface; setTime changes it between frames (then
  // updateImplicitScene), never during a render.
  rtcSetGeometryUserData(g, const_cast<geom::ImplicitSurface*>(&surface));
  rtcSetGeometryBoundsFunction(g, boundsFunction, nullptr);
  rtcSetGeometryIntersectFunction(g, intersectFunction);
  rtcSetGeometryOccludedFunction(g, occludedFunction);
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene, g, 0);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  try {
    throwIfEmbreeError(device, "building implicit surface '" + surface.name + "'");
  } catch (...) {
    rtcReleaseScene(scene);
    throw;
  }
  return scene;
}

void updateImplicitScene(RTCScene scene) {
  // Re-committing the geometry marks it modified, so the scene commit re-queries the
  // bounds callback. Scenes instancing this one must be committed again afterwards (their
  // instance bounds changed).
  RTCGeometry g = rtcGetGeometry(scene, 0);
  if (g) rtcCommitGeometry(g);
  rtcCommitScene(scene);
}

void implicitSurfaceHit(const geom::ImplicitSurface& surface, const Ray& ray, const RayHit& h,
                        const Imath::M44f& toWorld, const Imath::M44f& worldToObject,
                        const Imath::M44f& normalToWorld, SurfaceHit& s) {
  s.p = ray.o + ray.d * h.t;
  // World-space unit normal field: the object gradient under the inverse transpose.
  auto normalAt = [&](const V3f& pw) {
    V3f n = normalize(xformDir(normalToWorld, surface.gradient(xformPoint(worldToObject, pw))));
    return dot(n, n) > 0.0f ? n : V3f(0, 0, 1);
  };
  const V3f n = normalAt(s.p);
  s.ng = s.ns = n;
  s.frontFace = dot(ray.d, n) < 0.0f;
  s.shading.n = n;
  orthonormalBasis(n, s.shading.s, s.shading.t);
  // The parametrisation is arc length along the frame's tangents (no uvs): dp/du = s,
  // dp/dv = t, so computeUvDerivatives recovers the footprint in that frame.
  s.hasUv = false;
  s.uv = V2f(0, 0);
  s.dpdu = s.shading.s;
  s.dpdv = s.shading.t;
  // dn/du, dn/dv: central differences of the normal field along s and t (the
  // derivative of the normalised gradient along a tangent is the shape operator, also
  // off the surface to first order). Step: 1e-3 of the object's size in world units —
  // small against its curvature radii, large against float noise of the normal.
  const Imath::Box3f b = surface.bounds();
  const float hStep = std::max(1e-3f * length(xformDir(toWorld, b.size())), 1e-6f);
  auto tangentOnly = [&](V3f v) { return v - n * dot(n, v); };
  s.dndu = tangentOnly((normalAt(s.p + s.shading.s * hStep) - normalAt(s.p - s.shading.s * hStep)) / (2.0f * hStep));
  s.dndv = tangentOnly((normalAt(s.p + s.shading.t * hStep) - normalAt(s.p - s.shading.t * hStep)) / (2.0f * hStep));
}

}  // namespace gt::render

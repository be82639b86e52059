#include "render/point_geometry.h"

#include <cmath>
#include <string>

namespace gt::render {
namespace {

// Overlapping discs of a curved surface are not coplanar: a ray leaving disc i (a
// shadow or bounce ray from p) starts a hair below its neighbours' planes and would hit
// them at once (self-shadowing "acne" far beyond offsetOrigin's epsilon: the planes
// differ by ~r^2 / R). So a disc ignores rays that start within `kIgnoreFactor` of its
// radius from its centre: there the ray leaves the same bit of surface the disc stands
// for. The factor is 2 because a ray leaving at a shallow angle meets a neighbour's
// plane up to one radius beyond its centre's ball; real occluders of such a ray are
// other parts of the surface, many radii away (detail finer than a disc is not
// represented by the cloud anyway). Rays are in object space here: Embree hands the
// instanced geometry's filter the ray transformed into the instance.
constexpr float kIgnoreFactor = 2.0f;

void ignoreOwnSurface(const RTCFilterFunctionNArguments* args) {
  const auto* points = static_cast<const float*>(args->geometryUserPtr);  // x y z r per point
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const float* c = points + 4 * std::size_t(prim);
    const float dx = RTCRayN_org_x(args->ray, args->N, i) - c[0];
    const float dy = RTCRayN_org_y(args->ray, args->N, i) - c[1];
    const float dz = RTCRayN_org_z(args->ray, args->N, i) - c[2];
    const float reach = kIgnoreFactor * c[3];
    if (dx * dx + dy * dy + dz * dz < reach * reach) args->valid[i] = 0;
  }
}

}  // namespace

RTCScene newPointScene(RTCDevice device, const geom::PointCloud& cloud) {
  const std::size_t n = cloud.size();
  if (cloud.normals.size() != n || cloud.radii.size() != n || (cloud.hasColors() && cloud.colors.size() != n))
    throw RenderError("point cloud '" + cloud.name + "': normals, radii or colours missing for some points");
  if (!rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_POINT_GEOMETRY_SUPPORTED))
    throw RenderError("point cloud '" + cloud.name + "': this Embree build has no point geometry support");
  const bool filters = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED) != 0;
  for (std::size_t i = 0; i < n; ++i) {
    const V3f& p = cloud.positions[i];
    const float r = cloud.radii[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !(r > 0.0f) || !std::isfinite(r))
      throw RenderError("point cloud '" + cloud.name + "': point " + std::to_string(i) +
                        " has a non-finite position or a radius that is not > 0");
  }

  RTCScene scene = rtcNewScene(device);
  try {
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
    throwIfEmbreeError(device, "creating the disc geometry of point cloud '" + cloud.name + "'");
    rtcAttachGeometryByID(scene, g, 0);  // the scene owns the geometry from here on
    rtcReleaseGeometry(g);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), n));
    auto* nb = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), n));
    throwIfEmbreeError(device, "allocating " + std::to_string(n) + " points of point cloud '" + cloud.name + "'");
    for (std::size_t i = 0; i < n; ++i) {
      const V3f& p = cloud.positions[i];
      const V3f nrm = normalize(cloud.normals[i]);
      v[4 * i + 0] = p.x, v[4 * i + 1] = p.y, v[4 * i + 2] = p.z, v[4 * i + 3] = cloud.radii[i];
      nb[3 * i + 0] = nrm.x, nb[3 * i + 1] = nrm.y, nb[3 * i + 2] = nrm.z;
    }
    if (filters) {
      // The vertex buffer (x, y, z, r) lives as long as the geometry, i.e. the scene.
      rtcSetGeometryUserData(g, v);
      rtcSetGeometryIntersectFilterFunction(g, ignoreOwnSurface);
      rtcSetGeometryOccludedFilterFunction(g, ignoreOwnSurface);
    }
    rtcCommitGeometry(g);
    rtcCommitScene(scene);
    throwIfEmbreeError(device, "building the disc scene of point cloud '" + cloud.name + "'");
  } catch (...) {
    rtcReleaseScene(scene);
    throw;
  }
  return scene;
}

void pointSurfaceHit(const geom::PointCloud& cloud, const Ray& ray, const RayHit& h, const Imath::M44f& /*toWorld*/,
                     const Imath::M44f& normalToWorld, SurfaceHit& s) {
  const std::size_t i = std::size_t(h.prim);
  // The hit lies on the disc's plane: the world ray at t (instancing keeps t, as
  // Embree does not renormalise the transformed direction).
  s.p = ray.o + ray.d * h.t;
  const V3f n = normalize(xformDir(normalToWorld, cloud.normals[i]));
  s.ng = s.ns = n;
  s.frontFace = dot(ray.d, n) < 0.0f;
  s.shading.n = n;
  orthonormalBasis(n, s.shading.s, s.shading.t);
  // A unit-speed parametrisation of the disc's plane along the frame: u, v are lengths.
  s.hasUv = false;
  s.dpdu = s.shading.s;
  s.dpdv = s.shading.t;
  s.uv = V2f(0.0f, 0.0f);  // no parameterisation: image textures see one texel
  s.dndu = s.dndv = V3f(0, 0, 0);  // a disc is flat
  if (cloud.hasColors()) {
    s.hasVertexColor = true;
    s.vertexColor = cloud.colors[i];
  }
}

}  // namespace gt::render

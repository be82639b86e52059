#include "render/embree_scene.h"

#include <cmath>
#include <cstring>
#include <string>

namespace gt::render {

namespace {

// Embree reports errors through this callback on the calling thread; the message is
// kept for the rtcGetDeviceError check that follows each step of the build.
thread_local std::string lastEmbreeMessage;
void embreeError(void*, RTCError, const char* message) { lastEmbreeMessage = message ? message : ""; }

void throwIfError(RTCDevice device, const std::string& what) {
  RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE)
    throw RenderError("embree: " + what + " failed (error " + std::to_string(int(err)) +
                      (lastEmbreeMessage.empty() ? "" : ": " + lastEmbreeMessage) + ")");
}

// Shape transforms are affine: skip Imath's projective divide (hit records are hot).
inline V3f xformPoint(const Imath::M44f& m, const V3f& p) {
  return {p.x * m[0][0] + p.y * m[1][0] + p.z * m[2][0] + m[3][0],
          p.x * m[0][1] + p.y * m[1][1] + p.z * m[2][1] + m[3][1],
          p.x * m[0][2] + p.y * m[1][2] + p.z * m[2][2] + m[3][2]};
}
inline V3f xformDir(const Imath::M44f& m, const V3f& d) {
  return {d.x * m[0][0] + d.y * m[1][0] + d.z * m[2][0], d.x * m[0][1] + d.y * m[1][1] + d.z * m[2][1],
          d.x * m[0][2] + d.y * m[1][2] + d.z * m[2][2]};
}

}  // namespace

RTCDevice embreeDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw RenderError("embree: cannot create a device");
    rtcSetDeviceErrorFunction(d, embreeError, nullptr);
    return d;
  }();
  return device;
}

EmbreeScene::EmbreeScene(const scene::Scene& scene) : scene_(scene) {
  try {
    build(scene);
  } catch (...) {
    release();  // the destructor does not run for a constructor that throws
    throw;
  }
}

void EmbreeScene::build(const scene::Scene& scene) {
  RTCDevice device = embreeDevice();
  const int meshCount = int(scene.meshes.size());
  std::vector<bool> used(meshCount, false);
  for (const auto& shape : scene.shapes)
    if (shape.mesh >= 0 && shape.mesh < meshCount) used[shape.mesh] = true;

  meshScenes_.assign(meshCount, nullptr);
  for (int m = 0; m < meshCount; ++m) {
    const geom::TriangleMesh& mesh = scene.meshes[m];
    if (!used[m] || mesh.triangleCount() == 0) continue;
    for (uint32_t index : mesh.indices)
      if (index >= mesh.positions.size())
        throw RenderError("mesh '" + mesh.name + "': vertex index " + std::to_string(index) +
                          " out of range (" + std::to_string(mesh.positions.size()) +
                          " vertices)");
    RTCScene s = rtcNewScene(device);
    meshScenes_[m] = s;  // owned from here on (released on error)
    rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcAttachGeometryByID(s, g, 0);  // the scene owns the geometry from here on
    rtcReleaseGeometry(g);
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
    // rtcSetNewGeometryBuffer pads the allocation as Embree's SIMD loads require.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.triangleCount()));
    throwIfError(device, "allocating mesh '" + mesh.name + "'");
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      v[3 * i + 0] = mesh.positions[i].x;
      v[3 * i + 1] = mesh.positions[i].y;
      v[3 * i + 2] = mesh.positions[i].z;
    }
    std::memcpy(idx, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
    rtcCommitGeometry(g);
    rtcCommitScene(s);
    throwIfError(device, "building mesh '" + mesh.name + "'");
  }

  top_ = rtcNewScene(device);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_HIGH);
  placed_.resize(scene.shapes.size());
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const scene::Shape& shape = scene.shapes[i];
    if (shape.mesh < 0 || shape.mesh >= meshCount || !meshScenes_[shape.mesh]) continue;
    const Imath::M44f& m = shape.objectToWorld;
    bool finite = true;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) finite = finite && std::isfinite(m[r][c]);
    if (!finite || m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f)
      throw RenderError("shape '" + shape.name + "': transform is not a finite affine matrix");
    float det = m.determinant();
    if (!(std::abs(det) > 1e-30f))
      throw RenderError("shape '" + shape.name + "': transform is singular (determinant 0)");
    Placed& pl = placed_[i];
    pl.mesh = &scene.meshes[shape.mesh];
    pl.toWorld = shape.objectToWorld;
    pl.normalToWorld = shape.objectToWorld.inverse().transposed();
    pl.mirrored = det < 0.0f;
    pl.material = shape.material;
    pl.faceted = shape.faceted;
    RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, meshScenes_[shape.mesh]);
    // Imath's row-vector M44f laid out row by row is the column-major 4x4 of the
    // column-vector transform Embree expects.
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &pl.toWorld[0][0]);
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(top_, inst, unsigned(i));
    rtcReleaseGeometry(inst);
  }
  rtcCommitScene(top_);
  throwIfError(device, "building the scene");

  RTCBounds b;
  rtcGetSceneBounds(top_, &b);
  if (b.lower_x <= b.upper_x) {
    V3f lo(b.lower_x, b.lower_y, b.lower_z), hi(b.upper_x, b.upper_y, b.upper_z);
    center_ = (lo + hi) * 0.5f;
    radius_ = std::max(1e-3f, length(hi - lo) * 0.5f);
  }
}

EmbreeScene::~EmbreeScene() { release(); }

void EmbreeScene::release() {
  if (top_) rtcReleaseScene(top_);
  top_ = nullptr;
  for (RTCScene& s : meshScenes_) {
    if (s) rtcReleaseScene(s);
    s = nullptr;
  }
}

bool EmbreeScene::intersect(const Ray& ray, RayHit& hit, float tNear, float tFar) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = ray.o.x;
  rh.ray.org_y = ray.o.y;
  rh.ray.org_z = ray.o.z;
  rh.ray.dir_x = ray.d.x;
  rh.ray.dir_y = ray.d.y;
  rh.ray.dir_z = ray.d.z;
  rh.ray.tnear = tNear;
  rh.ray.tfar = tFar;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  hit.shape = int(rh.hit.instID[0]);
  hit.prim = int(rh.hit.primID);
  return true;
}

bool EmbreeScene::occluded(const V3f& o, const V3f& d, float tFar, float tNear) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  r.org_x = o.x;
  r.org_y = o.y;
  r.org_z = o.z;
  r.dir_x = d.x;
  r.dir_y = d.y;
  r.dir_z = d.z;
  r.tnear = tNear;
  r.tfar = tFar;
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(top_, &context, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

void EmbreeScene::worldTriangle(int shape, int prim, V3f& p0, V3f& p1, V3f& p2) const {
  const Placed& pl = placed_[shape];
  const uint32_t* tri = &pl.mesh->indices[3 * std::size_t(prim)];
  p0 = xformPoint(pl.toWorld, pl.mesh->positions[tri[0]]);
  p1 = xformPoint(pl.toWorld, pl.mesh->positions[tri[1]]);
  p2 = xformPoint(pl.toWorld, pl.mesh->positions[tri[2]]);
}

V3f EmbreeScene::orientedNormal(int shape, int prim, float b1, float b2) const {
  const Placed& pl = placed_[shape];
  V3f p0, p1, p2;
  worldTriangle(shape, prim, p0, p1, p2);
  V3f ng = normalize(cross(p1 - p0, p2 - p0));
  if (pl.mirrored) ng = -ng;
  if (pl.mesh->hasNormals() && !pl.faceted) {
    const uint32_t* tri = &pl.mesh->indices[3 * std::size_t(prim)];
    const auto& n = pl.mesh->normals;
    V3f ni = n[tri[0]] * (1.0f - b1 - b2) + n[tri[1]] * b1 + n[tri[2]] * b2;
    if (dot(xformDir(pl.normalToWorld, ni), ng) < 0.0f) ng = -ng;
  }
  return ng;
}

SurfaceHit EmbreeScene::surfaceHit(const Ray& ray, const RayHit& h) const {
  const Placed& pl = placed_[h.shape];
  const geom::TriangleMesh& mesh = *pl.mesh;
  const uint32_t* tri = &mesh.indices[3 * std::size_t(h.prim)];
  const float b1 = h.u, b2 = h.v, b0 = 1.0f - b1 - b2;

  SurfaceHit s;
  s.t = h.t;
  s.shapeId = h.shape;
  s.primId = h.prim;
  s.meshId = scene_.shapes[h.shape].mesh;
  s.materialId = pl.material;

  V3f p0, p1, p2;
  worldTriangle(h.shape, h.prim, p0, p1, p2);
  s.p = p0 * b0 + p1 * b1 + p2 * b2;
  V3f ng = normalize(cross(p1 - p0, p2 - p0));
  if (pl.mirrored) ng = -ng;

  // Parametrisation: mesh uvs, or barycentrics when there are none or they degenerate.
  V2f uv0(0, 0), uv1(1, 0), uv2(0, 1);
  if (mesh.hasUvs()) {
    uv0 = mesh.uvs[tri[0]];
    uv1 = mesh.uvs[tri[1]];
    uv2 = mesh.uvs[tri[2]];
  }
  V2f duv02 = uv0 - uv2, duv12 = uv1 - uv2;
  float det = duv02.x * duv12.y - duv02.y * duv12.x;
  bool degenerateUv = std::abs(det) < 1e-12f;
  if (degenerateUv) {
    uv0 = V2f(0, 0), uv1 = V2f(1, 0), uv2 = V2f(0, 1);
    duv02 = uv0 - uv2, duv12 = uv1 - uv2;
    det = duv02.x * duv12.y - duv02.y * duv12.x;
  }
  s.hasUv = mesh.hasUvs() && !degenerateUv;
  s.uv = uv0 * b0 + uv1 * b1 + uv2 * b2;
  float invDet = 1.0f / det;
  V3f dp02 = p0 - p2, dp12 = p1 - p2;
  s.dpdu = (dp02 * duv12.y - dp12 * duv02.y) * invDet;
  s.dpdv = (dp12 * duv02.x - dp02 * duv12.x) * invDet;

  // Shading normal and its derivatives.
  V3f ns = ng;
  s.dndu = s.dndv = V3f(0, 0, 0);
  if (mesh.hasNormals() && !pl.faceted) {
    V3f n0 = xformDir(pl.normalToWorld, mesh.normals[tri[0]]);
    V3f n1 = xformDir(pl.normalToWorld, mesh.normals[tri[1]]);
    V3f n2 = xformDir(pl.normalToWorld, mesh.normals[tri[2]]);
    V3f ni = n0 * b0 + n1 * b1 + n2 * b2;
    if (dot(ni, ni) > 1e-20f) {
      ns = normalize(ni);
      // pbrt convention: the geometric normal follows the vertex normals' side, so a
      // mesh whose winding disagrees with its normals still shades (and emits) outward.
      if (dot(ns, ng) < 0.0f) ng = -ng;
      V3f dn1 = n0 - n2, dn2 = n1 - n2;
      s.dndu = (dn1 * duv12.y - dn2 * duv02.y) * invDet;
      s.dndv = (dn2 * duv02.x - dn1 * duv12.x) * invDet;
    }
  }
  s.ng = ng;
  s.ns = ns;
  s.frontFace = dot(ray.d, ng) < 0.0f;

  // Tangent frame.
  V3f tangent(0, 0, 0);
  if (mesh.hasTangents()) {
    const auto& t = mesh.tangents;
    Imath::V4f ti = t[tri[0]] * b0 + t[tri[1]] * b1 + t[tri[2]] * b2;
    tangent = xformDir(pl.toWorld, V3f(ti.x, ti.y, ti.z));
  } else if (s.hasUv) {
    tangent = s.dpdu;
  }
  tangent = tangent - ns * dot(ns, tangent);
  if (dot(tangent, tangent) > 1e-12f) {
    s.shading.n = ns;
    s.shading.s = normalize(tangent);
    s.shading.t = cross(ns, s.shading.s);
  } else {
    s.shading.n = ns;
    orthonormalBasis(ns, s.shading.s, s.shading.t);
  }
  return s;
}

}  // namespace gt::render

#include "render/embree_scene.h"

#include "render/implicit_geometry.h"
#include "render/point_geometry.h"
#include "render/texture.h"

#include <cmath>
#include <cstring>
#include <string>

namespace gt::render {

namespace {

// Embree reports errors through this callback on the calling thread; the message is
// kept for the rtcGetDeviceError check that follows each step of the build.
thread_local std::string lastEmbreeMessage;
void embreeError(void*, RTCError, const char* message) { lastEmbreeMessage = message ? message : ""; }

}  // namespace

void throwIfEmbreeError(RTCDevice device, const std::string& what) {
  RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE)
    throw RenderError("embree: " + what + " failed (error " + std::to_string(int(err)) +
                      (lastEmbreeMessage.empty() ? "" : ": " + lastEmbreeMessage) + ")");
}

RTCDevice embreeDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw RenderError("embree: cannot create a device");
    rtcSetDeviceErrorFunction(d, embreeError, nullptr);
    return d;
  }();
  return device;
}

EmbreeScene::EmbreeScene(const scene::Scene& scene, RebuildMode mode) : scene_(scene), mode_(mode) {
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

  // Meshes some shape draws with a material that is not simply there for every ray:
  // glTF alpha mask or blend, or single-sided (culled from behind).
  std::vector<bool> filtered(meshCount, false);
  for (const auto& shape : scene.shapes)
    if (shape.mesh >= 0 && shape.mesh < meshCount && shape.material >= 0 &&
        shape.material < int(scene.materials.size())) {
      const scene::Material& mat = scene.materials[shape.material];
      if (mat.alphaMode != scene::AlphaMode::Opaque || !mat.doubleSided) filtered[shape.mesh] = true;
    }

  meshScenes_.assign(meshCount, nullptr);
  meshGeometry_.assign(meshCount, nullptr);
  meshVertices_.assign(meshCount, nullptr);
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
    // Deforming meshes under Refit: a refittable BVH (see the header). Everything else,
    // and deforming meshes under Rebuild, as for stills.
    const bool refit = mesh.deforming() && mode_ == RebuildMode::Refit;
    rtcSetSceneFlags(s, refit ? RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC) : RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s, refit ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcAttachGeometryByID(s, g, 0);  // the scene owns the geometry from here on
    rtcReleaseGeometry(g);
    meshGeometry_[m] = g;
    rtcSetGeometryBuildQuality(g, refit ? RTC_BUILD_QUALITY_REFIT : RTC_BUILD_QUALITY_HIGH);
    // rtcSetNewGeometryBuffer pads the allocation as Embree's SIMD loads require.
    meshVertices_[m] = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.triangleCount()));
    throwIfEmbreeError(device, "allocating mesh '" + mesh.name + "'");
    uploadVertices(m);
    std::memcpy(idx, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
    if (filtered[m]) {
      rtcSetGeometryUserData(g, this);
      rtcSetGeometryIntersectFilterFunction(g, surfaceFilter);
      rtcSetGeometryOccludedFilterFunction(g, surfaceFilter);
    }
    rtcCommitGeometry(g);
    rtcCommitScene(s);
    throwIfEmbreeError(device, "building mesh '" + mesh.name + "'");
  }

  // Implicit surfaces and point clouds: one object scene each, instanced like meshes.
  std::vector<bool> usedImplicit(scene.implicits.size(), false), usedPoints(scene.pointClouds.size(), false);
  for (const auto& shape : scene.shapes) {
    if (shape.kind == scene::ShapeKind::Implicit && shape.implicit >= 0 && shape.implicit < int(usedImplicit.size()))
      usedImplicit[shape.implicit] = true;
    if (shape.kind == scene::ShapeKind::Points && shape.points >= 0 && shape.points < int(usedPoints.size()))
      usedPoints[shape.points] = true;
  }
  implicitScenes_.assign(scene.implicits.size(), nullptr);
  for (std::size_t i = 0; i < scene.implicits.size(); ++i)
    if (usedImplicit[i]) implicitScenes_[i] = newImplicitScene(device, scene.implicits[i]);
  pointScenes_.assign(scene.pointClouds.size(), nullptr);
  for (std::size_t i = 0; i < scene.pointClouds.size(); ++i)
    if (usedPoints[i] && scene.pointClouds[i].size() > 0) pointScenes_[i] = newPointScene(device, scene.pointClouds[i]);

  top_ = rtcNewScene(device);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_HIGH);
  placed_.resize(scene.shapes.size());
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const scene::Shape& shape = scene.shapes[i];
    RTCScene object = nullptr;
    Placed& pl = placed_[i];
    pl.kind = shape.kind;
    switch (shape.kind) {
      case scene::ShapeKind::Mesh:
        if (shape.mesh < 0 || shape.mesh >= meshCount || !meshScenes_[shape.mesh]) continue;
        object = meshScenes_[shape.mesh];
        pl.mesh = &scene.meshes[shape.mesh];
        break;
      case scene::ShapeKind::Implicit:
        if (shape.implicit < 0 || shape.implicit >= int(implicitScenes_.size()) || !implicitScenes_[shape.implicit])
          continue;
        object = implicitScenes_[shape.implicit];
        pl.implicit = &scene.implicits[shape.implicit];
        break;
      case scene::ShapeKind::Points:
        if (shape.points < 0 || shape.points >= int(pointScenes_.size()) || !pointScenes_[shape.points]) continue;
        object = pointScenes_[shape.points];
        pl.points = &scene.pointClouds[shape.points];
        break;
    }
    place(pl, shape);
    pl.present = true;
    pl.material = shape.material;
    pl.faceted = shape.faceted;
    RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, object);
    // Imath's row-vector M44f laid out row by row is the column-major 4x4 of the
    // column-vector transform Embree expects.
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &pl.toWorld[0][0]);
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(top_, inst, unsigned(i));
    rtcReleaseGeometry(inst);
  }
  rtcCommitScene(top_);
  throwIfEmbreeError(device, "building the scene");

  updateBounds();
}

void EmbreeScene::place(Placed& pl, const scene::Shape& shape) const {
  const Imath::M44f& m = shape.objectToWorld;
  bool finite = true;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) finite = finite && std::isfinite(m[r][c]);
  if (!finite || m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f)
    throw RenderError("shape '" + shape.name + "': transform is not a finite affine matrix");
  float det = m.determinant();
  if (!(std::abs(det) > 1e-30f))
    throw RenderError("shape '" + shape.name + "': transform is singular (determinant 0)");
  pl.toWorld = shape.objectToWorld;
  pl.worldToObject = shape.objectToWorld.inverse();
  pl.normalToWorld = pl.worldToObject.transposed();
  pl.mirrored = det < 0.0f;
}

void EmbreeScene::uploadVertices(int m) {
  const geom::TriangleMesh& mesh = scene_.meshes[m];
  float* v = meshVertices_[m];
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    v[3 * i + 0] = mesh.positions[i].x;
    v[3 * i + 1] = mesh.positions[i].y;
    v[3 * i + 2] = mesh.positions[i].z;
  }
}

void EmbreeScene::updateBounds() {
  RTCBounds b;
  rtcGetSceneBounds(top_, &b);
  if (b.lower_x <= b.upper_x) {
    V3f lo(b.lower_x, b.lower_y, b.lower_z), hi(b.upper_x, b.upper_y, b.upper_z);
    center_ = (lo + hi) * 0.5f;
    radius_ = std::max(1e-3f, length(hi - lo) * 0.5f);
  }
}

void EmbreeScene::update(const scene::Scene& scene) {
  if (&scene != &scene_) throw RenderError("EmbreeScene::update: not the scene it was built from");
  RTCDevice device = embreeDevice();
  std::vector<bool> meshChanged(meshScenes_.size(), false), implicitChanged(implicitScenes_.size(), false);
  for (std::size_t m = 0; m < meshScenes_.size(); ++m) {
    const geom::TriangleMesh& mesh = scene.meshes[m];
    if (!meshScenes_[m] || !mesh.deforming()) continue;
    if (mesh.positions.size() != mesh.restPositions.size())
      throw RenderError("mesh '" + mesh.name + "': vertex count changed while animating");
    RTCGeometry g = meshGeometry_[m];
    uploadVertices(int(m));  // in place: Embree's buffer keeps its size and address
    rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(g);
    rtcCommitScene(meshScenes_[m]);  // Refit: refits the BVH; Rebuild: builds it anew
    throwIfEmbreeError(device, "updating mesh '" + mesh.name + "'");
    meshChanged[m] = true;
  }
  for (std::size_t i = 0; i < implicitScenes_.size(); ++i)
    if (implicitScenes_[i] && scene.implicits[i].animated()) {
      updateImplicitScene(implicitScenes_[i]);
      implicitChanged[i] = true;
    }
  for (std::size_t i = 0; i < placed_.size(); ++i) {
    Placed& pl = placed_[i];
    if (!pl.present) continue;
    const scene::Shape& shape = scene.shapes[i];
    const bool moved = shape.objectToWorld != pl.toWorld;
    const bool objectChanged = (pl.kind == scene::ShapeKind::Mesh && meshChanged[shape.mesh]) ||
                               (pl.kind == scene::ShapeKind::Implicit && implicitChanged[shape.implicit]);
    if (!moved && !objectChanged) continue;
    RTCGeometry inst = rtcGetGeometry(top_, unsigned(i));
    if (moved) {
      place(pl, shape);
      rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &pl.toWorld[0][0]);
    }
    rtcCommitGeometry(inst);  // also when only the instanced scene changed: new bounds
  }
  rtcCommitScene(top_);
  throwIfEmbreeError(device, "updating the scene");
  updateBounds();
}

EmbreeScene::~EmbreeScene() { release(); }

void EmbreeScene::release() {
  if (top_) rtcReleaseScene(top_);
  top_ = nullptr;
  for (auto* scenes : {&meshScenes_, &implicitScenes_, &pointScenes_})
    for (RTCScene& s : *scenes) {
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

namespace {

// Equal vertex normals (a flat face's) interpolate to themselves: the weighted sum would
// only add rounding that differs from hit to hit, and the noise's sub-boxes and frame
// memos need a plane's points to share their frame bit for bit.
V3f interpolateNormal(const V3f& n0, const V3f& n1, const V3f& n2, float b0, float b1, float b2) {
  const bool flat = n0.x == n1.x && n0.y == n1.y && n0.z == n1.z && n0.x == n2.x && n0.y == n2.y && n0.z == n2.z;
  return flat ? n0 : n0 * b0 + n1 * b1 + n2 * b2;
}

uint64_t mixBits(uint64_t h, uint64_t x) {
  h ^= x + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return h * 0xBF58476D1CE4E5B9ull;
}

}  // namespace

void EmbreeScene::surfaceFilter(const RTCFilterFunctionNArguments* args) {
  const auto* self = static_cast<const EmbreeScene*>(args->geometryUserPtr);
  const unsigned N = args->N;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned shape = RTCHitN_instID(args->hit, N, i, 0);
    if (shape == RTC_INVALID_GEOMETRY_ID || shape >= self->placed_.size()) continue;
    // The ray as the instanced mesh sees it: in the shape's object space, like the
    // mesh's own vertices (so winding needs no correction for the transform).
    const V3f o(RTCRayN_org_x(args->ray, N, i), RTCRayN_org_y(args->ray, N, i), RTCRayN_org_z(args->ray, N, i));
    const V3f d(RTCRayN_dir_x(args->ray, N, i), RTCRayN_dir_y(args->ray, N, i), RTCRayN_dir_z(args->ray, N, i));
    const unsigned prim = RTCHitN_primID(args->hit, N, i);
    // A hash of the ray and the primitive: the same ray always makes the same choice at
    // a blended surface (Embree may test a primitive more than once), other rays others.
    uint64_t h = 0x243F6A8885A308D3ull;
    for (float f : {o.x, o.y, o.z, d.x, d.y, d.z}) {
      uint32_t bits;
      std::memcpy(&bits, &f, 4);
      h = mixBits(h, bits);
    }
    h = mixBits(mixBits(h, prim), shape);
    if (!self->surfacePresent(int(shape), int(prim), RTCHitN_u(args->hit, N, i), RTCHitN_v(args->hit, N, i), d, h))
      args->valid[i] = 0;
  }
}

bool EmbreeScene::surfacePresent(int shape, int prim, float b1, float b2, const V3f& dirObject,
                                 uint64_t rayHash) const {
  const Placed& pl = placed_[shape];
  if (!pl.mesh || pl.material < 0 || pl.material >= int(scene_.materials.size())) return true;
  const scene::Material& m = scene_.materials[pl.material];
  if (!m.doubleSided) {
    // glTF: counter-clockwise winding is the front (in object space, whatever the
    // determinant of the transform: a mirroring transform keeps the same side in front).
    const uint32_t* tri = &pl.mesh->indices[3 * std::size_t(prim)];
    const V3f& p0 = pl.mesh->positions[tri[0]];
    const V3f n = cross(pl.mesh->positions[tri[1]] - p0, pl.mesh->positions[tri[2]] - p0);
    if (dot(n, dirObject) > 0.0f) return false;
  }
  if (m.alphaMode == scene::AlphaMode::Opaque) return true;
  float alpha = m.alpha;
  if (m.baseColorMap.present()) alpha *= sampleTexture(scene_, m.baseColorMap, uvAt(shape, prim, b1, b2)).w;
  if (pl.mesh->hasColors()) {  // COLOR_0's alpha multiplies too (glTF 2.0, 3.9.2)
    const uint32_t* tri = &pl.mesh->indices[3 * std::size_t(prim)];
    const auto& c = pl.mesh->colors;
    alpha *= c[tri[0]].w * (1.0f - b1 - b2) + c[tri[1]].w * b1 + c[tri[2]].w * b2;
  }
  if (m.alphaMode == scene::AlphaMode::Mask) return alpha >= m.alphaCutoff;
  return double(rayHash >> 11) * 0x1.0p-53 < alpha;  // Blend: stochastic transparency
}

V2f EmbreeScene::uvAt(int shape, int prim, float b1, float b2) const {
  const geom::TriangleMesh& mesh = *placed_[shape].mesh;
  if (!mesh.hasUvs()) return {b1, b2};
  const uint32_t* tri = &mesh.indices[3 * std::size_t(prim)];
  return mesh.uvs[tri[0]] * (1.0f - b1 - b2) + mesh.uvs[tri[1]] * b1 + mesh.uvs[tri[2]] * b2;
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

namespace {

// The rest pose at a hit on a deforming mesh (SurfaceHit::hasRest): rest position and
// normal by the same barycentric interpolation as the deformed ones, and M = R W^-1 with
// W = [e1 e2 n] the triangle's world edges and unit normal, R likewise at rest. W^-1 has
// rows (e2 x n, n x e1, e1 x e2) / det W.
void restAttributesImpl(const geom::TriangleMesh& mesh, bool faceted, const uint32_t* tri, float b0, float b1,
                        float b2, const V3f& p0, const V3f& p1, const V3f& p2, SurfaceHit& s) {
  const auto& rp = mesh.restPositions;
  const V3f r0 = rp[tri[0]], r1 = rp[tri[1]], r2 = rp[tri[2]];
  s.hasRest = true;
  s.pRest = r0 * b0 + r1 * b1 + r2 * b2;
  const V3f re1 = r1 - r0, re2 = r2 - r0;
  V3f rn = cross(re1, re2);
  rn = dot(rn, rn) > 0.0f ? normalize(rn) : V3f(0, 0, 1);
  s.nRest = rn;
  if (!mesh.restNormals.empty() && !faceted) {
    const auto& n = mesh.restNormals;
    const V3f ni = interpolateNormal(n[tri[0]], n[tri[1]], n[tri[2]], b0, b1, b2);
    if (dot(ni, ni) > 1e-20f) s.nRest = normalize(ni);
  }
  const V3f we1 = p1 - p0, we2 = p2 - p0;
  V3f wn = cross(we1, we2);
  const float len = length(wn);
  if (!(len > 0.0f)) return;  // degenerate in this pose: identity (the default)
  wn = wn / len;
  const float det = dot(we1, cross(we2, wn));
  if (!(std::abs(det) > 0.0f)) return;
  const V3f rows[3] = {cross(we2, wn) / det, cross(wn, we1) / det, cross(we1, we2) / det};
  const V3f cols[3] = {re1, re2, rn};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      float sum = 0.0f;
      for (int k = 0; k < 3; ++k) sum += cols[k][i] * rows[k][j];
      s.restFromWorld[3 * i + j] = sum;
    }
}

}  // namespace

void EmbreeScene::restAttributes(const Placed& pl, const uint32_t* tri, float b0, float b1, float b2, const V3f& p0,
                                 const V3f& p1, const V3f& p2, SurfaceHit& s) const {
  restAttributesImpl(*pl.mesh, pl.faceted, tri, b0, b1, b2, p0, p1, p2, s);
}

SurfaceHit EmbreeScene::surfaceHit(const Ray& ray, const RayHit& h) const {
  const Placed& pl = placed_[h.shape];
  if (pl.kind != scene::ShapeKind::Mesh) {
    SurfaceHit s;
    s.t = h.t;
    s.shapeId = h.shape;
    s.primId = h.prim;
    s.materialId = pl.material;
    if (pl.kind == scene::ShapeKind::Implicit)
      implicitSurfaceHit(*pl.implicit, ray, h, pl.toWorld, pl.worldToObject, pl.normalToWorld, s);
    else
      pointSurfaceHit(*pl.points, ray, h, pl.toWorld, pl.normalToWorld, s);
    return s;
  }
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

  if (mesh.deforming()) restAttributes(pl, tri, b0, b1, b2, p0, p1, p2, s);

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
    V3f ni = interpolateNormal(n0, n1, n2, b0, b1, b2);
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

  if (mesh.hasColors()) {
    const Imath::V4f c = mesh.colors[tri[0]] * b0 + mesh.colors[tri[1]] * b1 + mesh.colors[tri[2]] * b2;
    s.hasVertexColor = true;
    s.vertexColor = V3f(c.x, c.y, c.z);
  }

  // Tangent frame.
  V3f tangent(0, 0, 0);
  if (mesh.hasTangents()) {
    const auto& t = mesh.tangents;
    Imath::V4f ti = t[tri[0]] * b0 + t[tri[1]] * b1 + t[tri[2]] * b2;
    tangent = xformDir(pl.toWorld, V3f(ti.x, ti.y, ti.z));
    // A mirroring transform flips cross(n, t) but not the transformed bitangent.
    s.tangentSign = (ti.w < 0.0f) != pl.mirrored ? -1.0f : 1.0f;
  } else if (s.hasUv) {
    tangent = s.dpdu;
  }
  tangent = tangent - ns * dot(ns, tangent);
  if (dot(tangent, tangent) > 1e-12f) {
    s.shading.n = ns;
    s.shading.s = normalize(tangent);
    s.shading.t = cross(ns, s.shading.s);
    if (!mesh.hasTangents()) s.tangentSign = dot(s.shading.t, s.dpdv) > 0.0f ? -1.0f : 1.0f;
  } else {
    s.shading.n = ns;
    orthonormalBasis(ns, s.shading.s, s.shading.t);
  }
  return s;
}

}  // namespace gt::render

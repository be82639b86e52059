// The scene as Embree sees it. One process-wide RTCDevice; one RTCScene per render.
//
// Instancing: every distinct mesh gets its own RTCScene (one triangle geometry, high
// build quality, robust), and every shape is an Embree instance of its mesh's scene with
// the shape's objectToWorld. We chose instances over flattening because Scene::shapes may
// share meshes (instancing by transform): memory and build time then scale with the
// unique geometry, not with the number of placements, at the cost of a small two-level
// traversal overhead. Hit attributes are recomputed from the mesh data (vertices and
// normals transformed to world space, then interpolated), so they do not depend on
// Embree's conventions for instanced hits (whose Ng stays in object space).
//
// Animation: the Scene is posed in place (scene::applyFrame) and update() brings the
// Embree scene up to date without building it again: deforming meshes (those with rest
// data) get their vertex buffer rewritten in place and their BVH refitted
// (RTC_BUILD_QUALITY_REFIT, RTC_SCENE_FLAG_DYNAMIC; Embree honours the geometry quality
// only under a LOW-quality scene, so those mesh scenes use LOW), moved shapes get a new
// instance transform, animated implicit surfaces are re-committed; only the top-level
// scene of instances is rebuilt. RebuildMode::Rebuild instead rebuilds the BVH of every
// deforming mesh from scratch each update (the static meshes' HIGH quality), for
// comparison (tests, bench/refit_bench.cpp).
#pragma once
#include <embree3/rtcore.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/ray.h"
#include "render/render_error.h"
#include "render/surface_hit.h"
#include "scene/scene.h"

namespace gt::render {

// The one Embree device of the process (created on first use; errors throw RenderError).
RTCDevice embreeDevice();

// Throws RenderError "embree: <what> failed (error N: Embree's message)" if the device
// has an error pending (rtcGetDeviceError clears it).
void throwIfEmbreeError(RTCDevice device, const std::string& what);

// The raw hit of a ray: enough to rebuild a SurfaceHit.
struct RayHit {
  float t = 0.0f, u = 0.0f, v = 0.0f;
  int shape = -1, prim = -1;
};

enum class RebuildMode { Refit, Rebuild };

class EmbreeScene {
 public:
  explicit EmbreeScene(const scene::Scene& scene, RebuildMode mode = RebuildMode::Refit);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Closest hit with t in (tNear, tFar); false on a miss.
  bool intersect(const Ray& ray, RayHit& hit, float tNear = 0.0f,
                 float tFar = std::numeric_limits<float>::infinity()) const;
  // Any hit with t in (tNear, tFar).
  bool occluded(const V3f& o, const V3f& d, float tFar, float tNear = 0.0f) const;

  // Geometry at a hit (no differentials: see computeDifferentials).
  SurfaceHit surfaceHit(const Ray& ray, const RayHit& hit) const;

  // After `scene` (the object given to the constructor) was posed at another time:
  // refits (or rebuilds, by mode) deforming meshes, re-places moved shapes, re-commits
  // animated implicit surfaces. Mesh topology (vertex and index counts) must not change.
  void update(const scene::Scene& scene);
  RebuildMode rebuildMode() const { return mode_; }

  RTCScene handle() const { return top_; }
  // Bounding sphere of the scene (for the power of distant lights).
  V3f boundsCenter() const { return center_; }
  float boundsRadius() const { return radius_; }

  // What shape `shape` is made of (a mesh, an implicit surface, a point cloud).
  scene::ShapeKind shapeKind(int shape) const { return placed_[shape].kind; }

  // World-space corners of triangle `prim` of mesh shape `shape` (for area lights).
  void worldTriangle(int shape, int prim, V3f& p0, V3f& p1, V3f& p2) const;
  // The geometric normal at barycentrics (b1, b2) of that triangle, oriented as
  // SurfaceHit::ng is (it defines the emitting side of area lights).
  V3f orientedNormal(int shape, int prim, float b1, float b2) const;
  // The uv at barycentrics (b1, b2) of that triangle: the mesh's uvs interpolated, or
  // (b1, b2) when it has none (as SurfaceHit::uv).
  V2f uvAt(int shape, int prim, float b1, float b2) const;
  int shapeCount() const { return int(placed_.size()); }
  bool shapePresent(int shape) const { return placed_[shape].present; }

 private:
  void build(const scene::Scene& scene);
  void release();
  struct Placed;
  void place(Placed& pl, const scene::Shape& shape) const;  // transforms, checked
  void uploadVertices(int mesh);
  void restAttributes(const Placed& pl, const uint32_t* tri, float b0, float b1, float b2, const V3f& p0,
                      const V3f& p1, const V3f& p2, SurfaceHit& s) const;
  void updateBounds();
  // Embree's intersection and occlusion filter on meshes with glTF alpha modes or
  // single-sided materials: rejects hits where the surface is not there for this ray.
  static void surfaceFilter(const RTCFilterFunctionNArguments* args);
  bool surfacePresent(int shape, int prim, float b1, float b2, const V3f& dirObject, uint64_t rayHash) const;

  struct Placed {
    bool present = false;
    scene::ShapeKind kind = scene::ShapeKind::Mesh;
    const geom::TriangleMesh* mesh = nullptr;        // kind Mesh
    const geom::ImplicitSurface* implicit = nullptr;  // kind Implicit
    const geom::PointCloud* points = nullptr;        // kind Points
    Imath::M44f toWorld, worldToObject, normalToWorld;
    int material = -1;
    bool faceted = false;
    bool mirrored = false;  // negative determinant: winding normals flip
  };
  const scene::Scene& scene_;
  RebuildMode mode_ = RebuildMode::Refit;
  std::vector<RTCScene> meshScenes_;      // by mesh index (null: unused or empty)
  std::vector<RTCGeometry> meshGeometry_;  // by mesh index: the triangle geometry
  std::vector<float*> meshVertices_;      // by mesh index: its vertex buffer (Embree's)
  std::vector<RTCScene> implicitScenes_;  // by implicit index
  std::vector<RTCScene> pointScenes_;     // by point-cloud index
  std::vector<Placed> placed_;  // by shape index
  RTCScene top_ = nullptr;
  V3f center_{0, 0, 0};
  float radius_ = 1.0f;
};

}  // namespace gt::render

// What the renderer knows about a ray's hit on a surface: the record materials, lights
// and (next issue) procedural noise read. All vectors are in world space.
#pragma once
#include "render/math_util.h"
#include "render/ray.h"

namespace gt::render {

struct SurfaceHit {
  float t = 0.0f;  // ray parameter (the ray direction is unit, so also the distance)
  V3f p{0, 0, 0};           // position
  // Geometric normal of the triangle, unit: from its winding (counter-clockwise = front,
  // corrected for mirroring transforms), but flipped to the side of the vertex normals
  // when the mesh has them (pbrt's convention: a mesh whose winding disagrees with its
  // normals still faces outwards). frontFace says whether the ray came from the side
  // ng points to; one-sided area lights emit only on that side.
  V3f ng{0, 0, 0};
  bool frontFace = true;
  // Shading normal: vertex normals interpolated and normalised (transformed by the
  // inverse transpose), or ng when the shape is faceted or the mesh has none.
  V3f ns{0, 0, 0};
  // Tangent frame around ns, always right-handed (t = n x s): s from the glTF tangent
  // when the mesh has tangents, else from dp/du when it has uvs (both: the direction of
  // increasing u, projected onto the tangent plane), else an arbitrary orthonormal frame
  // (Duff et al. 2017). t then runs along +v or -v depending on the uv layout.
  Frame shading;
  // Handedness of the tangent frame in glTF's convention: the normal map's +y (the
  // bitangent, towards decreasing v) is tangentSign * cross(ns, shading.s). From the
  // mesh's tangent w when it has tangents, else from the sign of -dp/dv.
  float tangentSign = 1.0f;
  // Parametrisation: the mesh's uvs, or the triangle's barycentrics (b1, b2) when it has
  // none (hasUv false). dpdu/dpdv and the shading-normal derivatives dndu/dndv are with
  // respect to that parametrisation; specular differential propagation uses dndx/dndy.
  V2f uv{0, 0};
  bool hasUv = false;
  V3f dpdu{0, 0, 0}, dpdv{0, 0, 0}, dndu{0, 0, 0}, dndv{0, 0, 0};
  // Ids: shape (index into Scene::shapes), triangle within its mesh, mesh, material.
  int shapeId = -1, primId = -1, meshId = -1, materialId = -1;

  // Footprint of the pixel on the surface: the offset rays' intersections with the tangent
  // plane minus p (Igehy 1999). exactDifferentials is false when they come from the
  // camera-based approximation (after a diffuse or rough bounce).
  V3f dpdx{0, 0, 0}, dpdy{0, 0, 0};
  float dudx = 0, dvdx = 0, dudy = 0, dvdy = 0;
  bool exactDifferentials = false;

  // Per-point colour (point clouds with colours): multiplies the material's base colour.
  bool hasVertexColor = false;
  V3f vertexColor{1, 1, 1};

  // Rest pose of a deforming mesh (hasRest): the hit's position and unit normal on the
  // undeformed mesh, in its object space, and the linear map taking world-space
  // displacements at the hit to rest-space ones (the triangle's rest edges and normal
  // times the inverse of its world edges and normal; row-major, r = M w). Rest-space
  // noise reads these so texture sticks to the surface as it deforms.
  bool hasRest = false;
  V3f pRest{0, 0, 0}, nRest{0, 0, 0};
  float restFromWorld[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

  // sqrt of the area of the parallelogram dp/dx x dp/dy: a length, one "pixel width".
  float footprint() const { return std::sqrt(length(cross(dpdx, dpdy))); }
};

// Fills dpdx/dpdy and the uv derivatives of `hit` from the ray's differentials by
// intersecting the offset rays with the tangent plane at hit.p (normal ng).
void computeDifferentials(const RayDifferential& ray, SurfaceHit& hit);

// Derivatives of the uv parametrisation from dp/dx, dp/dy by least squares on dpdu, dpdv.
void computeUvDerivatives(SurfaceHit& hit);

// Differentials of a perfectly specular bounce at `hit`: the ray leaving along wi
// (reflection: Igehy 1999 / pbrt-v3; refraction: derived from wi = -wo/eta + mu n, see
// the definition). eta = IOR on the far side / IOR on the wo side (refraction only).
RayDifferential reflectDifferential(const RayDifferential& incoming, const SurfaceHit& hit,
                                    const V3f& wi, const V3f& origin);
RayDifferential refractDifferential(const RayDifferential& incoming, const SurfaceHit& hit,
                                    const V3f& wi, const V3f& origin, float eta);

}  // namespace gt::render

// Implicit surfaces in Embree: one user geometry (RTC_GEOMETRY_TYPE_USER) per surface,
// with bounds, intersect and occluded callbacks that trace the field, and the hit record
// built from the field's gradient.
#pragma once
#include <embree3/rtcore.h>

#include <Imath/ImathMatrix.h>

#include "geometry/implicit_surface.h"
#include "render/embree_scene.h"
#include "render/surface_hit.h"

namespace gt::render {

// A committed RTCScene holding `surface` as a user geometry (geometry ID 0). The caller
// owns the scene; `surface` must outlive it. Throws RenderError when Embree fails.
RTCScene newImplicitScene(RTCDevice device, const geom::ImplicitSurface& surface);

// Re-commits the scene after the surface's parameters changed (animation).
void updateImplicitScene(RTCScene scene);

// The hit record of world ray `ray` at parameter h.t on a surface placed by toWorld
// (worldToObject its inverse, normalToWorld its inverse transpose): position, ng/ns from
// the gradient, frontFace, shading frame, dpdu/dpdv and dndu/dndv. Ids are not set.
void implicitSurfaceHit(const geom::ImplicitSurface& surface, const Ray& ray, const RayHit& h,
                        const Imath::M44f& toWorld, const Imath::M44f& worldToObject,
                        const Imath::M44f& normalToWorld, SurfaceHit& s);

}  // namespace gt::render

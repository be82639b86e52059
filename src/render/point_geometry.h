// Point clouds in Embree: oriented disc points (RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT),
// one disc per point with its normal and radius.
#pragma once
#include <embree3/rtcore.h>

#include <Imath/ImathMatrix.h>

#include "geometry/point_cloud.h"
#include "render/embree_scene.h"
#include "render/surface_hit.h"

namespace gt::render {

// A committed RTCScene holding `cloud` as one disc-point geometry (geometry ID 0). The
// caller owns the scene. Throws RenderError when Embree fails.
RTCScene newPointScene(RTCDevice device, const geom::PointCloud& cloud);

// The hit record of world ray `ray` on point h.prim of a cloud placed by toWorld
// (normalToWorld its inverse transpose): position, ng/ns, frontFace, shading frame,
// dpdu/dpdv (dndu/dndv zero: a disc is flat) and the point's colour. Ids are not set.
void pointSurfaceHit(const geom::PointCloud& cloud, const Ray& ray, const RayHit& h,
                     const Imath::M44f& toWorld, const Imath::M44f& normalToWorld, SurfaceHit& s);

}  // namespace gt::render

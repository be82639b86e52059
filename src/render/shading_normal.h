// Shading normals that the path tracer can trust. Interpolated (and bumped) normals may
// tilt so far from the geometric normal that a direction above the true surface lies
// below the shading tangent plane; the BSDF then sees the viewer "inside" and the
// pixel goes black (an 8-vertex cube with averaged normals, steep bumps near a
// silhouette). These helpers bend such normals back, as Cycles does.
#pragma once
#include "render/surface_hit.h"

namespace gt::render {

// Sets hit.ns = n (unit) and re-orthogonalises the shading frame around it, keeping
// the tangent's direction where possible.
void setShadingNormal(SurfaceHit& hit, const V3f& n);

// Cycles' ensure_valid_reflection (Blender 2.90+, kernel/closure/bsdf_util.h), derived
// again here: ng and ns unit and on wo's side of the surface. If the mirror reflection
// of wo about ns lies below min(0.9 (wo.ng), 0.01) above the geometric surface, returns
// the normal in the plane of ns and ng, bent as little as possible towards ng, whose
// reflection of wo lies exactly at that height; otherwise ns. The result n always has
// wo.n > 0, so the BSDF sees wo in its upper hemisphere.
V3f validReflectionNormal(const V3f& ng, const V3f& wo, const V3f& ns);

// Applies validReflectionNormal to an opaque hit seen from wo (either side of the
// surface): a shading normal on the far side of ng is first flipped to ng's side
// (pbrt-v4's FaceForward in SurfaceInteraction::SetShadingGeometry), then bent. The
// shading frame follows. Directions of light below the corrected shading hemisphere
// but above the geometric surface still get no diffuse response, as in pbrt-v4 and
// Cycles (the shading-normal terminator); the bend removes only the black wedges.
void ensureValidShadingNormal(SurfaceHit& hit, const V3f& wo);

}  // namespace gt::render

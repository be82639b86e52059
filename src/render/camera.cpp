#include "render/camera.h"

#include <cmath>
#include "render/render_error.h"

namespace gt::render {

Camera::Camera(const scene::Camera& desc, int imageWidth, int imageHeight)
    : type_(desc.type), width_(imageWidth), height_(imageHeight) {
  if (imageWidth <= 0 || imageHeight <= 0) throw RenderError("camera: empty image");
  if (desc.type == scene::CameraType::Perspective && !(desc.fovY > 0.0f && desc.fovY < 180.0f))
    throw RenderError("camera: field of view must be in (0, 180) degrees");
  if (desc.type == scene::CameraType::Orthographic && !(desc.orthoHeight > 0.0f && std::isfinite(desc.orthoHeight)))
    throw RenderError("camera: orthographic height must be positive");
  if (desc.lensRadius > 0.0f && !(desc.focusDistance > 0.0f && std::isfinite(desc.focusDistance)))
    throw RenderError("camera: a thin lens needs a positive focus distance");
  aspect_ = float(imageWidth) / float(imageHeight);
  tanHalfFov_ = std::tan(desc.fovY * kPi / 360.0f);
  orthoHalfHeight_ = 0.5f * desc.orthoHeight;
  lensRadius_ = desc.lensRadius;
  focusDistance_ = desc.focusDistance;
  cameraToWorld_ = desc.cameraToWorld;
  worldToCamera_ = cameraToWorld_.inverse();
  // Normals go from world to camera space with the inverse transpose of worldToCamera.
  normalToCamera_ = cameraToWorld_.transposed();
  float step = type_ == scene::CameraType::Perspective ? 2.0f * tanHalfFov_ / float(height_)
                                                       : 2.0f * orthoHalfHeight_ / float(height_);
  dxCamera_ = V3f(step, 0, 0);
  dyCamera_ = V3f(0, -step, 0);
  origin_ = toWorldPoint(V3f(0, 0, 0));
  forward_ = normalize(toWorldDir(V3f(0, 0, -1)));
}

V3f Camera::toWorldPoint(const V3f& p) const {
  V3f r;
  cameraToWorld_.multVecMatrix(p, r);
  return r;
}
V3f Camera::toWorldDir(const V3f& d) const {
  V3f r;
  cameraToWorld_.multDirMatrix(d, r);
  return r;
}

RayDifferential Camera::generateRay(const V2f& film, const V2f& lens) const {
  // Camera-space point on the z = -1 plane (perspective) or z = 0 plane (orthographic).
  float sx = 2.0f * film.x / float(width_) - 1.0f;
  float sy = 1.0f - 2.0f * film.y / float(height_);
  RayDifferential ray;
  ray.hasDifferentials = true;
  if (type_ == scene::CameraType::Orthographic) {
    V3f o(sx * orthoHalfHeight_ * aspect_, sy * orthoHalfHeight_, 0.0f);
    V3f d = normalize(toWorldDir(V3f(0, 0, -1)));
    ray.o = toWorldPoint(o);
    ray.d = d;
    ray.rxOrigin = toWorldPoint(o + dxCamera_);
    ray.ryOrigin = toWorldPoint(o + dyCamera_);
    ray.rxDirection = ray.ryDirection = d;
    return ray;
  }
  V3f dir(sx * tanHalfFov_ * aspect_, sy * tanHalfFov_, -1.0f);
  if (lensRadius_ <= 0.0f) {
    ray.o = ray.rxOrigin = ray.ryOrigin = origin_;
    ray.d = normalize(toWorldDir(dir));
    ray.rxDirection = normalize(toWorldDir(dir + dxCamera_));
    ray.ryDirection = normalize(toWorldDir(dir + dyCamera_));
    return ray;
  }
  // Thin lens: every ray through the same lens point converges on the focal plane
  // z = -focusDistance; the differential rays share the lens point (as in pbrt).
  V2f disk = sampleUniformDisk(lens) * lensRadius_;
  V3f lensPoint(disk.x, disk.y, 0.0f);
  auto through = [&](const V3f& d) { return normalize(toWorldDir(d * focusDistance_ - lensPoint)); };
  ray.o = ray.rxOrigin = ray.ryOrigin = toWorldPoint(lensPoint);
  ray.d = through(dir);
  ray.rxDirection = through(dir + dxCamera_);
  ray.ryDirection = through(dir + dyCamera_);
  return ray;
}

void Camera::approximateDpDxy(const V3f& p, const V3f& n, V3f& dpdx, V3f& dpdy) const {
  V3f pc, nc;
  worldToCamera_.multVecMatrix(p, pc);
  normalToCamera_.multDirMatrix(n, nc);
  V3f o(0, 0, 0), d, dx, dy, ox = o, oy = o;
  if (type_ == scene::CameraType::Orthographic) {
    o = V3f(pc.x, pc.y, 0.0f);
    ox = o + dxCamera_;
    oy = o + dyCamera_;
    d = dx = dy = V3f(0, 0, -1);
  } else {
    if (pc.z >= 0.0f) {  // behind the camera plane: no meaningful footprint
      dpdx = dpdy = V3f(0, 0, 0);
      return;
    }
    d = pc / -pc.z;
    dx = d + dxCamera_;
    dy = d + dyCamera_;
  }
  auto hitPlane = [&](const V3f& ro, const V3f& rd) -> V3f {
    float denom = dot(nc, rd);
    if (std::abs(denom) < 1e-8f) return pc;
    return ro + rd * (dot(nc, pc - ro) / denom);
  };
  V3f px = hitPlane(ox, dx), py = hitPlane(oy, dy);
  dpdx = toWorldDir(px - pc);
  dpdy = toWorldDir(py - pc);
}

}  // namespace gt::render

// Cameras: perspective (vertical fov, optional thin lens) and orthographic, built from
// gt::scene::Camera for a given full image size. Every generated ray carries its x and y
// ray differentials, one pixel apart (no scaling by the sample count: the footprint is
// the pixel's, which is what a texture filter of the next issue wants).
#pragma once
#include <Imath/ImathMatrix.h>

#include "render/ray.h"
#include "scene/scene.h"

namespace gt::render {

class Camera {
 public:
  Camera(const scene::Camera& desc, int imageWidth, int imageHeight);

  // film: raster position in the FULL image, x in [0,width), y in [0,height), y down.
  // lens: uniform sample in [0,1)^2 for the thin lens (ignored for a pinhole and for
  // the orthographic camera, which has no lens model).
  RayDifferential generateRay(const V2f& film, const V2f& lens) const;

  // pbrt-v4's camera-based approximation of a point's footprint (used after diffuse or
  // rough bounces, where no differentials survive): the differentials a camera ray
  // aimed straight at p would have, intersected with the tangent plane (p, n).
  void approximateDpDxy(const V3f& p, const V3f& n, V3f& dpdx, V3f& dpdy) const;

  V3f position() const { return origin_; }
  V3f forward() const { return forward_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  V3f toWorldPoint(const V3f& p) const;
  V3f toWorldDir(const V3f& d) const;

  scene::CameraType type_;
  int width_, height_;
  float tanHalfFov_ = 0, aspect_ = 1, orthoHalfHeight_ = 1;
  float lensRadius_ = 0, focusDistance_ = 1;
  V3f dxCamera_, dyCamera_;  // camera-space change per pixel (direction or origin)
  Imath::M44f cameraToWorld_, worldToCamera_, normalToCamera_;
  V3f origin_, forward_;
};

}  // namespace gt::render

// Scenes built in code for the render tests: small, analytic set-ups whose answers are
// known in closed form.
#pragma once
#include <Imath/ImathMatrix.h>

#include <cmath>
#include <vector>

#include "geometry/shapes.h"
#include "render/integrator.h"
#include "render/lights.h"
#include "render/math_util.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace gt::render::test {

// A scene ready for tracing single rays through the renderer's hit path: the Embree scene,
// lights and a camera of a w x h film, and the integrator whose hitRecord fills the
// SurfaceHit (with differentials) exactly as rendering does.
struct Tracer {
  Tracer(const scene::Scene& s, int w, int h, int maxDepth = 4)
      : scene(s), embree(scene), lights(scene, embree), camera(scene.camera, w, h),
        integrator(scene, embree, lights, camera, maxDepth) {}
  bool trace(const RayDifferential& r, SurfaceHit& out) const {
    RayHit h;
    if (!embree.intersect(r, h)) return false;
    out = integrator.hitRecord(r, h);
    return true;
  }
  // A ray without differentials from o along d (normalised here).
  bool trace(const V3f& o, const V3f& d, SurfaceHit& out) const {
    RayDifferential r;
    r.o = o;
    r.d = normalize(d);
    return trace(r, out);
  }
  scene::Scene scene;
  EmbreeScene embree;
  LightSet lights;
  Camera camera;
  Integrator integrator;
};

// Camera-to-world for a camera at `eye` looking at `target` (camera looks down -Z, +Y up).
inline Imath::M44f lookAt(const V3f& eye, const V3f& target, const V3f& up = V3f(0, 1, 0)) {
  V3f back = normalize(eye - target);
  V3f right = normalize(cross(up, back));
  V3f newUp = cross(back, right);
  // Imath row-vector convention: rows are the images of the basis vectors, then translation.
  return Imath::M44f(right.x, right.y, right.z, 0, newUp.x, newUp.y, newUp.z, 0, back.x, back.y,
                     back.z, 0, eye.x, eye.y, eye.z, 1);
}

inline Imath::M44f translate(const V3f& t) {
  Imath::M44f m;
  m.setTranslation(t);
  return m;
}
inline Imath::M44f scale(const V3f& s) {
  Imath::M44f m;
  m.setScale(s);
  return m;
}
inline Imath::M44f rotateX(float radians) {
  Imath::M44f m;
  m.setAxisAngle(V3f(1, 0, 0), radians);
  return m;
}

inline int addMaterial(scene::Scene& s, scene::MaterialType type, C3f base, float roughness = 0.5f,
                       float ior = 1.5f, C3f emission = C3f(0.0f), float metallic = 0.0f) {
  scene::Material m;
  m.name = "m" + std::to_string(s.materials.size());
  m.type = type;
  m.baseColor = base;
  m.roughness = roughness;
  m.ior = ior;
  m.emission = emission;
  m.metallic = metallic;
  s.materials.push_back(m);
  return int(s.materials.size()) - 1;
}

inline int addShape(scene::Scene& s, geom::TriangleMesh mesh, int material, const Imath::M44f& toWorld,
                    bool faceted = false) {
  s.meshes.push_back(std::move(mesh));
  scene::Shape shape;
  shape.name = "shape" + std::to_string(s.shapes.size());
  shape.mesh = int(s.meshes.size()) - 1;
  shape.material = material;
  shape.objectToWorld = toWorld;
  shape.faceted = faceted;
  s.shapes.push_back(shape);
  return int(s.shapes.size()) - 1;
}

// A sphere of radius 1 at the origin under a uniform environment of radiance `env`,
// seen by a perspective camera at distance 4 that frames it.
inline scene::Scene furnaceScene(scene::MaterialType type, C3f base, float roughness, C3f env = C3f(1.0f)) {
  scene::Scene s;
  s.source = "furnace";
  s.camera.cameraToWorld = lookAt(V3f(0, 0, 4), V3f(0, 0, 0));
  s.camera.fovY = 32.0f;
  int m = addMaterial(s, type, base, roughness);
  // Faceted: the shading normal is the true surface normal, so the furnace is exact.
  addShape(s, geom::makeSphere(1.0f, 48), m, Imath::M44f(), true);
  s.environment.color = env;
  return s;
}

inline RenderOptions smallOptions(int w, int h, int spp, int maxDepth = 8) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  o.spp = spp;
  o.maxDepth = maxDepth;
  o.progress = false;
  o.tileSize = 16;
  return o;
}

struct SphereStats {
  double mean = 0, stddev = 0;
  double minValue = 1e30, maxValue = -1e30;
  int pixels = 0;
  // 5 standard errors of the mean: the tolerance for an unbiased estimate of a known value.
  double tolerance() const { return 5.0 * stddev / std::sqrt(double(pixels)) + 1e-4; }
};

// Statistics of the red channel over the pixels fully covered by the
// sphere (every sample hit it: the averaged albedo AOV equals the material's).
inline SphereStats sphereStats(const io::Image& img, float albedoR) {
  SphereStats st;
  double sum = 0, sum2 = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (std::abs(img.at(x, y, 3) - albedoR) > 1e-5f || img.at(x, y, 9) <= 0.0f) continue;
      double v = img.at(x, y, 0);
      sum += v;
      sum2 += v * v;
      st.minValue = std::min(st.minValue, v);
      st.maxValue = std::max(st.maxValue, v);
      ++st.pixels;
    }
  st.mean = sum / st.pixels;
  st.stddev = std::sqrt(std::max(0.0, sum2 / st.pixels - st.mean * st.mean));
  return st;
}

}  // namespace gt::render::test

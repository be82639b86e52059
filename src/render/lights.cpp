#include "render/lights.h"

#include "imageio/image.h"
#include "render/procedural_materials.h"
#include "render/texture.h"

namespace gt::render {

LightSet::LightSet(const scene::Scene& scene, const EmbreeScene& embree, const ProceduralMaterials* procedural)
    : scene_(scene), embree_(embree), procedural_(procedural), shapeToLight_(scene.shapes.size(), -1),
      unsampledEmission_(scene.shapes.size(), C3f(0.0f)) {
  sceneRadius_ = embree.boundsRadius();
  std::vector<float> power;
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (luminance(scene.lights[i].intensity) > 0.0f) deltaLights_.push_back(int(i));
  for (int s = 0; s < int(scene.shapes.size()); ++s) {
    const scene::Shape& shape = scene.shapes[s];
    if (!embree.shapePresent(s) || shape.material < 0 || shape.material >= int(scene.materials.size()))
      continue;
    C3f e = scene.materials[shape.material].emission;
    if (!(luminance(e) > 0.0f)) continue;
    if (embree.shapeKind(s) != scene::ShapeKind::Mesh) {
      // Implicit surfaces and point clouds have no triangles to sample: they emit when
      // rays hit them (BSDF sampling alone, unbiased, noisier) but are not sampled by NEE.
      unsampledEmission_[s] = e;
      continue;
    }
    AreaLight a;
    a.shape = s;
    a.radiance = e;
    std::vector<float> areas;
    const auto& mesh = scene.meshes[shape.mesh];
    for (int t = 0; t < int(mesh.triangleCount()); ++t) {
      V3f p0, p1, p2;
      embree.worldTriangle(s, t, p0, p1, p2);
      float area = 0.5f * length(cross(p1 - p0, p2 - p0));
      if (!(area > 0.0f)) continue;
      a.prims.push_back(t);
      areas.push_back(area);
      a.area += area;
    }
    if (a.prims.empty()) continue;
    a.triangles = Distribution1D(std::move(areas));
    shapeToLight_[s] = int(kinds_.size());
    kinds_.push_back(Kind::Area);
    kindIndex_.push_back(int(areas_.size()));
    power.push_back(kPi * a.area * luminance(e));
    areas_.push_back(std::move(a));
  }

  const scene::Environment& env = scene.environment;
  envToMap_ = env.rotation;
  mapToWorld_ = env.rotation.inverse();
  envMap_ = env.map;
  if (!envMap_ && !env.mapPath.empty()) {
    io::Image img;
    try {
      img = io::readImage(env.mapPath);
    } catch (const std::exception& e) {
      throw RenderError(env.mapPath + ": cannot read environment map: " + e.what());
    }
    auto t = std::make_shared<scene::Texture>();
    t->name = env.mapPath;
    t->width = img.width;
    t->height = img.height;
    t->channels = img.channels;
    t->pixels = std::move(img.pixels);
    envMap_ = t;
  }
  float envPower = 0;
  if (envMap_ && envMap_->width > 0 && envMap_->height > 0) {
    const int w = envMap_->width, h = envMap_->height;
    std::vector<float> weights(std::size_t(w) * h);
    double sum = 0;
    for (int y = 0; y < h; ++y) {
      float sinTheta = std::sin(kPi * (y + 0.5f) / h);
      for (int x = 0; x < w; ++x) {
        float lum = std::max(0.0f, luminance(texel(*envMap_, x, y))) * env.scale;
        if (!std::isfinite(lum)) lum = 0;
        weights[std::size_t(y) * w + x] = lum * sinTheta;
        sum += lum * sinTheta;
      }
    }
    envDistribution_ = Distribution2D(weights, w, h);
    // Average radiance over the sphere: sum of L sin(theta) dtheta dphi / 4 pi.
    float avg = float(sum * (kPi / h) * (2 * kPi / w) / (4 * kPi));
    envPower = 4 * kPi * kPi * sqr(sceneRadius_) * avg;
  } else {
    envMap_.reset();
    envConstant_ = env.color * env.scale;
    envPower = 4 * kPi * kPi * sqr(sceneRadius_) * std::max(0.0f, luminance(envConstant_));
  }
  if (envPower > 0.0f) {
    envIndex_ = int(kinds_.size());
    kinds_.push_back(Kind::Environment);
    kindIndex_.push_back(0);
    power.push_back(envPower);
  }
  // Selection among area lights and the environment as pbrt-v4's BVH light sampler does
  // it at the top level: the environment gets the same share as the whole group of area
  // lights, which are chosen by power within it. Plain power-proportional selection
  // would weight the environment by the scene's bounding sphere, so a big ground plane
  // made a dim sky take ~90% of the samples from the area light that actually lights it.
  // (Delta lights are not selected: every estimate samples all of them.)
  double areaPower = 0;
  for (std::size_t i = 0; i < kinds_.size(); ++i)
    if (kinds_[i] == Kind::Area) areaPower += power[i];
  int groups = (envIndex_ >= 0 ? 1 : 0) + (areaPower > 0 ? 1 : 0);
  for (std::size_t i = 0; i < kinds_.size(); ++i)
    power[i] = kinds_[i] == Kind::Environment ? 1.0f / float(groups) : float(power[i] / areaPower / groups);
  select_ = Distribution1D(std::move(power));
}

bool LightSet::sample(const V3f& p, float uSelect, const V2f& u, LightSample& out, bool deferTextures) const {
  if (kinds_.empty()) return false;
  float prob;
  int i = select_.sampleDiscrete(uSelect, &prob);
  if (!(prob > 0.0f)) return false;
  bool ok = false;
  switch (kinds_[i]) {
    case Kind::Area: ok = sampleArea(areas_[kindIndex_[i]], p, u, out, deferTextures); break;
    case Kind::Environment: ok = sampleEnvironment(u, out); break;
  }
  if (!ok) return false;
  out.pdf *= prob;
  return out.pdf > 0.0f && !isBlack(out.Li);
}

bool LightSet::sampleDeltaLight(int k, const V3f& p, LightSample& out) const {
  return sampleDelta(scene_.lights[deltaLights_[k]], p, out) && !isBlack(out.Li);
}

bool LightSet::sampleDelta(const scene::Light& l, const V3f& p, LightSample& out) const {
  out.delta = true;
  out.pdf = 1.0f;
  if (l.type == scene::LightType::Directional) {
    out.wi = normalize(-l.direction);
    out.distance = std::numeric_limits<float>::infinity();
    out.Li = l.intensity;
    return true;
  }
  V3f toLight = l.position - p;
  float d2 = dot(toLight, toLight);
  if (!(d2 > 0.0f)) return false;
  out.distance = std::sqrt(d2);
  out.wi = toLight / out.distance;
  C3f I = l.intensity;
  if (l.type == scene::LightType::Spot) {
    float cosTheta = dot(-out.wi, normalize(l.direction));
    float cosTotal = std::cos(l.spotAngle * kPi / 180.0f);
    float cosStart = std::cos(std::max(0.0f, l.spotAngle - l.spotFalloff) * kPi / 180.0f);
    if (cosTheta <= cosTotal) return false;
    if (cosTheta < cosStart) {
      float t = (cosTheta - cosTotal) / (cosStart - cosTotal);
      I *= t * t * (3 - 2 * t);  // smoothstep across the falloff band
    }
  }
  out.Li = I / d2;
  return true;
}

bool LightSet::sampleArea(const AreaLight& a, const V3f& p, const V2f& u, LightSample& out, bool deferTextures) const {
  float triProb, uRemapped;
  int k = a.triangles.sampleDiscrete(u.x, &triProb, &uRemapped);
  int prim = a.prims[k];
  V3f p0, p1, p2;
  embree_.worldTriangle(a.shape, prim, p0, p1, p2);
  // Uniform point on the triangle (pbrt's square-root map).
  float su = std::sqrt(uRemapped);
  float b0 = 1 - su, b1 = u.y * su, b2 = 1 - b0 - b1;
  V3f y = p0 * b0 + p1 * b1 + p2 * b2;
  V3f n = embree_.orientedNormal(a.shape, prim, b1, b2);
  V3f toLight = y - p;
  float d2 = dot(toLight, toLight);
  if (!(d2 > 0.0f)) return false;
  out.distance = std::sqrt(d2);
  out.wi = toLight / out.distance;
  float cosLight = -dot(out.wi, n);
  if (cosLight <= 0.0f) return false;  // one-sided: the back emits nothing
  out.Li = a.radiance;
  out.shape = a.shape, out.prim = prim, out.b1 = b1, out.b2 = b2, out.y = y, out.n = n;
  const scene::Material& m = scene_.materials[scene_.shapes[a.shape].material];
  out.pendingTextures = m.emissiveMap.present() || (procedural_ && procedural_->hasEmissionSlot(m));
  if (out.pendingTextures && !deferTextures) applyTextures(out);
  out.pdf = d2 / (cosLight * a.area);  // uniform by area over the whole shape
  out.delta = false;
  return std::isfinite(out.pdf);
}

bool LightSet::applyTextures(LightSample& out) const {
  if (!out.pendingTextures) return !isBlack(out.Li);
  out.pendingTextures = false;
  const scene::Material& m = scene_.materials[scene_.shapes[out.shape].material];
  if (m.emissiveMap.present()) {
    // A light sample has no footprint: bilinear (only the sampling estimate uses it).
    const Imath::V4f c = sampleTexture(scene_, m.emissiveMap, embree_.uvAt(out.shape, out.prim, out.b1, out.b2));
    out.Li = mul(out.Li, C3f(c.x, c.y, c.z));
  }
  if (procedural_ && procedural_->hasEmissionSlot(m)) {
    // The emission texture at the sampled point; no footprint here, so unfiltered.
    SurfaceHit h;
    h.p = out.y;
    h.ns = h.ng = out.n;
    h.shapeId = out.shape;
    h.meshId = scene_.shapes[out.shape].mesh;
    out.Li = mul(out.Li, procedural_->emissionScale(m, h));
  }
  return !isBlack(out.Li);
}

bool LightSet::mayEmit(const SurfaceHit& hit) const {
  if (hit.shapeId < 0) return false;
  return shapeToLight_[hit.shapeId] >= 0 || !isBlack(unsampledEmission_[hit.shapeId]);
}

C3f LightSet::emitted(const SurfaceHit& hit) const {
  if (hit.shapeId < 0 || !hit.frontFace) return C3f(0.0f);
  int li = shapeToLight_[hit.shapeId];
  C3f L(0.0f);
  if (li >= 0) {
    L = areas_[kindIndex_[li]].radiance;
  } else {
    L = unsampledEmission_[hit.shapeId];
    if (isBlack(L)) return L;
  }
  const scene::Material& m = scene_.materials[scene_.shapes[hit.shapeId].material];
  if (m.emissiveMap.present()) {  // glTF: emissiveFactor x emissiveTexture
    const Imath::V4f c = sampleTexture(scene_, m.emissiveMap, hit.uv, {hit.dudx, hit.dvdx, hit.dudy, hit.dvdy},
                                       procedural_ ? procedural_->imageTextures() : nullptr);  // filtered by the footprint
    L = mul(L, C3f(c.x, c.y, c.z));
  }
  if (procedural_ && procedural_->hasEmissionSlot(m))
    L = mul(L, procedural_->emissionScale(m, hit));  // filtered by the hit's footprint
  return L;
}

float LightSet::areaPdf(const V3f& from, const SurfaceHit& hit) const {
  int li = hit.shapeId >= 0 ? shapeToLight_[hit.shapeId] : -1;
  if (li < 0) return 0.0f;
  V3f d = hit.p - from;
  float d2 = dot(d, d);
  float cosLight = std::abs(dot(normalize(d), hit.ng));
  if (!(cosLight > 0.0f)) return 0.0f;
  return select_.discreteProbability(li) * d2 / (cosLight * areas_[kindIndex_[li]].area);
}

V2f LightSet::directionToUv(const V3f& dirWorld) const {
  V3f d;
  envToMap_.multDirMatrix(dirWorld, d);
  d = normalize(d);
  float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
  float phi = std::atan2(d.x, -d.z);
  return {0.5f + phi / (2 * kPi), theta / kPi};
}

V3f LightSet::uvToDirection(const V2f& uv) const {
  float theta = uv.y * kPi, phi = (uv.x - 0.5f) * 2 * kPi;
  float st = std::sin(theta);
  V3f d(st * std::sin(phi), std::cos(theta), -st * std::cos(phi)), w;
  mapToWorld_.multDirMatrix(d, w);
  return normalize(w);
}

C3f LightSet::environment(const V3f& dir) const {
  if (!envMap_) return envConstant_;
  return sampleBilinear(*envMap_, directionToUv(dir)) * scene_.environment.scale;
}

float LightSet::environmentPdf(const V3f& dir) const {
  if (envIndex_ < 0) return 0.0f;
  float sel = select_.discreteProbability(envIndex_);
  if (!envMap_) return sel / (4 * kPi);
  V2f uv = directionToUv(dir);
  // sin(theta) from the direction itself: sin(acos(y)) loses all precision at the poles.
  V3f d;
  envToMap_.multDirMatrix(dir, d);
  d = normalize(d);
  float sinTheta = std::sqrt(d.x * d.x + d.z * d.z);
  if (sinTheta <= 0.0f) return 0.0f;
  return sel * envDistribution_.pdf(uv) / (2 * kPi * kPi * sinTheta);
}

bool LightSet::sampleEnvironment(const V2f& u, LightSample& out) const {
  out.delta = false;
  out.distance = std::numeric_limits<float>::infinity();
  if (!envMap_) {
    // Uniform sphere.
    float z = 1 - 2 * u.x, r = safeSqrt(1 - z * z), phi = 2 * kPi * u.y;
    out.wi = V3f(r * std::cos(phi), r * std::sin(phi), z);
    out.pdf = 1.0f / (4 * kPi);
    out.Li = envConstant_;
    return true;
  }
  float mapPdf;
  V2f uv = envDistribution_.sample(u, &mapPdf);
  float sinTheta = std::sin(uv.y * kPi);
  if (!(mapPdf > 0.0f) || sinTheta <= 0.0f) return false;
  out.wi = uvToDirection(uv);
  out.pdf = mapPdf / (2 * kPi * kPi * sinTheta);
  out.Li = environment(out.wi);
  return true;
}

}  // namespace gt::render

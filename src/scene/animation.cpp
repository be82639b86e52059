#include "scene/animation.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "scene/scene.h"

namespace gt::scene {

using Imath::M44f;
using Imath::Quatf;
using Imath::V3f;

void WeightTrack::at(float t, std::size_t count, std::vector<float>& out) const {
  if (times.empty()) return;
  out.resize(count);
  auto key = [&](std::size_t i, std::size_t k) { return values[i * count + k]; };
  if (t <= times.front() || times.size() == 1) {
    for (std::size_t k = 0; k < count; ++k) out[k] = key(0, k);
    return;
  }
  if (t >= times.back()) {
    for (std::size_t k = 0; k < count; ++k) out[k] = key(times.size() - 1, k);
    return;
  }
  const std::size_t i = std::size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const float w = interpolation == geom::Interpolation::Step ? 0.0f : (t - times[i]) / (times[i + 1] - times[i]);
  for (std::size_t k = 0; k < count; ++k) out[k] = key(i, k) * (1.0f - w) + key(i + 1, k) * w;
}

namespace {

// T * R * S in Imath's row-vector convention (scale acts first).
M44f trs(const V3f& t, const Quatf& r, const V3f& s) {
  M44f ms, mt;
  ms.setScale(s);
  mt.setTranslation(t);
  return ms * r.normalized().toMatrix44() * mt;
}

bool singular(const M44f& m) { return !(std::abs(m.determinant()) > 1e-30f); }

}  // namespace

std::vector<M44f> GltfRig::worldMatrices(float t) const {
  std::vector<M44f> world(nodes.size());
  std::vector<char> done(nodes.size(), 0);
  // Parents first; a parent index outside the rig or a cycle (the loader refuses
  // both) would end the walk at that node, treated as a root.
  std::function<const M44f&(int)> eval = [&](int n) -> const M44f& {
    if (done[n]) return world[n];
    done[n] = 1;
    const GltfNode& node = nodes[n];
    const M44f local = node.hasMatrix ? node.matrix
                                      : trs(node.translationTrack.at(t, node.translation),
                                            node.rotationTrack.at(t, node.rotation), node.scaleTrack.at(t, node.scale));
    const bool root = node.parent < 0 || node.parent >= int(nodes.size()) || done[node.parent] == 1;
    world[n] = root ? local : local * eval(node.parent);
    done[n] = 2;
    return world[n];
  };
  for (std::size_t n = 0; n < nodes.size(); ++n) eval(int(n));
  return world;
}

void applySkin(const MeshDeformation& d, const GltfRig& rig, const std::vector<M44f>& world,
               const std::vector<V3f>& positions, const std::vector<V3f>& normals, geom::TriangleMesh& mesh) {
  const GltfSkin& skin = rig.skins[d.skin];
  std::vector<M44f> joints(skin.joints.size());
  for (std::size_t k = 0; k < joints.size(); ++k) joints[k] = skin.inverseBind[k] * world[skin.joints[k]];
  geom::linearBlendSkin(joints, d.influences, d.joints, d.jointWeights, positions, normals, d.restTangents,
                        mesh.positions, mesh.normals, mesh.tangents);
}

MeshDeformation& deformationFor(Scene& scene, int shapeIndex) {
  Shape& shape = scene.shapes[shapeIndex];
  Animation& a = scene.animation;
  int users = 0;
  for (const Shape& s : scene.shapes) users += s.kind == ShapeKind::Mesh && s.mesh == shape.mesh;
  auto find = [&](int mesh) -> MeshDeformation* {
    for (auto& d : a.deformations)
      if (d.mesh == mesh) return &d;
    return nullptr;
  };
  if (users > 1) {
    geom::TriangleMesh copy = scene.meshes[shape.mesh];
    copy.name += " (" + shape.name + ")";
    scene.meshes.push_back(std::move(copy));
    const int fresh = int(scene.meshes.size()) - 1;
    if (MeshDeformation* existing = find(shape.mesh)) {
      MeshDeformation d = *existing;
      d.mesh = fresh;
      a.deformations.push_back(std::move(d));
    }
    shape.mesh = fresh;
  }
  if (MeshDeformation* d = find(shape.mesh)) return *d;
  geom::TriangleMesh& mesh = scene.meshes[shape.mesh];
  if (mesh.restPositions.empty()) {
    mesh.restPositions = mesh.positions;
    mesh.restNormals = mesh.normals;
  }
  MeshDeformation d;
  d.mesh = shape.mesh;
  a.deformations.push_back(std::move(d));
  return a.deformations.back();
}

void bindAnimation(Scene& scene) {
  Animation& a = scene.animation;
  if (a.bound) return;
  a.restTransforms.resize(scene.shapes.size());
  a.transformAnimated.assign(scene.shapes.size(), false);
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) a.restTransforms[i] = scene.shapes[i].objectToWorld;
  for (const TransformTrack& t : a.transforms) a.transformAnimated[t.shape] = true;
  for (GltfRig& rig : a.rigs) {
    std::vector<M44f> world = std::vector<M44f>(rig.nodes.size());
    std::function<M44f(int)> rest = [&](int n) -> M44f {
      const GltfNode& node = rig.nodes[n];
      const M44f local = node.hasMatrix ? node.matrix : trs(node.translation, node.rotation, node.scale);
      return node.parent < 0 ? local : local * rest(node.parent);
    };
    for (auto& b : rig.shapes) {
      a.transformAnimated[b.shape] = true;
      const M44f g = rest(b.node);
      // The shape's world = node world * post; post absorbs the loader's placement and
      // any placement added later (a gltf shape's "transform" in a JSON scene).
      b.post = singular(g) ? rig.placement : g.inverse() * scene.shapes[b.shape].objectToWorld;
    }
  }
  for (const MeshDeformation& d : a.deformations) {
    geom::TriangleMesh& mesh = scene.meshes[d.mesh];
    if (mesh.restPositions.empty()) {
      mesh.restPositions = mesh.positions;
      mesh.restNormals = mesh.normals;
    }
  }
  a.bound = true;
}

void applyFrame(Scene& scene, float t) {
  bindAnimation(scene);
  Animation& a = scene.animation;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i)
    if (a.transformAnimated[i]) scene.shapes[i].objectToWorld = a.restTransforms[i];

  std::vector<std::vector<M44f>> rigWorld(a.rigs.size());
  for (std::size_t r = 0; r < a.rigs.size(); ++r) {
    const GltfRig& rig = a.rigs[r];
    rigWorld[r] = rig.worldMatrices(t);
    for (const auto& b : rig.shapes) scene.shapes[b.shape].objectToWorld = rigWorld[r][b.node] * b.post;
  }

  for (const TransformTrack& k : a.transforms) {
    const M44f keyed = trs(k.translation.at(t, V3f(0, 0, 0)), k.rotation.at(t, Quatf()), k.scale.at(t, V3f(1, 1, 1)));
    scene.shapes[k.shape].objectToWorld = scene.shapes[k.shape].objectToWorld * keyed;  // keyed acts after static
  }

  std::vector<V3f> morphed, morphedNormals, skinned, skinnedNormals;
  for (const MeshDeformation& d : a.deformations) {
    geom::TriangleMesh& mesh = scene.meshes[d.mesh];
    const std::vector<V3f>* p = &mesh.restPositions;
    const std::vector<V3f>* n = &mesh.restNormals;
    if (!d.targetPositions.empty() || !d.targetNormals.empty()) {
      std::vector<float> w = d.weights;
      d.weightTrack.at(t, w.size(), w);
      morphed = mesh.restPositions;
      morphedNormals = mesh.restNormals;
      for (std::size_t k = 0; k < w.size(); ++k) {
        if (w[k] == 0.0f) continue;
        if (k < d.targetPositions.size() && !d.targetPositions[k].empty())
          for (std::size_t v = 0; v < morphed.size(); ++v) morphed[v] += d.targetPositions[k][v] * w[k];
        if (k < d.targetNormals.size() && !d.targetNormals[k].empty() && !morphedNormals.empty())
          for (std::size_t v = 0; v < morphedNormals.size(); ++v) morphedNormals[v] += d.targetNormals[k][v] * w[k];
      }
      for (V3f& v : morphedNormals) {
        const float len = v.length();
        if (len > 0.0f) v /= len;
      }
      p = &morphed;
      n = &morphedNormals;
    }
    if (d.rig >= 0) {
      applySkin(d, a.rigs[d.rig], rigWorld[d.rig], *p, *n, mesh);
      if (d.deformers.empty()) continue;
      skinned = mesh.positions;
      skinnedNormals = mesh.normals;
      p = &skinned;
      n = &skinnedNormals;
    }
    geom::deform(d.deformers, t, *p, *n, mesh.positions, mesh.normals);
  }

  for (auto& implicit : scene.implicits)
    if (implicit.animated()) implicit.setTime(t);
}

bool isAnimated(const Scene& scene) {
  if (scene.animation.present) return true;
  for (const auto& implicit : scene.implicits)
    if (implicit.animated()) return true;
  return false;
}

}  // namespace gt::scene

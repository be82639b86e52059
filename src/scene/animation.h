// The animation block of a scene: what changes from frame to frame. Keyframed shape
// transforms (from the JSON "animation" block and from glTF node animations), per-vertex
// deformation of meshes (procedural deformers, glTF morph targets), and the time of
// animated implicit surfaces. applyFrame() poses a Scene in place at a time; the render
// layer then updates (refits) its Embree scene from it.
#pragma once
#include <Imath/ImathMatrix.h>
#include <Imath/ImathQuat.h>
#include <Imath/ImathVec.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/deformers.h"
#include "geometry/keyframes.h"

namespace gt::scene {

struct Scene;

// Keyed translate/rotate/scale of one shape (JSON). The keyed transform K(t) = T R S
// (scale first) acts AFTER the shape's static "transform": world = K(t) * static.
// Missing channels are identity.
struct TransformTrack {
  int shape = -1;
  geom::Track<Imath::V3f> translation;
  geom::Track<Imath::Quatf> rotation;  // unit quaternions, slerped (shortest arc)
  geom::Track<Imath::V3f> scale;
};

// A glTF node of an animated file: its rest TRS (or matrix) and keyed channels. A glTF
// CUBICSPLINE sampler is read as LINEAR between its key values (tangents ignored).
struct GltfNode {
  int parent = -1;           // index into GltfRig::nodes, -1 = root
  bool hasMatrix = false;    // a node with "matrix" cannot be animated (glTF rule)
  Imath::M44f matrix;        // rest local matrix (Imath row-vector convention)
  Imath::V3f translation{0, 0, 0}, scale{1, 1, 1};
  Imath::Quatf rotation;     // identity
  geom::Track<Imath::V3f> translationTrack, scaleTrack;
  geom::Track<Imath::Quatf> rotationTrack;
};

// A glTF skin (glTF 2.0, 3.7.3): its joints (nodes of the rig) and their inverse bind
// matrices (identity when the file gives none). Joint k's skinning matrix is
// inverseBind[k] * world(joint k) in Imath's row-vector convention: mesh space at bind
// time -> the joint's space -> glTF world in the current pose.
struct GltfSkin {
  std::vector<int> joints;                 // indices into GltfRig::nodes
  std::vector<Imath::M44f> inverseBind;    // one per joint
};

// One glTF file's animated node hierarchy (only files with animations get one).
struct GltfRig {
  std::vector<GltfNode> nodes;  // the file's nodes, same indices
  std::vector<GltfSkin> skins;  // the file's skins, same indices
  Imath::M44f placement;        // glTF world -> scene world given to the loader
  // Every node's local -> glTF world matrix at `seconds` (keyed channels applied).
  std::vector<Imath::M44f> worldMatrices(float seconds) const;
  struct Binding {
    int shape = -1, node = -1;
    Imath::M44f post;  // node world -> shape world (placement), set by bindAnimation
  };
  std::vector<Binding> shapes;  // shapes placed by (animated) nodes
};

// Morph-target weights over time: `count` weights per key (glTF "weights" channel).
struct WeightTrack {
  std::vector<float> times;
  std::vector<float> values;  // times.size() * count
  geom::Interpolation interpolation = geom::Interpolation::Linear;
  bool empty() const { return times.empty(); }
  // The weights at t into `out` (size count); unchanged when empty.
  void at(float t, std::size_t count, std::vector<float>& out) const;
};

// Per-vertex deformation of one scene mesh (its rest pose is in TriangleMesh::rest*):
// morph targets first (rest + sum_i w_i delta_i), then the glTF skin (linear-blend
// skinning, glTF 2.0 3.7.3.3), then the deformers in order.
struct MeshDeformation {
  int mesh = -1;  // index into Scene::meshes; a deformed mesh belongs to one shape
  std::vector<std::vector<Imath::V3f>> targetPositions, targetNormals;  // glTF deltas
  std::vector<float> weights;  // default weights (glTF mesh "weights", else 0)
  WeightTrack weightTrack;
  // Skin: skin `skin` of Animation::rigs[rig] (-1: none). `influences` joints per vertex
  // (4 per JOINTS_n/WEIGHTS_n pair), indices into the skin's joints, weights summing to
  // 1. The skinned positions are in glTF world space (the shape's transform is only the
  // placement); restTangents are the mesh's tangents before skinning (empty: none).
  int rig = -1, skin = -1;
  int influences = 0;
  std::vector<std::uint16_t> joints;
  std::vector<float> jointWeights;
  std::vector<Imath::V4f> restTangents;
  std::vector<geom::Deformer> deformers;
};

// Poses `mesh` by the skin of `d` with the rig's node world matrices `world`, from the
// (morphed) rest positions/normals given; tangents from d.restTangents.
void applySkin(const MeshDeformation& d, const GltfRig& rig, const std::vector<Imath::M44f>& world,
               const std::vector<Imath::V3f>& positions, const std::vector<Imath::V3f>& normals,
               geom::TriangleMesh& mesh);

struct Animation {
  bool present = false;   // the scene has an animation block (or animated glTF content)
  float fps = 24.0f;      // frame f is at time f / fps seconds
  int firstFrame = 0, lastFrame = 0;  // the default --frames range
  bool rangeGiven = false;  // firstFrame/lastFrame came from the JSON "frames"
  float duration = 0.0f;    // seconds: the last key time of any track

  std::vector<TransformTrack> transforms;
  std::vector<GltfRig> rigs;
  std::vector<MeshDeformation> deformations;

  // Static transforms of the animated shapes (the pose keyed transforms start from),
  // by shape index; filled by bindAnimation.
  std::vector<Imath::M44f> restTransforms;
  std::vector<bool> transformAnimated;  // by shape index
  bool bound = false;

  float timeOfFrame(float frame) const { return frame / fps; }
  // Without a given range: frames [0, ceil(duration * fps)].
  void defaultRange() {
    if (rangeGiven) return;
    firstFrame = 0;
    lastFrame = int(std::ceil(double(duration) * fps - 1e-4));
  }
};

// The deformation record of mesh shape `shape`, created on first use (rest data copied
// from the mesh). Copy on deform: when the shape's mesh is shared with other shapes, the
// shape first gets its own copy of the mesh (and of any deformation it already has), so
// the other placements stay undeformed.
MeshDeformation& deformationFor(Scene& scene, int shape);

// Records the rest state the animation is applied to (static shape transforms; rest
// positions/normals of deformed meshes). applyFrame calls it on first use; calling it
// again has no effect.
void bindAnimation(Scene& scene);

// Poses `scene` at `seconds`: shape transforms, deformed mesh positions and normals
// (rest data kept), animated implicit surfaces' time. Sizes of all scene vectors are
// unchanged, so pointers into them (the Embree scene's) stay valid.
void applyFrame(Scene& scene, float seconds);

// True when posing at different times can change the scene (an animation or animated
// implicit surfaces).
bool isAnimated(const Scene& scene);

}  // namespace gt::scene

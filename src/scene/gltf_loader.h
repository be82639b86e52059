// glTF 2.0 (.gltf and .glb) through tinygltf, appended to a Scene: the node
// hierarchy with its transforms, every triangle primitive of every mesh (indexed or
// not; accessors of every component type, strided, normalized or sparse), the first
// camera, PBR metallic-roughness materials with base-colour textures, morph targets
// (POSITION/NORMAL deltas; node or mesh "weights" baked in when not animated), skins, and animations
// (translation/rotation/scale/weights channels; LINEAR, STEP, CUBICSPLINE read as
// LINEAR through its key values), which are added to Scene::animation. Draco-compressed
// primitives (KHR_draco_mesh_compression) are decoded (scene/gltf_draco.h); points
// primitives (mode 0) become point clouds (normals from the file or estimated, radii
// estimated); an extensionsRequired entry not supported is refused by name.
#pragma once
#include <Imath/ImathBox.h>

#include <string>
#include <vector>

#include "scene/scene.h"
#include "scene/scene_error.h"

namespace gt::scene {

struct GltfImport {
  std::size_t firstShape = 0;  // the shapes added are scene.shapes[firstShape, +shapeCount)
  std::size_t shapeCount = 0;
  bool cameraSet = false;      // scene.camera was replaced by the file's camera
  Imath::Box3f worldBounds;    // of the added shapes, after `placement` (skinned ones posed at t = 0)
  std::vector<std::string> animations;  // the file's animation clips' names, by index
  int animation = -1;          // the clip that plays (-1: the file has none)
};

// Loads `path` and appends meshes, materials (MaterialType::PbrMetalRough), textures
// and one shape per (node, primitive) to `scene` (a Points shape for a points primitive); several nodes using one glTF mesh
// share the scene meshes (instancing), except that a node posing a morphed mesh with
// other weights (its own "weights" channel or node "weights") gets its own copy of
// it. Every node transform is followed by
// `placement` (object -> glTF world -> scene world). With `takeCamera`, the first
// camera met in the node hierarchy becomes scene.camera (scale removed).
// Throws SceneError("<path>: ...") naming the glTF element at fault
// ("/meshes/0/primitives/1: ..."); skipped non-triangle primitives and other
// recoverable oddities go to `warnings`.
// Skins (JOINTS_n/WEIGHTS_n, unsigned byte/short joints, float or normalized weights,
// inverse bind matrices) pose their meshes by linear-blend skinning in glTF world space;
// a skinned node's own transform is ignored, as the spec says. One animation clip plays:
// `animation` names it (its "name", else its index); empty = the first. An unknown
// clip is a SceneError listing the file's clips.
GltfImport appendGltf(Scene& scene, const std::string& path, const M44f& placement = M44f(),
                      bool takeCamera = true, std::vector<std::string>* warnings = nullptr,
                      const std::string& animation = "");

// True for .gltf and .glb (case-insensitive).
bool isGltfFileExtension(const std::string& path);

}  // namespace gt::scene

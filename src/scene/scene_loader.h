// Scene files: the JSON scene format (docs/SCENE_FORMAT.md), glTF files and plain
// mesh files as whole scenes, and the built-in default scene.
#pragma once
#include <Imath/ImathBox.h>

#include <string>
#include <vector>

#include "scene/scene.h"
#include "scene/scene_error.h"

namespace gt::scene {

// What the caller (gabortrace render) knows before loading that changes the scene.
struct LoadOptions {
  // --animation: the glTF clip that plays, by name or index (empty: each file's first).
  // For a JSON scene it is the default of gltf shapes without their own "animation".
  std::string animation;
  // Frames the automatic camera and ground of a model file (and a JSON scene without a
  // camera) are fitted to: [fitFirst, fitLast] (--frames), or the scene's own range
  // (fitSceneRange: a '#' output without --frames); otherwise the first frame.
  int fitFirst = -1, fitLast = -1;
  bool fitSceneRange = false;
};

// Dispatches on the extension: .json -> loadJsonScene; .gltf/.glb and .obj/.ply/.off/
// .stl -> the model as a whole scene (its own camera if a glTF file has one, else a
// default camera framing it; default lighting). Throws SceneError naming the file and,
// for JSON, the JSON pointer of the bad field. Warnings (dropped degenerate triangles,
// ignored glTF features) are appended to `warnings` when given.
Scene loadScene(const std::string& path, std::vector<std::string>* warnings = nullptr, const LoadOptions& options = {});

// Parses a JSON scene. Relative file names inside it resolve against `baseDir`;
// `source` names the document in messages ("scenes/x.json").
Scene parseJsonScene(const std::string& text, const std::string& source, const std::string& baseDir,
                     std::vector<std::string>* warnings = nullptr, const LoadOptions& options = {});
Scene loadJsonScene(const std::string& path, std::vector<std::string>* warnings = nullptr, const LoadOptions& options = {});

// The built-in default scene (compiled in, meshes procedural): spheres of several
// materials on a ground plane under an area light. Its JSON text is defaultSceneJson().
Scene defaultScene();
const char* defaultSceneJson();

// World-space bounds of all shapes (empty box when there are none).
Imath::Box3f sceneBounds(const Scene& scene);

// The union of sceneBounds over the frames [first, last] of an animated scene, posed on
// a copy (`scene` is unchanged; its textures are moved aside while it is copied). At most
// kMaxFitFrames poses, evenly spread, for long ranges. sceneBounds for a still scene.
constexpr int kMaxFitFrames = 256;
Imath::Box3f boundsOverFrames(Scene& scene, int first, int last);

// The frames LoadOptions asks the automatic camera to fit, for `scene` once loaded.
void fitRange(const Scene& scene, const LoadOptions& options, int& first, int& last);

// Camera-to-world matrix of a camera at `from` looking at `to` (down its -Z) with
// +Y towards `up`. Throws std::invalid_argument when to == from or up is parallel.
M44f lookAt(const V3f& from, const V3f& to, const V3f& up = V3f(0, 1, 0));

// A perspective camera (vertical fov `fovY` degrees) looking at the centre of
// `bounds` from a 3/4 view above and to the front-right (+X, +Y, +Z), just far enough
// (plus 10%) that every corner of the box is inside the frame at `aspect` = width/height.
Camera frameBounds(const Imath::Box3f& bounds, float aspect, float fovY = 40.0f);

// Default lighting for scenes that bring none: a soft sky-coloured environment and a
// sun (directional light) from the upper left.
void addDefaultLighting(Scene& scene);

// A large grey diffuse ground disk (facing +Y) just below `bounds`, for models shown
// as whole scenes. Nothing for empty bounds.
void addDefaultGround(Scene& scene, const Imath::Box3f& bounds);

}  // namespace gt::scene

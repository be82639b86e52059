// Scene entry points: dispatch on the file type, and the defaults (camera framing,
// lighting) for files that are models rather than scenes.
#include "scene/scene_loader.h"
#include "geometry/input_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "geometry/mesh_loader.h"
#include "geometry/point_cloud_loader.h"
#include "geometry/point_cloud_ply.h"
#include "geometry/shapes.h"
#include "scene/animation.h"
#include "scene/gltf_loader.h"
#include "scene/mesh_materials.h"

namespace gt::scene {
namespace {

constexpr float kPi = 3.14159265358979323846f;

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

Imath::Box3f sceneBounds(const Scene& scene) {
  Imath::Box3f box;
  auto add = [&](const Shape& s, const V3f& p) {
    V3f w;
    s.objectToWorld.multVecMatrix(p, w);
    box.extendBy(w);
  };
  for (const Shape& s : scene.shapes) {
    if (s.kind == ShapeKind::Mesh && s.mesh >= 0 && s.mesh < int(scene.meshes.size())) {
      for (const V3f& p : scene.meshes[s.mesh].positions) add(s, p);
    } else if (s.kind == ShapeKind::Implicit && s.implicit >= 0 && s.implicit < int(scene.implicits.size())) {
      const Imath::Box3f b = scene.implicits[s.implicit].bounds();
      if (b.isEmpty()) continue;
      for (int c = 0; c < 8; ++c)
        add(s, V3f(c & 1 ? b.max.x : b.min.x, c & 2 ? b.max.y : b.min.y, c & 4 ? b.max.z : b.min.z));
    } else if (s.kind == ShapeKind::Points && s.points >= 0 && s.points < int(scene.pointClouds.size())) {
      const geom::PointCloud& pc = scene.pointClouds[s.points];
      for (std::size_t i = 0; i < pc.size(); ++i) add(s, pc.positions[i]);
    }
  }
  return box;
}

Imath::Box3f boundsOverFrames(Scene& scene, int first, int last) {
  if (!isAnimated(scene)) return sceneBounds(scene);
  std::vector<Texture> textures = std::move(scene.textures);  // posing never needs them
  Scene work = scene;
  scene.textures = std::move(textures);
  Imath::Box3f box;
  const long long frames = (long long)last - first + 1;
  const long long poses = std::min<long long>(std::max<long long>(frames, 1), kMaxFitFrames);
  for (long long i = 0; i < poses; ++i) {
    const double frame = poses == 1 ? first : first + double(last - first) * double(i) / double(poses - 1);
    applyFrame(work, work.animation.timeOfFrame(float(frame)));
    box.extendBy(sceneBounds(work));
  }
  return box;
}

void fitRange(const Scene& scene, const LoadOptions& options, int& first, int& last) {
  first = last = scene.animation.firstFrame;
  if (options.fitFirst >= 0) {
    first = options.fitFirst;
    last = std::max(options.fitLast, options.fitFirst);
  } else if (options.fitSceneRange) {
    first = scene.animation.firstFrame;
    last = scene.animation.lastFrame;
  }
}

M44f lookAt(const V3f& from, const V3f& to, const V3f& up) {
  const V3f back = from - to;
  const V3f x = up.cross(back);
  if (!(back.length() > 1e-9f) || !(x.length() > 1e-6f * back.length() * up.length()))
    throw std::invalid_argument("lookAt: 'to' equals 'from' or 'up' is parallel to the view direction");
  const V3f z = back.normalized(), xn = x.normalized(), y = z.cross(xn);
  // Imath row vectors: the rows are the camera's axes in world space, then the eye.
  return M44f(xn.x, xn.y, xn.z, 0, y.x, y.y, y.z, 0, z.x, z.y, z.z, 0, from.x, from.y, from.z, 1);
}

Camera frameBounds(const Imath::Box3f& bounds, float aspect, float fovY) {
  Camera cam;
  cam.fovY = fovY;
  Imath::Box3f box = bounds;
  if (box.isEmpty()) box = Imath::Box3f(V3f(-1.0f), V3f(1.0f));
  const V3f center = box.center();
  const V3f dir = V3f(0.55f, 0.45f, 0.75f).normalized();  // from the front-right, above
  const V3f z = dir, x = V3f(0, 1, 0).cross(z).normalized(), y = z.cross(x);
  // Closest distance along `dir` at which every box corner projects inside the frame:
  // a corner at camera coordinates (cx, cy, cz) relative to the centre needs
  // d >= cz + |cx| / tan(halfH) and d >= cz + |cy| / tan(halfV).
  const float tanV = std::tan(0.5f * fovY * kPi / 180.0f);
  const float tanH = tanV * std::max(aspect, 1e-3f);
  float distance = 1e-4f;
  for (int i = 0; i < 8; ++i) {
    const V3f c(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z);
    const V3f r = c - center;
    const float cx = r.dot(x), cy = r.dot(y), cz = r.dot(z);
    distance = std::max({distance, cz + std::abs(cx) / tanH, cz + std::abs(cy) / tanV});
  }
  distance *= 1.1f;  // a margin around the model
  cam.cameraToWorld = lookAt(center + dir * distance, center, V3f(0, 1, 0));
  cam.focusDistance = distance;
  return cam;
}

void addDefaultLighting(Scene& scene) {
  // A soft blue sky plus a warm sun from the upper left, so that a model framed by
  // frameBounds (seen from the front-right) shows shading and a shadow.
  scene.environment.color = C3f(0.32f, 0.36f, 0.45f);
  scene.environment.scale = 1.0f;
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = V3f(0.55f, -1.0f, -0.35f).normalized();  // the direction the light travels
  sun.intensity = C3f(3.0f, 2.8f, 2.5f);
  scene.lights.push_back(sun);
}

void addDefaultGround(Scene& scene, const Imath::Box3f& bounds) {
  if (bounds.isEmpty()) return;
  const float radius = std::max(bounds.size().length(), 1e-3f);
  Material m;
  m.name = "default-ground";
  m.baseColor = C3f(0.45f, 0.45f, 0.45f);
  scene.materials.push_back(m);
  geom::TriangleMesh disk = geom::makeDisk(25.0f * radius, 96);
  disk.name = "default-ground";
  scene.meshes.push_back(std::move(disk));
  Shape s;
  s.name = "default-ground";
  s.mesh = int(scene.meshes.size()) - 1;
  s.material = int(scene.materials.size()) - 1;
  // The disk's +Z normal turned to +Y, just below the model so they do not overlap.
  M44f rot, lift;
  rot.setAxisAngle(V3f(1, 0, 0), -0.5f * 3.14159265358979323846f);
  lift.setTranslation(V3f(bounds.center().x, bounds.min.y - 1e-3f * radius, bounds.center().z));
  s.objectToWorld = rot * lift;
  scene.shapes.push_back(s);
}

Scene loadScene(const std::string& path, std::vector<std::string>* warnings, const LoadOptions& options) {
  if (const std::string why = geom::notARegularFile(path); !why.empty()) throw SceneError(path + ": " + why);
  const std::string ext = lowerExtension(path);
  if (ext == ".json") return loadJsonScene(path, warnings, options);
  const bool gltf = isGltfFileExtension(path);
  if (!gltf && !geom::isMeshFileExtension(path))
    throw SceneError(path + ": unknown scene file extension '" + ext +
                     "' (expected .json, .gltf, .glb, .obj, .ply, .off or .stl)");
  Scene scene;
  scene.source = path;
  if (!gltf) scene.inputFiles.push_back(path);  // the glTF reader lists its own files
  bool haveCamera = false;
  if (gltf) {
    haveCamera = appendGltf(scene, path, M44f(), true, warnings, options.animation).cameraSet;
  } else {
    if (!options.animation.empty())
      throw SceneError(path + ": --animation chooses a glTF animation, and this mesh file has none");
    // A PLY of vertices only is a point cloud, not a mesh without triangles.
    const bool points = geom::plyIsPointCloud(path);
    geom::MeshFile file;
    try {
      if (points) scene.pointClouds.push_back(geom::loadFacelessPly(path, warnings));
      else file = geom::loadMeshFile(path, {}, warnings);
    } catch (const geom::MeshError& e) {
      throw SceneError(e.what());
    }
    Material m;
    m.name = "default";
    m.type = MaterialType::Plastic;
    m.baseColor = C3f(0.7f, 0.7f, 0.7f);
    m.roughness = 0.4f;
    scene.materials.push_back(m);
    Shape s;
    s.name = std::filesystem::path(path).filename().string();
    s.material = 0;
    if (points) {
      s.kind = ShapeKind::Points;
      s.points = 0;
      scene.shapes.push_back(s);
    } else {
      // An OBJ's MTL materials replace the default one on the faces that use them.
      std::map<std::string, int> textureCache;
      for (const MeshPart& part : addMeshFile(scene, std::move(file), textureCache, warnings)) {
        Shape p = s;
        p.mesh = part.mesh;
        if (part.material >= 0) p.material = part.material;
        p.name += part.suffix;
        scene.shapes.push_back(p);
      }
    }
  }
  // Camera and ground fit every frame that will be rendered, so an animated model stays
  // in the picture and above the ground.
  int first = 0, last = 0;
  fitRange(scene, options, first, last);
  const Imath::Box3f bounds = boundsOverFrames(scene, first, last);
  if (!haveCamera)
    scene.camera = frameBounds(bounds, float(scene.settings.width) / float(scene.settings.height));
  addDefaultLighting(scene);
  addDefaultGround(scene, bounds);
  return scene;
}

Scene defaultScene() {
  return parseJsonScene(defaultSceneJson(), "<built-in default scene>", "");
}

}  // namespace gt::scene

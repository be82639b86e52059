// The in-memory scene: what a scene file (or a glTF file, or the built-in default)
// describes, as plain data. The scene layer builds it and validates it; the render
// layer consumes it. Nothing here knows about Embree.
#pragma once
#include <Imath/ImathColor.h>
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geometry/implicit_surface.h"
#include "geometry/point_cloud.h"
#include "geometry/triangle_mesh.h"
#include "scene/animation.h"
#include "texture/procedural_texture.h"

namespace gt::scene {

using Imath::C3f;
using Imath::M44f;
using Imath::V2f;
using Imath::V3f;

// A float texture: RGB, plus alpha (channels 4) when the image has one. Colour data
// is linear (sRGB images are decoded on load); alpha and data textures (metallic-
// roughness, normal maps) are stored as they are.
struct Texture {
  std::string name;  // file path or glTF image name, for messages
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // linear RGB(A), row-major, top row first
};

// How a texture is applied to one material parameter: glTF's textureInfo with its
// sampler's wrap modes and magnification filter, and KHR_texture_transform. JSON
// scene textures use the defaults (repeat, bilinear, identity transform).
enum class TextureWrap : uint8_t { Repeat, ClampToEdge, MirroredRepeat };
struct TextureRef {
  int texture = -1;  // index into Scene::textures, or -1 (none)
  TextureWrap wrapS = TextureWrap::Repeat, wrapT = TextureWrap::Repeat;
  bool nearest = false;  // sampler magFilter NEAREST (9728); else bilinear
  // KHR_texture_transform: uv' = offset + R(rotation) (scale * uv), R as the
  // extension's README defines it (render/texture.cpp).
  V2f offset{0, 0}, scale{1, 1};
  float rotation = 0.0f;
  bool present() const { return texture >= 0; }
};

// glTF alphaMode. Blend is rendered as stochastic transparency: a ray passes the
// surface with probability 1 - alpha (deterministically per ray), which converges to
// alpha blending without sorting.
enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

enum class MaterialType : uint8_t {
  Diffuse,     // Lambertian, albedo = baseColor
  Conductor,   // rough metal, GGX; baseColor = F0 reflectance (Schlick), roughness
  Plastic,     // diffuse base under a rough dielectric coat (GGX), ior
  Dielectric,  // rough glass, GGX transmission, ior
  Mirror,      // perfect specular reflection, tint baseColor
  Glass,       // perfect specular reflection + refraction, ior
  PbrMetalRough,  // glTF metallic-roughness: blend of Plastic-like and Conductor by metallic
  Mix,            // mixA where the "mask" slot is 0, mixB where it is 1 (chosen per sample)
};

struct Material {
  std::string name;
  MaterialType type = MaterialType::Diffuse;
  C3f baseColor{0.8f, 0.8f, 0.8f};
  float roughness = 0.5f;  // perceptual roughness; GGX alpha = roughness^2
  float metallic = 0.0f;
  float ior = 1.5f;
  C3f emission{0.0f, 0.0f, 0.0f};  // radiance emitted by surfaces with this material
  // glTF 2.0 metallic-roughness materials (3.9): factors above times these textures
  // (the JSON `texture` is a baseColorMap with the defaults).
  TextureRef baseColorMap;         // sRGB colour x baseColor, alpha x `alpha`
  TextureRef metallicRoughnessMap; // linear: G = roughness, B = metallic
  TextureRef emissiveMap;          // sRGB colour x emission
  TextureRef normalMap;            // linear tangent-space normal, xy scaled by normalScale
  float normalScale = 1.0f;
  float alpha = 1.0f;              // baseColorFactor's alpha
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;        // Mask: opaque where alpha >= cutoff
  // False: the back of a surface (the side its winding faces away from) is invisible
  // to every ray, as glTF's doubleSided false culls it. JSON scene materials are
  // double-sided.
  bool doubleSided = true;
  int mixA = -1, mixB = -1;        // Mix: the two materials (indices into Scene::materials)
  // Procedural textures: parameter name ("baseColor", "roughness", "metallic",
  // "emission", "bump", "mask") -> slot name in Scene::textureSlots.
  std::map<std::string, std::string> slots;
};

// What a shape is made of: a triangle mesh, an implicit surface or a point cloud.
enum class ShapeKind : uint8_t { Mesh, Implicit, Points };

// One placed mesh, implicit surface or point cloud. Instancing: several shapes may share
// a mesh (implicit, point cloud) index.
struct Shape {
  std::string name;
  ShapeKind kind = ShapeKind::Mesh;
  int mesh = -1;       // index into Scene::meshes (kind Mesh)
  int implicit = -1;   // index into Scene::implicits (kind Implicit)
  int points = -1;     // index into Scene::pointClouds (kind Points)
  int material = -1;   // index into Scene::materials
  M44f objectToWorld;  // identity by default
  bool faceted = false;  // ignore vertex normals
};

enum class LightType : uint8_t { Point, Spot, Directional };

// Delta lights. Area lights are shapes whose material has emission > 0.
struct Light {
  LightType type = LightType::Point;
  V3f position{0, 0, 0};
  V3f direction{0, 0, -1};   // spot and directional: direction the light travels
  C3f intensity{1, 1, 1};    // point/spot: W/sr (radiant intensity); directional: irradiance
  float spotAngle = 30.0f;   // degrees, half-angle of the cone
  float spotFalloff = 5.0f;  // degrees of smooth falloff inside the cone edge
};

struct Environment {
  C3f color{0, 0, 0};        // constant radiance (when no map)
  std::string mapPath;       // equirectangular EXR/HDR, empty = none
  float scale = 1.0f;
  M44f rotation;             // world-to-map rotation
  std::shared_ptr<Texture> map;  // loaded map
};

enum class CameraType : uint8_t { Perspective, Orthographic };

struct Camera {
  CameraType type = CameraType::Perspective;
  M44f cameraToWorld;        // camera looks down -Z, +Y up (right-handed)
  float fovY = 40.0f;        // degrees, vertical field of view (perspective)
  float orthoHeight = 2.0f;  // world units covered vertically (orthographic)
  float lensRadius = 0.0f;   // thin lens; 0 = pinhole
  float focusDistance = 1.0f;
};

// How image textures are looked up at camera and specular-path hits: through
// OpenImageIO's TextureSystem, MIP-mapped and anisotropically filtered over the hit's uv
// footprint (render/filtered_textures.h), or bilinearly at the hit's uv (for comparison).
enum class TextureFilter : uint8_t { Anisotropic, Bilinear };

struct RenderSettings {
  int width = 640, height = 480;
  int spp = 16;
  int maxDepth = 8;
  uint32_t seed = 0;
  int tileSize = 32;
  float exposure = 0.0f;     // stops, for the PNG preview
  float pixelSigma = 0.0f;   // pixel filter: 0 = box, > 0 = Gaussian of this sigma (pixels)
  TextureFilter textureFilter = TextureFilter::Anisotropic;  // `texture_filter`
};

struct Scene {
  std::string source;        // file the scene came from, for messages
  // Every file the scene was read from (the scene file, then meshes, images, clouds, glTF
  // buffers), in reading order: what a render part's scene content hash covers.
  std::vector<std::string> inputFiles;
  RenderSettings settings;
  Camera camera;
  std::vector<geom::TriangleMesh> meshes;
  std::vector<geom::ImplicitSurface> implicits;
  std::vector<geom::PointCloud> pointClouds;
  std::vector<Material> materials;
  std::vector<Shape> shapes;
  std::vector<Light> lights;
  std::vector<Texture> textures;
  Environment environment;
  // Procedural texture slots (`textures` / `noises` in the JSON), parsed and validated:
  // slot name -> description. Materials bind parameters to them (Material::slots).
  std::map<std::string, tex::ProceduralTextureDesc> textureSlots;
  Animation animation;       // what changes per frame (present = false: a still)
};

}  // namespace gt::scene

// The materials a mesh file brings (an OBJ's MTL files) as scene materials, and the mesh
// split into one part per material, for the JSON `mesh` shape and for a mesh file given
// directly to `gabortrace render`.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "geometry/mesh_loader.h"
#include "scene/scene.h"

namespace gt::scene {

// Diffuse material from an MTL material: baseColor = Kd (clamped to 1), baseColorMap =
// map_Kd, alpha = dissolve (Blend when < 1). `textureCache` (path -> Scene::textures
// index) loads each image once; an image that cannot be read is a warning naming the
// map_Kd line, and the material keeps Kd.
Material materialFromMtl(Scene& scene, const geom::MtlMaterial& mtl, std::map<std::string, int>& textureCache,
                         std::vector<std::string>* warnings);

struct MeshPart {
  int mesh = -1;       // index into Scene::meshes
  int material = -1;   // index into Scene::materials, or -1: the shape's own material
  std::string suffix;  // "/<material name>", empty for the part without a material
};

// Moves `file`'s mesh into the scene: split per MTL material (a Material added for each)
// when it has any, else whole. The MTL files and images read join Scene::inputFiles.
std::vector<MeshPart> addMeshFile(Scene& scene, geom::MeshFile file, std::map<std::string, int>& textureCache,
                                  std::vector<std::string>* warnings);

}  // namespace gt::scene

#include "scene/mesh_materials.h"

#include <algorithm>

#include "geometry/mesh_split.h"
#include "scene/scene_error.h"
#include "scene/texture_image.h"

namespace gt::scene {

Material materialFromMtl(Scene& scene, const geom::MtlMaterial& mtl, std::map<std::string, int>& textureCache,
                         std::vector<std::string>* warnings) {
  Material m;
  m.name = mtl.name;
  m.type = MaterialType::Diffuse;  // Ks/Ns are not read: the surface is Lambertian in Kd
  m.baseColor = C3f(std::min(mtl.kd.x, 1.0f), std::min(mtl.kd.y, 1.0f), std::min(mtl.kd.z, 1.0f));
  m.alpha = mtl.dissolve;
  if (mtl.dissolve < 1.0f) m.alphaMode = AlphaMode::Blend;
  if (!mtl.mapKd.empty()) {
    auto it = textureCache.find(mtl.mapKd);
    if (it == textureCache.end()) {
      int index = -1;
      try {
        scene.textures.push_back(loadTextureFile(mtl.mapKd));
        index = int(scene.textures.size()) - 1;
        scene.inputFiles.push_back(mtl.mapKd);
      } catch (const SceneError& e) {
        if (warnings)
          warnings->push_back(mtl.source + ": map_Kd: " + e.what() + " (material '" + mtl.name + "' uses Kd alone)");
      }
      it = textureCache.emplace(mtl.mapKd, index).first;
    }
    m.baseColorMap.texture = it->second;
  }
  return m;
}

std::vector<MeshPart> addMeshFile(Scene& scene, geom::MeshFile file, std::map<std::string, int>& textureCache,
                                  std::vector<std::string>* warnings) {
  for (const std::string& f : file.materialFiles) scene.inputFiles.push_back(f);
  std::vector<MeshPart> parts;
  if (file.materials.empty()) {
    scene.meshes.push_back(std::move(file.mesh));
    parts.push_back({int(scene.meshes.size()) - 1, -1, ""});
    return parts;
  }
  std::vector<int> materialIndex(file.materials.size(), -1);  // MTL material -> scene material, made when used
  for (auto& [group, mesh] : geom::splitByTriangleGroup(file.mesh, file.triangleMaterial)) {
    MeshPart part;
    if (group >= 0) {
      if (materialIndex[group] < 0) {
        scene.materials.push_back(materialFromMtl(scene, file.materials[group], textureCache, warnings));
        materialIndex[group] = int(scene.materials.size()) - 1;
      }
      part.material = materialIndex[group];
      part.suffix = "/" + file.materials[group].name;
    }
    scene.meshes.push_back(std::move(mesh));
    part.mesh = int(scene.meshes.size()) - 1;
    parts.push_back(part);
  }
  return parts;
}

}  // namespace gt::scene

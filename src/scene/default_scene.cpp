// The built-in default scene, as JSON parsed by the same loader as scene files.
// Five spheres, one per material family, on a ground plane under a square area light
// and a dim sky: diffuse, rough gold, glass, blue plastic, mirror.
#include "scene/scene_loader.h"

namespace gt::scene {

const char* defaultSceneJson() {
  return R"json({
  "description": "gabortrace built-in default scene",
  "render": { "resolution": [640, 480], "spp": 64, "max_depth": 8 },
  "camera": {
    "look_at": { "from": [0, 2.6, 8.0], "to": [0, 0.4, 0], "up": [0, 1, 0] },
    "fov": 34
  },
  "environment": { "color": [0.16, 0.19, 0.25] },
  "materials": {
    "ground":  { "type": "diffuse", "color": [0.55, 0.55, 0.52] },
    "clay":    { "type": "diffuse", "color": [0.75, 0.22, 0.15] },
    "gold":    { "type": "conductor", "color": [1.0, 0.78, 0.34], "roughness": 0.35 },
    "glass":   { "type": "glass", "ior": 1.5 },
    "plastic": { "type": "plastic", "color": [0.10, 0.25, 0.75], "roughness": 0.25, "ior": 1.5 },
    "mirror":  { "type": "mirror", "color": [0.95, 0.95, 0.95] },
    "light":   { "type": "diffuse", "color": 0, "emission": [14, 13, 12] }
  },
  "shapes": [
    { "type": "disk", "name": "ground", "radius": 60, "segments": 128, "material": "ground",
      "transform": [ { "rotate": { "angle": -90, "axis": [1, 0, 0] } } ] },
    { "type": "sphere", "name": "diffuse", "radius": 0.5, "material": "clay",
      "transform": [ { "translate": [-2.4, 0.5, 0] } ] },
    { "type": "sphere", "name": "rough-metal", "radius": 0.5, "material": "gold",
      "transform": [ { "translate": [-1.2, 0.5, 0] } ] },
    { "type": "sphere", "name": "glass", "radius": 0.5, "material": "glass",
      "transform": [ { "translate": [0, 0.5, 0] } ] },
    { "type": "sphere", "name": "plastic", "radius": 0.5, "material": "plastic",
      "transform": [ { "translate": [1.2, 0.5, 0] } ] },
    { "type": "sphere", "name": "mirror", "radius": 0.5, "material": "mirror",
      "transform": [ { "translate": [2.4, 0.5, 0] } ] },
    { "type": "quad", "name": "area-light", "size": [2.5, 2.5], "material": "light",
      "transform": [ { "rotate": { "angle": 90, "axis": [1, 0, 0] } }, { "translate": [0.5, 4.5, 1.5] } ] }
  ]
})json";
}

}  // namespace gt::scene

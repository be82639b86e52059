// The built-in default scene, as JSON parsed by the same loader as scene files: what
// `gabortrace render` shows first, so it shows Gabor noise. Five spheres, each a filtered
// procedural material (Lagae et al. 2009, Fig. 7 and Sec. 3.2), on a ground plane with an
// annular-sector band pattern, under a square area light and a dim sky:
//   marble   solid noise, an anisotropic layer bent by two isotropic ones (scenes/marble.json)
//   granite  setup-free surface noise, three isotropic layers; roughness follows it
//   wood     solid anisotropic noise: narrow-band rings plus a weak layer that bends them
//   brushed  rough metal whose roughness and bump are fine anisotropic surface noise,
//            streaks along the direction field (lathe-brushed around the vertical)
//   tiles    plastic coloured by a sector noise (a band of frequencies and orientations)
// Every slot is filtered from the pixel footprint (Sec. 5.2) and its colour map
// prefiltered (Hart et al. 1999), so a few samples per pixel give clean textures. The
// ground's map is linear, where the prefiltered map (its average over the variance the
// filter removed) is the map itself but for clamping in the tails, so its prefiltering is
// off: that saves the sector band's 128-node average of the filtered variance per hit
// (surface_noise.cpp), most of the ground's cost. 16 spp at 640x480: ~40 s of CPU time,
// about 20-35 s on two cores.
#include "scene/scene_loader.h"

namespace gt::scene {

const char* defaultSceneJson() {
  return R"json({
  "description": "gabortrace built-in default scene: filtered Gabor-noise materials (marble, granite, wood, brushed metal, a sector band) on a sector-band ground",
  "render": { "resolution": [640, 480], "spp": 16, "max_depth": 5 },
  "camera": {
    "look_at": { "from": [0, 2.6, 8.0], "to": [0, 0.4, 0], "up": [0, 1, 0] },
    "fov": 34
  },
  "environment": { "color": [0.16, 0.19, 0.25] },
  "textures": {
    "marble": {
      "noise": { "seed": 3, "layers": [
        { "type": "anisotropic", "weight": 1.0, "a": 0.15, "F0": 0.4, "omega0": 0.6, "theta0": 1.1, "impulses": 32 },
        { "type": "isotropic", "weight": 0.6, "a": 0.5, "F0": 0.9, "impulses": 32 },
        { "type": "isotropic", "weight": 0.15, "a": 1.5, "F0": 2.5, "impulses": 24 } ] },
      "domain": "solid", "space": "object", "scale": 4.0,
      "colormap": { "stops": [ [0, [0.62, 0.62, 0.60]], [0.3, [0.80, 0.79, 0.76]], [0.46, [0.86, 0.85, 0.82]],
                               [0.49, [0.36, 0.36, 0.39]], [0.5, [0.16, 0.16, 0.19]], [0.51, [0.36, 0.36, 0.39]],
                               [0.54, [0.86, 0.85, 0.82]], [0.7, [0.82, 0.81, 0.78]], [1, [0.70, 0.70, 0.69]] ] } },
    "granite": {
      "noise": { "seed": 5, "layers": [
        { "type": "isotropic", "weight": 1.0, "a": 0.9, "F0": 0.8, "impulses": 24 },
        { "type": "isotropic", "weight": 0.6, "a": 1.8, "F0": 1.8, "impulses": 24 },
        { "type": "isotropic", "weight": 0.35, "a": 3.5, "F0": 4.0, "impulses": 24 } ] },
      "space": "object", "scale": 18, "colormap": "granite" },
    "granite-polish": {
      "noise": { "seed": 5, "layers": [ { "type": "isotropic", "weight": 1.0, "a": 0.9, "F0": 0.8, "impulses": 24 } ] },
      "space": "object", "scale": 18, "values": [0.35, 0.15] },
    "wood": {
      "noise": { "seed": 11, "layers": [
        { "type": "anisotropic", "weight": 1.0, "a": 0.08, "F0": 1.6, "omega0": 1.5707963, "theta0": 1.0, "impulses": 32 },
        { "type": "anisotropic", "weight": 0.3, "a": 0.2, "F0": 0.4, "omega0": 1.3, "theta0": 0.7, "impulses": 32 } ] },
      "domain": "solid", "space": "object", "scale": 10, "range": 2.2, "colormap": "wood" },
    "brushed": {
      "noise": { "seed": 17, "type": "anisotropic", "a": 0.6, "F0": 6.0, "omega0": 1.5707963, "impulses": 24 },
      "space": "object", "scale": 12, "direction": [0, 1, 0], "values": [0.22, 0.5] },
    "brushed-bump": {
      "noise": { "seed": 17, "type": "anisotropic", "a": 0.6, "F0": 6.0, "omega0": 1.5707963, "impulses": 24 },
      "space": "object", "scale": 12, "direction": [0, 1, 0], "bump": 0.0015 },
    "band": {
      "noise": { "seed": 23, "type": "sector", "a": 0.35, "F0": [1.4, 2.2], "omega0": [0.2, 1.2], "impulses": 24 },
      "space": "object", "scale": 6, "range": 2.5,
      "colormap": { "stops": [ [0, [0.02, 0.06, 0.22]], [0.45, [0.10, 0.32, 0.60]], [0.55, [0.85, 0.55, 0.12]],
                               [1, [0.95, 0.85, 0.55]] ] } },
    "ground": {
      "noise": { "seed": 29, "type": "sector", "a": 0.15, "F0": [0.6, 0.9], "omega0": [-0.3, 0.3], "impulses": 10 },
      "scale": 2.5, "range": 2.5, "prefilter": false,
      "colormap": { "stops": [ [0, [0.10, 0.095, 0.09]], [1, [0.50, 0.48, 0.45]] ] } }
  },
  "materials": {
    "ground":  { "type": "diffuse", "slots": { "color": "ground" } },
    "marble":  { "type": "plastic", "roughness": 0.25, "slots": { "color": "marble" } },
    "granite": { "type": "plastic", "roughness": 0.25, "slots": { "color": "granite", "roughness": "granite-polish" } },
    "wood":    { "type": "plastic", "roughness": 0.45, "slots": { "color": "wood" } },
    "brushed": { "type": "conductor", "color": [0.92, 0.92, 0.94], "slots": { "roughness": "brushed", "bump": "brushed-bump" } },
    "band":    { "type": "plastic", "roughness": 0.3, "slots": { "color": "band" } },
    "light":   { "type": "diffuse", "color": 0, "emission": [14, 13, 12] }
  },
  "shapes": [
    { "type": "disk", "name": "ground", "radius": 60, "segments": 128, "material": "ground",
      "transform": [ { "rotate": { "angle": -90, "axis": [1, 0, 0] } } ] },
    { "type": "sphere", "name": "marble", "radius": 0.5, "material": "marble",
      "transform": [ { "translate": [-2.4, 0.5, 0] } ] },
    { "type": "sphere", "name": "granite", "radius": 0.5, "material": "granite",
      "transform": [ { "translate": [-1.2, 0.5, 0] } ] },
    { "type": "sphere", "name": "wood", "radius": 0.5, "material": "wood",
      "transform": [ { "translate": [0, 0.5, 0] } ] },
    { "type": "sphere", "name": "brushed-metal", "radius": 0.5, "material": "brushed",
      "transform": [ { "translate": [1.2, 0.5, 0] } ] },
    { "type": "sphere", "name": "sector-band", "radius": 0.5, "material": "band",
      "transform": [ { "translate": [2.4, 0.5, 0] } ] },
    { "type": "quad", "name": "area-light", "size": [2.5, 2.5], "material": "light",
      "transform": [ { "rotate": { "angle": 90, "axis": [1, 0, 0] } }, { "translate": [0.5, 4.5, 1.5] } ] }
  ]
})json";
}

}  // namespace gt::scene

// Parsers of scene-file sections that live in their own files. Each takes the shared
// JsonReader (file-and-pointer errors, strict value access) and the JSON value at `ptr`.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "scene/json_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// A shape object {"type": "implicit", ...}: checks all its keys (including the common
// "type", "name", "material", "transform") and returns the surface (json_implicit.cpp).
// Key times are frames, converted to seconds with the scene's `fps`.
geom::ImplicitSurface parseImplicitShape(const JsonReader& reader, const nlohmann::json& shape,
                                         const std::string& ptr, float fps);

// A shape object {"type": "points", "file": ...}: checks all its keys (including the
// common ones), loads the PLY point cloud and completes it (json_points.cpp).
geom::PointCloud parsePointsShape(const JsonReader& reader, const nlohmann::json& shape, const std::string& ptr);

// The top-level "animation" block, after all shapes are parsed: resolves its targets by
// shape name and records rest data in `scene` where it needs to (json_animation.cpp).
Animation parseAnimation(const JsonReader& reader, const nlohmann::json& block, const std::string& ptr,
                         Scene& scene);

}  // namespace gt::scene

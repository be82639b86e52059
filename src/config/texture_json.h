// Procedural texture slots of a scene (`textures` / `noises`, docs/SCENE_FORMAT.md) as
// strict JSON -> gt::tex::ProceduralTextureDesc. Errors are ConfigError with the JSON
// pointer of the bad value, under the given prefix.
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "config/noise_json.h"
#include "texture/procedural_texture.h"

namespace gt::config {

// `scalar`: the slot feeds a scalar parameter (roughness, metallic, a mask or a bump), so
// "values": [lo, hi] may replace "colormap" (default [0, 1]).
gt::tex::ProceduralTextureDesc parseTextureSlot(const nlohmann::json& j, const std::string& pointer);

}  // namespace gt::config

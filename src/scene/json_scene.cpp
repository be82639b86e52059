// The JSON scene format -> Scene. Strict: unknown keys and wrong types are errors,
// and every error names the file and the JSON pointer of the offending value.
#include <Imath/ImathMatrixAlgo.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validate.h"
#include "scene/mesh_materials.h"
#include "geometry/point_cloud_loader.h"
#include "geometry/point_cloud_ply.h"
#include "geometry/shapes.h"
#include "scene/gltf_loader.h"
#include "scene/json_reader.h"
#include "scene/json_sections.h"
#include "config/texture_json.h"
#include "scene/scene_loader.h"
#include "scene/texture_image.h"

namespace gt::scene {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// JSON pointer tokens escape "~" and "/" (RFC 6901), as the noise specs do.
std::string escapePointerToken(const std::string& key) { return config::pointerToken(key); }

class JsonSceneParser : JsonReader {
 public:
  JsonSceneParser(std::string source, std::string baseDir, std::vector<std::string>* warnings, LoadOptions options)
      : JsonReader(std::move(source), std::move(baseDir), warnings, &scene_.inputFiles), options_(std::move(options)) {}

  Scene parse(const std::string& text) {
    json root;
    try {
      root = json::parse(text, duplicateKeyCheck());
    } catch (const json::parse_error& e) {
      throw SceneError(source_ + ":" + lineColumn(text, e.byte) + ": JSON syntax error: " + stripPrefix(e.what()));
    } catch (const json::exception& e) {  // e.g. out_of_range: a number literal overflows a double
      throw SceneError(source_ + ": JSON error: " + stripPrefix(e.what()));
    }
    scene_.source = source_;
    scene_.inputFiles = {source_};
    requireObject(root, "");
    checkKeys(root, "", {"$schema", "description", "render", "camera", "environment", "materials", "textures",
                         "noises", "lights", "shapes", "animation"});
    if (root.contains("render")) parseRender(root["render"], "/render");
    if (root.contains("textures")) parseSlots(root["textures"], "/textures");
    if (root.contains("noises")) parseSlots(root["noises"], "/noises");
    if (root.contains("materials")) parseMaterials(root["materials"], "/materials");
    if (root.contains("environment")) parseEnvironment(root["environment"], "/environment");
    if (root.contains("lights")) {
      const json& lights = root["lights"];
      requireArray(lights, "/lights");
      for (size_t i = 0; i < lights.size(); ++i) parseLight(lights[i], "/lights/" + std::to_string(i));
    }
    // Shapes with keyframes inside them (metaballs) give key times in frames: they need
    // the animation block's fps before the block itself is parsed (and checked) below.
    if (root.contains("animation") && root["animation"].is_object() && root["animation"].contains("fps") &&
        root["animation"]["fps"].is_number()) {
      const double fps = root["animation"]["fps"].get<double>();
      if (fps >= 1e-3 && fps <= 1000.0) fps_ = float(fps);
    }
    if (root.contains("shapes")) {
      const json& shapes = root["shapes"];
      requireArray(shapes, "/shapes");
      for (size_t i = 0; i < shapes.size(); ++i) parseShape(shapes[i], "/shapes/" + std::to_string(i));
    }
    if (root.contains("animation")) scene_.animation = parseAnimation(*this, root["animation"], "/animation", scene_);
    const float aspect = float(scene_.settings.width) / float(scene_.settings.height);
    if (root.contains("camera")) {
      if (cameraFromGltf_) fail("/camera", "give either 'camera' or a gltf shape with \"camera\": true, not both");
      parseCamera(root["camera"], "/camera");
    } else if (!cameraFromGltf_ && !scene_.shapes.empty()) {
      // Fitted to the frames to be rendered when the caller names them (a still: the
      // scene as written, as before).
      if (options_.fitFirst >= 0 || options_.fitSceneRange) {
        int first = 0, last = 0;
        fitRange(scene_, options_, first, last);
        scene_.camera = frameBounds(boundsOverFrames(scene_, first, last), aspect);
      } else {
        scene_.camera = frameBounds(sceneBounds(scene_), aspect);
      }
    }
    if (!options_.animation.empty() && !animationOptionUsed_)
      throw SceneError(source_ + ": --animation '" + options_.animation +
                       "' was given but no gltf shape of this scene plays it (none, or each chooses its own \"animation\")");
    return std::move(scene_);
  }

 private:
  // nlohmann keeps the last of repeated keys silently; a repeated key in a scene is a
  // mistake (two materials with one name, "radius" given twice), so it is an error.
  // The callback tracks the JSON pointer of the object being parsed.
  json::parser_callback_t duplicateKeyCheck() {
    struct Frame {
      bool array = false;
      long index = -1;
      std::string key;
      std::set<std::string> keys;
    };
    auto stack = std::make_shared<std::vector<Frame>>();
    return [this, stack](int, json::parse_event_t event, json& parsed) {
      auto pointer = [&] {
        std::string p;
        for (const Frame& f : *stack) p += "/" + (f.array ? std::to_string(f.index) : escapePointerToken(f.key));
        return p;
      };
      auto elementStarts = [&] {
        if (!stack->empty() && stack->back().array) ++stack->back().index;
      };
      switch (event) {
        case json::parse_event_t::object_start:
          elementStarts();
          stack->push_back(Frame{});
          break;
        case json::parse_event_t::array_start:
          elementStarts();
          stack->emplace_back();
          stack->back().array = true;
          break;
        case json::parse_event_t::object_end:
        case json::parse_event_t::array_end:
          if (!stack->empty()) stack->pop_back();
          break;
        case json::parse_event_t::key: {
          Frame& f = stack->back();
          const std::string key = parsed.get<std::string>();
          f.key = key;
          if (!f.keys.insert(key).second) fail(pointer(), "duplicate key '" + key + "'");
          break;
        }
        case json::parse_event_t::value:
          elementStarts();
          break;
      }
      return true;
    };
  }

  static std::string stripPrefix(std::string what) {
    // nlohmann: "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    if (!what.empty() && what[0] == '[' && what.find("] ") != std::string::npos) what = what.substr(what.find("] ") + 2);
    if (what.rfind("parse error", 0) == 0 && what.find(": ") != std::string::npos) what = what.substr(what.find(": ") + 2);
    return what;
  }
  static std::string lineColumn(const std::string& text, size_t byte) {
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else ++col;
    }
    return std::to_string(line) + ":" + std::to_string(col);
  }

  // --- sections ------------------------------------------------------------------------

  void parseRender(const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    checkKeys(j, ptr, {"resolution", "spp", "max_depth", "seed", "tile_size", "exposure", "pixel_sigma", "texture_filter"});
    RenderSettings& s = scene_.settings;
    if (j.contains("resolution")) {
      const json& r = j["resolution"];
      const std::string rp = ptr + "/resolution";
      if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer())
        fail(rp, "expected [width, height] integers");
      const long long w = r[0].get<long long>(), h = r[1].get<long long>();
      // 16k per side is far beyond any sensible preview and keeps film buffers bounded.
      if (w < 1 || w > 16384) fail(rp + "/0", "width must be in [1, 16384]");
      if (h < 1 || h > 16384) fail(rp + "/1", "height must be in [1, 16384]");
      s.width = int(w);
      s.height = int(h);
    }
    s.spp = integer(j, "spp", ptr, s.spp, 1, 1 << 20);
    s.maxDepth = integer(j, "max_depth", ptr, s.maxDepth, 1, 1024);
    s.seed = uint32_t(integer(j, "seed", ptr, int(s.seed), 0, 0x7fffffff));
    s.tileSize = integer(j, "tile_size", ptr, s.tileSize, 1, 4096);
    s.exposure = number(j, "exposure", ptr, s.exposure, -30.0f, 30.0f);
    s.pixelSigma = number(j, "pixel_sigma", ptr, s.pixelSigma, 0.0f, 16.0f);
    if (j.contains("texture_filter")) {
      const std::string f = string(j["texture_filter"], ptr + "/texture_filter");
      if (f == "anisotropic") s.textureFilter = TextureFilter::Anisotropic;
      else if (f == "bilinear") s.textureFilter = TextureFilter::Bilinear;
      else fail(ptr + "/texture_filter", "expected \"anisotropic\" or \"bilinear\", got \"" + f + "\"");
    }
  }

  void parseSlots(const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = child(ptr, it.key());
      if (it.key().empty()) fail(p, "slot name must not be empty");
      if (scene_.textureSlots.count(it.key())) fail(p, "slot '" + it.key() + "' is defined twice (textures and noises share names)");
      if (!it.value().is_object()) fail(p, std::string("expected an object, got ") + typeName(it.value()));
      try {
        scene_.textureSlots[it.key()] = config::parseTextureSlot(it.value(), p);
      } catch (const config::ConfigError& e) {
        // The message starts with the pointer; fail() puts the file in front of it.
        std::string what = e.what();
        const std::string lead = e.pointer() + ": ";
        if (what.compare(0, lead.size(), lead) == 0) what = what.substr(lead.size());
        fail(e.pointer(), what);
      }
    }
  }

  void parseMaterials(const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = child(ptr, it.key());
      if (it.key().empty()) fail(p, "material name must not be empty");
      materialIndex_[it.key()] = int(scene_.materials.size());
      scene_.materials.push_back(parseMaterial(it.key(), it.value(), p));
    }
    // Mix materials name two others, possibly defined after them: resolve at the end.
    for (auto it = j.begin(); it != j.end(); ++it) {
      Material& m = scene_.materials[materialIndex_.at(it.key())];
      if (m.type != MaterialType::Mix) continue;
      const std::string p = child(ptr, it.key());
      if (!it.value().contains("materials")) fail(p + "/materials", "required for a mix: [\"a\", \"b\"]");
      const json& names = it.value().at("materials");
      if (!names.is_array() || names.size() != 2 || !names[0].is_string() || !names[1].is_string())
        fail(p + "/materials", "must be [\"name of material a\", \"name of material b\"]");
      int ids[2];
      for (int k = 0; k < 2; ++k) {
        const std::string pk = p + "/materials/" + std::to_string(k), name = names[k].get<std::string>();
        auto found = materialIndex_.find(name);
        if (found == materialIndex_.end()) fail(pk, "no material named '" + name + "'");
        if (scene_.materials[found->second].type == MaterialType::Mix) fail(pk, "a mix cannot contain another mix");
        ids[k] = found->second;
      }
      m.mixA = ids[0], m.mixB = ids[1];
      if (!m.slots.count("mask")) fail(p + "/slots", "a mix needs a \"mask\" slot (a procedural texture, 0 = first material, 1 = second)");
    }
  }

  Material parseMaterial(const std::string& name, const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    Material m;
    m.name = name;
    const std::string type = string(required(j, "type", ptr), ptr + "/type");
    // Parameters each type understands; anything else is an error, not ignored.
    static const std::map<std::string, std::pair<MaterialType, std::vector<std::string>>> kTypes = {
        {"diffuse", {MaterialType::Diffuse, {"color", "texture"}}},
        {"conductor", {MaterialType::Conductor, {"color", "texture", "roughness"}}},
        {"plastic", {MaterialType::Plastic, {"color", "texture", "roughness", "ior"}}},
        {"dielectric", {MaterialType::Dielectric, {"color", "roughness", "ior"}}},
        {"mirror", {MaterialType::Mirror, {"color"}}},
        {"glass", {MaterialType::Glass, {"color", "ior"}}},
        {"pbr", {MaterialType::PbrMetalRough, {"color", "texture", "roughness", "metallic", "ior"}}},
        {"mix", {MaterialType::Mix, {"materials"}}},
    };
    auto t = kTypes.find(type);
    if (t == kTypes.end())
      fail(ptr + "/type", "unknown material type '" + type +
                              "' (diffuse, conductor, plastic, dielectric, mirror, glass, pbr, mix)");
    m.type = t->second.first;
    std::vector<std::string> allowed = t->second.second;
    allowed.insert(allowed.end(), {"type", "emission", "slots"});
    for (auto k = j.begin(); k != j.end(); ++k)
      if (std::find(allowed.begin(), allowed.end(), k.key()) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(child(ptr, k.key()), "unknown key '" + k.key() + "' for a " + type + " material (allowed: " + list + ")");
      }
    if (j.contains("color")) m.baseColor = color(j["color"], ptr + "/color", 1.0f);
    if (m.type == MaterialType::Mirror || m.type == MaterialType::Glass || m.type == MaterialType::Dielectric)
      if (!j.contains("color")) m.baseColor = C3f(1.0f);  // clear glass / perfect mirror by default
    m.roughness = number(j, "roughness", ptr, m.roughness, 0.0f, 1.0f);
    m.metallic = number(j, "metallic", ptr, m.metallic, 0.0f, 1.0f);
    m.ior = number(j, "ior", ptr, m.ior, 1.0f, 4.0f);
    if (j.contains("emission")) m.emission = color(j["emission"], ptr + "/emission");
    if (j.contains("texture")) {
      const std::string path = existingFile(j["texture"], ptr + "/texture");
      try {
        scene_.textures.push_back(loadTextureFile(path));
      } catch (const SceneError& e) {
        fail(ptr + "/texture", e.what());
      }
      m.baseColorMap.texture = int(scene_.textures.size()) - 1;
    }
    if (j.contains("slots")) {
      const json& s = j["slots"];
      requireObject(s, ptr + "/slots");
      // JSON parameter name -> Material::slots key.
      static const std::map<std::string, std::string> kSlotParams = {
          {"color", "baseColor"}, {"roughness", "roughness"}, {"metallic", "metallic"},
          {"emission", "emission"}, {"bump", "bump"}, {"mask", "mask"}};
      for (auto it = s.begin(); it != s.end(); ++it) {
        const std::string p = child(ptr + "/slots", it.key());
        auto param = kSlotParams.find(it.key());
        if (param == kSlotParams.end())
          fail(p, "unknown slot parameter '" + it.key() + "' (color, roughness, metallic, emission, bump, mask)");
        const std::string slot = string(it.value(), p);
        if (!scene_.textureSlots.count(slot)) fail(p, "no texture or noise named '" + slot + "'");
        m.slots[param->second] = slot;
      }
    }
    return m;
  }

  void parseEnvironment(const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    checkKeys(j, ptr, {"color", "map", "scale", "rotation"});
    Environment& env = scene_.environment;
    if (j.contains("color")) env.color = color(j["color"], ptr + "/color");
    env.scale = number(j, "scale", ptr, env.scale, 0.0f, 1e9f);
    const float rotation = number(j, "rotation", ptr, 0.0f, -360.0f, 360.0f);
    M44f mapToWorld;
    mapToWorld.setAxisAngle(V3f(0, 1, 0), rotation * kPi / 180.0f);
    env.rotation = mapToWorld.inverse();
    if (j.contains("map")) {
      const std::string path = existingFile(j["map"], ptr + "/map");
      env.mapPath = path;
      try {
        env.map = std::make_shared<Texture>(loadTextureFile(path));
      } catch (const SceneError& e) {
        fail(ptr + "/map", e.what());
      }
      if (j.contains("color")) fail(ptr + "/color", "give either 'color' or 'map', not both");
    }
  }

  void parseLight(const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    Light l;
    const std::string type = string(required(j, "type", ptr), ptr + "/type");
    if (type == "point") {
      checkKeys(j, ptr, {"type", "position", "intensity"});
      l.type = LightType::Point;
      l.position = vec3(required(j, "position", ptr), ptr + "/position");
      l.intensity = color(required(j, "intensity", ptr), ptr + "/intensity");
    } else if (type == "spot") {
      checkKeys(j, ptr, {"type", "position", "direction", "to", "intensity", "angle", "falloff"});
      l.type = LightType::Spot;
      l.position = vec3(required(j, "position", ptr), ptr + "/position");
      if (j.contains("direction") == j.contains("to")) fail(ptr, "a spot light needs exactly one of 'direction' or 'to'");
      if (j.contains("direction")) {
        l.direction = direction(j["direction"], ptr + "/direction");
      } else {
        const V3f d = vec3(j["to"], ptr + "/to") - l.position;
        if (!(d.length() > 1e-12f)) fail(ptr + "/to", "'to' must differ from 'position'");
        l.direction = d.normalized();
      }
      l.intensity = color(required(j, "intensity", ptr), ptr + "/intensity");
      l.spotAngle = number(j, "angle", ptr, l.spotAngle, 0.01f, 90.0f);
      l.spotFalloff = number(j, "falloff", ptr, std::min(l.spotFalloff, l.spotAngle), 0.0f, l.spotAngle);
    } else if (type == "directional") {
      checkKeys(j, ptr, {"type", "direction", "irradiance"});
      l.type = LightType::Directional;
      l.direction = direction(required(j, "direction", ptr), ptr + "/direction");
      l.intensity = color(required(j, "irradiance", ptr), ptr + "/irradiance");
    } else {
      fail(ptr + "/type", "unknown light type '" + type +
                              "' (point, spot, directional; area lights are shapes with an emissive material)");
    }
    scene_.lights.push_back(l);
  }

  int materialFor(const json& j, const std::string& ptr) {
    if (!j.contains("material")) {
      if (defaultMaterial_ < 0) {
        Material m;
        m.name = "default";
        defaultMaterial_ = int(scene_.materials.size());
        scene_.materials.push_back(m);
      }
      return defaultMaterial_;
    }
    const std::string name = string(j["material"], ptr + "/material");
    auto it = materialIndex_.find(name);
    if (it == materialIndex_.end()) fail(ptr + "/material", "no material named '" + name + "'");
    return it->second;
  }

  // Built-in shape meshes are shared by every shape with the same parameters.
  int builtinMesh(const std::string& key, const std::function<geom::TriangleMesh()>& make, const std::string& ptr) {
    auto it = meshCache_.find(key);
    if (it != meshCache_.end()) return it->second;
    geom::TriangleMesh mesh;
    try {
      mesh = make();
      geom::validateMesh(mesh);
    } catch (const std::exception& e) {
      fail(ptr, e.what());
    }
    const int index = int(scene_.meshes.size());
    scene_.meshes.push_back(std::move(mesh));
    meshCache_[key] = index;
    return index;
  }

  void parseShape(const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    const std::string type = string(required(j, "type", ptr), ptr + "/type");
    Shape shape;
    shape.name = j.contains("name") ? string(j["name"], ptr + "/name") : type + std::to_string(scene_.shapes.size());
    const M44f toWorld = j.contains("transform") ? transform(j["transform"], ptr + "/transform") : M44f();
    shape.objectToWorld = toWorld;
    auto num = [&](const char* key, float def) {
      return number(j, key, ptr, def, 1e-6f, 1e6f);  // sizes: positive, bounded
    };
    std::ostringstream key;  // identifies equal built-in shapes; float-exact digits
    key << std::setprecision(9) << type;
    if (type == "sphere") {
      checkKeys(j, ptr, {"type", "name", "material", "transform", "radius", "segments"});
      const float r = num("radius", 1.0f);
      const int seg = integer(j, "segments", ptr, 64, 3, 4096);
      key << ":" << r << ":" << seg;
      shape.mesh = builtinMesh(key.str(), [&] { return geom::makeSphere(r, seg); }, ptr);
    } else if (type == "quad") {
      checkKeys(j, ptr, {"type", "name", "material", "transform", "size"});
      const auto s = j.contains("size") ? numbers(j["size"], ptr + "/size", 2, 1e-6f, 1e6f) : std::vector<float>{1, 1};
      key << ":" << s[0] << ":" << s[1];
      shape.mesh = builtinMesh(key.str(), [&] { return geom::makeQuad(s[0], s[1]); }, ptr);
    } else if (type == "box") {
      checkKeys(j, ptr, {"type", "name", "material", "transform", "size"});
      const auto s = j.contains("size") ? numbers(j["size"], ptr + "/size", 3, 1e-6f, 1e6f) : std::vector<float>{1, 1, 1};
      key << ":" << s[0] << ":" << s[1] << ":" << s[2];
      shape.mesh = builtinMesh(key.str(), [&] { return geom::makeBox(s[0], s[1], s[2]); }, ptr);
    } else if (type == "disk") {
      checkKeys(j, ptr, {"type", "name", "material", "transform", "radius", "segments"});
      const float r = num("radius", 1.0f);
      const int seg = integer(j, "segments", ptr, 64, 3, 4096);
      key << ":" << r << ":" << seg;
      shape.mesh = builtinMesh(key.str(), [&] { return geom::makeDisk(r, seg); }, ptr);
    } else if (type == "mesh") {
      checkKeys(j, ptr, {"type", "name", "material", "transform", "file", "faceted", "crease_angle"});
      const std::string path = existingFile(required(j, "file", ptr), ptr + "/file");
      shape.faceted = boolean(j, "faceted", ptr, false);
      geom::MeshLoadOptions load;
      load.creaseAngle = number(j, "crease_angle", ptr, geom::kDefaultCreaseAngle, 0.0f, 180.0f);
      // A `material` overrides the file's MTL materials: the mesh stays whole. The MTL is
      // read on first load even then, so that a file without materials is loaded once
      // for all its shapes; only a split file is loaded again, whole.
      const std::string cacheKey = "file:" + path + ":" + std::to_string(load.creaseAngle);
      const std::string wholeKey = cacheKey + ":whole";  // a file with MTL materials, overridden
      auto parts = meshParts_.find(cacheKey);  // instancing: one mesh, several transforms
      if (j.contains("material")) {
        if (parts == meshParts_.end()) {
          parts = meshParts_.find(wholeKey);
        } else if (parts->second.size() > 1 || parts->second[0].material >= 0) {
          load.readMaterials = false;  // split by its MTL: load it again, whole
          parts = meshParts_.find(wholeKey);
        }
      }
      if (parts == meshParts_.end()) {
        if (auto pc = meshCache_.find("points-file:" + path); pc != meshCache_.end()) {
          shape.kind = ShapeKind::Points;  // a PLY of vertices only, met before
          shape.points = pc->second;
        } else if (geom::plyIsPointCloud(path)) {
          // A PLY of vertices only is drawn as the point cloud it is (with a warning).
          std::vector<std::string> cloudWarnings;
          try {
            scene_.pointClouds.push_back(geom::loadFacelessPly(path, &cloudWarnings));
          } catch (const geom::MeshError& e) {
            fail(ptr + "/file", e.what());
          }
          for (const auto& w : cloudWarnings) warn(source_ + ": " + ptr + "/file: " + w);
          shape.kind = ShapeKind::Points;
          shape.points = int(scene_.pointClouds.size()) - 1;
          meshCache_["points-file:" + path] = shape.points;
        } else {
          std::vector<std::string> meshWarnings;
          geom::MeshFile file;
          try {
            file = geom::loadMeshFile(path, load, &meshWarnings);
          } catch (const geom::MeshError& e) {
            fail(ptr + "/file", e.what());
          }
          const bool whole = j.contains("material") && (!load.readMaterials || !file.materials.empty());
          if (whole) {  // the shape's material overrides the MTL
            file.materials.clear();
            file.triangleMaterial.clear();
          }
          std::vector<MeshPart> made = addMeshFile(scene_, std::move(file), textureCache_, &meshWarnings);
          for (const auto& w : meshWarnings) warn(source_ + ": " + ptr + "/file: " + w);
          parts = meshParts_.emplace(whole ? wholeKey : cacheKey, std::move(made)).first;
        }
      }
      if (parts != meshParts_.end()) {
        // One shape per MTL material ("<name>/<material>"); faces without one get the
        // shape's material.
        for (const MeshPart& p : parts->second) {
          Shape s = shape;
          s.mesh = p.mesh;
          s.material = p.material >= 0 ? p.material : materialFor(j, ptr);
          s.name += p.suffix;
          scene_.shapes.push_back(std::move(s));
        }
        return;
      }
    } else if (type == "implicit") {
      shape.kind = ShapeKind::Implicit;
      scene_.implicits.push_back(parseImplicitShape(*this, j, ptr, fps_));
      if (scene_.implicits.back().name.empty()) scene_.implicits.back().name = shape.name;
      shape.implicit = int(scene_.implicits.size()) - 1;
    } else if (type == "points") {
      shape.kind = ShapeKind::Points;
      scene_.pointClouds.push_back(parsePointsShape(*this, j, ptr));
      shape.points = int(scene_.pointClouds.size()) - 1;
    } else if (type == "gltf") {
      checkKeys(j, ptr, {"type", "name", "material", "transform", "file", "camera", "animation"});
      addGltf(j, ptr, toWorld);
      return;
    } else {
      fail(ptr + "/type", "unknown shape type '" + type + "' (sphere, quad, box, disk, mesh, gltf, implicit, points)");
    }
    shape.material = materialFor(j, ptr);
    scene_.shapes.push_back(std::move(shape));
  }

  // A glTF file placed in the scene; loaded once, then instanced by copying its shapes.
  // Its animation is copied per placement: each placement gets its own node rig (the
  // same channels under its own transform) and its own copy of every mesh with animated
  // morph weights, so every placement animates (other meshes stay shared).
  struct GltfContent {
    std::vector<Shape> shapes;  // in glTF world space
    bool hasCamera = false;
    Camera camera;              // in glTF world space
    int firstShape = 0;         // scene index of shapes[0] in the first placement
    int firstRig = 0;           // scene index of rigs[0] (skins name their rig by index)
    std::vector<GltfRig> rigs;  // as the loader added them (shape indices of the first placement)
    std::vector<MeshDeformation> morphs;  // the file's animated morphs (first placement's meshes)
  };

  void addGltf(const json& j, const std::string& ptr, const M44f& placement) {
    const std::string path = existingFile(required(j, "file", ptr), ptr + "/file");
    const bool takeCamera = boolean(j, "camera", ptr, false);
    const int materialOverride = j.contains("material") ? materialFor(j, ptr) : -1;
    // "animation": the clip that plays, by name or index; else --animation, else the first.
    std::string clip;
    if (j.contains("animation")) {
      const json& a = j["animation"];
      if (a.is_number_integer() && a.get<long long>() >= 0) clip = std::to_string(a.get<long long>());
      else if (a.is_string() && !a.get<std::string>().empty()) clip = a.get<std::string>();
      else fail(ptr + "/animation", "expected an animation's name or index (an integer >= 0), got " + a.dump());
    } else if (!options_.animation.empty()) {
      clip = options_.animation;
      animationOptionUsed_ = true;
    }
    const std::string cacheKey = path + '\n' + clip;  // another clip is another animation
    auto cached = gltfCache_.find(cacheKey);
    if (cached == gltfCache_.end()) {
      GltfContent content;
      const Camera sceneCamera = scene_.camera;
      GltfImport imp;
      std::vector<std::string> gltfWarnings;
      const std::size_t rigsBefore = scene_.animation.rigs.size();
      const std::size_t morphsBefore = scene_.animation.deformations.size();
      try {
        imp = appendGltf(scene_, path, M44f(), true, &gltfWarnings, clip);
      } catch (const SceneError& e) {
        const std::string what = e.what();  // an unknown clip is the "animation" key's fault
        fail(ptr + (j.contains("animation") && what.find(": /animations: ") != std::string::npos ? "/animation" : "/file"), what);
      }
      for (const auto& w : gltfWarnings) warn(source_ + ": " + ptr + "/file: " + w);
      content.shapes.assign(scene_.shapes.begin() + imp.firstShape, scene_.shapes.end());
      scene_.shapes.resize(imp.firstShape);
      content.hasCamera = imp.cameraSet;
      content.camera = scene_.camera;
      scene_.camera = sceneCamera;
      content.firstShape = int(imp.firstShape);
      content.firstRig = int(rigsBefore);
      Animation& anim = scene_.animation;
      // The file was loaded unplaced; its rigs are placed by this shape's transform.
      for (std::size_t r = rigsBefore; r < anim.rigs.size(); ++r) anim.rigs[r].placement = placement;
      content.rigs.assign(anim.rigs.begin() + long(rigsBefore), anim.rigs.end());
      content.morphs.assign(anim.deformations.begin() + long(morphsBefore), anim.deformations.end());
      cached = gltfCache_.emplace(cacheKey, std::move(content)).first;
    } else {
      instanceGltfAnimation(cached->second, placement, ptr);
    }
    const GltfContent& content = cached->second;
    if (takeCamera) {
      if (!content.hasCamera) fail(ptr + "/camera", "'" + j["file"].get<std::string>() + "' has no camera");
      // The file's camera lives in glTF world space: move it with the placement.
      Camera cam = content.camera;
      M44f m = cam.cameraToWorld * placement;
      Imath::removeScaling(m, false);
      cam.cameraToWorld = m;
      scene_.camera = cam;
      cameraFromGltf_ = true;
    }
    const std::string name = j.contains("name") ? string(j["name"], ptr + "/name") : "";
    for (Shape s : content.shapes) {
      s.objectToWorld = s.objectToWorld * placement;
      if (materialOverride >= 0) s.material = materialOverride;
      if (!name.empty()) s.name = name + "/" + s.name;
      if (auto copy = morphCopies_.find(s.mesh); s.kind == ShapeKind::Mesh && copy != morphCopies_.end())
        s.mesh = copy->second;
      scene_.shapes.push_back(std::move(s));
    }
    morphCopies_.clear();
  }

  // A further placement of an animated file (its shapes are about to be appended):
  // copies the file's rigs, re-bound to the new shapes, and its morph-animated meshes
  // with their deformations; morphCopies_ tells the shapes which mesh copy to use.
  void instanceGltfAnimation(const GltfContent& content, const M44f& placement, const std::string& ptr) {
    Animation& anim = scene_.animation;
    const int offset = int(scene_.shapes.size()) - content.firstShape;
    const int rigOffset = int(anim.rigs.size()) - content.firstRig;
    for (GltfRig rig : content.rigs) {
      rig.placement = placement;
      for (auto& b : rig.shapes) b.shape += offset;
      anim.rigs.push_back(std::move(rig));
    }
    for (MeshDeformation d : content.morphs) {
      geom::TriangleMesh copy = scene_.meshes[d.mesh];
      copy.name += " (" + ptr + ")";
      scene_.meshes.push_back(std::move(copy));
      const int fresh = int(scene_.meshes.size()) - 1;
      morphCopies_[d.mesh] = fresh;
      d.mesh = fresh;
      if (d.rig >= 0) d.rig += rigOffset;  // this placement's copy of the skin's rig
      anim.deformations.push_back(std::move(d));
    }
  }

  void parseCamera(const json& j, const std::string& ptr) {
    requireObject(j, ptr);
    Camera cam;
    const std::string type = j.contains("type") ? string(j["type"], ptr + "/type") : "perspective";
    if (type == "perspective") {
      checkKeys(j, ptr, {"type", "look_at", "matrix", "fov", "focal_length", "sensor_height", "aperture_radius",
                         "focus_distance"});
      cam.type = CameraType::Perspective;
      if (j.contains("fov") && j.contains("focal_length")) fail(ptr, "give either 'fov' or 'focal_length', not both");
      cam.fovY = number(j, "fov", ptr, cam.fovY, 0.01f, 179.0f);
      if (j.contains("focal_length")) {
        const float f = number(j["focal_length"], ptr + "/focal_length", 0.01f, 1e5f);
        const float sensor = number(j, "sensor_height", ptr, 24.0f, 0.01f, 1e4f);  // mm, full-frame
        cam.fovY = 2.0f * std::atan(0.5f * sensor / f) * 180.0f / kPi;
      } else if (j.contains("sensor_height")) {
        fail(ptr + "/sensor_height", "'sensor_height' needs 'focal_length'");
      }
      cam.lensRadius = number(j, "aperture_radius", ptr, 0.0f, 0.0f, 1e6f);
    } else if (type == "orthographic") {
      checkKeys(j, ptr, {"type", "look_at", "matrix", "height"});
      cam.type = CameraType::Orthographic;
      cam.orthoHeight = number(j, "height", ptr, cam.orthoHeight, 1e-6f, 1e9f);
    } else {
      fail(ptr + "/type", "unknown camera type '" + type + "' (perspective, orthographic)");
    }
    if (j.contains("look_at") == j.contains("matrix")) fail(ptr, "a camera needs exactly one of 'look_at' or 'matrix'");
    float distance = 1.0f;
    if (j.contains("look_at")) {
      const json& l = j["look_at"];
      const std::string lp = ptr + "/look_at";
      requireObject(l, lp);
      checkKeys(l, lp, {"from", "to", "up"});
      const V3f from = vec3(required(l, "from", lp), lp + "/from");
      const V3f to = vec3(required(l, "to", lp), lp + "/to");
      const V3f up = l.contains("up") ? vec3(l["up"], lp + "/up") : V3f(0, 1, 0);
      const V3f back = from - to;
      if (!(back.length() > 1e-9f)) fail(lp + "/to", "'to' must differ from 'from'");
      distance = back.length();
      try {
        cam.cameraToWorld = lookAt(from, to, up);
      } catch (const std::invalid_argument&) {  // from != to was checked: up is the culprit
        fail(lp + "/up", "'up' must not be parallel to the viewing direction");
      }
    } else {
      M44f m = matrix(j["matrix"], ptr + "/matrix");
      Imath::removeScaling(m, false);  // a camera frame must be orthonormal
      cam.cameraToWorld = m;
    }
    cam.focusDistance = number(j, "focus_distance", ptr, distance, 1e-6f, 1e9f);
    scene_.camera = cam;
  }

  Scene scene_;
  std::map<std::string, int> materialIndex_;
  std::map<std::string, int> meshCache_;
  std::map<std::string, std::vector<MeshPart>> meshParts_;  // mesh files: key -> parts (mesh_materials.h)
  std::map<std::string, int> textureCache_;                 // MTL map_Kd path -> Scene::textures
  std::map<std::string, GltfContent> gltfCache_;
  std::map<int, int> morphCopies_;  // during addGltf: the file's morphed mesh -> this placement's copy
  int defaultMaterial_ = -1;
  float fps_ = Animation{}.fps;
  bool cameraFromGltf_ = false;
  LoadOptions options_;
  bool animationOptionUsed_ = false;  // some gltf shape plays options_.animation
};

}  // namespace

Scene parseJsonScene(const std::string& text, const std::string& source, const std::string& baseDir,
                     std::vector<std::string>* warnings, const LoadOptions& options) {
  return JsonSceneParser(source, baseDir, warnings, options).parse(text);
}

Scene loadJsonScene(const std::string& path, std::vector<std::string>* warnings, const LoadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || fs::is_directory(path, ec)) throw SceneError(path + ": cannot open scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(path + ": read error");
  return parseJsonScene(text.str(), path, fs::path(path).parent_path().string(), warnings, options);
}

}  // namespace gt::scene

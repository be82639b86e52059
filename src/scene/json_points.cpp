// The "points" shape: a PLY point cloud rendered as oriented discs (docs: the
// "Point clouds" section of docs/SCENE_FORMAT.md).
#include "geometry/point_cloud_loader.h"
#include "scene/json_sections.h"

namespace gt::scene {

geom::PointCloud parsePointsShape(const JsonReader& r, const nlohmann::json& j, const std::string& ptr) {
  r.checkKeys(j, ptr,
              {"type", "name", "material", "transform", "file", "normals", "radius", "radius_scale",
               "radius_neighbours", "normal_neighbours"});
  const std::string path = r.existingFile(r.required(j, "file", ptr), JsonReader::child(ptr, "file"));
  geom::PointCloudOptions options;

  if (j.contains("normals")) {
    const std::string p = JsonReader::child(ptr, "normals");
    const std::string s = r.string(j["normals"], p);
    if (s == "auto") options.normals = geom::NormalSource::Auto;
    else if (s == "file") options.normals = geom::NormalSource::File;
    else if (s == "estimate") options.normals = geom::NormalSource::Estimate;
    else r.fail(p, "unknown normals source '" + s + "' (auto, file, estimate)");
  }
  if (j.contains("radius")) {
    const std::string p = JsonReader::child(ptr, "radius");
    const nlohmann::json& v = j["radius"];
    if (v.is_number()) {
      options.radii = geom::RadiusSource::Fixed;
      options.fixedRadius = r.number(v, p, 1e-9f, 1e9f);
    } else {
      if (!v.is_string()) r.fail(p, std::string("expected a number or \"auto\", \"file\", \"estimate\", got ") + v.type_name());
      const std::string s = r.string(v, p);
      if (s == "auto") options.radii = geom::RadiusSource::Auto;
      else if (s == "file") options.radii = geom::RadiusSource::File;
      else if (s == "estimate") options.radii = geom::RadiusSource::Estimate;
      else r.fail(p, "unknown radius source '" + s + "' (auto, file, estimate, or a number)");
    }
  }
  options.radiusScale = r.number(j, "radius_scale", ptr, 1.0f, 1e-3f, 1e3f);
  options.radiusEstimate.k = r.integer(j, "radius_neighbours", ptr, options.radiusEstimate.k, 1, 64);
  options.normalEstimate.k = r.integer(j, "normal_neighbours", ptr, options.normalEstimate.k, 3, 128);

  std::vector<std::string> warnings;
  geom::PointCloud cloud;
  try {
    cloud = geom::loadPointCloud(path, options, &warnings);
  } catch (const geom::MeshError& e) {
    r.fail(JsonReader::child(ptr, "file"), e.what());
  }
  for (const auto& w : warnings) r.warn(r.source() + ": " + JsonReader::child(ptr, "file") + ": " + w);
  return cloud;
}

}  // namespace gt::scene

#include "geometry/point_cloud_loader.h"

#include <cmath>

#include "geometry/point_cloud_ply.h"

namespace gt::geom {

void completePointCloud(PointCloud& cloud, const PointCloudOptions& options, std::vector<std::string>* warnings) {
  if (!(options.radiusScale > 0.0f) || !std::isfinite(options.radiusScale))
    throw MeshError(cloud.name + ": radius scale must be a positive number");
  switch (options.normals) {
    case NormalSource::File:
      if (cloud.normals.empty())
        throw MeshError(cloud.name + ": the file has no normals (nx, ny, nz); use \"normals\": \"estimate\"");
      break;
    case NormalSource::Estimate:
      estimateNormals(cloud, options.normalEstimate);
      break;
    case NormalSource::Auto:
      if (cloud.normals.empty()) {
        estimateNormals(cloud, options.normalEstimate);
        if (warnings) warnings->push_back(cloud.name + ": the file has no normals; estimated them from the points");
      }
      break;
  }
  switch (options.radii) {
    case RadiusSource::File:
      if (cloud.radii.empty())
        throw MeshError(cloud.name + ": the file has no per-point radius property; use \"radius\": \"estimate\"");
      break;
    case RadiusSource::Estimate:
      estimateRadii(cloud, options.radiusEstimate);
      break;
    case RadiusSource::Auto:
      if (cloud.radii.empty()) estimateRadii(cloud, options.radiusEstimate);
      break;
    case RadiusSource::Fixed:
      if (!(options.fixedRadius > 0.0f) || !std::isfinite(options.fixedRadius))
        throw MeshError(cloud.name + ": a fixed radius must be a positive number");
      cloud.radii.assign(cloud.size(), options.fixedRadius);
      cloud.radiiEstimated = false;
      break;
  }
  for (float& r : cloud.radii) r *= options.radiusScale;
}

PointCloud loadPointCloud(const std::string& path, const PointCloudOptions& options, std::vector<std::string>* warnings) {
  PointCloud cloud = readPointCloudPly(path, warnings);
  completePointCloud(cloud, options, warnings);
  return cloud;
}

PointCloud loadFacelessPly(const std::string& path, std::vector<std::string>* warnings) {
  PointCloud cloud = readPointCloudPly(path, warnings);
  const bool fileNormals = !cloud.normals.empty(), fileRadii = !cloud.radii.empty();
  completePointCloud(cloud, {}, nullptr);
  if (warnings)
    warnings->push_back(path + ": has vertices and no faces, so it is rendered as a point cloud (discs; normals " +
                        (fileNormals ? "from the file" : "estimated from the points") + ", radii " +
                        (fileRadii ? "from the file" : "estimated from the point spacing") +
                        "); a scene's \"points\" shape controls both");
  return cloud;
}

}  // namespace gt::geom

// A point cloud ready to render: read from PLY, then missing (or unwanted) normals and
// radii estimated, and radii scaled. The policy the scene's "points" shape and the
// `gabortrace points` command share.
#pragma once
#include <string>
#include <vector>

#include "geometry/point_cloud.h"
#include "geometry/point_cloud_estimate.h"

namespace gt::geom {

enum class NormalSource { Auto, File, Estimate };  // Auto: the file's if it has them
enum class RadiusSource { Auto, File, Estimate, Fixed };  // Auto: the file's if it has them

struct PointCloudOptions {
  NormalSource normals = NormalSource::Auto;
  RadiusSource radii = RadiusSource::Auto;
  float fixedRadius = 0.0f;   // RadiusSource::Fixed: every disc's radius
  float radiusScale = 1.0f;   // multiplies every radius (read, estimated or fixed)
  RadiusEstimate radiusEstimate;
  NormalEstimate normalEstimate;
};

// Fills in normals/radii of `cloud` as `options` say, then scales the radii. Throws
// MeshError naming the cloud: "file" asked for but absent, estimation impossible.
// Appends a warning when Auto had to estimate normals.
void completePointCloud(PointCloud& cloud, const PointCloudOptions& options, std::vector<std::string>* warnings);

// readPointCloudPly + completePointCloud.
PointCloud loadPointCloud(const std::string& path, const PointCloudOptions& options = {},
                          std::vector<std::string>* warnings = nullptr);

// A PLY with vertices and no faces (plyIsPointCloud) given where a mesh file was
// expected: loaded with the default options, with one warning saying that it is drawn
// as a point cloud and where its normals and radii came from.
PointCloud loadFacelessPly(const std::string& path, std::vector<std::string>* warnings = nullptr);

}  // namespace gt::geom

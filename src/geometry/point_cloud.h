// A point-sampled surface: oriented points, each standing for a small disc of the
// surface (a surfel). Loaders produce it; the render layer hands it to Embree as
// oriented disc points.
#pragma once
#include <Imath/ImathVec.h>

#include <string>
#include <vector>

namespace gt::geom {

struct PointCloud {
  std::string name;                 // for messages: file name
  std::vector<Imath::V3f> positions;
  std::vector<Imath::V3f> normals;  // unit, one per point (read, or estimated)
  std::vector<float> radii;         // disc radius per point (read, or estimated)
  std::vector<Imath::V3f> colors;   // linear RGB per point; empty = none
  // Where normals and radii came from, for `gabortrace points info` and messages.
  bool normalsEstimated = false, radiiEstimated = false;

  std::size_t size() const { return positions.size(); }
  bool hasColors() const { return !colors.empty(); }
};

}  // namespace gt::geom

// The kd-tree over point positions that radius/normal estimation and sample elimination
// share: nanoflann's dataset interface over a vector of positions (the vector must
// outlive the tree), and the index type built on it.
#pragma once
#include <Imath/ImathVec.h>

#include <cstddef>
#include <cstdint>
#include <nanoflann.hpp>
#include <vector>

namespace gt::geom {

struct PositionSet {
  const std::vector<Imath::V3f>& p;
  std::size_t kdtree_get_point_count() const { return p.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return p[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }  // nanoflann computes the bounds
};

using PositionKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PositionSet>, PositionSet, 3, uint32_t>;

}  // namespace gt::geom

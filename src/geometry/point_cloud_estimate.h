// Completing a point cloud: disc radii from the spacing of neighbouring points and
// normals by PCA of each point's neighbourhood, oriented consistently over the
// neighbour graph (Hoppe et al. 1992). Neighbours come from a kd-tree (nanoflann).
#pragma once
#include <string>
#include <vector>

#include "geometry/mesh_error.h"
#include "geometry/point_cloud.h"

namespace gt::geom {

// Radii: r_i = sqrt(coverage / k) * d_k(i), d_k the distance from point i to its k-th
// nearest neighbour. k / (pi d_k^2) estimates the local density rho of points per unit
// area, and a disc of radius r then covers on average rho pi r^2 = `coverage` discs'
// worth of neighbours: the mean number of discs over a surface point. A hexagonal
// lattice is covered from 2 pi / (3 sqrt 3) = 1.21 on; points spread like a Poisson
// process leave about exp(-coverage) uncovered under discs of one radius (adaptive
// radii do better). Measured on a unit sphere with 20000 points and 200000 probe
// points (docs-points.md): the blue-noise
// samples of samplePointCloud leave none uncovered from coverage 3 on (k = 8); the
// same number of independent uniform points leave 0.44% at 4 and 0.03% at 6. Hence 4:
// hole-free with a margin for even clouds, whose discs stay small (less overhang at
// silhouettes, flatter approximation); clumpy scans want "radius_scale" ~ 1.2 (which
// is coverage 5.8). k = 8: the density estimate's relative noise is ~ 1/sqrt(k), and a
// larger k averages the spacing over a wider patch, missing local gaps (k = 12 left
// more holes than 8 at the same coverage).
struct RadiusEstimate {
  int k = 8;             // neighbours for the density estimate
  float coverage = 4.0f;  // mean number of discs over a surface point
};

// Normals: the eigenvector of the smallest eigenvalue of the covariance of the point
// and its k nearest neighbours, then flipped for consistency by propagating along a
// minimum spanning tree of the k-neighbour graph with edge cost 1 - |n_i . n_j| (Hoppe
// et al. 1992), starting in each connected part from its point of largest x, whose
// normal is made to point to +x (outwards for a closed surface).
struct NormalEstimate {
  int k = 16;
};

// Fills cloud.radii (cloud.radiiEstimated = true). Needs at least 2 points; points
// with k coincident neighbours get the median radius. Throws MeshError naming the
// cloud when radii cannot be estimated (fewer than 2 points, all points coincident).
void estimateRadii(PointCloud& cloud, const RadiusEstimate& options = {});

// Fills cloud.normals (cloud.normalsEstimated = true). Needs at least 3 points not on
// one line; throws MeshError naming the cloud otherwise.
void estimateNormals(PointCloud& cloud, const NormalEstimate& options = {});

// Distance from each point to its k-th nearest other point (k clamped to size - 1).
std::vector<float> kthNeighbourDistances(const std::vector<Imath::V3f>& positions, int k);

}  // namespace gt::geom

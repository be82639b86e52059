#include "geometry/point_cloud_estimate.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathMatrixAlgo.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "geometry/point_kdtree.h"

namespace gt::geom {
namespace {

// The k nearest other points of every point (self excluded), row i = neighbours of i.
struct Neighbours {
  int k = 0;
  std::vector<uint32_t> index;
  std::vector<float> dist2;  // squared distances, ascending per row
};

Neighbours nearest(const std::vector<Imath::V3f>& positions, int k) {
  Neighbours nb;
  nb.k = std::max(0, std::min<int>(k, int(positions.size()) - 1));
  if (nb.k == 0) return nb;
  PositionSet set{positions};
  PositionKdTree tree(3, set, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const size_t n = positions.size(), q = size_t(nb.k) + 1;
  nb.index.resize(n * size_t(nb.k));
  nb.dist2.resize(n * size_t(nb.k));
  std::vector<uint32_t> idx(q);
  std::vector<float> d2(q);
  for (size_t i = 0; i < n; ++i) {
    const float query[3] = {positions[i].x, positions[i].y, positions[i].z};
    const size_t found = tree.knnSearch(query, q, idx.data(), d2.data());
    // Drop the point itself (it may not come first when other points coincide with it).
    size_t w = 0;
    for (size_t j = 0; j < found && w < size_t(nb.k); ++j) {
      if (idx[j] == i) continue;
      nb.index[i * nb.k + w] = idx[j];
      nb.dist2[i * nb.k + w] = d2[j];
      ++w;
    }
    for (; w < size_t(nb.k); ++w) {  // only when found == k (self not among them)
      nb.index[i * nb.k + w] = idx[found - 1];
      nb.dist2[i * nb.k + w] = d2[found - 1];
    }
  }
  return nb;
}

}  // namespace

std::vector<float> kthNeighbourDistances(const std::vector<Imath::V3f>& positions, int k) {
  const Neighbours nb = nearest(positions, k);
  std::vector<float> d(positions.size(), 0.0f);
  if (nb.k == 0) return d;
  for (size_t i = 0; i < positions.size(); ++i) d[i] = std::sqrt(nb.dist2[i * nb.k + nb.k - 1]);
  return d;
}

void estimateRadii(PointCloud& cloud, const RadiusEstimate& options) {
  if (cloud.size() < 2)
    throw MeshError(cloud.name + ": cannot estimate disc radii from " + std::to_string(cloud.size()) +
                    " point(s); give radii in the file or a fixed \"radius\"");
  if (options.k < 1 || !(options.coverage > 0.0f))
    throw MeshError(cloud.name + ": radius estimation needs k >= 1 and coverage > 0");
  const std::vector<float> d = kthNeighbourDistances(cloud.positions, options.k);
  const int k = std::min<int>(options.k, int(cloud.size()) - 1);
  const float c = std::sqrt(options.coverage / float(k));
  std::vector<float> positive;
  for (float x : d)
    if (x > 0.0f) positive.push_back(x);
  if (positive.empty())
    throw MeshError(cloud.name + ": cannot estimate disc radii: all points coincide");
  std::nth_element(positive.begin(), positive.begin() + positive.size() / 2, positive.end());
  const float median = positive[positive.size() / 2];
  cloud.radii.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) cloud.radii[i] = c * (d[i] > 0.0f ? d[i] : median);
  cloud.radiiEstimated = true;
}

void estimateNormals(PointCloud& cloud, const NormalEstimate& options) {
  const size_t n = cloud.size();
  if (n < 3)
    throw MeshError(cloud.name + ": cannot estimate normals from " + std::to_string(n) + " point(s)");
  const Neighbours nb = nearest(cloud.positions, std::max(2, options.k));
  const int k = nb.k;
  std::vector<Imath::V3f> normals(n);
  size_t degenerate = 0;
  for (size_t i = 0; i < n; ++i) {
    // Covariance of the point and its neighbours about their mean (double: the spread
    // is tiny next to the coordinates).
    Imath::V3d mean(cloud.positions[i]);
    for (int j = 0; j < k; ++j) mean += Imath::V3d(cloud.positions[nb.index[i * k + j]]);
    mean /= double(k + 1);
    Imath::M33d cov(0.0);
    auto add = [&](const Imath::V3f& p) {
      const Imath::V3d d = Imath::V3d(p) - mean;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) cov[r][c] += d[r] * d[c];
    };
    add(cloud.positions[i]);
    for (int j = 0; j < k; ++j) add(cloud.positions[nb.index[i * k + j]]);
    Imath::V3d eigenvalues;
    Imath::M33d vectors;
    Imath::jacobiEigenSolver(cov, eigenvalues, vectors);
    int smallest = 0;
    for (int c = 1; c < 3; ++c)
      if (eigenvalues[c] < eigenvalues[smallest]) smallest = c;
    // A = V S V^T: eigenvectors are V's columns.
    Imath::V3d nrm(vectors[0][smallest], vectors[1][smallest], vectors[2][smallest]);
    // Neighbourhood on a line or a point (the two larger eigenvalues not both > 0):
    // no plane. Such points keep the normal of the tree neighbour that reaches them.
    double e[3] = {eigenvalues[0], eigenvalues[1], eigenvalues[2]};
    std::sort(e, e + 3);
    if (!(e[1] > 1e-12 * e[2]) || !(nrm.length() > 0.5)) {
      ++degenerate;
      nrm = Imath::V3d(0.0);
    }
    normals[i] = Imath::V3f(nrm.normalized());
  }
  if (degenerate == n)
    throw MeshError(cloud.name + ": cannot estimate normals: the points lie on a line or coincide");

  // Orientation: Prim's minimum spanning tree over the symmetrised k-neighbour graph,
  // cost 1 - |n_i . n_j| so that flips propagate across nearly parallel planes first.
  std::vector<std::vector<uint32_t>> adjacency(n);
  for (size_t i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const uint32_t o = nb.index[i * k + j];
      adjacency[i].push_back(o);
      adjacency[o].push_back(uint32_t(i));
    }
  std::vector<uint32_t> byX(n);
  std::iota(byX.begin(), byX.end(), 0u);
  std::sort(byX.begin(), byX.end(), [&](uint32_t a, uint32_t b) { return cloud.positions[a].x > cloud.positions[b].x; });
  std::vector<bool> done(n, false);
  struct Edge {
    float cost;
    uint32_t from, to;
    bool operator>(const Edge& o) const { return cost > o.cost; }
  };
  std::priority_queue<Edge, std::vector<Edge>, std::greater<Edge>> queue;
  auto cost = [&](uint32_t a, uint32_t b) { return 1.0f - std::abs(normals[a].dot(normals[b])); };
  auto visit = [&](uint32_t v) {
    done[v] = true;
    for (uint32_t o : adjacency[v])
      if (!done[o]) queue.push({cost(v, o), v, o});
  };
  for (uint32_t seed : byX) {
    if (done[seed]) continue;
    // The extreme point of a closed surface along +x has its outward normal along +x.
    if (normals[seed].x < 0.0f) normals[seed] = -normals[seed];
    if (normals[seed].length2() == 0.0f) normals[seed] = Imath::V3f(1, 0, 0);
    visit(seed);
    while (!queue.empty()) {
      const Edge e = queue.top();
      queue.pop();
      if (done[e.to]) continue;
      Imath::V3f& m = normals[e.to];
      if (m.length2() == 0.0f) m = normals[e.from];  // degenerate neighbourhood
      else if (m.dot(normals[e.from]) < 0.0f) m = -m;
      visit(e.to);
    }
  }
  cloud.normals = std::move(normals);
  cloud.normalsEstimated = true;
}

}  // namespace gt::geom

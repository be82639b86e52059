#include "geometry/point_cloud_sample.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/point_kdtree.h"

namespace gt::geom {
namespace {

constexpr std::size_t kCandidatesPerPoint = 4;  // Yuksel: 3-5 times the output count
constexpr std::size_t kMaxEliminated = 1'000'000;  // measured: 0.6 GB for a million points

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform01(uint64_t& state) { return double(splitmix64(state) >> 11) * 0x1.0p-53; }

PointCloud stratifiedSamples(const TriangleMesh& mesh, std::size_t count, uint64_t seed, double& area);

// Weighted sample elimination (Yuksel 2015): of the candidates, repeatedly drop the one
// most crowded by its neighbours within 2 r_max (weight sum of (1 - d / 2 r_max)^8),
// until `count` remain. r_max = sqrt(A / (2 sqrt(3) count)) is the disc radius of the
// densest (hexagonal) packing of `count` points on area A.
PointCloud eliminate(const PointCloud& candidates, std::size_t count, double area) {
  const size_t m = candidates.size();
  const float rmax = float(std::sqrt(area / (2.0 * std::sqrt(3.0) * double(count))));
  const float reach = 2.0f * rmax;
  // Yuksel's lower bound on distances, so close pairs do not dominate the weights.
  const float rmin = reach * float(1.0 - std::pow(double(count) / double(m), 1.5)) * 0.65f;
  PositionSet set{candidates.positions};
  PositionKdTree tree(3, set, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  // Neighbour lists, flattened (~15 per candidate at 4 candidates per point); distances
  // are recomputed from the positions when weights are updated.
  std::vector<uint32_t> first(m + 1, 0), neighbours;
  std::vector<double> weight(m, 0.0);
  auto w = [&](uint32_t a, uint32_t b) {
    const float d = std::max(rmin, (candidates.positions[a] - candidates.positions[b]).length());
    return std::pow(1.0 - double(d) / double(reach), 8.0);
  };
  std::vector<std::pair<uint32_t, float>> found;
  for (size_t i = 0; i < m; ++i) {
    const auto& p = candidates.positions[i];
    const float query[3] = {p.x, p.y, p.z};
    tree.radiusSearch(query, reach * reach, found, nanoflann::SearchParams(32, 0.0f, false));
    for (const auto& nb : found)
      if (nb.first != i) {
        neighbours.push_back(nb.first);
        weight[i] += w(uint32_t(i), nb.first);
      }
    first[i + 1] = uint32_t(neighbours.size());
  }
  // An indexed binary max-heap on the weights: removals update a few neighbours each.
  std::vector<uint32_t> heap(m), slot(m);
  for (size_t i = 0; i < m; ++i) heap[i] = uint32_t(i), slot[i] = uint32_t(i);
  auto swapAt = [&](size_t a, size_t b) {
    std::swap(heap[a], heap[b]);
    slot[heap[a]] = uint32_t(a);
    slot[heap[b]] = uint32_t(b);
  };
  auto above = [&](size_t a, size_t b) {  // heap order; ties by index for determinism
    const double wa = weight[heap[a]], wb = weight[heap[b]];
    return wa > wb || (wa == wb && heap[a] > heap[b]);
  };
  size_t size = m;
  auto siftDown = [&](size_t i) {
    for (;;) {
      size_t best = i;
      const size_t l = 2 * i + 1, r = l + 1;
      if (l < size && above(l, best)) best = l;
      if (r < size && above(r, best)) best = r;
      if (best == i) return;
      swapAt(i, best);
      i = best;
    }
  };
  for (size_t i = m / 2; i-- > 0;) siftDown(i);
  std::vector<bool> removed(m, false);
  while (size > count) {
    const uint32_t worst = heap[0];
    removed[worst] = true;
    swapAt(0, --size);
    siftDown(0);
    for (uint32_t k = first[worst]; k < first[worst + 1]; ++k) {
      const uint32_t o = neighbours[k];
      if (removed[o]) continue;
      weight[o] -= w(worst, o);  // only decreases: sift towards the leaves
      siftDown(slot[o]);
    }
  }
  PointCloud out;
  out.name = candidates.name;
  out.positions.reserve(count);
  out.normals.reserve(count);
  for (size_t i = 0; i < m; ++i)  // candidate order: deterministic, spatially coherent
    if (!removed[i]) {
      out.positions.push_back(candidates.positions[i]);
      out.normals.push_back(candidates.normals[i]);
    }
  return out;
}

}  // namespace

PointCloud samplePointCloud(const TriangleMesh& mesh, std::size_t count, uint64_t seed) {
  if (count == 0) throw MeshError(mesh.name + ": cannot sample 0 points");
  double area = 0.0;
  // Elimination keeps ~15 neighbour indices per candidate in memory: beyond a million
  // points the stratified candidates are used as they are.
  if (count > kMaxEliminated) return stratifiedSamples(mesh, count, seed, area);
  const PointCloud candidates = stratifiedSamples(mesh, kCandidatesPerPoint * count, seed, area);
  return eliminate(candidates, count, area);
}

namespace {

PointCloud stratifiedSamples(const TriangleMesh& mesh, std::size_t count, uint64_t seed, double& area) {
  const size_t triangles = mesh.triangleCount();
  std::vector<double> cdf(triangles + 1, 0.0);
  for (size_t t = 0; t < triangles; ++t) {
    const auto& a = mesh.positions[mesh.indices[3 * t]];
    const auto& b = mesh.positions[mesh.indices[3 * t + 1]];
    const auto& c = mesh.positions[mesh.indices[3 * t + 2]];
    cdf[t + 1] = cdf[t] + 0.5 * double((b - a).cross(c - a).length());
  }
  area = cdf.back();
  if (!(area > 0.0) || !std::isfinite(area)) throw MeshError(mesh.name + ": cannot sample points: the mesh has no area");

  uint64_t state = seed;
  const double shift0 = uniform01(state), shift1 = uniform01(state), shift2 = uniform01(state);
  // R2 sequence (Roberts 2018): the plastic number's powers give a low-discrepancy 2D
  // sequence, so points of one triangle spread out instead of clumping.
  const double g = 1.32471795724474602596, a1 = 1.0 / g, a2 = 1.0 / (g * g);
  PointCloud cloud;
  cloud.name = mesh.name;
  cloud.positions.resize(count);
  cloud.normals.resize(count);
  size_t t = 0;
  for (size_t i = 0; i < count; ++i) {
    const double target = (double(i) + shift0) / double(count) * area;
    while (t + 1 < triangles && cdf[t + 1] <= target) ++t;
    double u = std::fmod(shift1 + a1 * double(i), 1.0), v = std::fmod(shift2 + a2 * double(i), 1.0);
    // Uniform on the triangle: fold the unit square's upper half back onto it.
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
    const float b1 = float(u), b2 = float(v), b0 = 1.0f - b1 - b2;
    const uint32_t* tri = &mesh.indices[3 * t];
    const auto &p0 = mesh.positions[tri[0]], &p1 = mesh.positions[tri[1]], &p2 = mesh.positions[tri[2]];
    cloud.positions[i] = p0 * b0 + p1 * b1 + p2 * b2;
    Imath::V3f n = (p1 - p0).cross(p2 - p0);
    if (mesh.hasNormals()) {
      const Imath::V3f ni = mesh.normals[tri[0]] * b0 + mesh.normals[tri[1]] * b1 + mesh.normals[tri[2]] * b2;
      if (ni.length2() > 1e-20f) n = ni;
    }
    cloud.normals[i] = n.length2() > 0.0f ? n.normalized() : Imath::V3f(0, 0, 1);
  }
  return cloud;
}

}  // namespace
}  // namespace gt::geom

#include "geometry/crease_normals.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace gt::geom {
namespace {

using Imath::V3f;

struct BitsHash {
  size_t operator()(const std::array<uint32_t, 3>& k) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t x : k) h = (h ^ x) * 1099511628211ull;
    return size_t(h ^ (h >> 29));
  }
};

std::array<uint32_t, 3> bitsOf(const V3f& v) {
  std::array<uint32_t, 3> k;
  std::memcpy(k.data(), &v.x, 12);
  for (uint32_t& x : k)
    if (x == 0x80000000u) x = 0;  // -0 and +0 are one position
  return k;
}

// Interior angle at corner `a` of triangle (a, b, c). atan2 rather than acos of the
// cosine: the thin corners of a fan (1e-4 rad) would round to a cosine of 1 and weight 0.
float cornerAngle(const V3f& a, const V3f& b, const V3f& c) {
  const V3f e1 = b - a, e2 = c - a;
  return std::atan2(e1.cross(e2).length(), e1.dot(e2));
}

// Vertices shared by more corners than this are grouped greedily into clusters of
// mutually near face normals, so a fan around one apex (a cone's tip, a fuzzer's file)
// costs O(corners x clusters) instead of O(corners^2).
constexpr size_t kPairwiseLimit = 32;
constexpr size_t kMaxClusters = 64;

}  // namespace

void computeCreaseNormals(TriangleMesh& mesh, float creaseDegrees) {
  const size_t corners = mesh.indices.size();
  const size_t faces = corners / 3;
  const float cosLimit = creaseDegrees <= 0.0f    ? 2.0f   // nothing else joins a corner
                         : creaseDegrees >= 180.0f ? -2.0f  // everything does
                                                   : std::cos(creaseDegrees * float(M_PI) / 180.0f);

  // Face normals and corner weights.
  std::vector<V3f> faceNormal(faces, V3f(0.0f));
  std::vector<float> weight(corners, 0.0f);
  for (size_t f = 0; f < faces; ++f) {
    const V3f& p0 = mesh.positions[mesh.indices[3 * f]];
    const V3f& p1 = mesh.positions[mesh.indices[3 * f + 1]];
    const V3f& p2 = mesh.positions[mesh.indices[3 * f + 2]];
    const V3f n = (p1 - p0).cross(p2 - p0);
    const float len = n.length();
    if (!(len > 0.0f) || !std::isfinite(len)) continue;  // degenerate: contributes nothing
    faceNormal[f] = n / len;
    weight[3 * f] = cornerAngle(p0, p1, p2);
    weight[3 * f + 1] = cornerAngle(p1, p2, p0);
    weight[3 * f + 2] = cornerAngle(p2, p0, p1);
  }

  // Weld vertices by position, then list each welded vertex's corners (CSR).
  std::vector<uint32_t> weldOf(mesh.positions.size());
  {
    std::unordered_map<std::array<uint32_t, 3>, uint32_t, BitsHash> ids;
    ids.reserve(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v)
      weldOf[v] = ids.emplace(bitsOf(mesh.positions[v]), uint32_t(ids.size())).first->second;
  }
  size_t welded = 0;
  for (uint32_t w : weldOf) welded = std::max<size_t>(welded, w + 1);
  std::vector<size_t> start(welded + 1, 0);
  for (uint32_t i : mesh.indices) ++start[weldOf[i] + 1];
  for (size_t w = 0; w < welded; ++w) start[w + 1] += start[w];
  std::vector<uint32_t> list(corners);
  {
    std::vector<size_t> fill(start.begin(), start.end() - 1);
    for (size_t c = 0; c < corners; ++c) list[fill[weldOf[mesh.indices[c]]]++] = uint32_t(c);
  }

  // Each corner's normal: the angle-weighted sum over the vertex's corners whose face
  // lies within the crease angle of the corner's own face.
  std::vector<V3f> cornerNormal(corners, V3f(0.0f));
  std::vector<V3f> leader, sum;
  std::vector<uint32_t> clusterOf;
  for (size_t w = 0; w < welded; ++w) {
    const uint32_t* L = list.data() + start[w];
    const size_t d = start[w + 1] - start[w];
    if (d <= kPairwiseLimit) {
      for (size_t i = 0; i < d; ++i) {
        // Summed in list order whichever corner asks, so corners with the same
        // neighbours get bit-identical normals and share one output vertex.
        const V3f& ni = faceNormal[L[i] / 3];
        V3f n(0.0f);
        for (size_t j = 0; j < d; ++j)
          if (j == i || ni.dot(faceNormal[L[j] / 3]) >= cosLimit) n += faceNormal[L[j] / 3] * weight[L[j]];
        cornerNormal[L[i]] = n;
      }
      continue;
    }
    leader.clear();
    sum.clear();
    clusterOf.assign(d, 0);
    for (size_t i = 0; i < d; ++i) {
      const V3f& ni = faceNormal[L[i] / 3];
      size_t best = leader.size();
      float bestDot = -3.0f;
      for (size_t k = 0; k < leader.size(); ++k) {
        const float dk = ni.dot(leader[k]);
        if (dk >= cosLimit) { best = k; break; }
        if (dk > bestDot) bestDot = dk, best = k;
      }
      if (best == leader.size() || (leader.size() < kMaxClusters && ni.dot(leader[best]) < cosLimit)) {
        best = leader.size();
        leader.push_back(ni);
        sum.push_back(V3f(0.0f));
      }
      sum[best] += ni * weight[L[i]];
      clusterOf[i] = uint32_t(best);
    }
    for (size_t i = 0; i < d; ++i) cornerNormal[L[i]] = sum[clusterOf[i]];
  }

  // Normalise; a corner whose sum vanished (degenerate face, opposite faces cancelling)
  // falls back to its face normal, or leaves zero for validateMesh to repair.
  for (size_t c = 0; c < corners; ++c) {
    V3f& n = cornerNormal[c];
    const float len = n.length();
    n = len > 1e-20f && std::isfinite(len) ? n / len : faceNormal[c / 3];
  }

  // Split vertices whose corners got different normals.
  TriangleMesh out;
  const bool uvs = mesh.hasUvs(), tangents = mesh.hasTangents(), colors = mesh.hasColors(), rest = mesh.deforming();
  std::vector<std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>>> copies(mesh.positions.size());
  for (size_t c = 0; c < corners; ++c) {
    const uint32_t v = mesh.indices[c];
    const auto key = bitsOf(cornerNormal[c]);
    uint32_t index = UINT32_MAX;
    for (const auto& copy : copies[v])
      if (copy.first == key) index = copy.second;
    if (index == UINT32_MAX) {
      index = uint32_t(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
      out.normals.push_back(cornerNormal[c]);
      if (uvs) out.uvs.push_back(mesh.uvs[v]);
      if (tangents) out.tangents.push_back(mesh.tangents[v]);
      if (colors) out.colors.push_back(mesh.colors[v]);
      if (rest) out.restPositions.push_back(mesh.restPositions[v]);
      copies[v].emplace_back(key, index);
    }
    out.indices.push_back(index);
  }
  if (rest) out.restNormals = out.normals;
  out.name = std::move(mesh.name);
  mesh = std::move(out);
}

}  // namespace gt::geom

// Implicit surfaces vs their tessellation (Google Benchmark). Run by hand:
//   build/bench/gt_implicit_bench
// ImplicitVsMesh/<surface>: primary rays (camera rays through pixel centres, 320x240,
//   one thread, EmbreeScene::intersect) on an implicit surface alone — sphere traced
//   (SDF) or segment traced (metaballs) inside Embree user geometry — and on its
//   marching-tetrahedra mesh (resolution 256 cells across, Embree triangles), same camera
//   and rays, in the same run. Counters: implicit_Mrays, mesh_Mrays (best iteration of
//   each), ratio = implicit / mesh speed, triangles, and hits_agree (fraction of rays on
//   which both agree about hit or miss; the rest are silhouette rays within the
//   tessellation error).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "geometry/implicit_surface.h"
#include "geometry/implicit_tessellate.h"
#include "render/camera.h"
#include "render/embree_scene.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace gt;
using geom::ImplicitSurface;
using geom::SdfNode;
using Imath::V3f;
using T = SdfNode::Type;

ImplicitSurface csg() {
  // The left shape of scenes/implicit_csg.json.
  std::vector<SdfNode> n;
  n.push_back(SdfNode::roundedBox(V3f(1.1f), 0.12f));
  n.push_back(SdfNode::sphere(0.55f, V3f(0.35f, 0.4f, 0.35f)));
  n.push_back(SdfNode::op(T::Subtraction, 0.1f, {0, 1}));
  n.push_back(SdfNode::torus(0.55f, 0.12f, V3f(0, -0.45f, 0)));
  n.push_back(SdfNode::op(T::Union, 0.15f, {2, 3}));
  return ImplicitSurface::makeSdf("csg", n);
}

ImplicitSurface blobs() {
  // scenes/metaballs.json at t = 0.75 (merged blobs), baked.
  std::vector<geom::Metaball> b(5);
  b[0].center = V3f(0, 0.8f, 0), b[0].radius = 1.1f;
  b[1].center = V3f(-0.475f, 0.8875f, 0.125f), b[1].radius = 0.9f;
  b[2].center = V3f(0.25f, 0.5625f, -0.425f), b[2].radius = 0.8f;
  b[3].center = V3f(0.25f, 1.5125f, 0.6f), b[3].radius = 0.7125f;
  b[4].center = V3f(-1.5f, 0.45f, -0.7f), b[4].radius = 0.6875f;
  return ImplicitSurface::makeMetaballs("blobs", b, 0.3f);
}

scene::Scene sceneWith(const ImplicitSurface* surface, const geom::TriangleMesh* mesh) {
  scene::Scene s;
  scene::Material m;
  s.materials.push_back(m);
  scene::Shape shape;
  shape.material = 0;
  if (surface) {
    s.implicits.push_back(*surface);
    shape.kind = scene::ShapeKind::Implicit;
    shape.implicit = 0;
  } else {
    s.meshes.push_back(*mesh);
    shape.mesh = 0;
  }
  s.shapes.push_back(shape);
  return s;
}

void ImplicitVsMesh(benchmark::State& state, ImplicitSurface (*make)()) {
  const ImplicitSurface surface = make();
  const geom::TriangleMesh mesh = geom::tessellate(surface, 256);
  const scene::Scene a = sceneWith(&surface, nullptr), b = sceneWith(nullptr, &mesh);
  const int W = 320, H = 240;
  // Framed on the mesh's bounds: the surface itself (a metaball field's bounds are its
  // kernels' supports, much larger than the surface).
  Imath::Box3f box;
  for (const V3f& p : mesh.positions) box.extendBy(p);
  scene::Camera cam = scene::frameBounds(box, float(W) / H);
  render::EmbreeScene ea(a), eb(b);
  render::Camera camera(cam, W, H);
  const render::PixelWindow window{0, W, 0, H};
  std::vector<float> da, db;
  double ta = 1e30, tb = 1e30;
  for (auto _ : state) {
    auto t0 = Clock::now();
    render::primaryVisibility(ea, camera, window, da);
    auto t1 = Clock::now();
    render::primaryVisibility(eb, camera, window, db);
    auto t2 = Clock::now();
    ta = std::min(ta, std::chrono::duration<double>(t1 - t0).count());
    tb = std::min(tb, std::chrono::duration<double>(t2 - t1).count());
    benchmark::DoNotOptimize(da.data());
    benchmark::DoNotOptimize(db.data());
  }
  std::size_t agree = 0, hits = 0;
  for (std::size_t i = 0; i < da.size(); ++i) {
    agree += std::isinf(da[i]) == std::isinf(db[i]);
    hits += !std::isinf(da[i]);
  }
  const double n = double(W) * H;
  state.counters["implicit_Mrays"] = n / ta * 1e-6;
  state.counters["mesh_Mrays"] = n / tb * 1e-6;
  state.counters["ratio"] = tb / ta;
  state.counters["triangles"] = double(mesh.triangleCount());
  state.counters["hit_fraction"] = double(hits) / n;
  state.counters["hits_agree"] = double(agree) / n;
}

BENCHMARK_CAPTURE(ImplicitVsMesh, csg, csg)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(ImplicitVsMesh, metaballs, blobs)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();

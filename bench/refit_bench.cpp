// Per-frame BVH update of a deforming mesh (Google Benchmark). Run by hand:
//   build/bench/gt_refit_bench
// A sphere of ~1M triangles (geom::makeSphere(1, 1024): 1024 x 512 quads) under a wave
// deformer; each iteration hands EmbreeScene::update the next of two precomputed poses
// (vertex upload + rtcCommitScene of the mesh and top-level scenes), timed in wall
// clock (Embree builds on all TBB threads).
//   Update/Refit:   RTC_BUILD_QUALITY_REFIT (the animation path)
//   Update/Rebuild: a full HIGH-quality build of the mesh BVH every frame (the still path)
//   RefitVsRebuild: both back to back, counter rebuild_over_refit = the speed-up
//                   (target >= 5).
//   Deform:         scene::applyFrame itself (the deformer on 1M vertices), for context.
//   RawCommit/q:    the same per-frame update on a bare Embree scene (no EmbreeScene
//                   wrapper) rebuilt at build quality q = LOW (0), MEDIUM (1), HIGH (2),
//                   or refitted (3): how refit compares with cheaper rebuilds too.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

#include "geometry/shapes.h"
#include "render/embree_scene.h"
#include "scene/animation.h"
#include "scene/scene.h"

namespace {

using namespace gt;
using Clock = std::chrono::steady_clock;

scene::Scene deformingSphere() {
  scene::Scene s;
  scene::Material m;
  s.materials.push_back(m);
  s.meshes.push_back(geom::makeSphere(1.0f, 1024));
  scene::Shape shape;
  shape.name = "sphere";
  shape.mesh = 0;
  shape.material = 0;
  s.shapes.push_back(shape);
  s.animation.present = true;
  geom::Deformer wave;
  wave.type = geom::DeformerType::Wave;
  wave.axis = Imath::V3f(0, 1, 0);
  wave.direction = Imath::V3f(1, 0, 0);
  wave.amplitudeValue = 0.1f;
  wave.wavelengthValue = 0.7f;
  wave.speedValue = 1.0f;
  scene::deformationFor(s, 0).deformers.push_back(wave);
  return s;
}

// The scene with two poses to alternate between (swapping vectors is O(1)).
struct Poses {
  scene::Scene scene = deformingSphere();
  std::vector<Imath::V3f> other;
  Poses() {
    scene::applyFrame(scene, 0.5f);
    other = scene.meshes[0].positions;
    scene::applyFrame(scene, 0.0f);
  }
  void next() { std::swap(scene.meshes[0].positions, other); }
};

Poses& poses() {
  static Poses p;
  return p;
}

double secondsPerUpdate(render::EmbreeScene& embree, Poses& p, int n) {
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    p.next();
    embree.update(p.scene);
  }
  return std::chrono::duration<double>(Clock::now() - t0).count() / n;
}

void Update(benchmark::State& state) {
  Poses& p = poses();
  const auto mode = state.range(0) == 0 ? render::RebuildMode::Refit : render::RebuildMode::Rebuild;
  render::EmbreeScene embree(p.scene, mode);
  for (auto _ : state) {
    p.next();
    embree.update(p.scene);
  }
  state.SetLabel(mode == render::RebuildMode::Refit ? "refit" : "rebuild");
  state.counters["triangles"] = double(p.scene.meshes[0].triangleCount());
}
BENCHMARK(Update)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void RefitVsRebuild(benchmark::State& state) {
  Poses& p = poses();
  render::EmbreeScene refit(p.scene, render::RebuildMode::Refit), rebuild(p.scene, render::RebuildMode::Rebuild);
  double bestRefit = 1e30, bestRebuild = 1e30;
  for (auto _ : state) {
    bestRefit = std::min(bestRefit, secondsPerUpdate(refit, p, 4));
    bestRebuild = std::min(bestRebuild, secondsPerUpdate(rebuild, p, 2));
  }
  state.counters["refit_ms"] = bestRefit * 1e3;
  state.counters["rebuild_ms"] = bestRebuild * 1e3;
  state.counters["rebuild_over_refit"] = bestRebuild / bestRefit;
}
BENCHMARK(RefitVsRebuild)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

void Deform(benchmark::State& state) {
  Poses& p = poses();
  float t = 0.0f;
  for (auto _ : state) scene::applyFrame(p.scene, t += 0.04f);
}
BENCHMARK(Deform)->Unit(benchmark::kMillisecond)->UseRealTime();

void RawCommit(benchmark::State& state) {
  Poses& p = poses();
  const int q = int(state.range(0));
  const bool refit = q == 3;
  RTCDevice device = render::embreeDevice();
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, refit ? RTC_SCENE_FLAG_DYNAMIC : RTC_SCENE_FLAG_NONE);
  const RTCBuildQuality quality[] = {RTC_BUILD_QUALITY_LOW, RTC_BUILD_QUALITY_MEDIUM, RTC_BUILD_QUALITY_HIGH};
  rtcSetSceneBuildQuality(scene, refit ? RTC_BUILD_QUALITY_LOW : quality[q]);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(g, refit ? RTC_BUILD_QUALITY_REFIT : quality[q]);
  const auto& mesh = p.scene.meshes[0];
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, mesh.positions.size()));
  auto* idx = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, mesh.triangleCount()));
  std::copy(mesh.indices.begin(), mesh.indices.end(), idx);
  auto upload = [&] {
    const auto& pos = p.scene.meshes[0].positions;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      v[3 * i] = pos[i].x;
      v[3 * i + 1] = pos[i].y;
      v[3 * i + 2] = pos[i].z;
    }
  };
  upload();
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  for (auto _ : state) {
    p.next();
    upload();
    rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(g);
    rtcCommitScene(scene);
  }
  rtcReleaseScene(scene);
  const char* names[] = {"rebuild LOW", "rebuild MEDIUM", "rebuild HIGH", "refit"};
  state.SetLabel(names[q]);
}
BENCHMARK(RawCommit)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

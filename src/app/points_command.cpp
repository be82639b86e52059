// `gabortrace points`: point-cloud tools. `sample` draws a stratified point cloud from a
// mesh file and writes it as binary PLY (normals, radii); `info` reads a PLY cloud the
// way a scene's "points" shape does and prints what it holds and what was estimated.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>

#include "app/commands.h"
#include "geometry/mesh_loader.h"
#include "geometry/point_cloud_loader.h"
#include "geometry/point_cloud_ply.h"
#include "geometry/point_cloud_sample.h"
#include "imageio/atomic_file.h"
#include "imageio/image.h"

namespace gt::app {
namespace {

constexpr long long kMaxPoints = 50'000'000;  // 1.4 GB of positions, normals and radii

struct SampleOptions {
  std::string mesh, output, radius = "auto";
  long long count = 100000;
  unsigned long long seed = 0;
  double radiusScale = 1.0;
  bool quiet = false, noNormals = false;
};
struct InfoOptions {
  std::string file, normals = "auto", radius = "auto";
  double radiusScale = 1.0;
};

bool hasPlyExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".ply";
}

// "--radius": auto | file | estimate | none | a positive number. `allowed` lists the words.
void parseRadius(const std::string& text, geom::PointCloudOptions& o, std::initializer_list<const char*> allowed,
                 bool& none) {
  none = false;
  for (const char* word : allowed)
    if (text == word) {
      if (text == "auto") o.radii = geom::RadiusSource::Auto;
      else if (text == "file") o.radii = geom::RadiusSource::File;
      else if (text == "estimate") o.radii = geom::RadiusSource::Estimate;
      else if (text == "none") none = true;
      return;
    }
  char* end = nullptr;
  const double r = std::strtod(text.c_str(), &end);
  std::string words;
  for (const char* word : allowed) words += std::string(words.empty() ? "" : ", ") + word;
  if (end == text.c_str() || *end != '\0' || !(r > 0.0) || !std::isfinite(r) || r > 1e9)
    throw CommandError("--radius: '" + text + "' is neither a positive number nor one of " + words);
  o.radii = geom::RadiusSource::Fixed;
  o.fixedRadius = float(r);
}

void checkRadiusScale(double s) {
  if (!(s >= 1e-3 && s <= 1e3)) throw CommandError("--radius-scale: must lie in [0.001, 1000]");
}

void runSample(const SampleOptions& o) {
  if (o.count < 1 || o.count > kMaxPoints)
    throw CommandError("-n/--count: must lie in [1, " + std::to_string(kMaxPoints) + "], got " + std::to_string(o.count));
  if (!hasPlyExtension(o.output)) throw CommandError("-o/--output: '" + o.output + "' must end in .ply");
  checkRadiusScale(o.radiusScale);
  geom::PointCloudOptions options;
  bool noRadius = false;
  parseRadius(o.radius, options, {"auto", "none"}, noRadius);
  options.normals = geom::NormalSource::File;  // the sampler sets the mesh's normals
  options.radiusScale = float(o.radiusScale);
  const auto start = std::chrono::steady_clock::now();
  geom::PointCloud cloud;
  try {
    io::requireParentDirectory(o.output);
    const geom::TriangleMesh mesh = geom::loadMesh(o.mesh);
    cloud = geom::samplePointCloud(mesh, std::size_t(o.count), o.seed);
    if (!noRadius) geom::completePointCloud(cloud, options, nullptr);
    if (o.noNormals) cloud.normals.clear();
    io::writeAtomically(o.output, [&](const std::string& temp) { geom::writePointCloudPly(cloud, temp); });
  } catch (const geom::MeshError& e) {
    throw CommandError(e.what());
  } catch (const io::IoError& e) {
    throw CommandError(e.what());
  }
  if (!o.quiet) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("wrote %zu points to %s in %.2f s", cloud.size(), o.output.c_str(), seconds);
    if (!cloud.radii.empty()) {
      double sum = 0.0;
      for (float r : cloud.radii) sum += r;
      std::printf(" (mean disc radius %.6g)", sum / double(cloud.size()));
    }
    std::printf("\n");
  }
}

void runInfo(const InfoOptions& o) {
  geom::PointCloudOptions options;
  if (o.normals == "auto") options.normals = geom::NormalSource::Auto;
  else if (o.normals == "file") options.normals = geom::NormalSource::File;
  else if (o.normals == "estimate") options.normals = geom::NormalSource::Estimate;
  else throw CommandError("--normals: '" + o.normals + "' is not one of auto, file, estimate");
  bool none = false;
  parseRadius(o.radius, options, {"auto", "file", "estimate"}, none);
  checkRadiusScale(o.radiusScale);
  options.radiusScale = float(o.radiusScale);
  std::vector<std::string> warnings;
  geom::PointCloud cloud;
  try {
    cloud = geom::loadPointCloud(o.file, options, &warnings);
  } catch (const geom::MeshError& e) {
    throw CommandError(e.what());
  }
  Imath::V3f lo(INFINITY), hi(-INFINITY);
  for (const auto& p : cloud.positions) {
    lo = Imath::V3f(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
    hi = Imath::V3f(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
  }
  float rmin = INFINITY, rmax = 0.0f;
  double rsum = 0.0;
  for (float r : cloud.radii) rmin = std::min(rmin, r), rmax = std::max(rmax, r), rsum += r;
  std::printf("file:    %s\npoints:  %zu\nbounds:  [%g, %g, %g] .. [%g, %g, %g]\n", o.file.c_str(), cloud.size(), lo.x,
              lo.y, lo.z, hi.x, hi.y, hi.z);
  std::printf("normals: %s\n", cloud.normalsEstimated ? "estimated (PCA of neighbours, MST-oriented)" : "from the file");
  std::printf("radii:   %s, min %g, mean %g, max %g\n",
              cloud.radiiEstimated ? "estimated from neighbour spacing"
                                   : (options.radii == geom::RadiusSource::Fixed ? "fixed" : "from the file"),
              rmin, rsum / double(cloud.size()), rmax);
  std::printf("colours: %s\n", cloud.hasColors() ? "yes" : "no");
  std::fflush(stdout);
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

}  // namespace

void addPointsCommand(CLI::App& app) {
  CLI::App* points = app.add_subcommand("points", "Point-cloud tools: sample a cloud from a mesh, inspect a cloud");
  points->require_subcommand(1);

  auto s = std::make_shared<SampleOptions>();
  CLI::App* sample = points->add_subcommand(
      "sample", "Sample a stratified point cloud (normals, disc radii) from a mesh file; write binary PLY");
  sample->add_option("mesh", s->mesh, "mesh file (.obj .ply .off .stl)")->required()->type_name("FILE");
  sample->add_option("-n,--count", s->count, "number of points")->capture_default_str();
  sample->add_option("--seed", s->seed, "seed of the stratified sampler")->capture_default_str();
  sample->add_option("--radius", s->radius,
                     "disc radius: auto (estimated from the spacing), none (omit: estimated on load), or a number")
      ->capture_default_str();
  sample->add_option("--radius-scale", s->radiusScale, "multiplies the radii")->capture_default_str();
  sample->add_option("-o,--output", s->output, "output PLY file")->required()->type_name("FILE");
  sample->add_flag("--no-normals", s->noNormals, "omit the normals (a scene then estimates them)");
  sample->add_flag("--quiet", s->quiet, "no summary");
  sample->callback([s] { runSample(*s); });

  auto i = std::make_shared<InfoOptions>();
  CLI::App* info = points->add_subcommand("info", "Read a PLY point cloud as a scene would and describe it");
  info->add_option("file", i->file, "PLY point cloud")->required()->type_name("FILE");
  info->add_option("--normals", i->normals, "auto, file or estimate")->capture_default_str();
  info->add_option("--radius", i->radius, "auto, file, estimate or a number")->capture_default_str();
  info->add_option("--radius-scale", i->radiusScale, "multiplies the radii")->capture_default_str();
  info->callback([i] { runInfo(*i); });
}

}  // namespace gt::app

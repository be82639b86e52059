// Regression: small renders of the built-in default scene and of every scenes/*.json,
// made by the gabortrace binary exactly as scripts/regenerate-references.sh makes the
// references in tests/render/references/, compared with OIIO's compare.
//
// On one machine a render is bit-identical (deterministic sampling), but Embree picks
// its SIMD kernels at run time, and a different ISA may flip the odd ray's hit at an
// edge, which changes that path's noise. So the thresholds are derived from the noise
// itself. Images are compared as the PNG preview shows them (clamped to [0,1], sRGB),
// which bounds the weight of fireflies (a point light's highlight on a near-mirror
// sphere reaches ~2000 in one 16-spp pixel). Measured for the five example scenes
// (default, cornell, gltf_globe, materials, torus), renders with seeds 1, 2, 3 (pure
// noise, same expectation) differ from the seed-0 references by RMSE <= 0.045 and,
// after averaging 8x8-pixel blocks, by <= 0.026 per block; the thresholds are 1.5x
// those. A real change moves whole blocks by more: e.g. the Cornell box at max depth 2
// instead of 5 differs by 0.12 in its worst block.
#include <gtest/gtest.h>

#include "test_env.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "imageio/compare.h"
#include "imageio/image.h"
#include "render/film.h"

namespace fs = std::filesystem;

namespace {

// Keep in sync with REGRESSION_FLAGS in scripts/regenerate-references.sh.
const char* const kFlags = "--res 64x48 --spp 16 --seed 0 --quiet";
constexpr double kMaxRmse = 0.07;         // full resolution, sRGB preview values
constexpr double kMaxBlockError = 0.04;   // 8x8 block means of them

std::string env(const char* name) {
  const char* v = testEnv(name);
  return v ? v : "";
}

// The beauty as the PNG preview shows it.
gt::io::Image preview(const gt::io::Image& img) { return gt::render::previewImage(img, 0.0f); }

gt::io::Image blockMeans(const gt::io::Image& img, int block) {
  gt::io::Image out(img.width / block, img.height / block, {"R", "G", "B"});
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int j = 0; j < block; ++j)
          for (int i = 0; i < block; ++i) sum += img.at(x * block + i, y * block + j, c);
        out.at(x, y, c) = float(sum / (block * block));
      }
  return out;
}

struct Case {
  std::string name, scene;  // scene empty: the built-in default
};

std::vector<Case> cases() {
  std::vector<Case> out = {{"default", ""}};
  fs::path scenes = fs::path(env("GABORTRACE_SOURCE_DIR")) / "scenes";
  if (fs::is_directory(scenes))
    for (const auto& entry : fs::directory_iterator(scenes))
      if (entry.path().extension() == ".json") out.push_back({entry.path().stem().string(), entry.path().string()});
  return out;
}

TEST(Regression, ExampleScenesMatchTheirReferences) {
  const std::string bin = env("GABORTRACE_BIN"), src = env("GABORTRACE_SOURCE_DIR");
  ASSERT_FALSE(bin.empty()) << "GABORTRACE_BIN not set";
  ASSERT_FALSE(src.empty()) << "GABORTRACE_SOURCE_DIR not set";
  fs::path tmp = fs::temp_directory_path() / ("gt_regression_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    fs::path ref = fs::path(src) / "tests/render/references" / (c.name + ".exr");
    if (!fs::exists(ref)) {
      ADD_FAILURE() << ref << " is missing: run scripts/regenerate-references.sh deliberately";
      continue;
    }
    fs::path out = tmp / (c.name + ".exr");
    std::string cmd = "'" + bin + "' render " + (c.scene.empty() ? "" : "'" + c.scene + "' ") + kFlags + " -o '" +
                      out.string() + "'";
    if (std::system(cmd.c_str()) != 0) {
      ADD_FAILURE() << "failed: " << cmd;
      continue;
    }
    gt::io::Image a = preview(gt::io::readImage(out.string())), b = preview(gt::io::readImage(ref.string()));
    if (a.width != b.width || a.height != b.height) {
      ADD_FAILURE() << c.name << ": size differs from the reference";
      continue;
    }
    gt::io::ImageDifference full = gt::io::compareImages(a, b);
    gt::io::ImageDifference blocks = gt::io::compareImages(blockMeans(a, 8), blockMeans(b, 8));
    std::printf("%s: rmse %.5f max %.4f, 8x8 blocks max %.5f\n", c.name.c_str(), full.rmse, full.maxError,
                blocks.maxError);
    EXPECT_LE(full.rmse, kMaxRmse) << c.name;
    EXPECT_LE(blocks.maxError, kMaxBlockError) << c.name << " at block " << blocks.maxX << "," << blocks.maxY;
  }
  fs::remove_all(tmp);
}

}  // namespace

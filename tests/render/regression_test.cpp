// Statistical render regression (issue 14, after Mitsuba 3's render tests): the built-in
// default scene and every scenes/*.json, rendered by the gabortrace binary at 160x120
// and 8 spp with a seed of their own, against references in tests/render/references/
// that hold the per-pixel mean and variance of kRenders renders made the same way with
// seeds 1..kRenders (`<name>.mean.exr`, `<name>.variance.exr`, both half floats, and
// `<name>.png` to look at).
//
// A Monte Carlo render is noise around its expectation, so a fixed threshold cannot tell
// a bug from bad luck. Instead each pixel and channel is a t-test of "one more draw from
// the reference's distribution" (imageio/statistical_compare.h), Sidak-corrected to a
// family rate of kAlpha, and so are the means of 8x8 blocks.
//  - Pixels: at 8 spp a pixel is not Gaussian. A rare bright path that none of the 24
//    reference renders took fails its pixel, so a fraction may fail (Mitsuba 3 allows
//    0.25 % at higher spp). Measured with test seeds 1000..5000 (GABORTRACE_REGRESSION_SEED)
//    on all 15 scenes: at most 0.75 % (snake; default 0.6 %, the rest <= 0.3 %).
//  - Blocks: 512 samples each, close to Gaussian but for those rare paths. Measured under
//    seeds 3000..5000: at most 1 of 300 failed (in 3 of 45 runs).
//  - Limits: kMaxFailedPixels 1.2 % and kMaxFailedBlocks 2. Real changes measured against
//    them: --max-depth 3 fails 24 Cornell-box blocks; a Gaussian pixel filter
//    (--pixel-sigma 0.5) fails 1.5-3.7 % of the pixels and 3-29 blocks of cornell,
//    granite and snake. (--max-depth 3 leaves granite and snake unchanged.)
// A shift of one pixel sigma moves a block mean by 8 of its standard errors, which the
// per-pixel test at 8 spp cannot see.
// The channels are the beauty as the PNG preview shows it (exposure 0, sRGB, clamped to
// [0, 1]: a near-mirror sphere's highlight reaches ~2000 in one sample, and a bounded
// statistic keeps block means Gaussian) and the first-hit albedo (the textures' colour).
// On failure the test writes the render, the difference and the p-value images (EXR and
// PNG) to regression-failures/ in the test's working directory and names them.
//
// Exact comparisons stay where results must be bit-identical (determinism_test.cpp).
// References are made only by scripts/regenerate-references.sh, which runs this test
// with GABORTRACE_REGENERATE_REFERENCES=1.
#include <gtest/gtest.h>

#include "test_env.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "imageio/image.h"
#include "imageio/statistical_compare.h"
#include "render/film.h"

namespace fs = std::filesystem;

namespace {

const char* const kFlags = "--res 160x120 --spp 8 --quiet";
constexpr int kRenders = 24;            // M: reference renders, seeds 1..M (t with 23 dof)
constexpr int kTestSeed = 1000;         // not among them
constexpr double kAlpha = 0.01;         // family rate of false failures, pixels and blocks alike
constexpr double kMaxFailedPixels = 0.012;  // see the measured rates above
constexpr std::size_t kMaxFailedBlocks = 2;  // of 300
constexpr int kBlock = 8;

std::string env(const char* name) {
  const char* v = testEnv(name);
  return v ? v : "";
}

// The compared channels: the preview's R, G, B and albedo.R, .G, .B.
gt::io::Image comparedChannels(const gt::io::Image& film) {
  const gt::io::Image preview = gt::render::previewImage(film, 0.0f);
  const gt::io::Image albedo = gt::io::withChannels(film, {"albedo.R", "albedo.G", "albedo.B"});
  gt::io::Image out(film.width, film.height, {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B"});
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x)
      for (int c = 0; c < 3; ++c) {
        out.at(x, y, c) = preview.at(x, y, c);
        out.at(x, y, 3 + c) = albedo.at(x, y, c);
      }
  return out;
}

// The first three channels of `img` as an 8-bit-ready RGB image, scaled by `scale`
// around `offset` (to make differences visible).
gt::io::Image rgbView(const gt::io::Image& img, float scale, float offset) {
  gt::io::Image out(img.width, img.height, {"R", "G", "B"});
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = offset + scale * img.at(x, y, std::min(c, img.channels - 1));
  return out;
}

struct Case {
  std::string name, scene;  // scene empty: the built-in default
};

std::vector<Case> cases() {
  std::vector<Case> out = {{"default", ""}};
  fs::path scenes = fs::path(env("GABORTRACE_SOURCE_DIR")) / "scenes";
  std::vector<fs::path> files;
  if (fs::is_directory(scenes))
    for (const auto& entry : fs::directory_iterator(scenes))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) out.push_back({f.stem().string(), f.string()});
  return out;
}

// Renders `c` with `seed` into `out` and returns its compared channels; "" error on success.
std::string render(const Case& c, int seed, const fs::path& out, gt::io::Image& result) {
  const std::string cmd = "'" + env("GABORTRACE_BIN") + "' render " + (c.scene.empty() ? "" : "'" + c.scene + "' ") +
                          kFlags + " --seed " + std::to_string(seed) + " -o '" + out.string() + "'";
  if (std::system(cmd.c_str()) != 0) return "failed: " + cmd;
  result = comparedChannels(gt::io::readImage(out.string()));
  return "";
}

void regenerate(const Case& c, const fs::path& refs, const fs::path& tmp) {
  std::vector<gt::io::Image> renders;
  for (int seed = 1; seed <= kRenders; ++seed) {
    gt::io::Image img;
    const std::string err = render(c, seed, tmp / (c.name + ".exr"), img);
    ASSERT_TRUE(err.empty()) << err;
    renders.push_back(std::move(img));
  }
  gt::io::ReferenceMoments m = gt::io::momentsOf(renders);
  m.mean.attributes = {{"gabortrace:reference_renders", std::to_string(kRenders)},
                       {"gabortrace:reference_flags", std::string(kFlags) + " --seed 1.." + std::to_string(kRenders)}};
  gt::io::writeImage((refs / (c.name + ".mean.exr")).string(), m.mean, /*half=*/true);
  gt::io::writeImage((refs / (c.name + ".variance.exr")).string(), m.variance, /*half=*/true);
  gt::io::writeImage((refs / (c.name + ".png")).string(), rgbView(m.mean, 1.0f, 0.0f));
  std::printf("wrote %s.{mean.exr,variance.exr,png} (%d renders)\n", (refs / c.name).string().c_str(), kRenders);
}

TEST(Regression, ExampleScenesMatchTheirReferencesStatistically) {
  const std::string bin = env("GABORTRACE_BIN"), src = env("GABORTRACE_SOURCE_DIR");
  ASSERT_FALSE(bin.empty()) << "GABORTRACE_BIN not set";
  ASSERT_FALSE(src.empty()) << "GABORTRACE_SOURCE_DIR not set";
  const bool regenerating = env("GABORTRACE_REGENERATE_REFERENCES") == "1";
  const fs::path refs = fs::path(src) / "tests/render/references";
  const fs::path tmp = fs::temp_directory_path() / ("gt_regression_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string only = env("GABORTRACE_REGRESSION_ONLY");  // one case by name, for regeneration
  for (const Case& c : cases()) {
    if (!only.empty() && c.name != only) continue;
    SCOPED_TRACE(c.name);
    if (regenerating) {
      regenerate(c, refs, tmp);
      continue;
    }
    const fs::path meanPath = refs / (c.name + ".mean.exr"), varPath = refs / (c.name + ".variance.exr");
    if (!fs::exists(meanPath) || !fs::exists(varPath)) {
      ADD_FAILURE() << meanPath << " or its variance is missing: run scripts/regenerate-references.sh deliberately";
      continue;
    }
    gt::io::ReferenceMoments ref;
    ref.mean = gt::io::readImage(meanPath.string());
    ref.renders = std::atoi(ref.mean.attribute("gabortrace:reference_renders").c_str());
    ref.relativeRounding = std::ldexp(1.0, -11);  // the mean is stored as half floats
    const std::vector<std::string> names = {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B"};
    ref.mean = gt::io::withChannels(ref.mean, names);
    ref.variance = gt::io::withChannels(gt::io::readImage(varPath.string()), names);
    ASSERT_GE(ref.renders, 2) << meanPath << " lacks gabortrace:reference_renders";
    // GABORTRACE_REGRESSION_SEED: another test seed, to see the thresholds' margin.
    const std::string seed = env("GABORTRACE_REGRESSION_SEED");
    gt::io::Image test;
    const std::string err = render(c, seed.empty() ? kTestSeed : std::atoi(seed.c_str()), tmp / (c.name + ".exr"), test);
    if (!err.empty()) {
      ADD_FAILURE() << err;
      continue;
    }
    if (test.width != ref.mean.width || test.height != ref.mean.height) {
      ADD_FAILURE() << c.name << ": size differs from the reference (regenerate it deliberately)";
      continue;
    }
    const gt::io::StatisticalComparison r = gt::io::compareStatistically(test, ref, kAlpha, kBlock);
    std::printf("%s: %zu of %zu pixels fail (%.3f %%, level %.2g), %zu of %zu blocks (worst p %.2g at %d,%d, level %.2g)\n",
                c.name.c_str(), r.pixelsFailed, r.pixels, 100 * r.failedFraction(), r.pixelLevel, r.blocksFailed,
                r.blocks, r.worstBlockP, r.worstBlockX, r.worstBlockY, r.blockLevel);
    const bool ok = r.failedFraction() <= kMaxFailedPixels && r.blocksFailed <= kMaxFailedBlocks;
    EXPECT_LE(r.failedFraction(), kMaxFailedPixels) << c.name;
    EXPECT_LE(r.blocksFailed, kMaxFailedBlocks) << c.name << ": worst block " << r.worstBlockX << "," << r.worstBlockY
                                                << " (x8 pixels), p " << r.worstBlockP;
    if (!ok) {
      const fs::path dir = fs::absolute("regression-failures");
      fs::create_directories(dir);
      const std::string base = (dir / c.name).string();
      // -log10(p) / 10: black where plausible, white at p = 1e-10.
      gt::io::Image logp(r.pValue.width, r.pValue.height, {"p"});
      for (std::size_t i = 0; i < logp.pixels.size(); ++i)
        logp.pixels[i] = float(-std::log10(std::max(double(r.pValue.pixels[i]), 1e-300)) / 10.0);
      gt::io::writeImage(base + ".render.png", rgbView(test, 1.0f, 0.0f));
      gt::io::writeImage(base + ".reference.png", rgbView(ref.mean, 1.0f, 0.0f));
      gt::io::writeImage(base + ".error.exr", r.difference);
      gt::io::writeImage(base + ".error.png", rgbView(r.difference, 2.0f, 0.5f));  // grey = no difference
      gt::io::writeImage(base + ".pvalue.exr", r.pValue);
      gt::io::writeImage(base + ".pvalue.png", rgbView(logp, 1.0f, 0.0f));
      ADD_FAILURE() << c.name << ": wrote " << base << ".{render,reference,error,pvalue}.png and .{error,pvalue}.exr";
    }
  }
  fs::remove_all(tmp);
}

}  // namespace

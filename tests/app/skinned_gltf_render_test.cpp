// End-to-end `gabortrace render` of a skinned glTF (tests/scene/skinned_strip.h): the
// frames of a sequence differ where the skin moves the strip and nowhere else, the
// first clip plays alone by default, and --animation names a clip or fails listing them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tiny_gltf.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../imageio/test_dir.h"
#include "run_gabortrace.h"
#include "../scene/skinned_strip.h"
#include "imageio/image.h"
#include "test_env.h"

namespace {


using Result = gt::test::RunResult;

Result render(const gt::test::ScratchDir& dir, const std::string& args) {
  return gt::test::runGabortrace(dir, "render " + args + " --quiet");
}

std::string saveStrip(const gt::test::ScratchDir& dir) {
  const tinygltf::Model m = gt::test::skinnedStrip();
  tinygltf::TinyGLTF writer;
  const std::string path = dir.file("strip.glb");
  EXPECT_TRUE(writer.WriteGltfSceneToFile(&m, path, true, true, true, true));
  return path;
}

}  // namespace

TEST(SkinnedGltfRender, FramesDifferWhereTheSkinMovesTheStrip) {
  gt::test::ScratchDir dir;
  const std::string strip = saveStrip(dir);
  // "bend" at 24 fps: frames 0..24 lift the strip's outer half from z = 0 to z = 1.
  const Result r = render(dir, "'" + strip + "' --frames 0:24 -o '" + dir.file("f_##.exr") + "' --res 64x48 --spp 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("already animated"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("only the first plays"), std::string::npos) << r.err;
  const gt::io::Image fa = gt::io::readImage(dir.file("f_00.exr")), fb = gt::io::readImage(dir.file("f_24.exr"));
  const gt::io::Image a = gt::io::withChannels(fa, {"position.X", "position.Y", "position.Z"});
  const gt::io::Image b = gt::io::withChannels(fb, {"position.X", "position.Y", "position.Z"});
  const gt::io::Image albedo = gt::io::withChannels(fb, {"albedo.R", "albedo.G", "albedo.B"});
  // With 1 spp a pixel's position AOV is one hit, at the same sample position in both
  // frames. Pixels whose hit moved by more than 0.05 (a tenth of a strip segment): the
  // tip's sweep covers several per cent of the picture.
  int moved = 0, onTip = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      float d = 0.0f;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a.at(x, y, c) - b.at(x, y, c)));
      moved += d > 0.05f;
      // The lifted tip in frame 24: the strip's white (glTF default material) above z = 0.3
      // (the ground is grey 0.45).
      onTip += albedo.at(x, y, 0) > 0.9f && b.at(x, y, 2) > 0.3f;
    }
  const int pixels = a.width * a.height;
  EXPECT_GT(moved, pixels / 50) << "moved pixels";
  EXPECT_GT(onTip, 0) << "no hit on the lifted tip in frame 24";
}

TEST(SkinnedGltfRender, AnimationOptionChoosesAClipOrListsThem) {
  gt::test::ScratchDir dir;
  const std::string strip = saveStrip(dir);
  Result r = render(dir, "'" + strip + "' --animation lift --frames 48 -o '" + dir.file("l_##.exr") + "' --res 16x12 --spp 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("animations"), std::string::npos) << r.err;  // a clip was chosen: no note about the others
  // (The chosen clip's poses are checked in tests/scene/gltf_skin_test.cpp.)
  r = render(dir, "'" + strip + "' --animation jump -o '" + dir.file("x.exr") + "' --res 16x12 --spp 1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(strip + ": /animations: no animation named or numbered 'jump'; the file's animations are: 0 'bend', 1 'lift'"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::ifstream(dir.file("x.exr")).good());
}

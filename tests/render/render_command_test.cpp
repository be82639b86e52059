// The `gabortrace render` command end to end: outputs and their channels, and errors
// that exit non-zero without writing anything.
#include <gtest/gtest.h>

#include "test_env.h"
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "imageio/image.h"

namespace fs = std::filesystem;

namespace {

struct CommandRun {
  int status;
  std::string err;
};

class RenderCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* bin = testEnv("GABORTRACE_BIN");
    ASSERT_NE(bin, nullptr) << "GABORTRACE_BIN not set";
    bin_ = bin;
    dir_ = fs::temp_directory_path() / ("gt_render_cmd_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  CommandRun run(const std::string& args) {
    fs::path err = dir_ / "stderr.txt";
    std::string cmd = "'" + bin_ + "' render " + args + " 2> '" + err.string() + "'";
    int status = std::system(cmd.c_str());
    std::ifstream f(err);
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    fs::remove(err);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
  }
  std::size_t fileCount() const {
    return std::size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  std::string bin_;
  fs::path dir_;
};

TEST_F(RenderCommand, DefaultSceneWritesExrWithAovsAndPng) {
  fs::path out = dir_ / "img.exr";
  CommandRun r = run("--res 32x24 --spp 2 --quiet -o '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  gt::io::Image exr = gt::io::readImage(out.string());
  EXPECT_EQ(exr.width, 32);
  EXPECT_EQ(exr.height, 24);
  EXPECT_EQ(exr.channels, 14);
  for (const char* name : {"R", "G", "B", "albedo.R", "normal.X", "depth.Z", "position.Z", "footprint.Y"})
    EXPECT_NE(std::find(exr.channelNames.begin(), exr.channelNames.end(), name), exr.channelNames.end()) << name;
  gt::io::Image png = gt::io::readImage((dir_ / "img.png").string());
  EXPECT_EQ(png.width, 32);
  EXPECT_EQ(png.channels, 3);
}

// A model file is a whole scene (default camera and lighting): glTF with its base-colour
// texture (a blue and white checker) and a plain OBJ mesh.
TEST_F(RenderCommand, ModelFilesRenderAsWholeScenes) {
  const char* src = testEnv("GABORTRACE_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  for (const char* model : {"scenes/meshes/checker_globe.gltf", "scenes/meshes/torus.obj"}) {
    fs::path file = fs::path(src) / model;
    if (!fs::exists(file)) GTEST_SKIP() << file << " not present";
    fs::path out = dir_ / "model.exr";
    CommandRun r = run("'" + file.string() + "' --res 48x36 --spp 4 --quiet -o '" + out.string() + "'");
    ASSERT_EQ(r.status, 0) << model << ": " << r.err;
    gt::io::Image img = gt::io::readImage(out.string());
    int covered = 0, blue = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        if (img.at(x, y, 9) > 0.0f) ++covered;  // depth AOV: the model (or its ground) was hit
        float r0 = img.at(x, y, 3), b0 = img.at(x, y, 5);  // albedo
        if (b0 > 2.0f * r0 && b0 > 0.2f) ++blue;
      }
    EXPECT_GT(covered, img.width * img.height / 20) << model;
    if (std::string(model).find("gltf") != std::string::npos) {
      EXPECT_GT(blue, 5) << "checker texture not applied";
    }
  }
}

TEST_F(RenderCommand, CropRendersTheWindowOnly) {
  fs::path out = dir_ / "crop.exr";
  CommandRun r = run("--res 40x20 --spp 1 --crop 0.25,0.75,0,0.5 --quiet -o '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  gt::io::Image exr = gt::io::readImage(out.string());
  EXPECT_EQ(exr.width, 20);
  EXPECT_EQ(exr.height, 10);
}

TEST_F(RenderCommand, ErrorsExitNonZeroAndWriteNothing) {
  const std::string out = " -o '" + (dir_ / "x.exr").string() + "'";
  struct Bad {
    std::string args, message;
  } cases[] = {
      {"'" + (dir_ / "missing.json").string() + "'", "missing.json"},
      {"--spp 0", "--spp"},
      {"--res 12", "--res"},
      {"--crop 0.5,0.2,0,1", "--crop"},
      {"--threads -3", "--threads"},
      {"--exposure nan", "--exposure"},
      // --max-depth means what a scene's max_depth means (1..1024), not an all-black image.
      {"--max-depth 0", "--max-depth: expected an integer in [1, 1024], got '0'"},
      // The film is checked against --max-memory before it is allocated: no std::bad_alloc.
      {"--res 16384x16384 --max-memory 8G", "the film of 16384x16384 pixels (--res 16384x16384) needs 17.0 GiB, "
                                            "more than --max-memory 8.0 GiB"},
      {"--max-memory lots", "--max-memory"},
      {"--checkpoint 0", "--checkpoint: expected minutes > 0"},
      {"--progress xml", "--progress"},
      // Input files must be regular files: a device would be read forever.
      {"/dev/zero", "/dev/zero: is not a regular file"},
      {"'" + (dir_ / "zero.obj").string() + "'", "zero.obj: is not a regular file"},
  };
  fs::create_symlink("/dev/zero", dir_ / "zero.obj");
  for (const Bad& c : cases) {
    CommandRun r = run(c.args + " --quiet" + out);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.find("std::"), std::string::npos) << c.args << ": " << r.err;  // no raw C++ exception text
  }
  {
    std::ofstream bad(dir_ / "bad.json");
    bad << "{ \"shapes\": [ { \"type\": \"sphere\", \"radius\": -1 } ] }";
  }
  CommandRun r = run("'" + (dir_ / "bad.json").string() + "' --quiet" + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/shapes/0"), std::string::npos) << r.err;
  // Nothing but the bad scene file itself (and the symlink).
  EXPECT_EQ(fileCount(), 2u);
}

// --frames: an image sequence named by the run of '#', the frame range checked before
// anything is rendered, and the still of an animated scene being its first frame.
TEST_F(RenderCommand, FramesWriteAnImageSequence) {
  const fs::path scene = dir_ / "anim.json";
  {
    std::ofstream f(scene);
    f << R"({"render": {"resolution": [16, 12], "spp": 1},
             "shapes": [{"type": "sphere", "name": "ball", "segments": 12}],
             "lights": [{"type": "point", "position": [0, 3, 3], "intensity": 10}],
             "animation": {"frames": [3, 5], "tracks": [
               {"type": "wave", "shape": "ball", "amplitude": 0.2, "wavelength": 1, "speed": 2}]}})";
  }
  const std::string sc = "'" + scene.string() + "'";
  CommandRun r = run(sc + " --frames 8:10 --quiet -o '" + (dir_ / "out_###.exr").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"out_008.exr", "out_008.png", "out_009.exr", "out_009.png", "out_010.exr", "out_010.png"})
    EXPECT_TRUE(fs::exists(dir_ / name)) << name;
  EXPECT_FALSE(fs::exists(dir_ / "out_011.exr"));
  // One frame; frame 9 alone equals frame 9 of the sequence.
  r = run(sc + " --frames 9 -o '" + (dir_ / "one_#.exr").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("frame 9 (1/1)"), std::string::npos) << r.err;  // progress per frame
  const gt::io::Image a = gt::io::readImage((dir_ / "one_9.exr").string());
  const gt::io::Image b = gt::io::readImage((dir_ / "out_009.exr").string());
  EXPECT_EQ(a.pixels, b.pixels);
  // '#' without --frames: the scene's own range [3, 5]; digits wider than the run are kept.
  r = run(sc + " --quiet -o '" + (dir_ / "seq#.exr").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "seq3.exr") && fs::exists(dir_ / "seq5.exr") && !fs::exists(dir_ / "seq6.exr"));
  // No '#', no --frames: a still of the first frame (3).
  r = run(sc + " --quiet -o '" + (dir_ / "still.exr").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run(sc + " --frames 3 --quiet -o '" + (dir_ / "f#.exr").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(gt::io::readImage((dir_ / "still.exr").string()).pixels, gt::io::readImage((dir_ / "f3.exr").string()).pixels);
  const gt::io::Image f5 = gt::io::readImage((dir_ / "seq5.exr").string());
  EXPECT_NE(gt::io::readImage((dir_ / "f3.exr").string()).pixels, f5.pixels);  // it does animate

  const std::size_t before = fileCount();
  struct Bad {
    std::string args, message;
  } cases[] = {
      {sc + " --frames 5:2 -o '" + (dir_ / "e_#.exr").string() + "'", "--frames: first frame 5 is after last frame 2"},
      {sc + " --frames 1:x -o '" + (dir_ / "e_#.exr").string() + "'", "--frames"},
      {sc + " --frames -1:3 -o '" + (dir_ / "e_#.exr").string() + "'", "--frames"},
      {sc + " --frames 1:3 -o '" + (dir_ / "e.exr").string() + "'", "needs a run of '#'"},
      {sc + " --frames 1:3 -o '" + (dir_ / "e_#_#.exr").string() + "'", "more than one run of '#'"},
      {"--frames 1:3 -o '" + (dir_ / "e_#.exr").string() + "'", "default scene is not animated"},
      {"-o '" + (dir_ / "e_#.exr").string() + "'", "is not animated"},
  };
  for (const Bad& c : cases) {
    CommandRun e = run(c.args + " --quiet");
    EXPECT_EQ(e.status, 1) << c.args;
    EXPECT_NE(e.err.find("error: "), std::string::npos) << e.err;
    EXPECT_NE(e.err.find(c.message), std::string::npos) << c.args << ": " << e.err;
  }
  EXPECT_EQ(fileCount(), before);  // nothing written for any of them
}

}  // namespace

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
    if (std::string(model).find("gltf") != std::string::npos) EXPECT_GT(blue, 5) << "checker texture not applied";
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
  };
  for (const Bad& c : cases) {
    CommandRun r = run(c.args + " --quiet" + out);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  {
    std::ofstream bad(dir_ / "bad.json");
    bad << "{ \"shapes\": [ { \"type\": \"sphere\", \"radius\": -1 } ] }";
  }
  CommandRun r = run("'" + (dir_ / "bad.json").string() + "' --quiet" + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/shapes/0"), std::string::npos) << r.err;
  // Nothing but the bad scene file itself.
  EXPECT_EQ(fileCount(), 1u);
}

}  // namespace

// Rendering in parts and assembling them (docs/FARM.md) end to end: tiles and pixel
// bounds assemble bit-identically to the whole render, in every channel; parts of
// different renders, gaps, overlaps, foreign and truncated files are refused with the
// files named and nothing written; --skip-existing skips valid parts only; --progress
// json prints parseable lines.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../imageio/test_dir.h"
#include "imageio/image.h"
#include "test_env.h"

namespace fs = std::filesystem;

namespace {

struct CommandRun {
  int status;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandRun gabortrace(const gt::test::ScratchDir& dir, const std::string& args) {
  const std::string outFile = dir.path().parent_path() / (dir.path().filename().string() + ".stdout");
  const std::string errFile = dir.path().parent_path() / (dir.path().filename().string() + ".stderr");
  const std::string cmd = std::string("cd '") + dir.path().string() + "' && '" + testEnv("GABORTRACE_BIN") + "' " +
                          args + " >'" + outFile + "' 2>'" + errFile + "'";
  const int status = std::system(cmd.c_str());
  CommandRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(outFile), slurp(errFile)};
  fs::remove(outFile), fs::remove(errFile);
  return r;
}

const std::string kScene = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/granite.json";
// Small and quick, noise-textured, with more than one bounce.
const std::string kBase = "render '" + kScene + "' --res 48x36 --quiet ";
const std::string kRender = kBase + "--spp 2 ";

// Every value of every channel, matched by name, bit for bit.
void expectSameImage(const gt::io::Image& a, const gt::io::Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.channelNames, b.channelNames);
  EXPECT_FALSE(b.isPart());
  EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)), 0);
  EXPECT_EQ(a.attributes, b.attributes);
}

}  // namespace

TEST(FarmCommands, TilesAndPixelBoundsAssembleBitIdenticalToOneRender) {
  gt::test::ScratchDir dir;
  ASSERT_EQ(gabortrace(dir, kRender + "-o whole.exr").status, 0);
  // Bands on a different thread count each, then two columns from --pixelbounds.
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(gabortrace(dir, kRender + "--tile " + std::to_string(i) + "/3 --threads " + std::to_string(1 + i % 2) +
                                  " -o band" + std::to_string(i) + ".exr").status, 0);
  ASSERT_EQ(gabortrace(dir, kRender + "--pixelbounds 0,17,0,36 -o left.exr").status, 0);
  ASSERT_EQ(gabortrace(dir, kRender + "--pixelbounds 17,48,0,36 -o right.exr").status, 0);
  const gt::io::Image band1 = gt::io::readImage(dir.file("band1.exr"));
  EXPECT_TRUE(band1.isPart());
  EXPECT_EQ(band1.originY, 12);
  EXPECT_EQ(band1.height, 12);
  EXPECT_EQ(band1.fullHeight, 36);
  EXPECT_EQ(band1.attribute("gabortrace:spp"), "2");

  CommandRun r = gabortrace(dir, "assemble band2.exr band0.exr band1.exr -o bands.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(gabortrace(dir, "assemble left.exr right.exr -o columns.exr --quiet").status, 0);
  const gt::io::Image whole = gt::io::readImage(dir.file("whole.exr"));
  ASSERT_EQ(whole.channels, 14);  // beauty and every AOV
  expectSameImage(whole, gt::io::readImage(dir.file("bands.exr")));
  expectSameImage(whole, gt::io::readImage(dir.file("columns.exr")));
  EXPECT_EQ(slurp(dir.file("whole.png")), slurp(dir.file("bands.png")));
}

TEST(FarmCommands, AssembleRefusesPartsThatDoNotMakeOneImageAndWritesNothing) {
  gt::test::ScratchDir dir;
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(gabortrace(dir, kRender + "--tile " + std::to_string(i) + "/2 -o t" + std::to_string(i) + ".exr").status, 0);
  ASSERT_EQ(gabortrace(dir, kBase + "--tile 1/2 --spp 3 -o spp3.exr").status, 0);
  ASSERT_EQ(gabortrace(dir, kRender + "--tile 1/2 --seed 9 -o seed9.exr").status, 0);
  ASSERT_EQ(gabortrace(dir, kRender + "--pixelbounds 0,48,10,30 -o middle.exr").status, 0);
  // The same scene file with one byte changed is a different scene.
  std::string text = slurp(kScene);
  text.insert(text.rfind('}'), " ");
  std::ofstream(dir.file("edited.json")) << text;
  ASSERT_EQ(gabortrace(dir, "render edited.json --res 48x36 --spp 2 --quiet --tile 1/2 -o edited.exr").status, 0);
  gt::io::Image foreign(48, 18, {"R", "G", "B"});
  foreign.originY = 18, foreign.fullWidth = 48, foreign.fullHeight = 36;
  gt::io::writeImage(dir.file("foreign.exr"), foreign);
  const std::string t1 = slurp(dir.file("t1.exr"));
  std::ofstream(dir.file("truncated.exr"), std::ios::binary) << t1.substr(0, t1.size() / 2);

  struct Case {
    std::string parts, expect1, expect2;
  };
  const Case cases[] = {
      {"t0.exr", "a part is missing", "pixel 0,18"},
      {"t0.exr t1.exr middle.exr", "'t0.exr'", "overlap"},
      {"t0.exr t1.exr t1.exr", "'t1.exr'", "overlap"},
      {"t0.exr spp3.exr", "'spp3.exr' and 't0.exr' are parts of different renders", "spp is '3', expected '2'"},
      {"t0.exr seed9.exr", "'seed9.exr'", "seed is '9'"},
      {"t0.exr edited.exr", "'edited.exr'", "scene_hash"},
      {"t0.exr foreign.exr", "'foreign.exr'", "channels"},
      {"t0.exr truncated.exr", "'truncated.exr'", "render it again"},
      {"t0.exr absent.exr", "'absent.exr'", "no such file"},
  };
  for (const Case& c : cases) {
    const CommandRun r = gabortrace(dir, "assemble " + c.parts + " -o out.exr");
    EXPECT_NE(r.status, 0) << c.parts;
    EXPECT_NE(r.err.find(c.expect1), std::string::npos) << c.parts << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect2), std::string::npos) << c.parts << ": " << r.err;
    EXPECT_EQ(r.err.find("std::"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("out.exr"))) << c.parts;
    EXPECT_FALSE(fs::exists(dir.file("out.png"))) << c.parts;
  }
}

TEST(FarmCommands, TileOutOfRangeAndConflictingWindowsAreRefused) {
  gt::test::ScratchDir dir;
  for (const char* bad : {"--tile 3/3", "--tile 0/0", "--tile 1/37", "--tile -1/3", "--tile 1", "--tile a/b",
                          "--tile 0/2 --crop 0,1,0,1", "--pixelbounds 0,49,0,36", "--pixelbounds 5,5,0,36"}) {
    const CommandRun r = gabortrace(dir, kRender + bad + " -o x.exr");
    EXPECT_NE(r.status, 0) << bad;
    EXPECT_TRUE(r.err.find("--tile") != std::string::npos || r.err.find("--pixelbounds") != std::string::npos)
        << bad << ": " << r.err;
    EXPECT_TRUE(dir.entries().empty()) << bad;
  }
}

TEST(FarmCommands, SkipExistingSkipsValidPartsAndRerendersOthers) {
  gt::test::ScratchDir dir;
  const std::string tile = kRender + "--tile 1/2 --skip-existing -o part.exr";
  ASSERT_EQ(gabortrace(dir, tile).status, 0);
  const std::string first = slurp(dir.file("part.exr"));
  const auto stamp = fs::last_write_time(dir.file("part.exr"));
  fs::remove(dir.file("part.png"));

  CommandRun r = gabortrace(dir, tile);  // valid: skipped, the missing preview remade from it
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(dir.file("part.exr")), stamp);
  EXPECT_TRUE(fs::exists(dir.file("part.png")));

  r = gabortrace(dir, kBase + "--tile 1/2 --skip-existing --spp 3 -o part.exr");  // other settings: rendered
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.err.find("spp is '2', expected '3'"), std::string::npos) << r.err;
  EXPECT_EQ(gt::io::readImage(dir.file("part.exr")).attribute("gabortrace:spp"), "3");

  r = gabortrace(dir, kBase + "--spp 3 --tile 0/2 --skip-existing -o part.exr");  // another tile: rendered
  EXPECT_NE(r.err.find("holds pixels"), std::string::npos) << r.err;

  ASSERT_EQ(gabortrace(dir, kRender + "--tile 1/2 -o part.exr").status, 0);
  std::ofstream(dir.file("part.exr"), std::ios::binary) << first.substr(0, first.size() / 3);  // truncated
  r = gabortrace(dir, tile);
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.err.find("cannot be read"), std::string::npos) << r.err;
  std::ofstream(dir.file("orig.exr"), std::ios::binary) << first;
  EXPECT_EQ(gt::io::readImage(dir.file("part.exr")).pixels, gt::io::readImage(dir.file("orig.exr")).pixels);
}

TEST(FarmCommands, ProgressJsonPrintsOneObjectPerLine) {
  gt::test::ScratchDir dir;
  const CommandRun r = gabortrace(dir, "render '" + kScene + "' --res 48x36 --spp 2 --tile 0/2 --progress json -o p.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int progress = 0, written = 0;
  nlohmann::json last;
  while (std::getline(lines, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);  // throws, failing the test, on a bad line
    if (j.at("event") == "progress") {
      ++progress;
      EXPECT_LE(j.at("done_pixels").get<long>(), j.at("total_pixels").get<long>());
      EXPECT_GE(j.at("eta_seconds").get<double>(), 0.0);
      last = j;
    } else if (j.at("event") == "written") {
      ++written;
      EXPECT_EQ(j.at("exr"), "p.exr");
    }
  }
  EXPECT_GE(progress, 1);
  EXPECT_EQ(written, 1);
  EXPECT_EQ(last.at("done_pixels").get<long>(), 48 * 18);
  EXPECT_EQ(last.at("total_pixels").get<long>(), 48 * 18);
  EXPECT_GT(last.at("samples_per_second").get<double>(), 0.0);
  EXPECT_EQ(r.err, "");  // no human output mixed in
  EXPECT_NE(gabortrace(dir, kRender + "--progress xml -o q.exr").err.find("--progress"), std::string::npos);
}

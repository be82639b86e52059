#include "imageio/image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "imageio/atomic_file.h"
#include "test_dir.h"

using gt::io::Image;
using gt::io::IoError;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Image randomImage(int w, int h, std::vector<std::string> names, unsigned seed) {
  Image img(w, h, std::move(names));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  for (float& v : img.pixels) v = u(rng);
  return img;
}

int channelIndex(const Image& img, const std::string& name) {
  auto it = std::find(img.channelNames.begin(), img.channelNames.end(), name);
  return it == img.channelNames.end() ? -1 : int(it - img.channelNames.begin());
}

}  // namespace

TEST(ImageIo, ExrRoundTripIsExactWithChannelNames) {
  gt::test::ScratchDir dir;
  // OpenEXR stores channels sorted by name, so compare by name rather than by position.
  const Image img = randomImage(37, 21, {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "depth.Z"}, 1);
  const std::string path = dir.file("multi.exr");
  gt::io::writeImage(path, img);
  const Image back = gt::io::readImage(path);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  ASSERT_EQ(back.channels, img.channels);
  for (int c = 0; c < img.channels; ++c) {
    const int bc = channelIndex(back, img.channelNames[c]);
    ASSERT_GE(bc, 0) << "channel " << img.channelNames[c] << " lost";
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        ASSERT_EQ(back.at(x, y, bc), img.at(x, y, c)) << img.channelNames[c] << " at " << x << "," << y;
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"multi.exr"});  // no temporary left
}

TEST(ImageIo, ExrSingleChannelKeepsNameAndSpecialValues) {
  gt::test::ScratchDir dir;
  Image img(3, 1, {"Y"});
  img.pixels = {-0.0f, 1e-30f, 3.0e38f};
  gt::io::writeImage(dir.file("y.exr"), img);
  const Image back = gt::io::readImage(dir.file("y.exr"));
  ASSERT_EQ(back.channelNames, std::vector<std::string>{"Y"});
  EXPECT_EQ(back.pixels, img.pixels);
}

TEST(ImageIo, PngIsClampedAndRoundedTo8Bits) {
  gt::test::ScratchDir dir;
  Image img(8, 1, {"Y"});
  img.pixels = {-0.5f, 0.0f, 0.2f, 0.5f, 0.998f, 1.0f, 2.0f, 0.0019f};
  gt::io::writeImage(dir.file("q.png"), img);
  const Image back = gt::io::readImage(dir.file("q.png"));
  ASSERT_EQ(back.width, 8);
  ASSERT_EQ(back.channels, 1);
  for (int i = 0; i < 8; ++i) {
    const float clamped = std::min(1.0f, std::max(0.0f, img.pixels[i]));
    const float expected = float(std::lround(clamped * 255.0f)) / 255.0f;
    EXPECT_NEAR(back.pixels[i], expected, 1e-6f) << "value " << img.pixels[i];
  }
}

TEST(ImageIo, RgbPngRoundTripsWithin8BitQuantisation) {
  gt::test::ScratchDir dir;
  Image img(16, 9, {"R", "G", "B"});
  for (std::size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float(i % 97) / 96.0f;
  gt::io::writeImage(dir.file("rgb.png"), img);
  const Image back = gt::io::readImage(dir.file("rgb.png"));
  ASSERT_EQ(back.channels, 3);
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_NEAR(back.pixels[i], img.pixels[i], 0.5f / 255.0f + 1e-6f);  // half a quantisation step
}

TEST(ImageIo, JpegIsWrittenAs8Bit) {
  gt::test::ScratchDir dir;
  Image img(16, 16, {"R", "G", "B"});
  for (float& v : img.pixels) v = 0.5f;
  gt::io::writeImage(dir.file("g.jpg"), img);
  const Image back = gt::io::readImage(dir.file("g.jpg"));
  ASSERT_EQ(back.width, 16);
  ASSERT_EQ(back.channels, 3);
  // JPEG is lossy, but a flat grey survives within a couple of code values.
  for (float v : back.pixels) ASSERT_NEAR(v, 128.0f / 255.0f, 2.0f / 255.0f);
}

TEST(ImageIo, MissingDirectoryIsAClearErrorAndWritesNothing) {
  gt::test::ScratchDir dir;
  const std::string path = dir.file("nope/out.exr");
  try {
    gt::io::writeImage(path, Image(2, 2, {"Y"}));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIo, UnknownExtensionIsAnErrorAndWritesNothing) {
  gt::test::ScratchDir dir;
  EXPECT_THROW(gt::io::writeImage(dir.file("out.notaformat"), Image(2, 2, {"Y"})), IoError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIo, BadBufferIsRejected) {
  gt::test::ScratchDir dir;
  Image img(4, 4, {"R", "G", "B"});
  img.pixels.resize(10);
  EXPECT_THROW(gt::io::writeImage(dir.file("bad.exr"), img), IoError);
  EXPECT_THROW(gt::io::writeImage(dir.file("empty.exr"), Image()), IoError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIo, FailedWriteLeavesExistingTargetUntouched) {
  gt::test::ScratchDir dir;
  const std::string path = dir.file("keep.png");
  {
    std::ofstream(path) << "previous contents";
  }
  // Five channels cannot go into an 8-bit PNG: the write fails after the atomic machinery
  // has started, and must neither damage the old file nor leave a temporary.
  EXPECT_THROW(gt::io::writeImage(path, Image(4, 4, {"R", "G", "B", "A", "X"})), IoError);
  EXPECT_EQ(slurp(path), "previous contents");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"keep.png"});
}

TEST(AtomicFile, WriterFailingMidwayRemovesItsTemporary) {
  gt::test::ScratchDir dir;
  const std::string path = dir.file("data.csv");
  {
    std::ofstream(path) << "old";
  }
  std::string tempSeen;
  EXPECT_THROW(gt::io::writeAtomically(path,
                                       [&](const std::string& temp) {
                                         tempSeen = temp;
                                         std::ofstream(temp) << "half a fi";
                                         throw std::runtime_error("disk full");
                                       }),
               IoError);
  EXPECT_NE(tempSeen.find(".data.tmp-"), std::string::npos) << tempSeen;
  EXPECT_EQ(tempSeen.substr(tempSeen.size() - 4), ".csv");  // real extension kept
  EXPECT_EQ(slurp(path), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"data.csv"});
}

TEST(AtomicFile, TextFileReplacesTarget) {
  gt::test::ScratchDir dir;
  const std::string path = dir.file("t.csv");
  gt::io::writeTextFile(path, "a,b\n1,2\n");
  gt::io::writeTextFile(path, "a,b\n3,4\n");
  EXPECT_EQ(slurp(path), "a,b\n3,4\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"t.csv"});
}

TEST(ImageIo, ReadErrorsNameTheFile) {
  gt::test::ScratchDir dir;
  const std::string missing = dir.file("missing.exr");
  try {
    gt::io::readImage(missing);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string garbage = dir.file("garbage.png");
  {
    std::ofstream(garbage) << "this is not a png";
  }
  try {
    gt::io::readImage(garbage);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(garbage), std::string::npos) << e.what();
  }
}

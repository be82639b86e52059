// Assembling parts: data windows round-trip through EXR, an exact cover assembles to the
// whole image value for value, and overlaps, gaps and mismatched parts are refused with
// the offending files named.
#include "imageio/assemble.h"

#include <gtest/gtest.h>

#include <random>

#include "imageio/image.h"
#include "test_dir.h"

using gt::io::Image;
using gt::io::IoError;

namespace {

Image randomImage(int w, int h, unsigned seed) {
  Image img(w, h, {"depth.Z", "B", "R", "G"});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  for (float& v : img.pixels) v = u(rng);
  return img;
}

// Pixels [x0,x1) x [y0,y1) of `whole` as a part.
Image part(const Image& whole, int x0, int x1, int y0, int y1) {
  Image p(x1 - x0, y1 - y0, whole.channelNames);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < whole.channels; ++c) p.at(x - x0, y - y0, c) = whole.at(x, y, c);
  p.originX = x0, p.originY = y0, p.fullWidth = whole.width, p.fullHeight = whole.height;
  p.attributes = {{"gabortrace:spp", "4"}};
  return p;
}

std::string errorOf(const std::vector<Image>& parts, const std::vector<std::string>& names) {
  try {
    gt::io::assembleParts(parts, names);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImageIo, ExrPartKeepsDataWindowAndAttributes) {
  gt::test::ScratchDir dir;
  const Image whole = randomImage(31, 17, 3);
  const Image p = part(whole, 5, 20, 7, 17);
  gt::io::writeImage(dir.file("p.exr"), p);
  const Image back = gt::io::readImage(dir.file("p.exr"));
  EXPECT_TRUE(back.isPart());
  EXPECT_EQ(back.originX, 5);
  EXPECT_EQ(back.originY, 7);
  EXPECT_EQ(back.width, 15);
  EXPECT_EQ(back.height, 10);
  EXPECT_EQ(back.fullWidth, 31);
  EXPECT_EQ(back.fullHeight, 17);
  EXPECT_EQ(back.attribute("gabortrace:spp"), "4");
  // Only gabortrace attributes come back, not what OIIO adds (DateTime, compression).
  for (const auto& a : back.attributes) EXPECT_EQ(a.first.rfind("gabortrace:", 0), 0u) << a.first;
  // A whole image reads back as one, not as a part.
  gt::io::writeImage(dir.file("w.exr"), whole);
  EXPECT_FALSE(gt::io::readImage(dir.file("w.exr")).isPart());
}

TEST(ImageIo, WritingADataWindowOutsideTheDisplayWindowIsRefused) {
  gt::test::ScratchDir dir;
  Image p = part(randomImage(8, 8, 1), 0, 8, 4, 8);
  p.originY = 6;  // rows 6..9 of an 8-row image
  EXPECT_THROW(gt::io::writeImage(dir.file("p.exr"), p), IoError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Assemble, ExactCoverGivesTheWholeImageWithChannelsMatchedByName) {
  gt::test::ScratchDir dir;
  const Image whole = randomImage(23, 19, 7);
  // Uneven pieces, written and read back so channels come in the EXR's sorted order.
  const std::vector<Image> pieces = {part(whole, 0, 23, 0, 5), part(whole, 0, 10, 5, 19), part(whole, 10, 23, 5, 12),
                                     part(whole, 10, 23, 12, 19)};
  std::vector<Image> parts;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    names.push_back(dir.file("p" + std::to_string(i) + ".exr"));
    gt::io::writeImage(names.back(), pieces[i]);
    parts.push_back(gt::io::readImage(names.back()));
  }
  ASSERT_NE(parts[0].channelNames, whole.channelNames);  // EXR reordered them: the mapping is exercised
  std::swap(parts[1], parts[3]), std::swap(names[1], names[3]);  // order does not matter
  Image out = gt::io::assembleParts(parts, names);
  ASSERT_EQ(out.width, whole.width);
  ASSERT_EQ(out.height, whole.height);
  EXPECT_FALSE(out.isPart());
  EXPECT_EQ(out.attribute("gabortrace:spp"), "4");
  for (int c = 0; c < whole.channels; ++c) {
    const auto it = std::find(out.channelNames.begin(), out.channelNames.end(), whole.channelNames[c]);
    ASSERT_NE(it, out.channelNames.end());
    const int oc = int(it - out.channelNames.begin());
    for (int y = 0; y < whole.height; ++y)
      for (int x = 0; x < whole.width; ++x) ASSERT_EQ(out.at(x, y, oc), whole.at(x, y, c)) << x << "," << y;
  }
}

TEST(Assemble, OverlapsGapsAndMismatchesAreRefusedNamingTheFiles) {
  const Image whole = randomImage(16, 12, 9);
  const Image top = part(whole, 0, 16, 0, 6), bottom = part(whole, 0, 16, 6, 12);
  EXPECT_EQ(errorOf({top, bottom}, {"top.exr", "bottom.exr"}), "");

  std::string e = errorOf({top, part(whole, 0, 16, 5, 12)}, {"top.exr", "low.exr"});
  EXPECT_NE(e.find("'top.exr'"), std::string::npos) << e;
  EXPECT_NE(e.find("'low.exr'"), std::string::npos) << e;
  EXPECT_NE(e.find("overlap"), std::string::npos) << e;

  e = errorOf({top, part(whole, 0, 16, 7, 12)}, {"top.exr", "low.exr"});
  EXPECT_NE(e.find("pixel 0,6 is in none"), std::string::npos) << e;

  Image other = bottom;
  other.fullWidth = 17;
  e = errorOf({top, other}, {"top.exr", "wide.exr"});
  EXPECT_NE(e.find("'wide.exr' belongs to a 17x12 image"), std::string::npos) << e;

  Image fewer(16, 6, {"R", "G", "B"});
  fewer.originY = 6, fewer.fullWidth = 16, fewer.fullHeight = 12;
  e = errorOf({top, fewer}, {"top.exr", "rgb.exr"});
  EXPECT_NE(e.find("'rgb.exr' has different channels"), std::string::npos) << e;

  EXPECT_NE(errorOf({}, {}).find("no parts"), std::string::npos);
}

// EXR and PNG are written through OpenEXR and libpng (exr_file.h, png_file.h) so that a
// render never loads OpenImageIO; these tests hold them to what OpenImageIO's writers,
// in the module, made of the same image: read back, every value, name, window and
// attribute must be the same.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "imageio/image.h"
#include "imageio/oiio_module.h"
#include "test_dir.h"

using gt::io::Image;

namespace {

Image randomImage(int w, int h, std::vector<std::string> names, float lo, float hi, unsigned seed) {
  Image img(w, h, std::move(names));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  for (float& v : img.pixels) v = u(rng);
  return img;
}

// Writes `img` to `name` through writeImage and through OpenImageIO's writer, and
// expects both files to read back alike.
void expectSameAsOpenImageIO(const Image& img, const std::string& name, bool half = false) {
  gt::test::ScratchDir dir;
  const std::string ours = dir.file(name), theirs = dir.file("oiio_" + name);
  gt::io::writeImage(ours, img, half);
  gt::io::oiioImageio("for the test").writeImage(theirs, theirs, img, half);
  const Image a = gt::io::readImage(ours), b = gt::io::readImage(theirs);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.channelNames, b.channelNames);
  EXPECT_EQ(a.originX, b.originX);
  EXPECT_EQ(a.originY, b.originY);
  EXPECT_EQ(a.fullWidth, b.fullWidth);
  EXPECT_EQ(a.fullHeight, b.fullHeight);
  EXPECT_EQ(a.attributes, b.attributes);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    // Bits, not values: NaN must stay NaN in EXR.
    ASSERT_TRUE(a.pixels[i] == b.pixels[i] || (std::isnan(a.pixels[i]) && std::isnan(b.pixels[i])))
        << name << " value " << i << ": " << a.pixels[i] << " vs OpenImageIO's " << b.pixels[i];
  }
}

}  // namespace

TEST(ImageFiles, ExrMatchesOpenImageIOsWriter) {
  Image img = randomImage(37, 21, {"R", "G", "B", "A", "albedo.R", "depth.Z", "normal.X", "normal.Y", "normal.Z"},
                          -1e3f, 1e3f, 1);
  img.pixels[5] = std::numeric_limits<float>::quiet_NaN();
  img.pixels[6] = std::numeric_limits<float>::infinity();
  img.pixels[7] = 1e-42f;  // a float denormal
  img.attributes = {{"gabortrace:scene", "a \"quoted\" name"}, {"gabortrace:spp", "16"}};
  expectSameAsOpenImageIO(img, "multi.exr");
  expectSameAsOpenImageIO(img, "half.exr", /*half=*/true);  // Imath's rounding both ways
}

TEST(ImageFiles, ExrZipChunksMatchOpenImageIOsWriter) {
  // Random values do not compress, so the images above are stored chunk by chunk as
  // packed. This one has chunks (16 scanlines each) of smooth gradients, which libdeflate
  // compresses, one of random values, which it cannot, and a short last chunk; its
  // channels are not in name order, in which they are packed.
  const int w = 70, h = 53;
  Image img(w, h, {"R", "G", "B", "A", "depth.Z"});
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < img.channels; ++c) {
        const float smooth = c == 3 ? 1.0f : 0.01f * float(x) + 0.02f * float(y) + 0.1f * float(c);
        img.pixels[(std::size_t(y) * w + x) * img.channels + c] = (y >= 16 && y < 32) ? u(rng) : smooth;
      }
  expectSameAsOpenImageIO(img, "zip.exr");
  expectSameAsOpenImageIO(img, "zip_half.exr", /*half=*/true);
  gt::test::ScratchDir dir;
  gt::io::writeImage(dir.file("size.exr"), img);
  // Three of four chunks compressed: well under the packed pixels' 70 x 53 x 5 x 4 bytes.
  EXPECT_LT(std::filesystem::file_size(dir.file("size.exr")), std::uintmax_t(w) * h * 5 * 4 / 2);
}

TEST(ImageFiles, ExrPartKeepsItsWindowsAsOpenImageIODid) {
  Image part = randomImage(13, 7, {"R", "G", "B"}, 0.0f, 1.0f, 2);
  part.originX = 20, part.originY = 5, part.fullWidth = 64, part.fullHeight = 48;
  expectSameAsOpenImageIO(part, "part.exr");
}

TEST(ImageFiles, PngMatchesOpenImageIOsWriterForEveryChannelCount) {
  // Values past [0, 1] and NaN test the clamp; alpha tests the un-premultiplication
  // OpenImageIO's PNG writer did (colour divided by alpha, truncated).
  const std::vector<std::vector<std::string>> layouts = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  unsigned seed = 3;
  for (const auto& names : layouts) {
    Image img = randomImage(29, 17, names, -0.2f, 1.2f, seed++);
    img.pixels[1] = std::numeric_limits<float>::quiet_NaN();
    expectSameAsOpenImageIO(img, "c" + std::to_string(names.size()) + ".png");
  }
}

TEST(ImageFiles, DuplicateOrEmptyChannelNamesAreRefusedBeforeWriting) {
  gt::test::ScratchDir dir;
  EXPECT_THROW(gt::io::writeImage(dir.file("d.exr"), Image(2, 2, {"R", "R"})), gt::io::IoError);
  EXPECT_THROW(gt::io::writeImage(dir.file("e.exr"), Image(2, 2, {"R", ""})), gt::io::IoError);
  EXPECT_TRUE(dir.entries().empty());
}

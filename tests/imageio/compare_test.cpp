#include "imageio/compare.h"

#include <gtest/gtest.h>

#include <cmath>

using gt::io::Image;

TEST(CompareImages, IdenticalImagesHaveNoError) {
  Image a(8, 4, {"R", "G", "B"});
  for (std::size_t i = 0; i < a.pixels.size(); ++i) a.pixels[i] = float(i) / a.pixels.size();
  const auto d = gt::io::compareImages(a, a);
  EXPECT_EQ(d.rmse, 0.0);
  EXPECT_EQ(d.maxError, 0.0);
  EXPECT_TRUE(std::isinf(d.psnr));
}

TEST(CompareImages, OneDifferentValueIsLocatedAndMeasured) {
  Image a(8, 4, {"R", "G", "B"});
  Image b = a;
  b.at(5, 2, 1) = 0.25f;
  const auto d = gt::io::compareImages(a, b);
  EXPECT_NEAR(d.maxError, 0.25, 1e-7);
  EXPECT_EQ(d.maxX, 5);
  EXPECT_EQ(d.maxY, 2);
  EXPECT_EQ(d.maxChannel, 1);
  const double rmse = 0.25 / std::sqrt(8.0 * 4.0 * 3.0);  // over all values
  EXPECT_NEAR(d.rmse, rmse, 1e-6);
  EXPECT_NEAR(d.psnr, 20.0 * std::log10(1.0 / rmse), 1e-3);
}

TEST(CompareImages, ShapeMismatchThrows) {
  EXPECT_THROW(gt::io::compareImages(Image(4, 4, {"Y"}), Image(4, 5, {"Y"})), std::invalid_argument);
  EXPECT_THROW(gt::io::compareImages(Image(4, 4, {"Y"}), Image(4, 4, {"R", "G"})), std::invalid_argument);
}

// The picture value types of core/image.h: layout and validation. Their files are io's
// (tests/io/test_image_file.cpp).

#include <stdexcept>

#include <gtest/gtest.h>

#include <voxnav/core/image.h>

namespace voxnav {
namespace {

TEST(Image, AtAddressesRowMajorTopRowFirst) {
  Image im(4, 3, Rgb{1, 2, 3});
  EXPECT_EQ(im.pixels.size(), 12u);
  im.at(2, 1) = Rgb{9, 8, 7};
  EXPECT_EQ(im.pixels[2 + 4 * 1], (Rgb{9, 8, 7}));
  EXPECT_EQ(im.bytes()[3 * (2 + 4 * 1) + 0], 9);
  EXPECT_EQ(im.bytes()[3 * (2 + 4 * 1) + 2], 7);
  EXPECT_EQ(im.count(Rgb{1, 2, 3}), 11u);
}

TEST(Image, NegativeSizeIsRefused) { EXPECT_THROW(Image(-1, 5, Rgb{}), std::invalid_argument); }

TEST(GreyImage, AtAddressesRowMajorTopRowFirst) {
  GreyImage im(4, 3, 7);
  EXPECT_EQ(im.pixels.size(), 12u);
  im.at(2, 1) = 200;
  EXPECT_EQ(im.pixels[2 + 4 * 1], 200);
  EXPECT_FALSE(im.empty());
  EXPECT_TRUE(GreyImage().empty());
  EXPECT_THROW(GreyImage(3, -1), std::invalid_argument);
}

}  // namespace
}  // namespace voxnav

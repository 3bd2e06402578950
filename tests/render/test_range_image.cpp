// Range image pictures (size, colours, mirroring, validation). The data files are io's
// (tests/io/test_image_file.cpp).

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <voxnav/core/errors.h>
#include <voxnav/core/image.h>
#include <voxnav/render/range_image.h>

#include "../common/range_images.h"

namespace voxnav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

using test::at;
using test::filled;

}  // namespace

TEST(RangeImagePicture, DefaultWidthMagnifiesByAWholeFactor) {
  // 720 columns: twice, 1440 px of image; pixels keep the scanner's 0.5 x 0.5 degree aspect.
  RangeImage im = filled(301, 720, 3.0f);
  ScannerModel s = ScannerModel::demo();
  RangeImageView v;
  v.scanner = &s;
  v.maxRange = 6.0;
  const Image pic = renderRangeImage(im, v);
  const Rgb mid = mapColour(ColourMap::Turbo, 0.5);
  EXPECT_GE(pic.count(mid), 1440u * 602u);  // the image area, plus its share of the colour bar
  EXPECT_LT(pic.count(mid), 1440u * 602u + 2000u);
  EXPECT_GT(pic.width, 1440);
  // 3600 columns are reduced to 1800 px.
  const Image big = renderRangeImage(filled(10, 3600, 3.0f), RangeImageView{});
  EXPECT_GE(big.count(mapColour(ColourMap::Turbo, 1.0)), 1800u * 5u);
}

TEST(RangeImagePicture, NoReturnIsGreyAndAsSeenMirrors) {
  // Column 0 has returns (range = max: the top colour), the rest not.
  RangeImage im = filled(4, 10, kNaN);
  for (int r = 0; r < 4; ++r) at(im, r, 0) = 5.0f;
  RangeImageView v;
  v.width = 100;  // 10 px per beam
  const Image seen = renderRangeImage(im, v);
  v.asSeen = false;
  const Image data = renderRangeImage(im, v);
  const Rgb top = mapColour(ColourMap::Turbo, 1.0);
  EXPECT_GE(seen.count(kNoReturnGrey), 9u * 10u * 4u * 10u);
  // Where the coloured block lies: the left tenth of the image in data layout, the right in as-seen.
  auto meanX = [&](const Image& im2) {
    double sum = 0;
    std::size_t n = 0;
    for (int y = 0; y < im2.height; ++y) {
      for (int x = 0; x < im2.width; ++x) {
        const Rgb c = im2.at(x, y);
        // The block, not the colour bar below it: rows where grey pixels are also present.
        if (c == top && im2.at(im2.width / 2, y) == kNoReturnGrey) sum += x, ++n;
      }
    }
    return n ? sum / static_cast<double>(n) : -1.0;
  };
  EXPECT_GT(meanX(seen), seen.width * 0.6);
  EXPECT_GT(meanX(data), 0.0);
  EXPECT_LT(meanX(data), data.width * 0.4);
}

TEST(RangeImagePicture, BadInputsThrow) {
  RangeImage bad = filled(2, 2, 1.0f);
  bad.range.push_back(1.0f);
  EXPECT_THROW((void)renderRangeImage(bad), std::invalid_argument);
  EXPECT_THROW((void)renderRangeImage(RangeImage{}), std::invalid_argument);
  RangeImageView v;
  v.maxRange = -1.0;
  EXPECT_THROW((void)renderRangeImage(filled(2, 2, 1.0f), v), std::invalid_argument);
  v = RangeImageView{};
  v.width = -5;
  EXPECT_THROW((void)renderRangeImage(filled(2, 2, 1.0f), v), std::invalid_argument);
  // All beams without return is a valid picture.
  EXPECT_FALSE(renderRangeImage(filled(3, 3, kNaN)).empty());
}

}  // namespace voxnav

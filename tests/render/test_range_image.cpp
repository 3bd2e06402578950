// Range images: the 16-bit millimetre PNG (exact values, no-return, clamping, round trip) and the
// picture (size, colours, mirroring, validation).

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/render/image.h>
#include <voxnav/render/range_image.h>

#include "../common/temp_dir.h"

namespace voxnav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

RangeImage filled(int rows, int columns, float value) {
  RangeImage im;
  im.rows = rows;
  im.columns = columns;
  im.range.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns), value);
  return im;
}

float& at(RangeImage& im, int r, int c) {
  return im.range[static_cast<std::size_t>(r) * static_cast<std::size_t>(im.columns) + static_cast<std::size_t>(c)];
}

}  // namespace

TEST(RangePng16, MillimetresZeroForNoReturnAndClamping) {
  test::TempDir dir;
  RangeImage im = filled(2, 3, kNaN);
  at(im, 0, 0) = 1.2345f;    // rounds to 1235 mm
  at(im, 0, 1) = 65.535f;    // the largest value
  at(im, 0, 2) = 100.0f;     // clamped
  at(im, 1, 0) = 0.0001f;    // a return nearer than half a millimetre still reads as a return: 1
  at(im, 1, 1) = 0.0005f;    // 0.5 mm rounds up to 1
  const std::string path = dir.file("r.png");
  writeRangePng16(path, im);
  EXPECT_EQ(dir.entries(), 1u) << "no temporary file left";
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_16UC1);
  ASSERT_EQ(m.rows, 2);
  ASSERT_EQ(m.cols, 3);
  EXPECT_EQ(m.at<std::uint16_t>(0, 0), 1235);
  EXPECT_EQ(m.at<std::uint16_t>(0, 1), 65535);
  EXPECT_EQ(m.at<std::uint16_t>(0, 2), 65535);
  EXPECT_EQ(m.at<std::uint16_t>(1, 0), 1);
  EXPECT_EQ(m.at<std::uint16_t>(1, 1), 1);
  EXPECT_EQ(m.at<std::uint16_t>(1, 2), 0);
}

TEST(RangePng16, RoundTripIsWithinHalfAMillimetre) {
  test::TempDir dir;
  RangeImage im = filled(30, 40, kNaN);
  for (int r = 0; r < 30; ++r) {
    for (int c = 0; c < 40; ++c) {
      if ((r + c) % 7 != 0) at(im, r, c) = 0.3f + 0.0137f * static_cast<float>(r * 40 + c);
    }
  }
  writeRangePng16(dir.file("r.png"), im);
  const RangeImage back = readRangePng16(dir.file("r.png"));
  ASSERT_EQ(back.rows, 30);
  ASSERT_EQ(back.columns, 40);
  for (std::size_t i = 0; i < im.range.size(); ++i) {
    if (std::isnan(im.range[i])) {
      EXPECT_TRUE(std::isnan(back.range[i])) << i;
    } else {
      EXPECT_NEAR(back.range[i], im.range[i], 0.0005f + 1e-6f) << i;
    }
  }
}

TEST(RangeTiff, RoundTripIsExactAndKeepsNoReturnAsNaN) {
  test::TempDir dir;
  RangeImage im = filled(30, 40, kNaN);
  for (int r = 0; r < 30; ++r) {
    for (int c = 0; c < 40; ++c) {
      if ((r + c) % 5 != 0) at(im, r, c) = 0.3f + 0.0137f * static_cast<float>(r * 40 + c);
    }
  }
  writeRangeTiff(dir.file("r.tiff"), im);
  const RangeImage back = readRangeTiff(dir.file("r.tiff"));
  ASSERT_EQ(back.rows, 30);
  ASSERT_EQ(back.columns, 40);
  for (std::size_t i = 0; i < im.range.size(); ++i) {
    if (std::isnan(im.range[i])) EXPECT_TRUE(std::isnan(back.range[i])) << i;
    else EXPECT_EQ(back.range[i], im.range[i]) << i;
  }
  EXPECT_EQ(dir.entries(), 1u);  // no temporary file left
  EXPECT_THROW((void)readRangeTiff(dir.file("missing.tiff")), InputError);
  writeRangePng16(dir.file("r16.png"), im);
  EXPECT_THROW((void)readRangeTiff(dir.file("r16.png")), InputError);  // 16-bit, not float32
}

TEST(RangePng16, BadFilesAndImagesAreRefused) {
  test::TempDir dir;
  EXPECT_THROW((void)readRangePng16(dir.file("missing.png")), InputError);
  writePng(dir.file("rgb.png"), Image(4, 4, Rgb{1, 2, 3}));
  try {
    (void)readRangePng16(dir.file("rgb.png"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("rgb.png"));
  }
  RangeImage bad = filled(2, 2, 1.0f);
  bad.range.pop_back();
  EXPECT_THROW(writeRangePng16(dir.file("bad.png"), bad), std::invalid_argument);
  EXPECT_THROW(writeRangePng16(dir.file("empty.png"), RangeImage{}), std::invalid_argument);
  EXPECT_THROW(writeRangePng16(dir.file("nodir/r.png"), filled(2, 2, 1.0f)), std::runtime_error);
}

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

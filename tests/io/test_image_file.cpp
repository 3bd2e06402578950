// Image files through io: pictures (RGB and grey PNG) and range images (16-bit PNG, float32 TIFF)
// read back as written; every reader throws InputError naming the file; a failed write leaves
// nothing behind. (The WritePng, RangePng16 and RangeTiff tests moved here from tests/render with
// the code.)

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/io/image_file.h>

#include "../common/range_images.h"

#include "../common/temp_dir.h"

namespace voxnav::io {
namespace {

namespace fs = std::filesystem;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

using test::at;
using test::filled;

Image randomImage(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  Image im(w, h, Rgb{});
  for (Rgb& p : im.pixels) {
    p = Rgb{static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
            static_cast<std::uint8_t>(byte(rng))};
  }
  return im;
}

/// The message of the InputError `f` throws, checking that it names `file`.
template <typename F>
std::string inputErrorNaming(const std::string& file, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << file;
  return {};
}

}  // namespace

TEST(WritePng, ReadsBackWithTheSameSizeAndPixels) {
  test::TempDir dir;
  const Image im = randomImage(37, 23, 7);
  const fs::path file = dir.path() / "picture.png";
  writePng(file.string(), im);
  const cv::Mat back = cv::imread(file.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(back.empty());
  ASSERT_EQ(back.cols, 37);
  ASSERT_EQ(back.rows, 23);
  int differing = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const cv::Vec3b bgr = back.at<cv::Vec3b>(y, x);
      const Rgb& p = im.at(x, y);
      if (bgr[2] != p.r || bgr[1] != p.g || bgr[0] != p.b) ++differing;
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(dir.entries(), 1u) << "the temporary file must be gone";
}

TEST(WritePng, ReplacesAnExistingFile) {
  test::TempDir dir;
  const fs::path file = dir.path() / "picture.png";
  writePng(file.string(), randomImage(10, 10, 1));
  writePng(file.string(), randomImage(20, 5, 2));
  const cv::Mat back = cv::imread(file.string(), cv::IMREAD_COLOR);
  EXPECT_EQ(back.cols, 20);
  EXPECT_EQ(back.rows, 5);
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(WritePng, MissingDirectoryThrowsNamingThePathAndLeavesNoFile) {
  test::TempDir dir;
  const fs::path file = dir.path() / "no-such-dir" / "picture.png";
  try {
    writePng(file.string(), randomImage(8, 8, 3));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(dir.entries(), 0u) << "nothing may be left behind";
}

TEST(WritePng, EmptyImageIsRefused) {
  test::TempDir dir;
  EXPECT_THROW(writePng((dir.path() / "x.png").string(), Image()), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}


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


TEST(ReadImage, PngRoundTripIsExact) {
  test::TempDir dir;
  const Image im = randomImage(31, 17, 11);
  writePng(dir.file("c.png"), im);
  const Image back = readImage(dir.file("c.png"));
  ASSERT_EQ(back.width, 31);
  ASSERT_EQ(back.height, 17);
  EXPECT_TRUE(back.pixels == im.pixels);
}

TEST(ReadImage, AlphaIsCompositedOnWhiteAndGreyBecomesThreeEqualChannels) {
  test::TempDir dir;
  cv::Mat rgba(1, 3, CV_8UC4);
  rgba.at<cv::Vec4b>(0, 0) = {0, 0, 255, 255};  // BGRA: opaque red
  rgba.at<cv::Vec4b>(0, 1) = {0, 0, 0, 0};      // transparent: paper
  rgba.at<cv::Vec4b>(0, 2) = {0, 0, 0, 128};    // half black: (0 * 128 + 255 * 127 + 127) / 255 = 127
  ASSERT_TRUE(cv::imwrite(dir.file("a.png"), rgba));
  const Image im = readImage(dir.file("a.png"));
  EXPECT_EQ(im.at(0, 0), (Rgb{255, 0, 0}));
  EXPECT_EQ(im.at(1, 0), (Rgb{255, 255, 255}));
  EXPECT_EQ(im.at(2, 0), (Rgb{127, 127, 127}));
  writePng(dir.file("g.png"), GreyImage(2, 1, 77));
  EXPECT_EQ(readImage(dir.file("g.png")).at(1, 0), (Rgb{77, 77, 77}));
}

TEST(ReadGreyImage, GreyPngRoundTripIsExact) {
  test::TempDir dir;
  GreyImage im(23, 9, 0);
  for (std::size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = static_cast<std::uint8_t>(i * 37 % 256);
  writePng(dir.file("g.png"), im);
  EXPECT_EQ(dir.entries(), 1u) << "no temporary file left";
  const cv::Mat m = cv::imread(dir.file("g.png"), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(m.type(), CV_8UC1) << "a grey image is written as one channel";
  const GreyImage back = readGreyImage(dir.file("g.png"));
  ASSERT_EQ(back.width, 23);
  ASSERT_EQ(back.height, 9);
  EXPECT_EQ(back.pixels, im.pixels);
}

TEST(ReadGreyImage, ColourBecomesLuminanceAndANeutralGreyKeepsItsLevel) {
  test::TempDir dir;
  Image im(3, 1, Rgb{100, 100, 100});
  im.at(1, 0) = Rgb{255, 0, 0};   // 0.299 * 255 = 76.2
  im.at(2, 0) = Rgb{0, 0, 255};   // 0.114 * 255 = 29.1
  writePng(dir.file("c.png"), im);
  const GreyImage g = readGreyImage(dir.file("c.png"));
  EXPECT_EQ(g.at(0, 0), 100);
  EXPECT_EQ(g.at(1, 0), 76);
  EXPECT_EQ(g.at(2, 0), 29);
}

TEST(ImageReaders, MissingDirectoryOrCorruptFilesAreInputErrorsNamingTheFile) {
  test::TempDir dir;
  const std::string missing = dir.file("missing.png");
  EXPECT_EQ(inputErrorNaming(missing, [&] { (void)readImage(missing); }), missing + ": cannot open the image: no such file");
  EXPECT_EQ(inputErrorNaming(missing, [&] { (void)readGreyImage(missing); }), missing + ": cannot open the image: no such file");
  (void)inputErrorNaming(missing, [&] { (void)readRangePng16(missing); });
  (void)inputErrorNaming(missing, [&] { (void)readRangeTiff(missing); });
  const std::string junk = dir.file("junk.png");
  std::ofstream(junk, std::ios::binary) << "not a png at all";
  const std::string corrupt = junk + ": cannot read the image (not an image format OpenCV reads, or damaged)";
  EXPECT_EQ(inputErrorNaming(junk, [&] { (void)readImage(junk); }), corrupt);
  EXPECT_EQ(inputErrorNaming(junk, [&] { (void)readGreyImage(junk); }), corrupt);
  EXPECT_EQ(inputErrorNaming(junk, [&] { (void)readRangePng16(junk); }), corrupt);
  EXPECT_EQ(inputErrorNaming(junk, [&] { (void)readRangeTiff(junk); }), corrupt);
  const std::string sub = dir.file("sub.png");
  fs::create_directories(sub);
  EXPECT_EQ(inputErrorNaming(sub, [&] { (void)readGreyImage(sub); }), sub + ": cannot read the image: it is a directory");
}

TEST(WritePng, GreyImageIntoAMissingDirectoryLeavesNothing) {
  test::TempDir dir;
  EXPECT_THROW(writePng(dir.file("none/g.png"), GreyImage(4, 4, 0)), std::runtime_error);
  EXPECT_THROW(writePng(dir.file("e.png"), GreyImage()), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}

}  // namespace voxnav::io

namespace voxnav::io {

TEST(WritePng, CompressionLevelChangesTheSizeNotThePixels) {
  test::TempDir dir;
  GreyImage im(200, 100, 255);
  for (int r = 20; r < 80; ++r)
    for (int c = 30; c < 170; ++c) im.at(c, r) = static_cast<std::uint8_t>((r / 10) * 16);
  writePng(dir.file("fast.png"), im, 0);
  writePng(dir.file("small.png"), im, 9);
  EXPECT_LT(fs::file_size(dir.file("small.png")), fs::file_size(dir.file("fast.png")));
  EXPECT_EQ(readGreyImage(dir.file("small.png")).pixels, im.pixels);
  EXPECT_EQ(readGreyImage(dir.file("fast.png")).pixels, im.pixels);
  EXPECT_THROW(writePng(dir.file("bad.png"), im, 10), std::invalid_argument);
  EXPECT_THROW(writePng(dir.file("bad.png"), Image(2, 2, Rgb{}), -2), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 2u);
}

}  // namespace voxnav::io

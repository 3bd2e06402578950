// Image storage and PNG output: what is written reads back identical, and a failed write leaves
// nothing behind and names the path.

#include <atomic>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <voxnav/render/image.h>

namespace voxnav {
namespace {

namespace fs = std::filesystem;

// A fresh, empty directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> n{0};
    path_ = fs::temp_directory_path() /
            ("voxnav-render-test-" + std::to_string(std::random_device{}()) + "-" + std::to_string(n++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }

 private:
  fs::path path_;
};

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

TEST(WritePng, ReadsBackWithTheSameSizeAndPixels) {
  TempDir dir;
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
  TempDir dir;
  const fs::path file = dir.path() / "picture.png";
  writePng(file.string(), randomImage(10, 10, 1));
  writePng(file.string(), randomImage(20, 5, 2));
  const cv::Mat back = cv::imread(file.string(), cv::IMREAD_COLOR);
  EXPECT_EQ(back.cols, 20);
  EXPECT_EQ(back.rows, 5);
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(WritePng, MissingDirectoryThrowsNamingThePathAndLeavesNoFile) {
  TempDir dir;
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
  TempDir dir;
  EXPECT_THROW(writePng((dir.path() / "x.png").string(), Image()), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}

}  // namespace
}  // namespace voxnav

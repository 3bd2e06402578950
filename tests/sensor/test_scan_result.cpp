#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <voxnav/sensor/range_image_check.h>

namespace voxnav {
namespace {

RangeImage sized(int rows, int columns) {
  RangeImage im;
  im.rows = rows;
  im.columns = columns;
  im.range.assign(static_cast<std::size_t>(rows > 0 ? rows : 0) * static_cast<std::size_t>(columns > 0 ? columns : 0), 1.0f);
  return im;
}

std::string messageOf(const RangeImage& im) {
  try {
    requireConsistentRangeImage(im, "writer");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RangeImage, RequireConsistentNamesTheCallerAndTheSizes) {
  EXPECT_EQ(messageOf(sized(2, 3)), "");
  EXPECT_EQ(messageOf(sized(0, 3)), "writer: empty range image (0 x 3)");
  RangeImage bad = sized(2, 3);
  bad.range.pop_back();
  EXPECT_EQ(messageOf(bad), "writer: 5 ranges for 2 x 3 beams");
}

}  // namespace
}  // namespace voxnav

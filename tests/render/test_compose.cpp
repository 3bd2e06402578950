#include <gtest/gtest.h>

#include <stdexcept>

#include <voxnav/render/compose.h>

using namespace voxnav;

namespace {
const Rgb kRed{255, 0, 0};
const Rgb kBlue{0, 0, 255};
const Rgb kWhite{255, 255, 255};
}  // namespace

TEST(ComposeRows, TwoPanelsSideBySideWithGapsAround) {
  const Image a(3, 2, kRed), b(4, 5, kBlue);
  const Image out = composeRows({{&a, &b}}, 2);
  // 2 + 3 + 2 + 4 + 2 wide, 2 + 5 + 2 high.
  EXPECT_EQ(out.width, 13);
  EXPECT_EQ(out.height, 9);
  EXPECT_EQ(out.count(kRed), 6u);
  EXPECT_EQ(out.count(kBlue), 20u);
  EXPECT_EQ(out.count(kWhite), 13u * 9u - 26u);
  EXPECT_EQ(out.at(2, 2), kRed);    // a's top-left corner
  EXPECT_EQ(out.at(4, 3), kRed);    // a's bottom-right corner
  EXPECT_EQ(out.at(2, 4), kWhite);  // below a: the row is as high as b
  EXPECT_EQ(out.at(7, 2), kBlue);   // b starts after a and one gap
  EXPECT_EQ(out.at(10, 6), kBlue);
}

TEST(ComposeRows, RowsStackAndTheWidestRowSetsTheWidth) {
  const Image a(3, 2, kRed), b(4, 5, kBlue);
  const Image out = composeRows({{&a}, {&a, &b}}, 1, Rgb{0, 0, 0});
  EXPECT_EQ(out.width, 1 + 3 + 1 + 4 + 1);
  EXPECT_EQ(out.height, 1 + 2 + 1 + 5 + 1);
  EXPECT_EQ(out.at(1, 1), kRed);  // row 0
  EXPECT_EQ(out.at(1, 4), kRed);  // row 1 starts after row 0 and one gap
  EXPECT_EQ(out.at(5, 4), kBlue);
  EXPECT_EQ(out.at(5, 1), (Rgb{0, 0, 0}));  // right of the narrower row 0: background
  EXPECT_EQ(out.count(kRed), 12u);
}

TEST(ComposeRows, RejectsANegativeGapAndANullPanel) {
  const Image a(1, 1, kRed);
  EXPECT_THROW((void)composeRows({{&a}}, -1), std::invalid_argument);
  EXPECT_THROW((void)composeRows({{&a, nullptr}}), std::invalid_argument);
}

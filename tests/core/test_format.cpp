#include <gtest/gtest.h>

#include <voxnav/core/format.h>

using namespace voxnav;

TEST(Formatted, PrintsOneNumberWithTheGivenFormat) {
  EXPECT_EQ(formatted("%.2f", 3.14159), "3.14");
  EXPECT_EQ(formatted("%+.2f", 0.5), "+0.50");
  EXPECT_EQ(formatted("%g", 0.2), "0.2");
}

TEST(WithThousandsSeparators, GroupsDigitsInThrees) {
  EXPECT_EQ(withThousandsSeparators(0), "0");
  EXPECT_EQ(withThousandsSeparators(999), "999");
  EXPECT_EQ(withThousandsSeparators(1000), "1,000");
  EXPECT_EQ(withThousandsSeparators(1234567), "1,234,567");
}

#include <gtest/gtest.h>

#include <cmath>

#include <voxnav/pipeline/scan_pictures.h>

using namespace voxnav;

namespace {

/// A 3-beam scan: two returns (at 2.2 m and 4.5 m) and one beam without.
ScanResult threeBeams() {
  ScanResult r;
  r.station.name = "s1";
  r.station.pose.position = {0, 0, 1.5};
  r.image.columns = 3;
  r.image.rows = 1;
  r.image.range = {2.2f, NAN, 4.5f};
  r.points = {{2.2f, 0, 1.5f}, {NAN, NAN, NAN}, {0, 4.5f, 1.5f}};
  r.beams = 3;
  r.hits = 2;
  return r;
}

}  // namespace

TEST(LabelledReturns, KeepsTheFinitePointsWithTheirStation) {
  pipeline::LabelledReturns all;
  all.add(threeBeams(), 1, "s1");
  all.add(threeBeams(), 2, "s2");
  ASSERT_EQ(all.points.size(), 4u);
  EXPECT_EQ(all.station, (std::vector<std::uint32_t>{1, 1, 2, 2}));
  EXPECT_EQ(all.names.at(2), "s2");
}

TEST(LabelledReturns, AStrideKeepsEveryStrideThReturnAcrossScans) {
  pipeline::LabelledReturns some;
  some.stride = 3;
  for (std::uint32_t k = 1; k <= 3; ++k) some.add(threeBeams(), k, "s");  // returns 0..5: 0 and 3 kept
  EXPECT_EQ(some.total, 6u);
  ASSERT_EQ(some.points.size(), 2u);
  EXPECT_EQ(some.station, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(some.points[1], Eigen::Vector3f(0, 4.5f, 1.5f)) << "return 3 is the second of scan 2";
  EXPECT_EQ(pipeline::LabelledReturns::strideFor(pipeline::kMaxPicturePoints), 1u);
  EXPECT_EQ(pipeline::LabelledReturns::strideFor(pipeline::kMaxPicturePoints + 1), 2u);
}

TEST(RangeScale, IsTheLongestRangeRoundedUpOrOneWithoutReturns) {
  EXPECT_EQ(pipeline::rangeScale(threeBeams().image), 5.0);
  RangeImage none;
  none.range = {NAN, NAN};
  EXPECT_EQ(pipeline::rangeScale(none), 1.0);
}

TEST(ScanPointView, DrawsAPictureOfTheReturns) {
  const ScanResult r = threeBeams();
  const Image im = pipeline::scanPointView(r, 5.0, Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 3)));
  EXPECT_FALSE(im.empty());
}

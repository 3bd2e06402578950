#include <gtest/gtest.h>

#include <stdexcept>

#include <voxnav/core/grid_geometry.h>

using voxnav::GridGeometry;

namespace {
GridGeometry sample() { return GridGeometry({4, 3, 2}, {1.0, -2.0, 0.5}, 0.25); }
}  // namespace

TEST(GridGeometry, IndexIsXFastestAndCoordsInvertsIt) {
  const GridGeometry g = sample();
  EXPECT_EQ(g.voxelCount(), 24u);
  EXPECT_EQ(g.index(0, 0, 0), 0u);
  EXPECT_EQ(g.index(1, 0, 0), 1u);
  EXPECT_EQ(g.index(0, 1, 0), 4u);
  EXPECT_EQ(g.index(0, 0, 1), 12u);
  EXPECT_EQ(g.index(3, 2, 1), 23u);
  for (std::size_t i = 0; i < g.voxelCount(); ++i) EXPECT_EQ(g.index(g.coords(i)), i);
}

TEST(GridGeometry, ContainsIsFalseOneVoxelPastEachEdge) {
  const GridGeometry g = sample();
  EXPECT_TRUE(g.contains(0, 0, 0));
  EXPECT_TRUE(g.contains(3, 2, 1));
  EXPECT_FALSE(g.contains(-1, 0, 0));
  EXPECT_FALSE(g.contains(0, -1, 0));
  EXPECT_FALSE(g.contains(0, 0, -1));
  EXPECT_FALSE(g.contains(4, 0, 0));
  EXPECT_FALSE(g.contains(0, 3, 0));
  EXPECT_FALSE(g.contains(0, 0, 2));
}

TEST(GridGeometry, CenterIsHalfAVoxelFromTheCorner) {
  const GridGeometry g = sample();
  const Eigen::Vector3d c = g.center({0, 0, 0});
  EXPECT_DOUBLE_EQ(c.x(), 1.125);
  EXPECT_DOUBLE_EQ(c.y(), -1.875);
  EXPECT_DOUBLE_EQ(c.z(), 0.625);
  const Eigen::Vector3d far = g.center({3, 2, 1});
  EXPECT_DOUBLE_EQ(far.x(), 1.875);
  EXPECT_DOUBLE_EQ(far.y(), -1.375);
  EXPECT_DOUBLE_EQ(far.z(), 0.875);
  EXPECT_DOUBLE_EQ(g.maxCorner().x(), 2.0);
  EXPECT_DOUBLE_EQ(g.maxCorner().y(), -1.25);
  EXPECT_DOUBLE_EQ(g.maxCorner().z(), 1.0);
}

TEST(GridGeometry, VoxelOfFloorsAndAPointOnAFaceBelongsToTheVoxelAbove) {
  const GridGeometry g = sample();
  EXPECT_EQ(g.voxelOf(g.center({2, 1, 1})), Eigen::Vector3i(2, 1, 1));
  EXPECT_EQ(g.voxelOf({1.0, -2.0, 0.5}), Eigen::Vector3i(0, 0, 0));   // the origin corner
  EXPECT_EQ(g.voxelOf({1.25, -2.0, 0.5}), Eigen::Vector3i(1, 0, 0));  // on the face x = 1.25
  EXPECT_EQ(g.voxelOf({0.999, -2.001, 0.499}), Eigen::Vector3i(-1, -1, -1));
  EXPECT_EQ(g.voxelOf(g.maxCorner()), Eigen::Vector3i(4, 3, 2));  // the far corner is outside
  EXPECT_FALSE(g.contains(g.voxelOf(g.maxCorner())));
  EXPECT_EQ(g.clampedVoxelOf({100.0, -100.0, 0.6}), Eigen::Vector3i(3, 0, 0));
}

TEST(GridGeometry, MetresToVoxelsRoundsToNearest) {
  const GridGeometry g({1, 1, 1}, {0, 0, 0}, 0.05);
  EXPECT_EQ(g.metresToVoxels(1.80), 36);
  EXPECT_EQ(g.metresToVoxels(0.25), 5);
  EXPECT_EQ(g.metresToVoxels(0.30), 6);
  EXPECT_EQ(g.metresToVoxels(0.024), 0);
  EXPECT_EQ(g.metresToVoxels(0.025), 1);
  EXPECT_THROW((void)g.metresToVoxels(-0.1), std::invalid_argument);
}

TEST(GridGeometry, InvalidGeometryIsRejectedByName) {
  GridGeometry g = sample();
  g.voxelSize = -1.0;
  EXPECT_FALSE(g.valid());
  try {
    g.validate("Caller");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Caller"), std::string::npos);
  }
}

#include <gtest/gtest.h>

#include <voxnav/core/point_set.h>

using namespace voxnav;

TEST(PointSet, BoundingGeometryIsAlignedAndPadded) {
  const PointSet pts = {{0.01f, 0.01f, 0.01f}, {0.49f, 0.26f, 0.11f}};
  const GridGeometry g = boundingGeometry(pts, 0.1, 1);
  EXPECT_NEAR(g.origin.x(), -0.1, 1e-12);
  EXPECT_EQ(g.dims, Eigen::Vector3i(7, 5, 4));  // voxels 0..4 / 0..2 / 0..1 plus one each side
  const VoxelModel m = voxelizePoints(pts, g);
  EXPECT_EQ(m.count(kHard), 2u);
  EXPECT_EQ(m.at(1, 1, 1), kHard);
  EXPECT_EQ(m.at(5, 3, 2), kHard);
  EXPECT_EQ(voxelCenters(m, kHard).size(), 2u);
}

TEST(PointSet, PointsOutsideTheGridAreCounted) {
  const GridGeometry g({2, 2, 2}, {0, 0, 0}, 1.0);
  std::size_t outside = 0;
  const VoxelModel m = voxelizePoints({{0.5f, 0.5f, 0.5f}, {5.f, 0.f, 0.f}}, g, &outside);
  EXPECT_EQ(outside, 1u);
  EXPECT_EQ(m.count(kHard), 1u);
}

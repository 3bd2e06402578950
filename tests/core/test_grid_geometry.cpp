#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <voxnav/core/errors.h>
#include <voxnav/core/grid_geometry.h>

using voxnav::GridGeometry;
using voxnav::MemoryLimitError;
using voxnav::checkedGridDims;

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

// Sizes from data in 64 bits (issue 15): absurd bounds are a MemoryLimitError with the size they
// need, before anything is allocated, never an int that wraps.

TEST(GridGeometry, FromBoundsPutsTheBoundsOnTheVoxelLattice) {
  const GridGeometry g = GridGeometry::fromBounds({0.12, -0.03, 0.0}, {1.0, 0.5, 0.26}, 0.1, 1, "test");
  // x: voxels 1..10 (0.12 -> 1, 1.0 -> 10), padded: 0..11 => origin 0, 12 voxels.
  EXPECT_EQ(g.dims, Eigen::Vector3i(12, 9, 5));
  EXPECT_TRUE(g.origin.isApprox(Eigen::Vector3d(0.0, -0.2, -0.1))) << g.origin.transpose();
  EXPECT_DOUBLE_EQ(g.voxelSize, 0.1);
}

TEST(GridGeometry, AbsurdBoundsAreAMemoryLimitNamingTheAxis) {
  // 2^32 m at 5 cm: 8.6e10 voxels along x, more than an int indexes.
  try {
    (void)GridGeometry::fromBounds({0, 0, 0}, {4294967296.0, 0, 0}, 0.05, 0, "the scans");
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    EXPECT_NE(std::string(e.what()).find("the scans: a grid of 8.58993e+10 x 1 x 1 voxels (more than 2147483647 along x)"),
              std::string::npos)
        << e.what();
  }
  // 1e308 / 0.05 is infinite in double: still a MemoryLimitError, with the largest size.
  try {
    (void)GridGeometry::fromBounds({-1e308, 0, 0}, {1e308, 1, 1}, 0.05, 0, "the scans");
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    EXPECT_EQ(e.requestedBytes(), std::numeric_limits<std::size_t>::max());
    EXPECT_NE(std::string(e.what()).find("(more than 2147483647 along x) needs more than 16.00 EB, more than the memory limit"), std::string::npos) << e.what();
  }
  // Within int but over the budget: the bytes it needs, at once.
  try {
    (void)checkedGridDims({100000, 100000, 1000}, "a big grid", 4);
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    EXPECT_EQ(e.requestedBytes(), std::size_t{40000000000000});
  }
  EXPECT_EQ(checkedGridDims({3, 4, 5}, "small"), Eigen::Vector3i(3, 4, 5));
  EXPECT_THROW((void)checkedGridDims({3, std::nan(""), 5}, "nan"), std::invalid_argument);
  EXPECT_THROW((void)GridGeometry::fromBounds({0, 0, 0}, {std::numeric_limits<double>::infinity(), 1, 1}, 0.05, 0, "inf"),
               std::invalid_argument);
}

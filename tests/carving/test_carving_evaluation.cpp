// evaluateCarving: counts a carved model against its truth, on worlds small enough to count by hand.

#include <voxnav/carving/carving_evaluation.h>

#include <gtest/gtest.h>

namespace voxnav {
namespace {

TEST(CarvingEvaluation, CountsSurfaceObservedAirRecoveredAndErrors) {
  // A 5 x 1 x 1 row: truth hard hard air air hard; voxel 0 is hidden behind voxel 1.
  const GridGeometry g(Eigen::Vector3i(5, 1, 1), Eigen::Vector3d::Zero(), 1.0);
  VoxelModel truth(g, kAir);
  truth.at(0, 0, 0) = kHard;
  truth.at(1, 0, 0) = kHard;
  truth.at(4, 0, 0) = kHard;
  VoxelModel carved(g, kUnknown);
  carved.at(1, 0, 0) = kCarvedHard;   // surface, observed
  carved.at(2, 0, 0) = kTransparent;  // air, recovered
  carved.at(3, 0, 0) = kCarvedHard;   // air carved hard: an error
  carved.at(4, 0, 0) = kTransparent;  // surface carved transparent: an error (but near a hard voxel)
  const CarvingEvaluation ev = evaluateCarving(carved, truth);
  EXPECT_EQ(ev.truthHard, 3u);
  EXPECT_EQ(ev.truthAir, 2u);
  EXPECT_EQ(ev.truthSurface, 2u);  // voxels 1 and 4; voxel 0 has no air neighbour in the grid
  EXPECT_EQ(ev.surfaceObserved, 1u);
  EXPECT_EQ(ev.surfaceNearHard, 2u);
  EXPECT_EQ(ev.airTransparent, 1u);
  EXPECT_EQ(ev.airHard, 1u);
  EXPECT_EQ(ev.hardTransparent, 1u);
  EXPECT_EQ(ev.carved.hard, 2u);
  EXPECT_EQ(ev.carved.unknown, 1u);
  EXPECT_DOUBLE_EQ(ev.surfaceObservedFraction(), 0.5);
  EXPECT_DOUBLE_EQ(ev.airRecoveredFraction(), 0.5);
  EXPECT_DOUBLE_EQ(ev.hardPrecision(), 0.5);
}

TEST(CarvingEvaluation, DifferentGridsAreRefused) {
  const VoxelModel a(GridGeometry(Eigen::Vector3i(2, 2, 2), Eigen::Vector3d::Zero(), 1.0), kAir);
  const VoxelModel b(GridGeometry(Eigen::Vector3i(2, 2, 3), Eigen::Vector3d::Zero(), 1.0), kAir);
  EXPECT_THROW((void)evaluateCarving(a, b), std::invalid_argument);
}

}  // namespace
}  // namespace voxnav

#include <gtest/gtest.h>

#include "boxes.h"

#include <voxnav/navigation/label_grids.h>

using namespace voxnav;
using voxnav::test::box;
using voxnav::test::kS;

namespace {



/// A 20 x 10 voxel slab; with `wall`, a wall up to the grid's top at x = 10 splits it into a
/// room of 10 x 10 floor voxels (west) and one of 9 x 10 (east).
std::shared_ptr<const VoxelModel> slab(bool wall) {
  auto m = std::make_shared<VoxelModel>(GridGeometry({20, 10, 10}, {0, 0, 0}, kS), kAir);
  box(*m, {0, 0, 0}, {20, 10, 1});
  if (wall) box(*m, {10, 0, 1}, {11, 10, 10});
  return m;
}

/// The paper's air-layer navigation (a 2-voxel layer above every hard voxel), the largest kept.
std::shared_ptr<NavigableSpaceResult> navigate(const std::shared_ptr<const VoxelModel>& m) {
  NavigableSpace nav;
  nav.setInputGrid(m);
  nav.setMode(NavigableSpace::Mode::AirLayer);
  Actor a;
  a.maxStep = 0.0;
  a.layerThickness = 2 * kS;
  nav.setActor(a);
  nav.keepLargest();
  auto r = std::make_shared<NavigableSpaceResult>();
  nav.compute(*r);
  return r;
}

}  // namespace

TEST(NavigableLabels, FloorMarksTheKeptRoomsFloorOneAndTheOtherRoomsFloorTwo) {
  const auto space = navigate(slab(true));
  ASSERT_EQ(space->floorVoxels, 100u);
  const DenseGrid<std::uint32_t> labels = navigableLabels(*space, NavigableVoxels::Floor);
  EXPECT_EQ(labels.geometry().dims, space->geometry.dims);
  EXPECT_EQ(labels.count(1u), 100u);  // the west room's 10 x 10 floor
  EXPECT_EQ(labels.count(2u), 90u);   // the east room's 9 x 10 floor, rejected
  EXPECT_EQ(labels.count(0u), labels.size() - 190u);
}

TEST(NavigableLabels, FloorAndLayerMarksEveryVoxelOfTheKeptAndRejectedComponents) {
  const auto space = navigate(slab(true));
  const DenseGrid<std::uint32_t> labels = navigableLabels(*space, NavigableVoxels::FloorAndLayer);
  EXPECT_EQ(labels.count(1u), space->space.voxelCount());
  EXPECT_EQ(labels.count(2u), space->rejected.voxelCount());
  EXPECT_GT(labels.count(1u), 100u);  // the layer above the floor too
  EXPECT_GT(labels.count(2u), 90u);
}

TEST(NearestExitLabels, SplitsASymmetricFloorBetweenItsTwoEndsAndAgreesWithDenseNearestExit) {
  const auto space = navigate(slab(false));
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(Eigen::Vector3d(0.5 * kS, 5 * kS, kS), "west");
  df.addExit(Eigen::Vector3d(19.5 * kS, 5 * kS, kS), "east");
  auto field = std::make_shared<DistanceFieldResult>();
  df.compute(*field);
  ASSERT_EQ(field->unreachable, 0u);
  const DenseGrid<std::uint32_t> labels = nearestExitLabels(*field);
  // Mirror-symmetric world, exits on the mirror's two sides, no ties (x = 9.5 is no voxel).
  EXPECT_EQ(labels.count(1u), field->reachable / 2);
  EXPECT_EQ(labels.count(2u), field->reachable / 2);
  for (const Eigen::Vector3i& v : space->floor()) {
    EXPECT_EQ(labels.at(v.x(), v.y(), v.z()), v.x() < 10 ? 1u : 2u);
  }
  const DenseGrid<std::uint16_t> dense = field->denseNearestExit();
  for (std::size_t i = 0; i < labels.size(); ++i) ASSERT_EQ(labels[i], dense[i]);
}

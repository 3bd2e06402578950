// Navigation on carved (three-class) models: unknown blocks like hard, floors must be observed
// hard; route reliability; floor agreement between two results.

#include <gtest/gtest.h>

#include "boxes.h"

#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>

using namespace voxnav;
using voxnav::test::box;
using voxnav::test::kS;

namespace {


/// A carved corridor 40 x 12 voxels: a hard floor at z = 0 with transparent air above it up to
/// z = 49, unknown elsewhere; `unknownFrom` marks columns x >= unknownFrom at y <= 1 unknown in the
/// layer (a strip of unobserved space along one side).
VoxelModel carvedCorridor(int unknownFrom = 100) {
  VoxelModel m(GridGeometry({40, 12, 50}, {0, 0, 0}, kS), kUnknown);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 40; ++x) {
      m.at(x, y, 0) = kCarvedHard;
      for (int z = 1; z < 50; ++z) m.at(x, y, z) = (x >= unknownFrom && y <= 1) ? kUnknown : kTransparent;
    }
  return m;
}

NavigableSpaceResult navigate(const VoxelModel& m, ClassScheme scheme) {
  NavigableSpace nav;
  nav.setInputGrid(std::make_shared<VoxelModel>(m.clone()), scheme);
  Actor a = Actor::pedestrian();
  a.clearance = 0.05;  // one voxel
  nav.setActor(a);
  NavigableSpaceResult r;
  nav.compute(r);
  return r;
}

}  // namespace

TEST(CarvedNavigation, UnknownSpaceBlocksLikeHard) {
  const NavigableSpaceResult open = navigate(carvedCorridor(), ClassScheme::Carved);
  // The clearance of one voxel keeps the actor one voxel from the unknown sides (y = -1 and 12 are
  // outside the grid, which blocks in a carved model): 40 x 10 floor voxels minus the ends.
  const NavigableSpaceResult strip = navigate(carvedCorridor(20), ClassScheme::Carved);
  EXPECT_GT(open.floorVoxels, 0u);
  EXPECT_LT(strip.floorVoxels, open.floorVoxels);
  // Where y <= 1 is unknown from x = 20 on, the floor at y = 1 and y = 2 (within one voxel) is gone.
  for (int x = 22; x < 38; ++x) {
    EXPECT_FALSE(strip.isFloor(x, 1, 0)) << x;
    EXPECT_FALSE(strip.isFloor(x, 2, 0)) << x;
    EXPECT_TRUE(strip.isFloor(x, 5, 0)) << x;
  }
}

TEST(CarvedNavigation, CompareFloorsCountsCommonVoxels) {
  const NavigableSpaceResult open = navigate(carvedCorridor(), ClassScheme::Carved);
  const NavigableSpaceResult strip = navigate(carvedCorridor(20), ClassScheme::Carved);
  const FloorAgreement a = compareFloors(strip, open);
  EXPECT_EQ(a.found, strip.floorVoxels);
  EXPECT_EQ(a.truth, open.floorVoxels);
  EXPECT_EQ(a.common, strip.floorVoxels);  // the strip's floor is a subset of the open corridor's
  EXPECT_DOUBLE_EQ(a.precision(), 1.0);
  EXPECT_DOUBLE_EQ(a.recall(), static_cast<double>(strip.floorVoxels) / static_cast<double>(open.floorVoxels));
  EXPECT_DOUBLE_EQ(a.iou(), a.recall());
  const FloorAgreement self = compareFloors(open, open);
  EXPECT_DOUBLE_EQ(self.iou(), 1.0);
}

TEST(RouteReliability, CountsRouteVoxelsNextToUnknownSpace) {
  const VoxelModel m = carvedCorridor(20);
  Route r;
  for (int x = 5; x < 35; ++x) r.voxels.emplace_back(x, 3, 1);  // a straight route at y = 3, z = 1
  // y = 3 borders y = 2 (transparent) only; no unknown beside or above: reliable.
  EXPECT_EQ(routeReliability(r, m).borderUnknown, 0u);
  Route side;
  for (int x = 5; x < 35; ++x) side.voxels.emplace_back(x, 2, 1);  // next to the unknown strip from x = 19
  const RouteReliability rel = routeReliability(side, m);
  EXPECT_EQ(rel.voxels, 30u);
  EXPECT_EQ(rel.borderUnknown, 35u - 19u);  // x = 19 .. 34 have an unknown neighbour at y = 1, x >= 20
  EXPECT_DOUBLE_EQ(rel.fraction(), 16.0 / 30.0);
  Route onFloor;
  onFloor.voxels.emplace_back(10, 6, 0);  // the hard floor voxel: its feet voxel is (10, 6, 1)
  EXPECT_EQ(routeReliability(onFloor, m).borderUnknown, 0u);  // the unknown slab below does not count
  Route underCeiling;
  underCeiling.voxels.emplace_back(10, 6, 49);  // z = 50 is outside the grid: unknown
  EXPECT_EQ(routeReliability(underCeiling, m).borderUnknown, 1u);
}

// Behaviour of the installed voxnav library, seen from another project: worlds of a few boxes,
// each checked against the number its geometry implies.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include <voxnav/carving/three_class_carver.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>

namespace {

constexpr double kVoxel = 0.05;  // 5 cm: the pedestrian's disk has a radius of 4.5 voxels

/// A closed box room: a floor slab at z = 0 and one-voxel walls around a grid of nx x ny x 50
/// voxels (2.5 m; the walls reach the grid's top, so their tops are no floor).
std::shared_ptr<voxnav::VoxelModel> boxRoom(int nx, int ny) {
  auto m = std::make_shared<voxnav::VoxelModel>(voxnav::GridGeometry({nx, ny, 50}, {0, 0, 0}, kVoxel), voxnav::kAir);
  for (int z = 0; z < 50; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (z == 0 || x == 0 || y == 0 || x == nx - 1 || y == ny - 1) m->at(x, y, z) = voxnav::kHard;
      }
  return m;
}

std::shared_ptr<voxnav::NavigableSpaceResult> navigate(const std::shared_ptr<const voxnav::VoxelModel>& model) {
  voxnav::NavigableSpace nav;
  nav.setInputGrid(model);
  auto r = std::make_shared<voxnav::NavigableSpaceResult>();
  nav.compute(*r);
  return r;
}

TEST(InstalledVoxnav, BoxRoomFloorKeepsTheActorsClearanceFromTheWalls) {
  // Interior floor voxels x, y in [1, n-2]; a wall voxel within 4 voxels (the disk's radius 4.5)
  // enters the cylinder above the stick, so x, y in [5, n-6]: (50 - 10) x (40 - 10) voxels.
  const auto r = navigate(boxRoom(50, 40));
  EXPECT_EQ(r->floorVoxels, 40u * 30u);
  EXPECT_NEAR(r->floorArea(), 40 * 30 * kVoxel * kVoxel, 1e-9);  // 3.0 m2
  EXPECT_TRUE(r->isFloor(5, 5, 0));
  EXPECT_FALSE(r->isFloor(4, 5, 0));
  ASSERT_EQ(r->storeys().size(), 1u);
  EXPECT_NEAR(r->storeys().front().floorZ, kVoxel, 1e-9);  // the top of the floor voxels
}

TEST(InstalledVoxnav, WalkingDistanceAlongAStraightRowIsItsLength) {
  // The exit at floor voxel (5, 20, 0); the floor voxel (44, 20, 0) is 39 axial steps away.
  const auto space = navigate(boxRoom(50, 40));
  voxnav::DistanceField field;
  field.setInputSpace(space);
  field.addExit(space->geometry.center({5, 20, 0}), "door");
  voxnav::DistanceFieldResult d;
  field.compute(d);
  EXPECT_EQ(d.unreachable, 0u);
  EXPECT_NEAR(d.at(5, 20, 0), 0.0, 1e-6);
  EXPECT_NEAR(d.at(44, 20, 0), 39 * kVoxel, 1e-5);
}

TEST(InstalledVoxnav, OneCarvedBeamMakesTheCrossedVoxelsTransparentAndItsEndHard) {
  // A beam along x at y = z = 1.5 m from x = 0.5 to x = 5.5 m, in a 10 x 4 x 4 grid of 1 m voxels.
  auto scan = std::make_shared<voxnav::ScanCloud>();
  scan->pose.position = Eigen::Vector3d(0.5, 1.5, 1.5);
  scan->points.push_back(Eigen::Vector3f(5.5f, 1.5f, 1.5f));
  voxnav::ThreeClassCarver carver;
  carver.setGeometry(voxnav::GridGeometry({10, 4, 4}, {0, 0, 0}, 1.0));
  carver.setInputScans({scan});
  voxnav::CarvedModel c;
  carver.compute(c);
  const voxnav::ClassCounts n = voxnav::countClasses(c.model);
  EXPECT_EQ(n.transparent, 5u);
  EXPECT_EQ(n.hard, 1u);
  EXPECT_EQ(n.unknown, 160u - 6u);
  EXPECT_EQ(c.model.at(5, 1, 1), voxnav::kCarvedHard);
}

}  // namespace

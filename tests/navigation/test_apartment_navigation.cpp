#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/routes.h>

using namespace voxnav;

namespace {
std::shared_ptr<const VoxelModel> apartment() {
  static const auto m = std::make_shared<const VoxelModel>(
      rasterizeBoxes(evaluateBoxScriptFile(std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes", io::tryReadTextFile)));
  return m;
}

std::shared_ptr<NavigableSpaceResult> navigate(const Actor& actor) {
  NavigableSpace nav;
  nav.setInputGrid(apartment());
  nav.setActor(actor);
  auto r = std::make_shared<NavigableSpaceResult>();
  nav.compute(*r);
  return r;
}

const Eigen::Vector3d kEntrance{10.125, 5.125, 0.10};  // datasets/apartment/README.md
}  // namespace

TEST(ApartmentNavigation, ThePedestrianReachesBothStoreysByTheStairs) {
  const auto space = navigate(Actor::pedestrian());
  const auto storeys = space->storeys();
  ASSERT_EQ(storeys.size(), 3u);  // ground, upper, and the stairs between them
  EXPECT_NEAR(storeys[0].floorZ, 0.10, 1e-9);
  EXPECT_NEAR(storeys[1].floorZ, 2.50, 1e-9);
  EXPECT_TRUE(std::isnan(storeys[2].floorZ));
  // Every one of the 12 treads (0.30 .. 2.30 m for steps 1..11) carries navigable floor.
  std::size_t treads = 0;
  for (int k = 1; k <= 11; ++k) {
    const int z = 1 + 4 * k;  // top voxel of step k
    const int x = 92 - 5 * (k - 1) - 3;
    treads += space->isFloor(x, 120, z) ? 1 : 0;
  }
  EXPECT_EQ(treads, 11u);
  // Pinned when measured (docs/benchmarks.md): a change in the kernel or the model shows here.
  EXPECT_EQ(space->floorVoxels, 47023u);
}

TEST(ApartmentNavigation, AWheelchairStaysOnTheGroundFloor) {
  const auto space = navigate(Actor::wheelchair());
  for (const auto& v : space->floor()) ASSERT_LT(v.z(), 10) << "wheelchair floor above the ground floor";
  EXPECT_GT(space->floorArea(), 30.0);
}

TEST(ApartmentNavigation, TwentyRandomRoutesAllReachTheEntrance) {
  auto space = navigate(Actor::pedestrian());
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(kEntrance, "entrance");
  auto field = std::make_shared<DistanceFieldResult>();
  df.compute(*field);
  EXPECT_EQ(field->unreachable, 0u);  // one component: everything navigable reaches the entrance
  EXPECT_EQ(field->exitVoxels[0], Eigen::Vector3i(202, 102, 1));
  RoutePlanner rp;
  rp.setInputField(field);
  for (const Route& r : rp.routes(rp.randomSources(20, 1))) {
    ASSERT_TRUE(r.reached);
    EXPECT_EQ(r.exit, 0);
    // The field's distance is a path length through the space: the route is at least as long as
    // the straight line and the chamfer metric stays within 10% of the descent's length.
    EXPECT_GE(r.smoothedLength + 1e-9, (r.points.front() - r.points.back()).norm());
    EXPECT_NEAR(r.fieldDistance, r.length, 0.10 * r.length + 0.1);
  }
}

#include <gtest/gtest.h>

#include <voxnav/pipeline/carving_study.h>

#include <cmath>
#include <limits>

#include "worlds.h"

using namespace voxnav;

namespace {

/// The room as a perfect carving: the slab hard, the air transparent.
VoxelModel carvedRoom(bool observed) {
  VoxelModel m(GridGeometry({40, 20, 27}, {0, 0, 0}, test::kVoxel), observed ? kTransparent : kUnknown);
  test::box(m, {0, 0, 0}, {40, 20, 1}, kCarvedHard);
  return m;
}

pipeline::NavigationSettings exitWest() {
  pipeline::NavigationSettings s;
  s.exits = {{{0.45, 1.0, 0.1}, "west"}};
  s.seedPoint = s.exits[0].position;
  return s;
}

}  // namespace

TEST(CompareWithTruth, APerfectCarvingLosesOnlyTheClearanceFromTheUnknownOutside) {
  const VoxelModel truth = test::room();
  const pipeline::TruthComparison c = pipeline::compareWithTruth(carvedRoom(true), truth);
  ASSERT_TRUE(c.carvedSpace && c.truthSpace);
  // Outside the grid is air for a model but unknown (blocking) for a carved model, so the
  // pedestrian keeps its 0.20 m clearance from the carved room's open sides: 36 x 16 of 40 x 20.
  EXPECT_EQ(c.truthSpace->floorVoxels, 800u);
  EXPECT_EQ(c.carvedSpace->floorVoxels, 576u);
  EXPECT_EQ(c.floors.common, 576u);
  EXPECT_DOUBLE_EQ(c.floors.iou(), 0.72);
  EXPECT_DOUBLE_EQ(c.classes.surfaceObservedFraction(), 1.0);  // the slab's top, all observed hard
}

TEST(StationsStudyRow, APerfectCarvingRoutesEverySource) {
  const VoxelModel truth = test::room();
  const pipeline::TruthComparison c = pipeline::compareWithTruth(carvedRoom(true), truth);
  const pipeline::StationsStudyRow row =
      pipeline::stationsStudyRow(carvedRoom(true), 3, truth, *c.truthSpace, exitWest(), {{3.5, 1.0, 0.1}, {2.0, 1.0, 0.1}});
  EXPECT_EQ(row.stations, 3u);
  EXPECT_TRUE(row.exitReached);
  EXPECT_EQ(row.routable, 2u);
  EXPECT_NEAR(row.floorArea, c.carvedSpace->floorArea(), 1e-9);
  EXPECT_NEAR(row.allFloorArea, c.carvedSpace->floorArea(), 1e-9);
  EXPECT_DOUBLE_EQ(row.floors.iou(), c.floors.iou());
}

TEST(StationsStudyRow, UnobservedAirLeavesNoFloorAndSaysSoWithoutThrowing) {
  const VoxelModel truth = test::room();
  const pipeline::TruthComparison c = pipeline::compareWithTruth(carvedRoom(true), truth);
  const pipeline::StationsStudyRow row =
      pipeline::stationsStudyRow(carvedRoom(false), 1, truth, *c.truthSpace, exitWest(), {{3.5, 1.0, 0.1}});
  EXPECT_EQ(row.floorArea, 0.0);
  EXPECT_FALSE(row.exitReached);
  EXPECT_EQ(row.routable, 0u);
  EXPECT_EQ(row.classes.unknown, truth.size() - 40u * 20u);
}

TEST(CarvedPictures, ShowsHardTransparentAndBlockingVoxels) {
  const std::vector<pipeline::NamedImage> pictures = pipeline::carvedPictures(carvedRoom(false), 1.0);
  ASSERT_EQ(pictures.size(), 3u);
  EXPECT_EQ(pictures[0].name, "hard.png");
  EXPECT_EQ(pictures[1].name, "transparent.png");
  EXPECT_EQ(pictures[2].name, "hard_unknown.png");
  for (const auto& p : pictures) EXPECT_FALSE(p.image.empty()) << p.name;
  // The unknown air over the slab is drawn (slate) only in the blocking picture.
  EXPECT_NE(pictures[2].image.pixels, pictures[0].image.pixels);
}

TEST(CarvedPictures, TheDefaultCutLiesAboveTheFloorSeenMost) {
  // Two observed floors: the slab (top voxel z = 0, 800 columns under air) and a mezzanine of
  // 10 x 20 columns at z = 10; the slab is seen most, so the cut is 1.2 m above its top (0.1 m, voxels of 0.1 m).
  VoxelModel m = carvedRoom(true);
  test::box(m, {0, 0, 10}, {10, 20, 11}, kCarvedHard);
  EXPECT_NEAR(pipeline::defaultCutHeight(m), 0.1 + pipeline::kCutAboveFloor, 1e-9);
  // Inferred floor counts as floor; a carving that saw no floor has no default cut.
  VoxelModel inferred = carvedRoom(true);
  test::box(inferred, {0, 0, 0}, {40, 20, 1}, kTransparent);
  test::box(inferred, {0, 0, 4}, {40, 20, 5}, kInferredHard);
  EXPECT_NEAR(pipeline::defaultCutHeight(inferred), 0.5 + pipeline::kCutAboveFloor, 1e-9);
  EXPECT_TRUE(std::isnan(pipeline::defaultCutHeight(carvedRoom(false))));
  // Without a cut given, the pictures say where they are cut: not the whole unknown box.
  const std::vector<pipeline::NamedImage> cut = pipeline::carvedPictures(m, std::numeric_limits<double>::quiet_NaN());
  const std::vector<pipeline::NamedImage> given = pipeline::carvedPictures(m, 0.1 + pipeline::kCutAboveFloor);
  EXPECT_EQ(cut[2].image.pixels, given[2].image.pixels);
}

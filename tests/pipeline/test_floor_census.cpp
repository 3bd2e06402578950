#include <gtest/gtest.h>

#include <voxnav/pipeline/floor_census.h>
#include <voxnav/pipeline/navigate.h>

#include "worlds.h"

using namespace voxnav;

namespace {

/// The paper's air layer (2 voxels above every hard voxel), every component kept: no clearance, so
/// the floor is every voxel of a slab with air above it.
pipeline::NavigationSettings airLayer() {
  pipeline::NavigationSettings s;
  s.mode = NavigableSpace::Mode::AirLayer;
  s.actor.maxStep = 0.0;
  s.actor.layerThickness = 2 * test::kVoxel;
  s.keep = pipeline::KeepComponents::AllAbove;
  s.minArea = 0.0;
  s.exits = {{{0.05, 1.0, 0.1}, "west"}, {{2.95, 1.0, 0.1}, "east"}};
  s.from = {{0.55, 1.05, 0.1}, {2.45, 1.05, 0.1}};
  return s;
}

}  // namespace

TEST(FloorCensus, CountsFloorPerStoreyStairAndHoleAndSplitsItBetweenTheExits) {
  VoxelModel m = test::room();
  test::box(m, {30, 0, 1}, {40, 20, 4});  // a raised platform, top at 0.4 m
  const pipeline::NavigationSettings s = airLayer();
  const pipeline::NavigationRun run = pipeline::navigate(m, ClassScheme::Model, s);
  pipeline::NavigationSettings west = s;
  west.exits.resize(1);
  const pipeline::NavigationRun first = pipeline::navigate(m, ClassScheme::Model, west);

  pipeline::BuildingPlaces places;
  places.storeyFloorZ = {0.1};
  places.stairs = {{3.0, 0.0, 4.0, 2.0}};  // over the platform
  places.hole = {0.0, 0.0, 1.0, 1.0};      // the room's south-west square metre
  const pipeline::FloorCensus c = pipeline::floorCensus(places, *run.space, *first.field, *run.field, run.routes);
  // Floor: the slab west of the platform (30 x 20 voxels of 0.01 m^2) and the platform's top (10 x 20).
  EXPECT_NEAR(c.storeyArea.at(0), 6.0, 1e-9);
  EXPECT_NEAR(c.stairArea.at(0), 2.0, 1e-9);
  EXPECT_NEAR(c.otherArea, 0.0, 1e-12);
  EXPECT_EQ(c.holeFloorVoxels, 100u);
  // Farthest floor of the storey from the west exit alone: the slab's east corners, about
  // sqrt(2.9^2 + 0.95^2) = 3.05 m away; from the nearer exit, the middle's corners (~1.7 m).
  EXPECT_NEAR(c.storeyMaxFirst.at(0), 3.05, 0.25);
  EXPECT_NEAR(c.storeyMaxNearest.at(0), 1.73, 0.25);
  // The exits split the slab in two equal halves (15 columns each); the platform, reached over
  // its edge from the east half, is nearest to the east exit.
  ASSERT_EQ(c.nearestExitFloor.size(), 2u);
  EXPECT_EQ(c.nearestExitFloor[0], 300u);
  EXPECT_EQ(c.nearestExitFloor[1], 500u);
  EXPECT_EQ(c.routesReached, 2u);
  double mean = 0.0;
  for (const Route& r : run.routes) mean += r.length / 2.0;
  EXPECT_NEAR(c.meanRoute, mean, 1e-9);
}

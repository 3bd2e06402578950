#include <gtest/gtest.h>

#include <voxnav/pipeline/navigate.h>

#include "worlds.h"

using namespace voxnav;

namespace {

pipeline::NavigationSettings oneExit() {
  pipeline::NavigationSettings s;
  s.exits = {{{0.05, 1.0, 0.1}, "west"}};
  s.from = {{3.95, 1.0, 0.1}};
  return s;
}

}  // namespace

TEST(Navigate, RunsSpaceFieldAndRoutesOnAnOpenRoom) {
  const VoxelModel m = test::room();
  pipeline::NavigationSettings s = oneExit();
  s.randomSources = 3;
  const pipeline::NavigationRun run = pipeline::navigate(m, ClassScheme::Model, s);
  ASSERT_TRUE(run.space && run.field);
  // The pedestrian's clearance (0.20 m) keeps 2 voxels off each open side: 36 x 16 floor voxels.
  EXPECT_EQ(run.space->floorVoxels, run.space->floor().size());
  EXPECT_GT(run.space->floorVoxels, 0u);
  EXPECT_EQ(run.field->unreachable, 0u);
  ASSERT_EQ(run.routes.size(), 4u);  // the given source first, then the random ones
  EXPECT_TRUE(run.routes[0].reached);
  EXPECT_NEAR(run.routes[0].smoothedLength, 3.9, 0.45);  // straight across, give or take the snapping
  EXPECT_TRUE(run.reliability.empty());  // a Model, not a carved model
}

TEST(Navigate, KeepContainingNeedsTheSeedInAComponent) {
  const VoxelModel m = test::room();
  pipeline::NavigationSettings s = oneExit();
  s.keep = pipeline::KeepComponents::Containing;
  s.seedPoint = {10.0, 10.0, 0.1};  // outside the grid
  EXPECT_THROW((void)pipeline::navigate(m, ClassScheme::Model, s), std::invalid_argument);
}

TEST(Navigate, CarvedModelsGetOneReliabilityPerRoute) {
  VoxelModel m(GridGeometry({40, 20, 27}, {0, 0, 0}, test::kVoxel), kTransparent);
  test::box(m, {0, 0, 0}, {40, 20, 1}, kCarvedHard);
  const pipeline::NavigationRun run = pipeline::navigate(m, ClassScheme::Carved, oneExit());
  ASSERT_EQ(run.routes.size(), 1u);
  EXPECT_EQ(run.reliability.size(), 1u);
}

TEST(NavigationPictures, OneStoreyGivesThreeViewsAndOnePlan) {
  const VoxelModel m = test::room();
  const pipeline::NavigationRun run = pipeline::navigate(m, ClassScheme::Model, oneExit());
  const std::vector<pipeline::NamedImage> pictures = pipeline::navigationPictures(m, ClassScheme::Model, run);
  ASSERT_EQ(pictures.size(), 4u);
  EXPECT_EQ(pictures[0].name, "navigable.png");
  EXPECT_EQ(pictures[1].name, "distance.png");
  EXPECT_EQ(pictures[2].name, "routes.png");
  EXPECT_EQ(pictures[3].name, "distance_plan0.png");
  for (const auto& p : pictures) EXPECT_FALSE(p.image.empty()) << p.name;
}

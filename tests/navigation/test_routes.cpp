#include <gtest/gtest.h>

#include "boxes.h"

#include <random>

#include <voxnav/navigation/routes.h>

using namespace voxnav;
using voxnav::test::box;
using voxnav::test::kS;

namespace {



/// Two rooms joined by a door, a raised platform with a 4-voxel step, an exit in each room.
std::shared_ptr<DistanceFieldResult> field(DistanceMetric metric, const VoxelModel& m) {
  NavigableSpace nav;
  nav.setInputGrid(std::make_shared<VoxelModel>(m.clone()));
  nav.setMode(NavigableSpace::Mode::AirLayer);
  Actor a;
  a.maxStep = 0.0;  // the air-layer mode has no step test
  a.layerThickness = 6 * kS;
  nav.setActor(a);
  auto space = std::make_shared<NavigableSpaceResult>();
  nav.compute(*space);
  DistanceField df;
  df.setInputSpace(space);
  df.setMetric(metric);
  df.addExit({0.1, 0.1, 0.05});
  df.addExit({3.9, 2.9, 0.05});
  auto r = std::make_shared<DistanceFieldResult>();
  df.compute(*r);
  return r;
}

VoxelModel rooms() {
  VoxelModel m(GridGeometry({80, 60, 20}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {80, 60, 1});
  box(m, {40, 0, 1}, {41, 25, 20});
  box(m, {40, 35, 1}, {41, 60, 20});
  box(m, {10, 30, 1}, {30, 50, 5});  // a platform: step of 4 voxels
  return m;
}

}  // namespace

TEST(RoutePlanner, DescentStrictlyDecreasesAndEndsAtAnExit) {
  const VoxelModel m = rooms();
  for (DistanceMetric metric : {DistanceMetric::Chamfer345, DistanceMetric::Accurate}) {
    const auto f = field(metric, m);
    RoutePlanner rp;
    rp.setInputField(f);
    const auto sources = rp.randomSources(40, 3);
    ASSERT_EQ(sources.size(), 40u);
    for (const Route& r : rp.routes(sources)) {
      ASSERT_TRUE(r.reached);
      ASSERT_GE(r.voxels.size(), 1u);
      for (std::size_t k = 1; k < r.voxels.size(); ++k) {
        const auto& a = r.voxels[k - 1];
        const auto& b = r.voxels[k];
        EXPECT_LT(f->at(b.x(), b.y(), b.z()), f->at(a.x(), a.y(), a.z()));
        EXPECT_LE((b - a).cwiseAbs().maxCoeff(), metric == DistanceMetric::Chamfer345 ? 1 : 2);
      }
      const auto& last = r.voxels.back();
      EXPECT_EQ(f->at(last.x(), last.y(), last.z()), 0.0f);
      EXPECT_EQ(last, f->exitVoxels[static_cast<std::size_t>(r.exit)]);
      EXPECT_LE(r.smoothedLength, r.length + 1e-9);
      EXPECT_GE(r.smoothedLength, (r.points.back() - r.points.front()).norm() - 1e-9);
      // The smoothed route is a subsequence of the descent; each of its segments is in line of
      // sight, or joins two consecutive descent points (a single move, e.g. up a step).
      std::size_t at = 0;
      for (std::size_t k = 1; k < r.smoothed.size(); ++k) {
        std::size_t next = at + 1;
        while (next < r.points.size() && (r.points[next] - r.smoothed[k]).norm() > 1e-12) ++next;
        ASSERT_LT(next, r.points.size()) << "smoothed point " << k << " is not a descent point";
        EXPECT_TRUE(next == at + 1 || lineOfSight(*f, r.smoothed[k - 1], r.smoothed[k]));
        at = next;
      }
    }
  }
}

TEST(RoutePlanner, RouteThroughTheDoorIsSmoothedToTheStraightLineWhereVisible) {
  const VoxelModel m = rooms();
  const auto f = field(DistanceMetric::Chamfer345, m);
  RoutePlanner rp;
  rp.setInputField(f);
  // From the right room's middle, straight through the door to the exit in the right room's corner.
  const Route r = rp.route({3.0, 1.5, 0.05});
  ASSERT_TRUE(r.reached);
  EXPECT_EQ(r.exit, 1);
  ASSERT_EQ(r.smoothed.size(), 2u);  // in line of sight: one segment
  EXPECT_NEAR(r.smoothedLength, (r.smoothed.back() - r.smoothed.front()).norm(), 1e-12);
  // Standing height: the top of the floor slab (z = 0.05 m).
  for (const auto& p : r.points) EXPECT_NEAR(p.z(), 0.05, 1e-12);
}

TEST(RoutePlanner, RoutesFromThePlatformStepDown) {
  const VoxelModel m = rooms();
  const auto f = field(DistanceMetric::Chamfer345, m);
  RoutePlanner rp;
  rp.setInputField(f);
  const Route r = rp.route({1.0, 2.0, 0.25});  // on the platform, top at 5 voxels = 0.25 m
  ASSERT_TRUE(r.reached);
  EXPECT_NEAR(r.points.front().z(), 0.25, 1e-12);
  EXPECT_NEAR(r.points.back().z(), 0.05, 1e-12);
  EXPECT_EQ(r.exit, 0);
}

TEST(RoutePlanner, RandomSourcesAreReproducibleForASeed) {
  const auto f = field(DistanceMetric::Chamfer345, rooms());
  RoutePlanner rp;
  rp.setInputField(f);
  EXPECT_EQ(rp.randomSources(10, 42), rp.randomSources(10, 42));
  EXPECT_NE(rp.randomSources(10, 42), rp.randomSources(10, 43));
}

TEST(RoutePlanner, AStartFarFromTheSpaceIsNotReached) {
  const auto f = field(DistanceMetric::Chamfer345, rooms());
  RoutePlanner rp;
  rp.setInputField(f);
  rp.setSnapTolerance(0.2);
  EXPECT_FALSE(rp.route({2.0, 1.5, 0.9}).reached);  // 0.575 m above the top layer voxel
  RoutePlanner none;
  EXPECT_THROW((void)none.route({0, 0, 0}), std::logic_error);
}

TEST(RoutePlanner, BadParameterNamesClassAndParameter) {
  const auto f = field(DistanceMetric::Chamfer345, rooms());
  RoutePlanner rp;
  rp.setInputField(*f);  // borrowed
  rp.setSnapTolerance(-1.0);
  try {
    (void)rp.route({2.0, 1.5, 0.3});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "RoutePlanner: parameter 'snapTolerance' must be >= 0 m, got -1");
  }
}

TEST(RoutePlanner, TheFreeFunctionsGiveWhatTheOperatorGives) {
  const auto f = field(DistanceMetric::Chamfer345, rooms());
  RoutePlanner rp;
  rp.setInputField(f);
  EXPECT_EQ(rp.randomSources(5, 3), randomRouteSources(*f, 5, 3));
  for (const Eigen::Vector3d& from : rp.randomSources(5, 3)) {
    const Route a = rp.route(from), b = planRoute(*f, from, 1.0);
    EXPECT_EQ(a.reached, b.reached);
    EXPECT_EQ(a.voxels, b.voxels);
    EXPECT_EQ(a.smoothed, b.smoothed);
  }
}

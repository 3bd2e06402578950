#include <gtest/gtest.h>

#include "boxes.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>

#include "reference.h"

using namespace voxnav;
using voxnav::test::box;
using voxnav::test::kS;

namespace {



/// The paper's office variant (a layer of air above every hard voxel, no headroom test) keeps
/// the worlds small while giving the field walls, holes and levels to go around.
std::shared_ptr<NavigableSpaceResult> airLayerSpace(const VoxelModel& m, int layerVoxels, bool keepAll = true) {
  NavigableSpace nav;
  nav.setInputGrid(std::make_shared<VoxelModel>(m.clone()));
  nav.setMode(NavigableSpace::Mode::AirLayer);
  Actor a;
  a.maxStep = 0.0;  // the air-layer mode has no step test
  a.layerThickness = layerVoxels * kS;
  nav.setActor(a);
  if (keepAll) nav.keepAllAbove(0.0);
  auto r = std::make_shared<NavigableSpaceResult>();
  nav.compute(*r);
  return r;
}

Eigen::Vector3d floorTop(const GridGeometry& g, const Eigen::Vector3i& v) {
  return g.center(v) + Eigen::Vector3d(0, 0, 0.5 * g.voxelSize);
}

/// A random world: a slab, random walls (some with gaps), raised platforms and holes.
VoxelModel randomWorld(std::mt19937& rng) {
  VoxelModel m(GridGeometry({28, 24, 10}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {28, 24, 1});
  std::uniform_int_distribution<int> X(0, 27), Y(0, 23), Z(1, 5), L(2, 14);
  for (int k = 0; k < 6; ++k) {
    const int x = X(rng), y = Y(rng), len = L(rng), h = Z(rng);
    if (rng() % 2) box(m, {x, y, 1}, {x + 1, y + len, 1 + h});
    else box(m, {x, y, 1}, {x + len, y + 1, 1 + h});
  }
  for (int k = 0; k < 3; ++k) {
    const int x = X(rng), y = Y(rng);
    box(m, {x, y, 1}, {x + 4, y + 3, 1 + Z(rng) / 2});
  }
  const int hx = X(rng), hy = Y(rng);
  box(m, {hx, hy, 0}, {hx + 3, hy + 3, 1}, kAir);  // a hole in the slab
  return m;
}

}  // namespace

TEST(DistanceField, EqualsTheIteratedTwoPassChamferOnRandomWorlds) {
  std::mt19937 rng(20261214);
  for (int trial = 0; trial < 12; ++trial) {
    const VoxelModel m = randomWorld(rng);
    const auto space = airLayerSpace(m, 3);
    ASSERT_GT(space->floorVoxels, 0u);
    // Exits: two random navigable floor voxels.
    const auto floor = space->floor();
    DistanceField df;
    df.setInputSpace(space);
    const Eigen::Vector3i e0 = floor[rng() % floor.size()], e1 = floor[rng() % floor.size()];
    df.addExit(floorTop(m.geometry(), e0));
    df.addExit(floorTop(m.geometry(), e1));
    DistanceFieldResult r;
    df.compute(r);
    ASSERT_EQ(r.exitVoxels[0], e0);

    DenseGrid<std::uint8_t> mask(m.geometry(), 0);
    space->space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
      for (int z = run.z0; z < run.z1; ++z) mask.at(x, y, z) = 1;
    });
    const DenseGrid<int> ref = reference::referenceChamfer345(mask, {e0, e1});
    std::size_t compared = 0;
    for (int z = 0; z < m.dims().z(); ++z)
      for (int y = 0; y < m.dims().y(); ++y)
        for (int x = 0; x < m.dims().x(); ++x) {
          const std::uint32_t i = r.space.find(x, y, z);
          if (i == ColumnRuns::npos) continue;
          ++compared;
          const int want = ref.at(x, y, z);
          if (want == reference::kChamferInf) {
            EXPECT_EQ(r.chamfer[i], std::numeric_limits<std::uint32_t>::max()) << trial << " at " << x << "," << y << "," << z;
            EXPECT_TRUE(std::isinf(r.distance[i]));
          } else {
            EXPECT_EQ(r.chamfer[i], static_cast<std::uint32_t>(want)) << trial << " at " << x << "," << y << "," << z;
            EXPECT_FLOAT_EQ(r.distance[i], static_cast<float>(want * kS / 3.0));
          }
        }
    EXPECT_EQ(compared, space->space.voxelCount());
  }
}

TEST(DistanceField, ChamferOnAnOpenFloorIsThreePerFaceStep) {
  VoxelModel m(GridGeometry({41, 41, 4}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {41, 41, 1});
  const auto space = airLayerSpace(m, 1);
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(floorTop(m.geometry(), {20, 20, 0}));
  DistanceFieldResult r;
  df.compute(r);
  EXPECT_FLOAT_EQ(r.at(30, 20, 0), static_cast<float>(10 * kS));          // 10 face steps: 30 units
  EXPECT_FLOAT_EQ(r.at(30, 30, 0), static_cast<float>(40 * kS / 3.0));    // 10 diagonal steps: 40 units
  EXPECT_FLOAT_EQ(r.at(40, 30, 0), static_cast<float>(70 * kS / 3.0));    // 10 diagonal + 10 face
  EXPECT_EQ(r.unreachable, 0u);
}

TEST(DistanceField, AccurateModeIsWithinTwoAndAHalfPercentOnAnOpenFloor) {
  VoxelModel m(GridGeometry({121, 121, 4}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {121, 121, 1});
  const auto space = airLayerSpace(m, 1);
  for (DistanceMetric metric : {DistanceMetric::Accurate, DistanceMetric::Chamfer345}) {
    DistanceField df;
    df.setInputSpace(space);
    df.setMetric(metric);
    df.addExit(floorTop(m.geometry(), {60, 60, 0}));
    DistanceFieldResult r;
    df.compute(r);
    double worstHigh = 0.0, worstLow = 0.0;
    for (int y = 0; y < 121; ++y)
      for (int x = 0; x < 121; ++x) {
        const double truth = std::hypot(x - 60, y - 60) * kS;
        if (truth < 20 * kS) continue;  // relative errors of a few voxels are discretisation, not metric
        const double rel = (r.at(x, y, 0) - truth) / truth;
        worstHigh = std::max(worstHigh, rel);
        worstLow = std::min(worstLow, rel);
      }
    std::printf("%s metric, open floor: relative error in [%.4f, %.4f]\n", distanceMetricName(metric), worstLow, worstHigh);
    if (metric == DistanceMetric::Accurate) {
      EXPECT_LE(worstHigh, 0.025);
      EXPECT_GE(worstLow, -0.025);
    } else {
      EXPECT_GT(worstHigh - worstLow, 0.05);  // the chamfer metric is visibly off: the reason for the accurate mode
    }
  }
}

namespace {
/// True Euclidean geodesic in the plane (voxel-centre coordinates) around a wall of cells x = wx,
/// with a door of cells y in [d0, d1): the shortest path through the visibility graph of the two
/// end points and the four corners of the door jambs.
double doorGeodesic(Eigen::Vector2d p, Eigen::Vector2d q, int wx, int d0, int d1, int ny) {
  const double xl = wx - 0.5, xr = wx + 0.5, ya = d0 - 0.5, yb = d1 - 0.5;
  auto blocked = [&](Eigen::Vector2d a, Eigen::Vector2d b) {  // does a-b pass through the wall's interior?
    for (int s = 1; s < 400; ++s) {
      const Eigen::Vector2d c = a + (b - a) * (s / 400.0);
      if (c.x() > xl + 1e-9 && c.x() < xr - 1e-9 && (c.y() < ya - 1e-9 || c.y() > yb + 1e-9) && c.y() > -0.5 && c.y() < ny - 0.5) return true;
    }
    return false;
  };
  std::vector<Eigen::Vector2d> nodes = {p, q, {xl, ya}, {xr, ya}, {xl, yb}, {xr, yb}};
  std::vector<double> d(nodes.size(), 1e300);
  std::vector<bool> done(nodes.size(), false);
  d[0] = 0.0;
  for (std::size_t it = 0; it < nodes.size(); ++it) {
    std::size_t u = 0;
    double best = 1e301;
    for (std::size_t k = 0; k < nodes.size(); ++k)
      if (!done[k] && d[k] < best) best = d[k], u = k;
    done[u] = true;
    for (std::size_t k = 0; k < nodes.size(); ++k)
      if (!done[k] && !blocked(nodes[u], nodes[k])) d[k] = std::min(d[k], d[u] + (nodes[k] - nodes[u]).norm());
  }
  return d[1];
}
}  // namespace

TEST(DistanceField, AccurateModeIsWithinTwoAndAHalfPercentAroundAWallWithADoor) {
  const int nx = 121, ny = 81, wx = 60, d0 = 34, d1 = 46;
  VoxelModel m(GridGeometry({nx, ny, 6}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {nx, ny, 1});
  box(m, {wx, 0, 1}, {wx + 1, d0, 6});   // the wall, full height, with a door of 12 voxels
  box(m, {wx, d1, 1}, {wx + 1, ny, 6});
  const auto space = airLayerSpace(m, 1);
  DistanceField df;
  df.setInputSpace(space);
  df.setMetric(DistanceMetric::Accurate);
  const Eigen::Vector2i exit(20, 10);  // left of the wall, far below the door: most paths bend at a jamb
  df.addExit(floorTop(m.geometry(), {exit.x(), exit.y(), 0}));
  DistanceFieldResult r;
  df.compute(r);
  double worst = 0.0;
  std::size_t compared = 0;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (x == wx && (y < d0 || y >= d1)) continue;
      const double truth = doorGeodesic(exit.cast<double>(), {x, y}, wx, d0, d1, ny) * kS;
      if (truth < 40 * kS) continue;
      ASSERT_TRUE(std::isfinite(r.at(x, y, 0))) << x << "," << y;
      worst = std::max(worst, std::abs(r.at(x, y, 0) - truth) / truth);
      ++compared;
    }
  std::printf("accurate metric, wall with a door: largest relative error %.4f over %zu voxels\n", worst, compared);
  EXPECT_GT(compared, 5000u);
  EXPECT_LE(worst, 0.025);
}

TEST(DistanceField, NearestExitLabelsSplitACorridorWithAnExitAtEachEnd) {
  const int n = 61;
  VoxelModel m(GridGeometry({n, 3, 4}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {n, 3, 1});
  const auto space = airLayerSpace(m, 1);
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(floorTop(m.geometry(), {0, 1, 0}), "west");
  df.addExit(floorTop(m.geometry(), {n - 1, 1, 0}), "east");
  DistanceFieldResult r;
  df.compute(r);
  for (int x = 0; x < n; ++x) {
    const std::uint32_t i = r.space.find(x, 1, 0);
    ASSERT_NE(i, ColumnRuns::npos);
    const int expected = x < 30 ? 0 : x > 30 ? 1 : 0;  // x = 30 is equidistant: the lower index
    EXPECT_EQ(r.nearestExit[i], expected) << x;
    EXPECT_FLOAT_EQ(r.distance[i], static_cast<float>(std::min(x, n - 1 - x) * kS));
  }
  const DenseGrid<std::uint16_t> dense = r.denseNearestExit();
  EXPECT_EQ(dense.at(5, 1, 0), 1);
  EXPECT_EQ(dense.at(55, 1, 0), 2);
  EXPECT_EQ(dense.at(5, 1, 3), 0);  // not navigable
}

TEST(DistanceField, UnreachableVoxelsAreInfinite) {
  VoxelModel m(GridGeometry({30, 10, 6}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {30, 10, 1});
  box(m, {15, 0, 1}, {16, 10, 6});  // a wall without a door
  const auto space = airLayerSpace(m, 1);
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(floorTop(m.geometry(), {2, 5, 0}));
  DistanceFieldResult r;
  df.compute(r);
  EXPECT_TRUE(std::isfinite(r.at(10, 5, 0)));
  EXPECT_TRUE(std::isinf(r.at(20, 5, 0)));
  EXPECT_EQ(r.unreachable, 14u * 10u * 2u);  // x 16..29, floor + layer
  EXPECT_EQ(r.nearestExit[r.space.find(20, 5, 0)], kNoExit);
}

TEST(DistanceField, AnExitFarFromTheNavigableFloorIsAClearError) {
  VoxelModel m(GridGeometry({20, 20, 6}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {20, 20, 1});
  const auto space = airLayerSpace(m, 1);
  DistanceField df;
  df.setInputSpace(space);
  df.addExit({0.5, 0.5, 3.0}, "roof hatch");
  DistanceFieldResult r;
  try {
    df.compute(r);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("DistanceField: exit 0 'roof hatch'"), std::string::npos) << what;
    EXPECT_NE(what.find("not within 1.00 m"), std::string::npos) << what;
  }
  DistanceField none;
  EXPECT_THROW(none.compute(r), std::logic_error);
}

TEST(DistanceField, SliceStreamingMatchesTheDenseField) {
  std::mt19937 rng(7);
  const VoxelModel m = randomWorld(rng);
  const auto space = airLayerSpace(m, 2);
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(floorTop(m.geometry(), space->floor().front()));
  DistanceFieldResult r;
  df.compute(r);
  const DenseGrid<float> dense = r.denseDistance();
  const std::size_t slice = static_cast<std::size_t>(m.dims().x()) * static_cast<std::size_t>(m.dims().y());
  int slices = 0;
  r.forEachDistanceSlice([&](int z, const std::vector<float>& s) {
    ++slices;
    for (std::size_t k = 0; k < slice; ++k) {
      const float want = dense[static_cast<std::size_t>(z) * slice + k];
      if (std::isinf(want)) EXPECT_TRUE(std::isinf(s[k]));
      else EXPECT_EQ(s[k], want);
    }
  });
  EXPECT_EQ(slices, m.dims().z());
}

TEST(DistanceField, BadParameterNamesClassAndParameter) {
  VoxelModel m(GridGeometry({20, 20, 6}, {0, 0, 0}, kS), kAir);
  box(m, {0, 0, 0}, {20, 20, 1});
  const auto space = airLayerSpace(m, 1);
  DistanceField df;
  df.setInputSpace(*space);  // borrowed
  df.addExit({0.5, 0.5, 0.1}, "door");
  df.setSnapTolerance(-0.5);
  DistanceFieldResult r;
  try {
    df.compute(r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DistanceField: parameter 'snapTolerance' must be >= 0 m, got -0.5");
  }
  df.setSnapTolerance(1.0);
  df.addExit({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
  try {
    df.compute(r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DistanceField: parameter 'exits' exit 1 is not a finite point");
  }
}

TEST(DistanceField, TheFreeFunctionGivesWhatTheOperatorGives) {
  std::mt19937 rng(11);
  const VoxelModel m = randomWorld(rng);
  const auto space = airLayerSpace(m, 2);
  const std::vector<ExitPoint> exits{{floorTop(m.geometry(), space->floor().front()), "a"},
                                     {floorTop(m.geometry(), space->floor().back()), "b"}};
  for (const DistanceMetric metric : {DistanceMetric::Chamfer345, DistanceMetric::Accurate}) {
    DistanceField df;
    df.setInputSpace(space);
    for (const auto& e : exits) df.addExit(e.position, e.name);
    df.setMetric(metric);
    DistanceFieldResult byClass, byFunction;
    df.compute(byClass);
    df.compute(byClass);  // compute overwrites: twice gives what once gives
    computeDistanceField(*space, exits, metric, 1.0, byFunction);
    EXPECT_EQ(byClass.distance, byFunction.distance);
    EXPECT_EQ(byClass.nearestExit, byFunction.nearestExit);
    EXPECT_EQ(byClass.chamfer, byFunction.chamfer);
    EXPECT_EQ(byClass.reachable, byFunction.reachable);
  }
  DistanceFieldResult r;
  EXPECT_THROW(computeDistanceField(*space, {}, DistanceMetric::Chamfer345, 1.0, r), std::invalid_argument);
}

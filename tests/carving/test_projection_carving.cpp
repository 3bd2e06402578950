// CarvingMethod::Projection against the walk, voxel by voxel: random scans in random worlds (any
// position, orientation, tilt, range, misses), thread and order independence, the walk's
// conventions (scanner outside the grid, returns on faces), and the apartment's simulated scans,
// where beams end exactly on voxel faces (the differences are counted and located).

#include <voxnav/carving/three_class_carver.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <voxnav/builders/box_script.h>
#include <voxnav/core/fast_math.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

namespace voxnav {
namespace {

CarvedModel carveWith(CarvingMethod method, const GridGeometry& g, const std::vector<ScanCloudConstPtr>& scans,
                      int threads = 1, MissPolicy policy = MissPolicy::Ignore, double range = 0.0) {
  ThreeClassCarver carver;
  carver.setGeometry(g);
  carver.setThreads(threads);
  carver.setMissPolicy(policy, range);
  carver.setMethod(method);
  carver.setInputScans(scans);
  CarvedModel out;
  carver.compute(out);
  return out;
}

/// Voxels in which two carved models differ (the first few are printed).
std::size_t differences(const VoxelModel& a, const VoxelModel& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == b[i]) continue;
    if (++n <= 5) {
      const Eigen::Vector3i c = a.geometry().coords(i);
      std::printf("  differs at (%d, %d, %d): %d against %d\n", c.x(), c.y(), c.z(), a[i], b[i]);
    }
  }
  return n;
}

/// Whether the segment a -> b (voxel units) meets the closed box [lo, hi] (slab test).
bool segmentMeetsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (d == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

/// Whether voxel `c` is one that some beam of `scans` only grazes: a segment meets the voxel grown
/// by `eps` (voxels) but none meets it shrunk by `eps` (a beam through an edge or corner).
bool grazedOnly(const std::vector<ScanCloudConstPtr>& scans, const GridGeometry& g, const Eigen::Vector3i& c, double eps) {
  const Eigen::Vector3d lo = c.cast<double>(), hi = lo + Eigen::Vector3d::Ones();
  bool grazed = false;
  for (const auto& s : scans) {
    const Eigen::Vector3d a = (s->pose.position - g.origin) / g.voxelSize;
    for (const Eigen::Vector3f& p : s->points) {
      const Eigen::Vector3d b = (p.cast<double>() - g.origin) / g.voxelSize;
      if (segmentMeetsBox(a, b, lo + Eigen::Vector3d::Constant(eps), hi - Eigen::Vector3d::Constant(eps))) return false;
      grazed = grazed || segmentMeetsBox(a, b, lo - Eigen::Vector3d::Constant(eps), hi + Eigen::Vector3d::Constant(eps));
    }
  }
  return grazed;
}

/// A scan from `origin` turned by `orientation`: beams on an elevation x azimuth lattice of
/// `stepDeg` (jittered by a tenth of a step, as a real scanner's are), each ending at a random
/// range in [0.05, maxRange] m, one in `missEvery` without a return.
ScanCloudConstPtr randomScan(std::mt19937& rng, const Eigen::Vector3d& origin, const Eigen::Quaterniond& orientation,
                             double stepDeg, double maxRange, int missEvery) {
  auto s = std::make_shared<ScanCloud>();
  s->name = "random";
  s->pose.position = origin;
  s->pose.orientation = orientation;
  s->maxRange = maxRange;
  std::uniform_real_distribution<double> range(0.05, maxRange), jitter(-0.1 * stepDeg, 0.1 * stepDeg);
  std::uniform_int_distribution<int> miss(0, missEvery - 1);
  const double toRad = kPi / 180.0;
  for (double el = -80.0; el <= 90.0; el += stepDeg) {
    for (double az = 0.0; az < 360.0; az += stepDeg) {
      const double e = (el + jitter(rng)) * toRad, a = (az + jitter(rng)) * toRad;
      const Eigen::Vector3d local(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      const Eigen::Vector3d dir = orientation * local;
      if (miss(rng) == 0) {
        s->misses.push_back(dir.cast<float>());
      } else {
        s->points.push_back((origin + range(rng) * dir).cast<float>());
      }
    }
  }
  return s;
}

Eigen::Quaterniond randomOrientation(std::mt19937& rng, double maxTiltDeg) {
  std::uniform_real_distribution<double> yaw(-180.0, 180.0), tilt(-maxTiltDeg, maxTiltDeg);
  return Pose::fromYawPitchRoll({0, 0, 0}, yaw(rng), tilt(rng), tilt(rng)).orientation;
}

TEST(FastAtan2, IsWithinItsStatedErrorEverywhere) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double y = u(rng), x = u(rng);
    worst = std::max(worst, std::abs(fastAtan2(y, x) - std::atan2(y, x)));
  }
  for (double x : {1.0, -1.0, 0.0, 1e-300, -1e-300}) {
    for (double y : {1.0, -1.0, 0.0, 1e-300}) worst = std::max(worst, std::abs(fastAtan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, kFastAtan2Error / 1.5) << "the bound must keep a margin over the measured error";
  EXPECT_EQ(fastAtan2(0.0, 0.0), 0.0);
}

TEST(ProjectionCarving, EqualsTheWalkOnRandomScansInRandomWorlds) {
  std::mt19937 rng(2024);
  for (int world = 0; world < 6; ++world) {
    // Grids of 0.1 m voxels off the lattice, scanners inside and (world 5) outside the grid.
    std::uniform_int_distribution<int> dim(12, 40);
    const GridGeometry g(Eigen::Vector3i(dim(rng), dim(rng), dim(rng)), Eigen::Vector3d(-0.37, 0.21, -0.13), 0.1);
    const Eigen::Vector3d size = g.dims.cast<double>() * g.voxelSize;
    std::uniform_real_distribution<double> ux(0.0, size.x()), uy(0.0, size.y()), uz(0.0, size.z());
    std::vector<ScanCloudConstPtr> scans;
    for (int s = 0; s < 3; ++s) {
      Eigen::Vector3d origin = g.origin + Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
      if (world == 5 && s == 0) origin.x() = g.origin.x() - 0.8;
      scans.push_back(randomScan(rng, origin, randomOrientation(rng, world < 3 ? 0.0 : 12.0), 3.0, 0.8 * size.norm(), 9));
    }
    for (MissPolicy policy : {MissPolicy::Ignore, MissPolicy::CarveToMaxRange}) {
      const CarvedModel walk = carveWith(CarvingMethod::Walk, g, scans, 1, policy, 1.5);
      const CarvedModel projected = carveWith(CarvingMethod::Projection, g, scans, 1, policy, 1.5);
      EXPECT_EQ(differences(walk.model, projected.model), 0u) << "world " << world;
      const ClassCounts n = countClasses(walk.model);
      EXPECT_GT(n.transparent, 0u);
      EXPECT_GT(n.hard, 0u);
      EXPECT_EQ(projected.stats.returns, walk.stats.returns);
      EXPECT_EQ(projected.stats.returnsOutside, walk.stats.returnsOutside);
      EXPECT_EQ(projected.stats.missesCarved, walk.stats.missesCarved);
      EXPECT_GT(projected.stats.voxelsAsked, 0u);
      EXPECT_GT(projected.stats.voxelTests, 0u);
    }
  }
}

TEST(ProjectionCarving, ScansOfOtherSizesReuseTheWorkspaceExactly) {
  // One carver keeps the projection's arrays and pyramid from scan to scan: a scan with more bins
  // (more pyramid levels) after a coarse one, then a coarser one after it, must carve as the walk
  // does, whatever the last scan left in the workspace.
  std::mt19937 rng(31);
  const GridGeometry g(Eigen::Vector3i(28, 24, 18), Eigen::Vector3d(-0.11, 0.07, 0.02), 0.1);
  std::vector<ScanCloudConstPtr> scans;
  const double steps[] = {4.0, 1.0, 6.0, 2.0};
  for (int s = 0; s < 4; ++s) {
    scans.push_back(randomScan(rng, Eigen::Vector3d(0.6 + 0.5 * s, 0.8 + 0.3 * s, 0.9), randomOrientation(rng, 8.0), steps[s],
                               3.0, 8));
  }
  for (MissPolicy policy : {MissPolicy::Ignore, MissPolicy::CarveToMaxRange}) {
    const CarvedModel walk = carveWith(CarvingMethod::Walk, g, scans, 2, policy, 2.0);
    const CarvedModel projected = carveWith(CarvingMethod::Projection, g, scans, 2, policy, 2.0);
    EXPECT_EQ(differences(walk.model, projected.model), 0u);
    EXPECT_GT(countClasses(walk.model).transparent, 0u);
  }
}

TEST(ProjectionCarving, IsTheSameForAnyThreadCountAndScanOrder) {
  std::mt19937 rng(99);
  const GridGeometry g(Eigen::Vector3i(30, 26, 20), Eigen::Vector3d(0.03, -0.02, 0.01), 0.1);
  std::vector<ScanCloudConstPtr> scans;
  for (int s = 0; s < 3; ++s) {
    scans.push_back(randomScan(rng, Eigen::Vector3d(0.5 + s, 1.0 + 0.4 * s, 1.1), randomOrientation(rng, 5.0), 2.0, 4.0, 7));
  }
  const CarvedModel one = carveWith(CarvingMethod::Projection, g, scans, 1, MissPolicy::CarveToMaxRange, 2.0);
  const CarvedModel three = carveWith(CarvingMethod::Projection, g, scans, 3, MissPolicy::CarveToMaxRange, 2.0);
  const CarvedModel reversed =
      carveWith(CarvingMethod::Projection, g, {scans[2], scans[1], scans[0]}, 2, MissPolicy::CarveToMaxRange, 2.0);
  EXPECT_EQ(differences(one.model, three.model), 0u);
  EXPECT_EQ(differences(one.model, reversed.model), 0u);
}

TEST(ProjectionCarving, KeepsTheWalksConventionsForBeamsAlongFacesAndEndsOnFaces) {
  // 1 m voxels; the scanner on a voxel corner, beams along grid lines and faces and ending on faces:
  // the cases in which a point on a face must belong to the cell above it.
  const GridGeometry g(Eigen::Vector3i(8, 8, 4), Eigen::Vector3d::Zero(), 1.0);
  auto s = std::make_shared<ScanCloud>();
  s->name = "faces";
  s->pose.position = Eigen::Vector3d(3.0, 3.0, 2.0);
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(7.0f, 3.0f, 2.0f), Eigen::Vector3f(3.0f, 0.0f, 2.0f),
                                   Eigen::Vector3f(3.0f, 3.0f, 0.0f), Eigen::Vector3f(6.5f, 5.0f, 2.0f),
                                   Eigen::Vector3f(0.2f, 3.0f, 3.5f)}) {
    s->points.push_back(p);
  }
  const CarvedModel walk = carveWith(CarvingMethod::Walk, g, {s});
  const CarvedModel projected = carveWith(CarvingMethod::Projection, g, {s});
  EXPECT_EQ(differences(walk.model, projected.model), 0u);
  EXPECT_EQ(walk.model.at(3, 3, 2), kTransparent) << "the scanner's own voxel";
  EXPECT_EQ(walk.model.at(6, 3, 2), kTransparent);
}

TEST(ProjectionCarving, DiffersFromTheWalkOnlyBesideAnEdgeTheBeamPassesExactly) {
  // From a voxel corner to a voxel corner: the segment passes the corner (5, 6, 1) itself, touching
  // the cells around it only there. The walk, stepping one axis at a time, also visits one of them
  // (which one, rounding decides); the projection keeps to the cells the segment enters.
  const GridGeometry g(Eigen::Vector3i(8, 8, 4), Eigen::Vector3d::Zero(), 1.0);
  auto s = std::make_shared<ScanCloud>();
  s->name = "corner";
  s->pose.position = Eigen::Vector3d(3.0, 3.0, 2.0);
  s->points.push_back(Eigen::Vector3f(5.0f, 6.0f, 1.0f));
  const CarvedModel walk = carveWith(CarvingMethod::Walk, g, {s});
  const CarvedModel projected = carveWith(CarvingMethod::Projection, g, {s});
  EXPECT_EQ(differences(walk.model, projected.model), 1u);
  EXPECT_EQ(countClasses(projected.model).transparent + 1, countClasses(walk.model).transparent);
  EXPECT_EQ(projected.model.at(5, 6, 0), kCarvedHard);
  EXPECT_EQ(walk.model.at(5, 6, 0), kCarvedHard);
}

TEST(ProjectionCarving, OnTheApartmentsSimulatedScansDiffersFromTheWalkInAFewVoxelsAtMost) {
  // The seven stations of the demo, the demo scanner at 1 degree, through a VoxelScene: every
  // return lies exactly on a voxel face, the stations on "round" coordinates, so beams do pass
  // voxel edges within rounding here.
  const std::string dir = std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/";
  const auto truth = std::make_shared<const VoxelModel>(
      rasterizeBoxes(evaluateBoxScriptFile(dir + "apartment.boxes", io::tryReadTextFile)));
  ScanSimulator sim;
  sim.setScene(std::make_shared<VoxelScene>(truth, ClassScheme::Model));
  ScannerModel scanner = ScannerModel::demo();
  scanner.columns = 360;
  scanner.rows = 151;
  scanner.azimuthStepDeg = 1.0;
  scanner.elevationStepDeg = 1.0;
  sim.setScanner(scanner);
  std::vector<ScanCloudConstPtr> scans;
  for (const Station& st : io::readStations(dir + "stations.csv")) {
    ScanResult r;
    sim.simulate(st, r);
    scans.push_back(std::make_shared<ScanCloud>(scanCloudFrom(r)));
  }
  const CarvedModel walk = carveWith(CarvingMethod::Walk, truth->geometry(), scans, 2);
  const CarvedModel projected = carveWith(CarvingMethod::Projection, truth->geometry(), scans, 2);
  const ClassCounts n = countClasses(walk.model);
  const std::size_t differ = differences(walk.model, projected.model);
  std::printf("  apartment: %zu of %zu transparent voxels differ\n", differ, n.transparent);
  EXPECT_LE(differ * 100000, n.transparent) << "more than 1e-5 of the transparent voxels";
  // Where: each of them only grazed by a beam, through one of its edges or corners.
  for (std::size_t i = 0; i < walk.model.size(); ++i) {
    if (walk.model[i] == projected.model[i]) continue;
    const Eigen::Vector3i c = truth->geometry().coords(i);
    EXPECT_TRUE(grazedOnly(scans, truth->geometry(), c, 1e-6)) << c.transpose() << " is entered by a beam";
  }
  EXPECT_EQ(countClasses(projected.model).hard, n.hard);
}

}  // namespace
}  // namespace voxnav

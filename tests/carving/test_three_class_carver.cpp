// ThreeClassCarver: the class of every voxel from hand-placed beams, a brute-force reference on
// random worlds, order and thread-count independence, and a scanned room.

#include <voxnav/carving/three_class_carver.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

namespace voxnav {
namespace {

/// A 10 x 4 x 4 grid of 1 m voxels at the world origin.
GridGeometry smallGrid() { return GridGeometry(Eigen::Vector3i(10, 4, 4), Eigen::Vector3d::Zero(), 1.0); }

ScanCloudConstPtr scanFrom(const Eigen::Vector3d& origin, const PointSet& returns,
                           const std::vector<Eigen::Vector3f>& misses = {}, double maxRange = 0.0) {
  auto s = std::make_shared<ScanCloud>();
  s->name = "test";
  s->pose.position = origin;
  s->points = returns;
  s->misses = misses;
  s->maxRange = maxRange;
  return s;
}

CarvedModel carve(const GridGeometry& g, const std::vector<ScanCloudConstPtr>& scans, int threads = 1,
                  MissPolicy policy = MissPolicy::Ignore, double range = 0.0) {
  ThreeClassCarver carver;
  carver.setGeometry(g);
  carver.setThreads(threads);
  carver.setMissPolicy(policy, range);
  carver.setInputScans(scans);
  CarvedModel out;
  carver.compute(out);
  return out;
}

TEST(ThreeClassCarver, CrossedVoxelsAreTransparentTheEndVoxelHardTheRestUnknown) {
  // One beam along x at y = z = 1.5 from x = 0.5 to x = 5.5: voxels 0..4 crossed, 5 hit.
  const CarvedModel c = carve(smallGrid(), {scanFrom({0.5, 1.5, 1.5}, {Eigen::Vector3f(5.5f, 1.5f, 1.5f)})});
  for (int x = 0; x < 10; ++x) {
    const std::uint8_t expected = x < 5 ? kTransparent : (x == 5 ? kCarvedHard : kUnknown);
    EXPECT_EQ(c.model.at(x, 1, 1), expected) << "x = " << x;
  }
  const ClassCounts n = countClasses(c.model);
  EXPECT_EQ(n.transparent, 5u);
  EXPECT_EQ(n.hard, 1u);
  EXPECT_EQ(n.unknown, 160u - 6u);
  EXPECT_EQ(c.stats.returns, 1u);
  EXPECT_EQ(c.stats.voxelSteps, 6u);
}

TEST(ThreeClassCarver, AVoxelHitOnceAndCrossedThreeTimesStaysHard) {
  // Beam 1 ends in voxel (5,1,1); beams 2-4 pass through it, before and after it in the scan order.
  const PointSet first = {Eigen::Vector3f(5.5f, 1.5f, 1.5f)};
  const PointSet through = {Eigen::Vector3f(8.5f, 1.5f, 1.5f), Eigen::Vector3f(9.5f, 1.5f, 1.5f),
                            Eigen::Vector3f(7.5f, 1.5f, 1.5f)};
  for (bool hitFirst : {true, false}) {
    std::vector<ScanCloudConstPtr> scans = {scanFrom({0.5, 1.5, 1.5}, first), scanFrom({0.5, 1.5, 1.5}, through)};
    if (!hitFirst) std::swap(scans[0], scans[1]);
    const CarvedModel c = carve(smallGrid(), scans);
    EXPECT_EQ(c.model.at(5, 1, 1), kCarvedHard);
    EXPECT_EQ(c.model.at(6, 1, 1), kTransparent);
    EXPECT_EQ(c.model.at(7, 1, 1), kCarvedHard);  // hit by the third beam, crossed by the first two
    EXPECT_EQ(c.model.at(8, 1, 1), kCarvedHard);
    EXPECT_EQ(c.model.at(9, 1, 1), kCarvedHard);
  }
}

TEST(ThreeClassCarver, ADiagonalBeamCrossesSixConnectedVoxels) {
  // From (0.5, 0.2, 0.5) to (3.5, 2.9, 0.5): a 2D line crossing 3 x-faces and 2 y-faces.
  const CarvedModel c = carve(smallGrid(), {scanFrom({0.5, 0.2, 0.5}, {Eigen::Vector3f(3.5f, 2.9f, 0.5f)})});
  const ClassCounts n = countClasses(c.model);
  EXPECT_EQ(n.hard, 1u);
  EXPECT_EQ(n.transparent, 5u);  // 3 + 2 face crossings = 5 voxels before the end voxel
  EXPECT_EQ(c.model.at(3, 2, 0), kCarvedHard);
  EXPECT_EQ(c.model.at(0, 0, 0), kTransparent);
}

TEST(ThreeClassCarver, AReturnOnAVoxelFaceLandsInTheVoxelBehindTheFace) {
  // A beam straight down onto the face z = 1 between voxels z = 0 and z = 1: the floor is voxel z = 0.
  const CarvedModel c = carve(smallGrid(), {scanFrom({2.5, 1.5, 3.5}, {Eigen::Vector3f(2.5f, 1.5f, 1.0f)})});
  EXPECT_EQ(c.model.at(2, 1, 0), kCarvedHard);
  EXPECT_EQ(c.model.at(2, 1, 1), kTransparent);
  EXPECT_EQ(c.model.at(2, 1, 3), kTransparent);
}

TEST(ThreeClassCarver, ScannerAndEndPointOutsideTheGridCarveOnlyTheCrossedPart) {
  // From x = -3 to x = 12 along a row: every voxel of the row is crossed, none is hard.
  const CarvedModel c = carve(smallGrid(), {scanFrom({-3.0, 2.5, 2.5}, {Eigen::Vector3f(12.0f, 2.5f, 2.5f)})});
  for (int x = 0; x < 10; ++x) EXPECT_EQ(c.model.at(x, 2, 2), kTransparent) << x;
  EXPECT_EQ(countClasses(c.model).hard, 0u);
  EXPECT_EQ(c.stats.returnsOutside, 1u);
  // A beam that misses the grid entirely carves nothing.
  const CarvedModel none = carve(smallGrid(), {scanFrom({-3.0, 8.0, 2.5}, {Eigen::Vector3f(12.0f, 8.0f, 2.5f)})});
  EXPECT_EQ(countClasses(none.model).unknown, smallGrid().voxelCount());
}

TEST(ThreeClassCarver, MissesCarveToTheMaximumRangeOnlyWhenAsked) {
  const std::vector<Eigen::Vector3f> miss = {Eigen::Vector3f(1, 0, 0)};
  const auto scan = scanFrom({0.5, 0.5, 0.5}, {}, miss, 3.2);
  const CarvedModel ignored = carve(smallGrid(), {scan});
  EXPECT_EQ(countClasses(ignored.model).transparent, 0u);
  const CarvedModel carved = carve(smallGrid(), {scan}, 1, MissPolicy::CarveToMaxRange);
  // 0.5 + 3.2 = 3.7: voxels x = 0..3 transparent, none hard.
  EXPECT_EQ(countClasses(carved.model).transparent, 4u);
  EXPECT_EQ(countClasses(carved.model).hard, 0u);
  EXPECT_EQ(carved.model.at(3, 0, 0), kTransparent);
  EXPECT_EQ(carved.model.at(4, 0, 0), kUnknown);
  EXPECT_EQ(carved.stats.missesCarved, 1u);
  // The carver's range overrides the scan's.
  const CarvedModel longer = carve(smallGrid(), {scan}, 1, MissPolicy::CarveToMaxRange, 100.0);
  EXPECT_EQ(countClasses(longer.model).transparent, 10u);
  // Without any range, carving misses is a usage error naming the class.
  ThreeClassCarver carver;
  carver.setGeometry(smallGrid());
  carver.setMissPolicy(MissPolicy::CarveToMaxRange);
  carver.setInputScan(scanFrom({0.5, 0.5, 0.5}, {}, miss, 0.0));
  CarvedModel out;
  try {
    carver.compute(out);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ThreeClassCarver"), std::string::npos) << e.what();
  }
}

TEST(ThreeClassCarver, MisuseIsReportedWithTheClassName) {
  ThreeClassCarver carver;
  CarvedModel out;
  EXPECT_THROW(carver.compute(out), std::logic_error);
  carver.setInputScan(scanFrom({0.5, 0.5, 0.5}, {Eigen::Vector3f(1.5f, 0.5f, 0.5f)}));
  try {
    carver.compute(out);
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("ThreeClassCarver: no geometry"), std::string::npos) << e.what();
  }
  // Setters only store: a bad voxel size and a null scan are refused when compute starts.
  carver.setVoxelSize(-1.0);
  EXPECT_THROW(carver.compute(out), std::invalid_argument);
  carver.setVoxelSize(0.5);
  carver.setInputScan(ScanCloudConstPtr());
  EXPECT_THROW(carver.compute(out), std::invalid_argument);
}

/// The message of the std::invalid_argument that f throws ("" when it throws none).
template <class F>
std::string invalidArgument(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ThreeClassCarver, BadParameterNamesClassAndParameter) {
  const auto scan = scanFrom({0.5, 0.5, 0.5}, {Eigen::Vector3f(1.5f, 0.5f, 0.5f)});
  CarvedModel out;
  {
    ThreeClassCarver carver;
    carver.setInputScan(scan);
    carver.setVoxelSize(-0.05);
    const std::string what = invalidArgument([&] { carver.compute(out); });
    EXPECT_NE(what.find("ThreeClassCarver: parameter 'voxelSize' must be > 0 m"), std::string::npos) << what;
    EXPECT_NE(what.find("-0.05"), std::string::npos) << what;
  }
  {
    ThreeClassCarver carver;
    carver.setInputScan(scan);
    carver.setGeometry(smallGrid());
    carver.setMissPolicy(MissPolicy::CarveToMaxRange, -1.0);
    const std::string what = invalidArgument([&] { carver.addScans(out); });
    EXPECT_NE(what.find("ThreeClassCarver: parameter 'maxRange'"), std::string::npos) << what;
  }
  {
    ThreeClassCarver carver;
    carver.setInputScan(scan);
    carver.setGeometry(smallGrid());
    carver.setThreads(-2);
    const std::string what = invalidArgument([&] { carver.compute(out); });
    EXPECT_NE(what.find("ThreeClassCarver: parameter 'threads'"), std::string::npos) << what;
  }
}

TEST(ThreeClassCarver, ComputeOverwritesItsOutput) {
  const auto a = scanFrom({0.5, 0.5, 0.5}, {Eigen::Vector3f(9.5f, 3.5f, 3.5f)});
  const auto b = scanFrom({9.5, 0.5, 3.5}, {Eigen::Vector3f(0.5f, 3.5f, 0.5f), Eigen::Vector3f(4.5f, 0.5f, 0.5f)});
  ThreeClassCarver carver;
  carver.setGeometry(smallGrid());
  carver.setInputScan(a);
  CarvedModel once, twice;
  carver.compute(once);
  carver.compute(twice);
  carver.compute(twice);
  EXPECT_EQ(twice.stats.scans, 1u);
  EXPECT_EQ(twice.stats.returns, once.stats.returns);
  EXPECT_EQ(twice.stats.voxelSteps, once.stats.voxelSteps);
  ASSERT_EQ(twice.model.size(), once.model.size());
  EXPECT_TRUE(std::equal(once.model.data(), once.model.data() + once.model.size(), twice.model.data()));
  // A compute on another scan leaves nothing of the first one.
  carver.setInputScan(*b);  // borrowed
  carver.compute(twice);
  const CarvedModel onlyB = carve(smallGrid(), {b});
  EXPECT_EQ(twice.stats.scans, 1u);
  EXPECT_TRUE(std::equal(onlyB.model.data(), onlyB.model.data() + onlyB.model.size(), twice.model.data()));
}

TEST(ThreeClassCarver, GeometryFromTheScansBoundsHoldsEveryReturnAndTheScanner) {
  ThreeClassCarver carver;
  carver.setVoxelSize(0.5, 1);
  carver.setInputScan(scanFrom({1.0, 1.0, 1.0}, {Eigen::Vector3f(3.2f, 1.1f, 1.0f), Eigen::Vector3f(1.0f, -2.1f, 0.2f)}));
  CarvedModel out;
  carver.compute(out);
  const GridGeometry& g = out.model.geometry();
  EXPECT_DOUBLE_EQ(g.voxelSize, 0.5);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(3.2, 1.1, 1.0), Eigen::Vector3d(1.0, -2.1, 0.2), Eigen::Vector3d(1, 1, 1)}) {
    EXPECT_TRUE(g.contains(g.voxelOf(p))) << p.transpose();
  }
  EXPECT_EQ(countClasses(out.model).hard, 2u);
  EXPECT_EQ(out.stats.returnsOutside, 0u);
}

TEST(ThreeClassCarver, AddScansOncePerScanEqualsOneComputeWithAllScans) {
  const auto a = scanFrom({0.5, 0.5, 0.5}, {Eigen::Vector3f(9.5f, 3.5f, 3.5f)});
  const auto b = scanFrom({9.5, 0.5, 3.5}, {Eigen::Vector3f(0.5f, 3.5f, 0.5f), Eigen::Vector3f(4.5f, 0.5f, 0.5f)});
  ThreeClassCarver carver;
  carver.setGeometry(smallGrid());
  CarvedModel incremental;
  carver.setInputScan(a);
  carver.addScans(incremental);
  carver.setInputScan(b);
  carver.addScans(incremental);
  const CarvedModel once = carve(smallGrid(), {a, b});
  EXPECT_EQ(incremental.stats.scans, 2u);
  EXPECT_EQ(incremental.stats.returns, 3u);
  ASSERT_EQ(incremental.model.size(), once.model.size());
  EXPECT_TRUE(std::equal(once.model.data(), once.model.data() + once.model.size(), incremental.model.data()));
  // Adding to a model of another grid is refused, naming the parameter.
  CarvedModel other;
  other.model = VoxelModel(GridGeometry(Eigen::Vector3i(2, 2, 2), Eigen::Vector3d::Zero(), 1.0), kUnknown);
  const std::string what = invalidArgument([&] { carver.addScans(other); });
  EXPECT_NE(what.find("ThreeClassCarver: parameter 'geometry'"), std::string::npos) << what;
}

// ---- the brute-force reference -------------------------------------------------------------

/// Does the segment a -> b (voxel units) meet the open cell [c, c + 1)^3? A slab test per cell.
bool segmentMeetsCell(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3i& c) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k], lo = c[k], hi = c[k] + 1.0;
    if (d == 0.0) {
      if (a[k] < lo || a[k] >= hi) return false;
      continue;
    }
    double ta = (lo - a[k]) / d, tb = (hi - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

/// The end point as the carver takes it: 1/1000 voxel further along the beam (three_class_carver.h).
Eigen::Vector3d nudged(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return b + (b - a).normalized() * 1e-3; }

/// Every voxel any segment meets is transparent, every voxel holding an end point hard: by
/// testing every voxel against every beam.
VoxelModel referenceCarve(const GridGeometry& g, const std::vector<ScanCloudConstPtr>& scans) {
  VoxelModel m(g, kUnknown);
  for (const auto& s : scans) {
    const Eigen::Vector3d a = (s->pose.position - g.origin) / g.voxelSize;
    for (const Eigen::Vector3f& p : s->points) {
      const Eigen::Vector3d b = nudged(a, (p.cast<double>() - g.origin) / g.voxelSize);
      for (int z = 0; z < g.dims.z(); ++z)
        for (int y = 0; y < g.dims.y(); ++y)
          for (int x = 0; x < g.dims.x(); ++x)
            if (m.at(x, y, z) == kUnknown && segmentMeetsCell(a, b, {x, y, z})) m.at(x, y, z) = kTransparent;
    }
  }
  for (const auto& s : scans) {
    const Eigen::Vector3d a = (s->pose.position - g.origin) / g.voxelSize;
    for (const Eigen::Vector3f& p : s->points) {
      const Eigen::Vector3d b = nudged(a, (p.cast<double>() - g.origin) / g.voxelSize);
      const Eigen::Vector3i v(static_cast<int>(std::floor(b.x())), static_cast<int>(std::floor(b.y())),
                              static_cast<int>(std::floor(b.z())));
      if (g.contains(v)) m.at(v) = kCarvedHard;
    }
  }
  return m;
}

/// Random scans in a 12 x 9 x 7 grid of 0.25 m voxels: scanners inside and outside the grid, end
/// points inside and outside, at random (not lattice) positions.
std::vector<ScanCloudConstPtr> randomScans(std::mt19937_64& rng, int scans, int beams) {
  std::uniform_real_distribution<double> u(-0.8, 3.8);
  std::vector<ScanCloudConstPtr> out;
  for (int s = 0; s < scans; ++s) {
    PointSet pts;
    for (int i = 0; i < beams; ++i) pts.emplace_back(u(rng), u(rng) * 0.75, u(rng) * 0.6);
    out.push_back(scanFrom({u(rng), u(rng) * 0.75, u(rng) * 0.6}, pts));
  }
  return out;
}

GridGeometry randomWorldGrid() { return GridGeometry(Eigen::Vector3i(12, 9, 7), Eigen::Vector3d(0.1, -0.2, 0.05), 0.25); }

TEST(ThreeClassCarver, AgreesWithABruteForceReferenceOnRandomWorlds) {
  std::mt19937_64 rng(20261214);
  for (int world = 0; world < 12; ++world) {
    const auto scans = randomScans(rng, 3, 40);
    const CarvedModel fast = carve(randomWorldGrid(), scans);
    const VoxelModel ref = referenceCarve(randomWorldGrid(), scans);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) differ += fast.model[i] != ref[i] ? 1 : 0;
    EXPECT_EQ(differ, 0u) << "world " << world;
  }
}

TEST(ThreeClassCarver, SegmentVoxelsAreTheCellsTheSegmentMeetsInWalkOrder) {
  std::mt19937_64 rng(7);
  const GridGeometry g = randomWorldGrid();
  std::uniform_real_distribution<double> u(-0.8, 3.8);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const auto walk = segmentVoxels(g, a, b);
    std::set<std::size_t> walked;
    for (std::size_t k = 0; k < walk.size(); ++k) {
      walked.insert(g.index(walk[k]));
      if (k > 0) {
        EXPECT_EQ((walk[k] - walk[k - 1]).cwiseAbs().sum(), 1) << "not face-connected";
      }
    }
    EXPECT_EQ(walked.size(), walk.size()) << "a voxel visited twice";
    std::set<std::size_t> met;
    const Eigen::Vector3d av = (a - g.origin) / g.voxelSize, bv = (b - g.origin) / g.voxelSize;
    for (int z = 0; z < g.dims.z(); ++z)
      for (int y = 0; y < g.dims.y(); ++y)
        for (int x = 0; x < g.dims.x(); ++x)
          if (segmentMeetsCell(av, bv, {x, y, z})) met.insert(g.index(x, y, z));
    EXPECT_EQ(walked, met) << "segment " << a.transpose() << " -> " << b.transpose();
  }
}

TEST(ThreeClassCarver, ResultIsTheSameForAnyScanOrderAndThreadCount) {
  std::mt19937_64 rng(99);
  const GridGeometry g(Eigen::Vector3i(40, 30, 20), Eigen::Vector3d::Zero(), 0.1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ScanCloudConstPtr> scans;
  for (int s = 0; s < 4; ++s) {
    PointSet pts;
    for (int i = 0; i < 20000; ++i) pts.emplace_back(4.0 * u(rng), 3.0 * u(rng), 2.0 * u(rng));
    scans.push_back(scanFrom({4.0 * u(rng), 3.0 * u(rng), 2.0 * u(rng)}, pts));
  }
  const CarvedModel base = carve(g, scans, 1);
  std::vector<ScanCloudConstPtr> reversed(scans.rbegin(), scans.rend());
  for (int threads : {1, 2, 4, 7}) {
    for (const auto* order : {&scans, &reversed}) {
      const CarvedModel c = carve(g, *order, threads);
      EXPECT_TRUE(std::equal(base.model.data(), base.model.data() + base.model.size(), c.model.data()))
          << threads << " threads";
      EXPECT_EQ(c.stats.voxelSteps, base.stats.voxelSteps);
    }
  }
}

// ---- beams that stop at surfaces (BeamExtent::ToFirstSurface) ------------------------------

CarvedModel carveToSurface(const GridGeometry& g, const std::vector<ScanCloudConstPtr>& scans, int threads = 1) {
  ThreeClassCarver carver;
  carver.setGeometry(g);
  carver.setThreads(threads);
  carver.setBeamExtent(BeamExtent::ToFirstSurface);
  carver.setInputScans(scans);
  CarvedModel out;
  carver.compute(out);
  return out;
}

TEST(ThreeClassCarver, ToFirstSurfaceABeamStopsAtASurfaceAnyScanSaw) {
  // A row of 20 one-metre voxels. Scan A at x = 0.5 ends at x = 10.5 (a wall at voxel 10); scan B
  // at x = 19.5 ends at x = 5.5, through A's wall (a ghost, or a misregistered scan). Through
  // surfaces (the paper): 0..4 transparent, 5 hard, 6..9 transparent, 10 hard, 11..19 transparent.
  // To the first surface: A stops at B's end voxel 5 and B at A's wall, so 6..9 stay unknown.
  const GridGeometry g(Eigen::Vector3i(20, 1, 1), Eigen::Vector3d::Zero(), 1.0);
  const auto a = scanFrom({0.5, 0.5, 0.5}, {Eigen::Vector3f(10.5f, 0.5f, 0.5f)});
  const auto b = scanFrom({19.5, 0.5, 0.5}, {Eigen::Vector3f(5.5f, 0.5f, 0.5f)});
  auto row = [](const VoxelModel& m) {
    std::string out;
    for (int x = 0; x < 20; ++x) out += static_cast<char>('0' + m.at(x, 0, 0));
    return out;
  };
  EXPECT_EQ(row(carve(g, {a, b}).model), "11111211112111111111");
  for (const auto& order : {std::vector<ScanCloudConstPtr>{a, b}, std::vector<ScanCloudConstPtr>{b, a}}) {
    const CarvedModel c = carveToSurface(g, order);
    EXPECT_EQ(row(c.model), "11111200002111111111");
    EXPECT_EQ(c.stats.beamsStopped, 2u);
    EXPECT_EQ(c.stats.returnsOutside, 0u);
  }
  // A scanner standing in a hard voxel (a mount, an operator) still carves: the first voxel never stops a beam.
  const auto c = scanFrom({5.5, 0.5, 0.5}, {Eigen::Vector3f(8.5f, 0.5f, 0.5f)});
  EXPECT_EQ(row(carveToSurface(g, {b, c}).model), "00000211211111111111");
}

/// The reference for ToFirstSurface: every end voxel hard first; then each beam's cells, found by
/// testing every voxel against it and ordered by where the beam enters them, are transparent up to
/// the first hard one after the first cell.
VoxelModel referenceCarveToSurface(const GridGeometry& g, const std::vector<ScanCloudConstPtr>& scans) {
  VoxelModel m(g, kUnknown);
  auto endVoxel = [&](const Eigen::Vector3d& a, const Eigen::Vector3f& p) {
    const Eigen::Vector3d b = nudged(a, (p.cast<double>() - g.origin) / g.voxelSize);
    return Eigen::Vector3i(static_cast<int>(std::floor(b.x())), static_cast<int>(std::floor(b.y())),
                           static_cast<int>(std::floor(b.z())));
  };
  for (const auto& s : scans) {
    const Eigen::Vector3d a = (s->pose.position - g.origin) / g.voxelSize;
    for (const Eigen::Vector3f& p : s->points)
      if (g.contains(endVoxel(a, p))) m.at(endVoxel(a, p)) = kCarvedHard;
  }
  const VoxelModel hard = m.clone();
  for (const auto& s : scans) {
    const Eigen::Vector3d a = (s->pose.position - g.origin) / g.voxelSize;
    for (const Eigen::Vector3f& p : s->points) {
      const Eigen::Vector3d b = nudged(a, (p.cast<double>() - g.origin) / g.voxelSize);
      std::vector<std::pair<double, Eigen::Vector3i>> cells;  // (entry t, cell)
      for (int z = 0; z < g.dims.z(); ++z)
        for (int y = 0; y < g.dims.y(); ++y)
          for (int x = 0; x < g.dims.x(); ++x) {
            if (!segmentMeetsCell(a, b, {x, y, z})) continue;
            double t0 = 0.0;
            for (int k = 0; k < 3; ++k) {
              const double d = b[k] - a[k];
              if (d == 0.0) continue;
              const double lo = (Eigen::Vector3d(x, y, z)[k] - a[k]) / d, hi = (Eigen::Vector3d(x, y, z)[k] + 1.0 - a[k]) / d;
              t0 = std::max(t0, std::min(lo, hi));
            }
            cells.emplace_back(t0, Eigen::Vector3i(x, y, z));
          }
      std::sort(cells.begin(), cells.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const Eigen::Vector3i& c = cells[k].second;
        if (k > 0 && hard.at(c) == kCarvedHard) break;
        if (m.at(c) == kUnknown) m.at(c) = kTransparent;
      }
    }
  }
  return m;
}

TEST(ThreeClassCarver, ToFirstSurfaceAgreesWithABruteForceReferenceAndCarvesLessThanTheWalk) {
  std::mt19937_64 rng(20261218);
  const GridGeometry g = randomWorldGrid();
  std::size_t stoppedInAll = 0;
  for (int world = 0; world < 12; ++world) {
    const auto scans = randomScans(rng, 3, 40);
    const CarvedModel fast = carveToSurface(g, scans);
    const VoxelModel ref = referenceCarveToSurface(g, scans);
    const CarvedModel walk = carve(g, scans);
    std::size_t differ = 0, more = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      differ += fast.model[i] != ref[i] ? 1 : 0;
      // Never more than the walk: the same hard voxels, transparent only where the walk's are.
      more += (fast.model[i] == kCarvedHard) != (walk.model[i] == kCarvedHard) ||
                      (fast.model[i] == kTransparent && walk.model[i] != kTransparent)
                  ? 1
                  : 0;
    }
    EXPECT_EQ(differ, 0u) << "world " << world;
    EXPECT_EQ(more, 0u) << "world " << world;
    stoppedInAll += fast.stats.beamsStopped;
    // Any order of scans, any thread count, and scan by scan (addSurfaces of all, then addScans).
    const std::vector<ScanCloudConstPtr> reversed(scans.rbegin(), scans.rend());
    for (int threads : {2, 3}) {
      const CarvedModel other = carveToSurface(g, reversed, threads);
      EXPECT_TRUE(std::equal(fast.model.data(), fast.model.data() + fast.model.size(), other.model.data())) << threads;
    }
    ThreeClassCarver carver;
    carver.setGeometry(g);
    carver.setBeamExtent(BeamExtent::ToFirstSurface);
    CarvedModel byScan;
    for (const auto& s : scans) {
      carver.setInputScan(s);
      carver.addSurfaces(byScan);
    }
    for (const auto& s : reversed) {
      carver.setInputScan(s);
      carver.addScans(byScan);
    }
    EXPECT_TRUE(std::equal(fast.model.data(), fast.model.data() + fast.model.size(), byScan.model.data()));
  }
  EXPECT_GT(stoppedInAll, 0u) << "the worlds should make some beams meet a surface";
}

TEST(ThreeClassCarver, ToFirstSurfaceNeedsTheWalk) {
  ThreeClassCarver carver;
  carver.setGeometry(smallGrid());
  carver.setInputScan(scanFrom({0.5, 0.5, 0.5}, {Eigen::Vector3f(5.5f, 0.5f, 0.5f)}));
  carver.setBeamExtent(BeamExtent::ToFirstSurface);
  carver.setMethod(CarvingMethod::Projection);
  EXPECT_NE(invalidArgument([&] { carver.validate(); }).find("parameter 'beamExtent'"), std::string::npos);
}

// ---- a scanned room ------------------------------------------------------------------------

/// A 2 x 2 x 2 m room of 10 cm voxels inside one-voxel walls (22^3 grid, origin -0.1).
std::shared_ptr<VoxelModel> closedRoom() {
  const GridGeometry g(Eigen::Vector3i(22, 22, 22), Eigen::Vector3d::Constant(-0.1), 0.1);
  auto room = std::make_shared<VoxelModel>(g, kHard);
  for (int z = 1; z < 21; ++z)
    for (int y = 1; y < 21; ++y)
      for (int x = 1; x < 21; ++x) room->at(x, y, z) = kAir;
  return room;
}

/// The demo scanner over the whole sphere at `stepDeg` degrees, from 0 m.
ScannerModel sphereScanner(double stepDeg) {
  ScannerModel scanner = ScannerModel::demo();
  scanner.azimuthStepDeg = stepDeg;
  scanner.columns = static_cast<int>(std::lround(360.0 / stepDeg));
  scanner.elevationStepDeg = stepDeg;
  scanner.rows = static_cast<int>(std::lround(180.0 / stepDeg)) + 1;
  scanner.minRange = 0.0;
  return scanner;
}

/// One station's scan of `truth` (a VoxelScene) with `scanner` from `pose`.
ScanResult scanOnce(const std::shared_ptr<const VoxelModel>& truth, const ScannerModel& scanner, const Pose& pose) {
  ScanSimulator sim;
  sim.setScene(std::make_shared<VoxelScene>(truth, ClassScheme::Model));
  sim.setScanner(scanner);
  Station st;
  st.name = "s";
  st.pose = pose;
  ScanResult r;
  sim.simulate(st, r);
  return r;
}

TEST(ThreeClassCarver, GrazingReturnsOnAFloorFaceLandInTheFloorNotInTheAirAboveIt) {
  // A floor whose top face is the lattice plane z = 30.1 m (10 cm voxels; a storey 30 m up, or a
  // wall 30 m from the world origin, has this float precision: 2e-6 m), scanned at 0.2 degrees over
  // the whole sphere 0.45 m above it: floor returns up to 25 m away, at grazing angles down to 1
  // degree, each stored as float. Every hard voxel must be in the floor's top layer, none in the
  // air layer above it: the rounding of a grazing return can put it in front of the face by more
  // than the nudge along the beam moves it across (beam_walk.h); at 30 m it does not.
  auto truth = std::make_shared<VoxelModel>(GridGeometry(Eigen::Vector3i(500, 500, 20), Eigen::Vector3d(-20.3, -46.25, 28.4), 0.1), kAir);
  for (int z = 0; z <= 16; ++z)
    for (int y = 0; y < 500; ++y)
      for (int x = 0; x < 500; ++x) truth->at(x, y, z) = kHard;
  ScannerModel scanner = sphereScanner(0.2);
  scanner.maxRange = 25.0;
  Pose pose;
  pose.position = Eigen::Vector3d(4.65, -21.85, 30.55);
  const ScanResult r = scanOnce(truth, scanner, pose);
  const CarvedModel c = carve(truth->geometry(), {std::make_shared<ScanCloud>(scanCloudFrom(r))}, 2);
  std::size_t floor = 0, other = 0;
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 500; ++y)
      for (int x = 0; x < 500; ++x) {
        if (c.model.at(x, y, z) == kCarvedHard) ++(z == 16 ? floor : other);
      }
  EXPECT_EQ(other, 0u) << "hard voxels off the floor's top layer (the air above it is layer 17)";
  EXPECT_GT(floor, 10000u);
}

TEST(ThreeClassCarver, AScanFromTheMiddleOfAClosedRoomSeesItAll) {
  // A 2 x 2 x 2 m room of 10 cm voxels inside one-voxel walls (22^3 grid, origin -0.1), scanned at
  // 1 degree over the whole sphere from its centre: every air voxel is crossed (each lies on a
  // segment from the centre to a wall), every inner wall voxel is hit, and no air voxel is hard
  // (wall edges may be: a beam can end within a hair of an edge).
  auto truth = closedRoom();
  const GridGeometry& g = truth->geometry();
  const ScannerModel scanner = sphereScanner(1.0);
  ScanSimulator sim;
  sim.setScene(std::make_shared<VoxelScene>(truth, ClassScheme::Model));
  sim.setScanner(scanner);
  Station st;
  st.name = "centre";
  st.pose = Pose::fromYawPitchRoll({0.93, 1.02, 0.97}, 17.0, 0.0, 0.0);
  ScanResult r;
  sim.simulate(st, r);
  const auto scan = std::make_shared<ScanCloud>(scanCloudFrom(r));
  EXPECT_EQ(scan->points.size(), scanner.beams());
  const CarvedModel c = carve(g, {scan}, 2);
  std::size_t airNotTransparent = 0, innerWallNotHard = 0, airHard = 0;
  for (int z = 0; z < 22; ++z)
    for (int y = 0; y < 22; ++y)
      for (int x = 0; x < 22; ++x) {
        const bool air = truth->at(x, y, z) == kAir;
        const int inner = (x >= 1 && x <= 20) + (y >= 1 && y <= 20) + (z >= 1 && z <= 20);
        const bool innerWall = !air && inner == 2;  // a wall voxel facing the room (not an edge or corner)
        const std::uint8_t v = c.model.at(x, y, z);
        if (air && v != kTransparent) ++airNotTransparent;
        if (innerWall && v != kCarvedHard) ++innerWallNotHard;
        if (air && v == kCarvedHard) ++airHard;
      }
  EXPECT_EQ(airNotTransparent, 0u);
  EXPECT_EQ(innerWallNotHard, 0u);
  EXPECT_EQ(airHard, 0u);
}

TEST(ThreeClassCarver, CarvingARangeImageWithItsPoseEqualsCarvingTheScan) {
  // The same closed room as above, scanned once; the range image and the pose alone carve the
  // same model as the scan's points (misses carved to the maximum range in both).
  auto truth = closedRoom();
  const GridGeometry& g = truth->geometry();
  truth->at(10, 10, 20) = kAir;  // a hole in the ceiling: some beams leave and return nothing
  truth->at(10, 10, 21) = kAir;
  ScannerModel scanner = sphereScanner(2.0);
  scanner.maxRange = 5.0;
  Station st;
  st.name = "s";
  st.pose = Pose::fromYawPitchRoll({1.01, 0.97, 1.03}, 30.0, 5.0, -3.0);
  const ScanResult r = scanOnce(truth, scanner, st.pose);
  const ScanCloud fromScan = scanCloudFrom(r);
  const ScanCloud fromImage = scanCloudFromRangeImage(r.image, scanner, st.pose, "s");
  EXPECT_EQ(fromImage.points.size(), fromScan.points.size());
  EXPECT_EQ(fromImage.misses.size(), fromScan.misses.size());
  const CarvedModel a = carve(g, {std::make_shared<ScanCloud>(fromScan)}, 1, MissPolicy::CarveToMaxRange);
  const CarvedModel b = carve(g, {std::make_shared<ScanCloud>(fromImage)}, 1, MissPolicy::CarveToMaxRange);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.model.size(); ++i) differ += a.model[i] != b.model[i] ? 1 : 0;
  // Points rebuilt from float ranges differ from the simulator's by rounding (micrometres): a voxel
  // or two at faces may flip; no more.
  EXPECT_LE(differ, 2u);
  EXPECT_EQ(a.model.at(10, 10, 21), kTransparent) << "the miss through the hole is carved";
  EXPECT_THROW((void)scanCloudFromRangeImage(r.image, ScannerModel::demo(), st.pose, "s"), std::invalid_argument);
}

}  // namespace
}  // namespace voxnav

// ScanSimulator: range images and organised clouds in worlds whose answers the geometry gives.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <voxnav/simulation/mesh_scene.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

#include "scan_worlds.h"

namespace voxnav {
namespace {

RayScene::ConstPtr roomMesh() { return std::make_shared<MeshScene>(test::boxRoomMesh()); }
RayScene::ConstPtr roomVoxels() { return std::make_shared<VoxelScene>(test::boxRoomModel(), ClassScheme::Model); }

ScanResult scan(const RayScene::ConstPtr& scene, const ScannerModel& scanner, const Pose& pose, int threads = 0,
                bool normals = false) {
  ScanSimulator sim;
  sim.setScene(scene);
  sim.setScanner(scanner);
  sim.setThreads(threads);
  sim.setWantNormals(normals);
  ScanResult result;
  sim.simulate(Station{"s", pose}, result);
  return result;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(ScanSimulator, RangeImageDimensionsFollowTheScanner) {
  const ScanResult r = scan(roomMesh(), ScannerModel::demo(), Pose::fromYawPitchRoll({3, 2, 1.5}, 0, 0, 0));
  EXPECT_EQ(r.image.columns, 720);
  EXPECT_EQ(r.image.rows, 301);
  EXPECT_EQ(r.image.range.size(), 216720u);
  EXPECT_EQ(r.points.size(), 216720u);
  EXPECT_EQ(r.beams, 216720u);
  EXPECT_EQ(r.hits, 216720u);  // a closed room: every beam returns
  EXPECT_TRUE(r.normals.empty());
  EXPECT_EQ(r.scanner.name, "demo");
  EXPECT_EQ(r.station.name, "s");
  ScannerModel small = ScannerModel::demo();
  small.columns = 10;
  small.rows = 7;
  EXPECT_EQ(scan(roomMesh(), small, Pose{}).image.range.size(), 70u);
}

TEST(ScanSimulator, BoxRoomRangesAreTheDistancesToTheWalls) {
  ScannerModel scanner = ScannerModel::demo();
  scanner.rows = 361;  // the whole sphere, down to -90
  const Eigen::Vector3d p(2.1, 1.7, 1.3);
  const Pose pose = Pose::fromYawPitchRoll(p, 0, 0, 0);
  const ScanResult mesh = scan(roomMesh(), scanner, pose);
  const ScanResult voxels = scan(roomVoxels(), scanner, pose);
  double worstMesh = 0, worstVoxel = 0;
  for (int r = 0; r < scanner.rows; ++r) {
    for (int c = 0; c < scanner.columns; ++c) {
      const Eigen::Vector3d d = scanner.direction(r, c);
      const double expected = test::roomDistance(p, d);
      worstMesh = std::max(worstMesh, std::abs(mesh.image.at(r, c) - expected) / expected);
      worstVoxel = std::max(worstVoxel, std::abs(voxels.image.at(r, c) - expected));
      // The point lies on a wall: one coordinate at the room's bounds.
      const Eigen::Vector3f q = mesh.points[static_cast<std::size_t>(r) * 720 + static_cast<std::size_t>(c)];
      const double toWall = std::min((q.cast<double>() - test::kRoomMin).cwiseAbs().minCoeff(),
                                     (q.cast<double>() - test::kRoomMax).cwiseAbs().minCoeff());
      ASSERT_LT(toWall, 1e-4);
    }
  }
  EXPECT_LT(worstMesh, 1e-4);   // float precision
  EXPECT_LT(worstVoxel, 1e-4);  // the faces lie on voxel boundaries: entry distance = wall distance
  EXPECT_EQ(mesh.hits, scanner.beams());
  EXPECT_EQ(voxels.hits, scanner.beams());
}

TEST(ScanSimulator, BeamsThatLeaveAnOpenModelAreNaNAndMakeNoPoints) {
  // A floor only: 4 x 4 m, 10 cm thick, its top at z = 0.1; the station 1.5 m above it.
  const GridGeometry g(Eigen::Vector3i(80, 80, 60), Eigen::Vector3d(0, 0, 0), 0.05);
  auto model = std::make_shared<VoxelModel>(g, kAir);
  test::fillBox(*model, {0, 0, 0}, {4, 4, 0.1}, kHard);
  const auto scene = std::make_shared<VoxelScene>(model, ClassScheme::Model);
  ScannerModel scanner = ScannerModel::demo();
  scanner.rows = 361;
  const Eigen::Vector3d p(2.0, 2.0, 1.6);
  const ScanResult r = scan(scene, scanner, Pose::fromYawPitchRoll(p, 0, 0, 0));
  std::size_t expectedHits = 0, ambiguous = 0, finitePoints = 0;
  for (int row = 0; row < scanner.rows; ++row) {
    for (int c = 0; c < scanner.columns; ++c) {
      const std::size_t i = static_cast<std::size_t>(row) * 720 + static_cast<std::size_t>(c);
      const Eigen::Vector3d d = scanner.direction(row, c);
      const float range = r.image.range[i];
      EXPECT_EQ(std::isnan(range), !r.points[i].allFinite());
      EXPECT_EQ(std::isnan(range), std::isnan(r.points[i].x()) && std::isnan(r.points[i].y()) && std::isnan(r.points[i].z()));
      finitePoints += r.points[i].allFinite();
      if (d.z() >= 0) {  // upwards and horizontal: into the open
        EXPECT_TRUE(std::isnan(range)) << row << " " << c;
        continue;
      }
      // Downwards: the floor's top at z = 0.1 where the beam comes down inside the 4 x 4 m slab;
      // a beam that would come down beyond it leaves the grid (the slab spans it) above the slab.
      const double t = (0.1 - p.z()) / d.z();
      const Eigen::Vector3d q = p + t * d;
      const double margin = std::min({q.x(), 4.0 - q.x(), q.y(), 4.0 - q.y()});
      if (std::abs(margin) < 1e-3) {  // through the slab's edge: either way
        ++ambiguous;
      } else if (margin > 0) {
        ++expectedHits;
        EXPECT_NEAR(range, t, 1e-4) << row << " " << c;
      } else {
        EXPECT_TRUE(std::isnan(range)) << row << " " << c;
      }
    }
  }
  EXPECT_GE(r.hits, expectedHits);
  EXPECT_LE(r.hits, expectedHits + ambiguous);
  EXPECT_EQ(r.hits, finitePoints);
  EXPECT_LT(r.hits, r.beams * 6 / 10);  // most of the sphere sees nothing
  // Merging drops the NaN points: two scans give both scans' returns.
  const ScanResult r2 = scan(scene, scanner, Pose::fromYawPitchRoll({1, 1, 1}, 0, 0, 0));
  const PointSet merged = mergeScans({r, r2});
  EXPECT_EQ(merged.size(), r.hits + r2.hits);
  for (const Eigen::Vector3f& q : merged) ASSERT_TRUE(q.allFinite());
}

TEST(ScanSimulator, MeasuredNoiseSigmaIsTheScannersWithinFivePercent) {
  ScannerModel scanner = ScannerModel::demo();
  scanner.rows = 361;
  scanner.rangeNoiseSigma = 0.01;
  scanner.seed = 42;
  const Pose pose = Pose::fromYawPitchRoll({3, 2, 1.5}, 0, 0, 0);
  const auto scene = roomMesh();
  const ScanResult noisy = scan(scene, scanner, pose);
  scanner.rangeNoiseSigma = 0.0;
  const ScanResult clean = scan(scene, scanner, pose);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < clean.image.range.size(); ++i) {
    const double e = static_cast<double>(noisy.image.range[i]) - clean.image.range[i];
    sum += e;
    sum2 += e * e;
    ++n;
  }
  ASSERT_EQ(n, 259920u);
  const double mean = sum / static_cast<double>(n);
  const double sigma = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  EXPECT_NEAR(sigma, 0.01, 0.0005);
  EXPECT_NEAR(mean, 0.0, 4 * 0.01 / std::sqrt(static_cast<double>(n)));
  // Another seed: other noise, the same spread.
  scanner.rangeNoiseSigma = 0.01;
  scanner.seed = 43;
  const ScanResult other = scan(scene, scanner, pose);
  EXPECT_FALSE(sameBits(other.image.range, noisy.image.range));
}

TEST(ScanSimulator, IdenticalOutputForOneTwoAndThreeThreads) {
  ScannerModel scanner = ScannerModel::demo();
  scanner.rangeNoiseSigma = 0.005;
  scanner.seed = 7;
  const Pose pose = Pose::fromYawPitchRoll({2.3, 2.9, 1.55}, 20, 3, -2);
  for (const RayScene::ConstPtr& scene :
       {RayScene::ConstPtr(std::make_shared<VoxelScene>(test::buildingModel(2), ClassScheme::Model)),
        RayScene::ConstPtr(std::make_shared<MeshScene>(voxelSurfaceMesh(*test::buildingModel(2), kHard)))}) {
    const ScanResult a = scan(scene, scanner, pose, 1, true);
    const ScanResult b = scan(scene, scanner, pose, 2, true);
    const ScanResult c = scan(scene, scanner, pose, 3, true);
    EXPECT_TRUE(sameBits(a.image.range, b.image.range)) << scene->className();
    EXPECT_TRUE(sameBits(a.image.range, c.image.range)) << scene->className();
    EXPECT_TRUE(sameBits(a.points, b.points));
    EXPECT_TRUE(sameBits(a.points, c.points));
    EXPECT_TRUE(sameBits(a.normals, c.normals));
    EXPECT_TRUE(sameBits(a.incidenceDeg, c.incidenceDeg));
    EXPECT_EQ(a.hits, c.hits);
    EXPECT_GT(a.hits, a.beams / 2);
  }
}

TEST(ScanSimulator, AYawedStationHitsTheSameWalls) {
  const ScannerModel scanner = ScannerModel::demo();  // 0.5 degrees: 90 degrees are 180 columns
  const auto scene = roomMesh();
  const Eigen::Vector3d p(2.0, 1.5, 1.5);
  const ScanResult r0 = scan(scene, scanner, Pose::fromYawPitchRoll(p, 0, 0, 0));
  const ScanResult r90 = scan(scene, scanner, Pose::fromYawPitchRoll(p, 90, 0, 0));
  const ScanResult r180 = scan(scene, scanner, Pose::fromYawPitchRoll(p, 180, 0, 0));
  // Forward (row 180 = horizontal, column 0): the east wall at 4 m; yawed 90, the north wall at
  // 2.5 m; yawed 180, the west wall at 2 m.
  EXPECT_NEAR(r0.image.at(180, 0), 4.0, 1e-5);
  EXPECT_NEAR(r90.image.at(180, 0), 2.5, 1e-5);
  EXPECT_NEAR(r180.image.at(180, 0), 2.0, 1e-5);
  // Yawing by 90 degrees shifts the image by 180 columns: r90(row, c) = r0(row, c + 180).
  double worst90 = 0, worst180 = 0;
  for (int row = 0; row < scanner.rows; ++row) {
    for (int c = 0; c < scanner.columns; ++c) {
      worst90 = std::max(worst90, static_cast<double>(std::abs(r90.image.at(row, c) - r0.image.at(row, (c + 180) % 720))));
      worst180 = std::max(worst180, static_cast<double>(std::abs(r180.image.at(row, c) - r0.image.at(row, (c + 360) % 720))));
    }
  }
  EXPECT_LT(worst90, 1e-4);
  EXPECT_LT(worst180, 1e-4);
  // The points are world positions: the same wall points whatever the yaw.
  const Eigen::Vector3f a = r90.points[180 * 720 + 0], b = r0.points[180 * 720 + 180];
  EXPECT_LT((a - b).norm(), 1e-4f);
  EXPECT_NEAR(a.y(), 4.0f, 1e-4f);
}

TEST(ScanSimulator, NormalsAndIncidenceAngles) {
  ScannerModel scanner = ScannerModel::demo();
  scanner.rows = 361;
  const Eigen::Vector3d p(3.0, 2.0, 1.0);
  for (const RayScene::ConstPtr& scene : {roomMesh(), roomVoxels()}) {
    const ScanResult r = scan(scene, scanner, Pose::fromYawPitchRoll(p, 0, 0, 0), 0, true);
    ASSERT_EQ(r.normals.size(), r.beams);
    ASSERT_EQ(r.incidenceDeg.size(), r.beams);
    const std::size_t down = 360 * 720, forward = 180 * 720, diagonal = 270 * 720;  // -90, 0, -45 degrees
    EXPECT_NEAR(r.incidenceDeg[down], 0.0f, 1e-3f) << scene->className();
    EXPECT_LT((r.normals[down] - Eigen::Vector3f(0, 0, 1)).norm(), 1e-5f);
    EXPECT_NEAR(r.incidenceDeg[forward], 0.0f, 1e-3f);  // the east wall, head on
    EXPECT_LT((r.normals[forward] - Eigen::Vector3f(-1, 0, 0)).norm(), 1e-5f);
    EXPECT_NEAR(r.incidenceDeg[diagonal], 45.0f, 1e-3f);  // the floor 1 m ahead
    EXPECT_NEAR(r.image.range[diagonal], std::sqrt(2.0f), 1e-4f);
  }
}

TEST(ScanSimulator, PointsAreOriginPlusRangeTimesDirection) {
  const ScannerModel scanner = ScannerModel::demo();
  const Pose pose = Pose::fromYawPitchRoll({2.5, 1.5, 1.2}, 33, 4, -3);
  const ScanResult r = scan(roomVoxels(), scanner, pose);
  for (int row = 0; row < scanner.rows; row += 7) {
    for (int c = 0; c < scanner.columns; c += 11) {
      const std::size_t i = static_cast<std::size_t>(row) * 720 + static_cast<std::size_t>(c);
      const Eigen::Vector3d d = pose.orientation * scanner.direction(row, c);
      const Eigen::Vector3d expected = pose.position + static_cast<double>(r.image.range[i]) * d;
      ASSERT_LT((r.points[i].cast<double>() - expected).norm(), 1e-5);
    }
  }
}

TEST(ScanSimulator, RejectsMisuse) {
  ScanSimulator sim;
  ScanResult r;
  try {
    sim.simulate(Station{}, r);
    ADD_FAILURE() << "no scene was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("ScanSimulator"), std::string::npos);
  }
  sim.setScene(roomMesh());
  ScannerModel bad = ScannerModel::demo();
  bad.rows = 0;
  sim.setScanner(bad);
  EXPECT_THROW(sim.simulate(Station{}, r), std::invalid_argument);
}

TEST(ScanSimulator, BadParameterNamesClassAndParameter) {
  const RayScene::ConstPtr scene = roomVoxels();
  ScanSimulator sim;
  sim.setScene(*scene);  // borrowed
  ScannerModel bad = ScannerModel::demo();
  bad.rows = 0;
  sim.setScanner(bad);
  ScanResult r;
  try {
    sim.simulate(Station{}, r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("ScanSimulator: parameter 'scanner' is not valid: ", 0), 0u) << what;
    EXPECT_NE(what.find("rows must be positive (got 0)"), std::string::npos) << what;
  }
  sim.setScanner(ScannerModel::demo());
  sim.setThreads(-1);
  try {
    sim.simulate(Station{}, r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ScanSimulator: parameter 'threads' must be >= 0 (0: all cores), got -1");
  }
}

}  // namespace
}  // namespace voxnav

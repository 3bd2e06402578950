#include <gtest/gtest.h>

#include "../common/input_error.h"

#include "../common/temp_dir.h"
#include "room_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Eigenvalues>

#include <voxnav/core/errors.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/threedtk.h>

using namespace voxnav;
using namespace voxnav::io;
using namespace voxnav::test;

namespace {

const std::string kRealDir = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/scans/3dtk";

/// Points of a cloud hashed into cubic cells, for neighbour queries within one cell size.
class CellHash {
 public:
  CellHash(const PointSet& points, double cell) : points_(points), cell_(cell) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[key(cellOf(points[i]))].push_back(i);
  }
  /// Indices of the points within `radius` (<= cell) of p.
  void near(const Eigen::Vector3f& p, double radius, std::vector<std::size_t>& out) const {
    out.clear();
    const Eigen::Vector3i c = cellOf(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second) {
            if ((points_[i] - p).norm() <= radius) out.push_back(i);
          }
        }
  }

 private:
  [[nodiscard]] Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const {
    return (p.cast<double>() / cell_).array().floor().cast<int>();
  }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x() + (1 << 20)) << 42) ^ (static_cast<std::int64_t>(c.y() + (1 << 20)) << 21) ^
           static_cast<std::int64_t>(c.z() + (1 << 20));
  }
  const PointSet& points_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

/// Least-squares plane through points: returns the unit normal (smallest principal axis).
Eigen::Vector3d planeNormal(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d* centroid = nullptr,
                            double* rms = nullptr) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (centroid) *centroid = c;
  if (rms) *rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)) / static_cast<double>(pts.size()));
  return es.eigenvectors().col(0);
}

}  // namespace

TEST(ThreeDtk, AxesTurnLeftHandedYUpCentimetresIntoOurFrame) {
  // x = z3 / 100 (forward), y = -x3 / 100 (left), z = y3 / 100 (up).
  const Eigen::Vector3d p = fromThreeDtk(Eigen::Vector3d(100.0, 200.0, 300.0));
  EXPECT_NEAR((p - Eigen::Vector3d(3.0, -1.0, 2.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(threeDtkAxes().determinant(), -1.0, 1e-12);  // a reflection: left- to right-handed
}

TEST(ThreeDtk, RotationIsRxRyRzOfTheEulerAngles) {
  // 3DTK's EulerToMatrix4 for (rx, ry, rz) = (0, 90, 0) maps its z axis (forward) to its x axis.
  const Eigen::Matrix3d M = threeDtkRotation(Eigen::Vector3d(0.0, 90.0, 0.0));
  EXPECT_NEAR((M * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  // Element by element against EulerToMatrix4's formulas for general angles.
  const double rx = 0.3, ry = -0.7, rz = 1.1;
  const Eigen::Matrix3d A = threeDtkRotation(Eigen::Vector3d(rx, ry, rz) * 180.0 / M_PI);
  const double sx = std::sin(rx), cx = std::cos(rx), sy = std::sin(ry), cy = std::cos(ry), sz = std::sin(rz),
               cz = std::cos(rz);
  Eigen::Matrix3d B;
  B << cy * cz, -cy * sz, sy,                                     //
      sx * sy * cz + cx * sz, -sx * sy * sz + cx * cz, -sx * cy,  //
      -cx * sy * cz + sx * sz, cx * sy * sz + sx * cz, cx * cy;
  EXPECT_LT((A - B).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ThreeDtk, PoseTurnsForwardToTheRightForNinetyDegreesAboutUp) {
  // In 3DTK, the pose (0, 90, 0) turns forward (z3) into x3 (right); in our frame forward (x)
  // becomes -y (right), a rotation of -90 degrees about z.
  const Pose pose = poseFromThreeDtk(Eigen::Vector3d(100.0, 50.0, 200.0), Eigen::Vector3d(0.0, 90.0, 0.0));
  EXPECT_NEAR((pose.orientation * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((pose.orientation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((pose.position - Eigen::Vector3d(2.0, -1.0, 0.5)).norm(), 0.0, 1e-12);
}

TEST(ThreeDtk, PoseConversionRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-170.0, 170.0), pitch(-85.0, 85.0), pos(-2000.0, 2000.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d t(pos(rng), pos(rng), pos(rng)), e(angle(rng), pitch(rng), angle(rng));
    const Pose pose = poseFromThreeDtk(t, e);
    Eigen::Vector3d t2, e2;
    poseToThreeDtk(pose, t2, e2);
    const Pose back = poseFromThreeDtk(t2, e2);
    EXPECT_LT((t2 - t).norm(), 1e-9);
    EXPECT_LT(angleBetween(back.orientation, pose.orientation), 1e-9);
  }
}

TEST(ThreeDtk, HandWrittenScanLandsWhereThePoseSays) {
  TempDir dir;
  // Scanner 1 m forward of itself; pose: at (100, 50, 200) cm, turned 90 degrees about 3DTK's y.
  writeText(dir.file("scan000.3d"), "# a comment\n100 0 0\n0 0 100 7 8\n\n0 100 0\n");
  writeText(dir.file("scan000.pose"), "100 50 200\n0 90 0\n");
  const ScanCloud s = readThreeDtkScan(dir.file("scan000.3d"));
  EXPECT_EQ(s.name, "scan000");
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_TRUE(s.misses.empty());
  // 3DTK world: M3 * p + t3 with M3 = Ry(90): (100,0,0) -> (0,0,-100) + t3 = (100, 50, 100);
  // ours: (z3, -x3, y3) / 100.
  EXPECT_NEAR((s.points[0] - Eigen::Vector3f(1.0f, -1.0f, 0.5f)).norm(), 0.0f, 1e-6f);
  // (0,0,100) -> (100,0,0) + t3 = (200, 50, 200) -> (2, -2, 0.5).
  EXPECT_NEAR((s.points[1] - Eigen::Vector3f(2.0f, -2.0f, 0.5f)).norm(), 0.0f, 1e-6f);
  // (0,100,0) (up) -> (100, 150, 200) -> (2, -1, 1.5).
  EXPECT_NEAR((s.points[2] - Eigen::Vector3f(2.0f, -1.0f, 1.5f)).norm(), 0.0f, 1e-6f);
}

TEST(ThreeDtk, RoomScanRoundTripsOntoTheWalls) {
  TempDir dir;
  const ScanCloud room = scanCloudFrom(roomScan(roomPose()));
  writeThreeDtkScan(dir.file("scan004.3d"), room);
  EXPECT_TRUE(std::filesystem::exists(dir.file("scan004.pose")));
  const auto scans = readScans(dir.file("scan004.3d"));
  ASSERT_EQ(scans.size(), 1u);
  const ScanCloud& s = scans[0];
  EXPECT_LT((s.pose.position - room.pose.position).norm(), 1e-7);
  EXPECT_LT(angleBetween(s.pose.orientation, room.pose.orientation), 1e-8);
  ASSERT_EQ(s.points.size(), room.points.size());
  double worst = 0.0, worstWall = 0.0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    worst = std::max(worst, static_cast<double>((s.points[i] - room.points[i]).norm()));
    worstWall = std::max(worstWall, wallDistance(s.points[i]));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(worstWall, 1e-3);
}

TEST(ThreeDtk, RangeLimitsComeFromConfigIniOrOptions) {
  TempDir dir;
  // Distances 30, 60, 3276 cm; an old-style "W x H" header line first.
  writeText(dir.file("scan000.3d"), "3 x 1\n30 0 0\n0 60 0\n0 0 3276\n");
  writeText(dir.file("scan000.pose"), "0 0 0\n0 0 0\n");
  ScanCloud s = readThreeDtkScan(dir.file("scan000.3d"));
  EXPECT_EQ(s.points.size(), 3u);  // no config.ini: nothing dropped, no maximum range
  EXPECT_TRUE(s.misses.empty());
  writeText(dir.file("config.ini"),
            "max=3276 # maximum point distance to display\nmin=48   # minimum point distance\n");
  s = readThreeDtkScan(dir.file("scan000.3d"));
  EXPECT_DOUBLE_EQ(s.maxRange, 32.76);
  ASSERT_EQ(s.points.size(), 1u);  // 30 cm < 48 cm dropped; the point at 3276 cm is "no echo"
  ASSERT_EQ(s.misses.size(), 1u);
  EXPECT_NEAR((s.misses[0] - Eigen::Vector3f(1, 0, 0)).norm(), 0.0f, 1e-6f);  // 3DTK's z is our x
  ThreeDtkOptions o;
  o.atMaxRange = MaxRangePoints::Drop;
  s = readThreeDtkScan(dir.file("scan000.3d"), o);
  EXPECT_EQ(s.points.size(), 1u);
  EXPECT_TRUE(s.misses.empty());
  o.atMaxRange = MaxRangePoints::Keep;
  o.minRange = 0.0;
  EXPECT_EQ(readThreeDtkScan(dir.file("scan000.3d"), o).points.size(), 3u);
  o = ThreeDtkOptions();
  o.useConfigIni = false;
  EXPECT_DOUBLE_EQ(readThreeDtkScan(dir.file("scan000.3d"), o).maxRange, 0.0);
}

TEST(ThreeDtk, DirectoryReadsScansInOrderUntilAGap) {
  TempDir dir;
  for (int i : {0, 1, 3}) {
    char name[32];
    std::snprintf(name, sizeof name, "scan%03d", i);
    writeText(dir.file(std::string(name) + ".3d"), "100 0 0\n");
    writeText(dir.file(std::string(name) + ".pose"), std::to_string(i * 100) + " 0 0\n0 0 0\n");
  }
  const auto scans = readThreeDtkDirectory(dir.path().string());
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[1].name, "scan001");
  EXPECT_NEAR(scans[1].pose.position.y(), -1.0, 1e-12);  // x3 = 100 cm -> y = -1 m
  EXPECT_NE(inputError([&] { (void)readThreeDtkDirectory(dir.file("none")); }).find("no 3DTK scan"), std::string::npos);
}

TEST(ThreeDtk, MissingPoseFileIsRejected) {
  TempDir dir;
  writeText(dir.file("scan000.3d"), "1 2 3\n");
  const std::string m = inputError([&] { (void)readThreeDtkScan(dir.file("scan000.3d")); });
  EXPECT_NE(m.find("scan000.pose"), std::string::npos) << m;
  EXPECT_NE(m.find("missing pose file"), std::string::npos) << m;
}

TEST(ThreeDtk, BadLinesNameFileAndLine) {
  TempDir dir;
  writeText(dir.file("scan000.pose"), "0 0 0\n0 0 0\n");
  writeText(dir.file("scan000.3d"), "1 2 3\n4 5 six\n");
  std::string m = inputError([&] { (void)readThreeDtkScan(dir.file("scan000.3d")); });
  EXPECT_NE(m.find("scan000.3d:2: not a number: 'six'"), std::string::npos) << m;
  writeText(dir.file("scan000.3d"), "1 2 3\n\n4 5\n");
  m = inputError([&] { (void)readThreeDtkScan(dir.file("scan000.3d")); });
  EXPECT_NE(m.find("scan000.3d:3: expected x y z"), std::string::npos) << m;
  writeText(dir.file("scan000.3d"), "1 2 3\n");
  writeText(dir.file("scan000.pose"), "0 0 0\n0 0\n");
  m = inputError([&] { (void)readThreeDtkScan(dir.file("scan000.3d")); });
  EXPECT_NE(m.find("scan000.pose:2: expected 3 numbers (Euler angles, degrees), got 2"), std::string::npos) << m;
  writeText(dir.file("scan000.pose"), "0 0 0\n");
  m = inputError([&] { (void)readThreeDtkScan(dir.file("scan000.3d")); });
  EXPECT_NE(m.find("no second line"), std::string::npos) << m;
  writeText(dir.file("scan000.pose"), "0 0 0\n0 0 0\n");
  writeText(dir.file("config.ini"), "min=forty\n");
  m = inputError([&] { (void)readThreeDtkScan(dir.file("scan000.3d")); });
  EXPECT_NE(m.find("config.ini:1: 'min' is not a distance"), std::string::npos) << m;
}

namespace {

/// The floor under a scanner: the plane through the points within 2.5 m horizontally and more
/// than 25 cm below it, refitted twice without the points more than 5 cm off the plane.
struct Floor {
  double tiltDeg = 0.0, depth = 0.0;  // normal's angle to z; how far below the scanner
  std::size_t points = 0;
};
Floor floorUnder(const ScanCloud& s) {
  const Eigen::Vector3d o = s.pose.position;
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : s.points) {
    const Eigen::Vector3d q = p.cast<double>();
    if ((q - o).head<2>().norm() < 2.5 && q.z() < o.z() - 0.25) pts.push_back(q);
  }
  Floor f;
  if (pts.size() < 10) return f;
  Eigen::Vector3d c, n;
  for (int it = 0; it < 3; ++it) {
    n = planeNormal(pts, &c);
    std::vector<Eigen::Vector3d> keep;
    for (const auto& q : pts) {
      if (std::abs(n.dot(q - c)) < 0.05) keep.push_back(q);
    }
    pts.swap(keep);
  }
  f.points = pts.size();
  f.tiltDeg = std::acos(std::min(1.0, std::abs(n.z()))) * 180.0 / M_PI;
  f.depth = o.z() - c.z();
  return f;
}

/// Point-to-plane distances (m) of every 5th point of `a` to the local planes of `b` (the points
/// of b within 10 cm, at least 8), sorted; the fraction of a's sampled points that had such a plane.
std::vector<double> planeDistances(const ScanCloud& a, const ScanCloud& b, double& overlapFraction) {
  CellHash hash(b.points, 0.1);
  std::vector<double> d;
  std::vector<std::size_t> near;
  std::vector<Eigen::Vector3d> local;
  std::size_t sampled = 0;
  for (std::size_t i = 0; i < a.points.size(); i += 5) {
    ++sampled;
    hash.near(a.points[i], 0.1, near);
    if (near.size() < 8) continue;
    local.clear();
    for (std::size_t j : near) local.push_back(b.points[j].cast<double>());
    Eigen::Vector3d c;
    const Eigen::Vector3d n = planeNormal(local, &c);
    d.push_back(std::abs(n.dot(a.points[i].cast<double>() - c)));
  }
  std::sort(d.begin(), d.end());
  overlapFraction = sampled ? static_cast<double>(d.size()) / static_cast<double>(sampled) : 0.0;
  return d;
}

/// The scan with its points re-posed: p -> R' R^T (p - t) + t.
ScanCloud withRotation(const ScanCloud& s, const Eigen::Matrix3d& Rnew) {
  ScanCloud out = s;
  const Eigen::Matrix3d R = s.pose.orientation.toRotationMatrix();
  for (auto& p : out.points)
    p = (Rnew * (R.transpose() * (p.cast<double>() - s.pose.position)) + s.pose.position).cast<float>();
  return out;
}

double medianOf(const std::vector<double>& sorted) { return sorted.empty() ? 1e9 : sorted[sorted.size() / 2]; }

}  // namespace

TEST(ThreeDtk, RealCorridorScansAreUprightAndOverlap) {
  if (!std::filesystem::exists(kRealDir + "/scan000.3d")) GTEST_SKIP() << "shared test data not present: " << kRealDir;
  const auto scans = readThreeDtkDirectory(kRealDir);
  ASSERT_EQ(scans.size(), 3u);
  for (const ScanCloud& s : scans) {
    EXPECT_DOUBLE_EQ(s.maxRange, 32.76);  // config.ini
    EXPECT_GT(s.points.size(), 77000u);   // of 81,359 lines: the robot's body (< 48 cm) and "no echo" points out
    EXPECT_GT(s.misses.size(), 1000u);    // the points at 3276 cm
    const Floor f = floorUnder(s);
    std::printf(
        "%s: %zu returns, %zu misses, scanner at (%.3f %.3f %.3f) m; floor %.3f m below it, normal %.2f deg "
        "from z (%zu points)\n",
        s.name.c_str(), s.points.size(), s.misses.size(), s.pose.position.x(), s.pose.position.y(), s.pose.position.z(),
        f.depth, f.tiltDeg, f.points);
    // z is up: the floor is under the scanner and nearly level. (The data's floor descends about
    // 4-5 degrees along the scanner's forward axis already in scan000, whose pose is the identity:
    // a tilt of the raw scanner data, not of the conversion.)
    EXPECT_GT(f.points, 5000u);
    EXPECT_LT(f.tiltDeg, 6.0);
    EXPECT_GT(f.depth, 0.3);
    EXPECT_LT(f.depth, 0.5);
  }
  for (std::size_t k = 1; k < scans.size(); ++k) {
    double overlap = 0.0;
    const std::vector<double> d = planeDistances(scans[k], scans[k - 1], overlap);
    ASSERT_FALSE(d.empty());
    const double median = medianOf(d), p90 = d[d.size() * 9 / 10];
    std::printf("%s against %s: %.0f%% of its points overlap; point-to-plane distance median %.4f m, 90%% %.4f m\n",
                scans[k].name.c_str(), scans[k - 1].name.c_str(), 100.0 * overlap, median, p90);
    EXPECT_GT(overlap, 0.5);
    EXPECT_LT(median, 0.02);
    EXPECT_LT(p90, 0.05);
  }
}

TEST(ThreeDtk, RealScansOverlapBestWithThreeDtksRotationDirection) {
  // The inverse rotation (R^T) or none at all fits the scans together worse than ours.
  if (!std::filesystem::exists(kRealDir + "/scan000.3d")) GTEST_SKIP() << "shared test data not present: " << kRealDir;
  const auto scans = readThreeDtkDirectory(kRealDir);
  ASSERT_EQ(scans.size(), 3u);
  double overlap = 0.0;
  const double ours = medianOf(planeDistances(scans[2], scans[1], overlap));
  const Eigen::Matrix3d R1 = scans[1].pose.orientation.toRotationMatrix(),
                        R2 = scans[2].pose.orientation.toRotationMatrix();
  const double inverse =
      medianOf(planeDistances(withRotation(scans[2], R2.transpose()), withRotation(scans[1], R1.transpose()), overlap));
  const double none = medianOf(planeDistances(withRotation(scans[2], Eigen::Matrix3d::Identity()),
                                              withRotation(scans[1], Eigen::Matrix3d::Identity()), overlap));
  std::printf(
      "scan002 against scan001, median point-to-plane distance: ours %.4f m, inverse rotation %.4f m, no rotation %.4f "
      "m\n",
      ours, inverse, none);
  EXPECT_LT(ours, 0.6 * inverse);
  EXPECT_LT(ours, 0.6 * none);
}

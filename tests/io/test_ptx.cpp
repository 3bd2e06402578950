#include <gtest/gtest.h>

#include "../common/input_error.h"

#include "../common/temp_dir.h"
#include "room_scan.h"

#include <fstream>
#include <string>
#include <vector>

#include <voxnav/core/errors.h>
#include <voxnav/io/ptx.h>

using namespace voxnav;
using namespace voxnav::io;
using namespace voxnav::test;

namespace {

const char* const kIdentityHeader =
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
    "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";

/// The world returns and the world directions of the misses of a simulated scan, in PTX's
/// column-major order (column after column, rows top down).
void columnMajor(const ScanResult& s, PointSet& points, std::vector<Eigen::Vector3f>& misses) {
  for (int c = 0; c < s.image.columns; ++c) {
    for (int r = 0; r < s.image.rows; ++r) {
      const Eigen::Vector3f& p = s.points[static_cast<std::size_t>(r * s.image.columns + c)];
      if (p.allFinite())
        points.push_back(p);
      else
        misses.push_back((s.station.pose.orientation * s.scanner.direction(r, c)).cast<float>());
    }
  }
}

}  // namespace

TEST(Ptx, MatrixIsAppliedInLeicasRowVectorForm) {
  // LAStools' sample (rapidlasso, "matrix transformation in LAStools"): the point
  // (1.111111, 2.111111, 3.111) becomes (2.156, 10.553, 2.685) in CloudCompare and Cyclone.
  TempDir dir;
  writeText(dir.file("sample.ptx"),
            "3\n3\n0.000000 0.000000 0.000000\n1.000000 0.000000 0.000000\n0.000000 1.000000 0.000000\n"
            "0.000000 0.000000 1.000000\n-0.955179 0.296021 -0.002106 0.000000\n-0.296023 -0.955180 0.001152 0.000000\n"
            "-0.001670 0.001724 0.999997 0.000000\n3.847211 12.235314 -0.425777 1.000000\n"
            "1.111111 2.111111 3.111 0.111\n1.222222 2.222222 3.222 0.212\n0 0 0 0\n0 0 0 0 \n"
            "1.333333 2.333333 3.333 0.312\n1.444444 2.444444 3.444 0.423\n0 0 0 0\n1.555555 2.555555 3.555 0.534\n"
            "1.666666 2.666666 3.666 0.678\n");
  const auto scans = readPtx(dir.file("sample.ptx"));
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].name, "sample");
  ASSERT_EQ(scans[0].points.size(), 6u);
  EXPECT_NEAR((scans[0].points[0] - Eigen::Vector3f(2.156f, 10.553f, 2.685f)).norm(), 0.0f, 1e-3f);
  EXPECT_NEAR((scans[0].pose.position - Eigen::Vector3d(3.847211, 12.235314, -0.425777)).norm(), 0.0, 1e-9);
}

TEST(Ptx, RoomScanRoundTripsWithPoseAndMisses) {
  TempDir dir;
  const ScanResult room = roomScan(roomPose());
  writePtx(dir.file("room.ptx"), {room});
  const auto scans = readPtx(dir.file("room.ptx"));
  ASSERT_EQ(scans.size(), 1u);
  const ScanCloud& s = scans[0];
  EXPECT_LT((s.pose.position - room.station.pose.position).norm(), 1e-6);
  EXPECT_LT(angleBetween(s.pose.orientation, room.station.pose.orientation), 1e-5);
  PointSet points;
  std::vector<Eigen::Vector3f> misses;
  columnMajor(room, points, misses);
  ASSERT_EQ(s.points.size(), points.size());
  double worst = 0.0, worstWall = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    worst = std::max(worst, static_cast<double>((s.points[i] - points[i]).norm()));
    worstWall = std::max(worstWall, wallDistance(s.points[i]));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(worstWall, 1e-3);
  // Every miss's direction inferred from its column and row (the window: 5 degree lattice).
  ASSERT_EQ(s.misses.size(), misses.size());
  ASSERT_GT(misses.size(), 10u);
  double worstAngle = 0.0;
  for (std::size_t i = 0; i < misses.size(); ++i)
    worstAngle = std::max(worstAngle, directionAngle(s.misses[i], misses[i]));
  EXPECT_LT(worstAngle, 1e-4);
}

TEST(Ptx, SeveralScansInOneFile) {
  TempDir dir;
  const ScanResult a = roomScan(roomPose(), "a");
  const ScanResult b = roomScan(Pose::fromYawPitchRoll(Eigen::Vector3d(4.0, 2.5, 2.2), 170.0, -20.0, 0.0), "b");
  writePtx(dir.file("two.ptx"), {a, b});
  const auto scans = readPtx(dir.file("two.ptx"));
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[0].name, "two_0");
  EXPECT_EQ(scans[1].name, "two_1");
  EXPECT_LT((scans[1].pose.position - b.station.pose.position).norm(), 1e-6);
  EXPECT_EQ(scans[0].points.size(), a.hits);
  EXPECT_EQ(scans[1].points.size(), b.hits);
  for (const auto& p : scans[1].points) ASSERT_LT(wallDistance(p), 1e-3);
}

TEST(Ptx, WriterRejectsScansOfTheWrongSize) {
  TempDir dir;
  ScanResult s = roomScan(roomPose());
  s.points.pop_back();
  EXPECT_THROW(writePtx(dir.file("bad.ptx"), {s}), std::invalid_argument);
  EXPECT_THROW(writePtx(dir.file("bad.ptx"), {}), std::invalid_argument);
}

TEST(Ptx, MalformedFilesNameFileLineAndFault) {
  TempDir dir;
  const std::string f = dir.file("bad.ptx");
  writeText(f, "");
  EXPECT_NE(inputError([&] { (void)readPtx(f); }).find("no scan"), std::string::npos);
  writeText(f, "2\n2\n0 0 0\n1 0 0\n");  // truncated header
  std::string m = inputError([&] { (void)readPtx(f); });
  EXPECT_NE(m.find("bad.ptx:4: scan 1: the header ends before the scanner's Y axis"), std::string::npos) << m;
  writeText(f, "2\ntwo\n");
  m = inputError([&] { (void)readPtx(f); });
  EXPECT_NE(m.find("bad.ptx:2: not a number: 'two'"), std::string::npos) << m;
  writeText(f, "2.5\n2\n");
  EXPECT_NE(inputError([&] { (void)readPtx(f); }).find("bad.ptx:1: expected the number of columns"), std::string::npos);
  writeText(f, std::string("2\n2\n") + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  m = inputError([&] { (void)readPtx(f); });
  EXPECT_NE(m.find("bad.ptx:10: scan 1: the 4x4 matrix is not a rotation"), std::string::npos) << m;
  writeText(f, std::string("2\n2\n") + kIdentityHeader + "1 0 0 0.5\n0 1 0 0.5\n0 0 1 0.5\n");  // 3 of 4 points
  m = inputError([&] { (void)readPtx(f); });
  EXPECT_NE(m.find("the file ends after 3 of 4 points"), std::string::npos) << m;
  writeText(f, std::string("2\n2\n") + kIdentityHeader + "1 0 0 0.5\n0 1\n0 0 1 0.5\n1 1 1 0.5\n");
  m = inputError([&] { (void)readPtx(f); });
  EXPECT_NE(m.find("bad.ptx:12: expected a point: x y z [intensity] [r g b], got 2 numbers"), std::string::npos) << m;
  EXPECT_NE(inputError([&] { (void)readPtx(dir.file("none.ptx")); }).find("no such file"), std::string::npos);
}

TEST(Ptx, ColourColumnsAreAccepted) {
  TempDir dir;
  writeText(dir.file("c.ptx"), std::string("1\n2\n") + kIdentityHeader + "1 2 3 0.5 10 20 30\n0 0 0 0.5 0 0 0\n");
  const auto scans = readPtx(dir.file("c.ptx"));
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].points.size(), 1u);
  EXPECT_NEAR((scans[0].points[0] - Eigen::Vector3f(1, 2, 3)).norm(), 0.0f, 1e-6f);
}

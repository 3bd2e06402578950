#include <gtest/gtest.h>

#include "../common/temp_dir.h"
#include "room_scan.h"

#include <fstream>
#include <string>
#include <vector>

#include <voxnav/core/errors.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/ptx.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/threedtk.h>

using namespace voxnav;
using namespace voxnav::io;
using namespace voxnav::test;

namespace {

/// The world directions of the NaN beams of a simulated scan, row-major.
std::vector<Eigen::Vector3f> trueMisses(const ScanResult& s) {
  std::vector<Eigen::Vector3f> out;
  for (int r = 0; r < s.image.rows; ++r) {
    for (int c = 0; c < s.image.columns; ++c) {
      if (!s.points[static_cast<std::size_t>(r * s.image.columns + c)].allFinite()) {
        out.push_back((s.station.pose.orientation * s.scanner.direction(r, c)).cast<float>());
      }
    }
  }
  return out;
}

void expectOnWalls(const ScanCloud& s, std::size_t points) {
  ASSERT_EQ(s.points.size(), points);
  double worst = 0.0;
  for (const auto& p : s.points) worst = std::max(worst, wallDistance(p));
  EXPECT_LT(worst, 1e-3);
}

}  // namespace

TEST(ScanFile, FormatFollowsTheExtensionCaseInsensitively) {
  EXPECT_EQ(scanFormatFromPath("a/b.pcd"), ScanFormat::Pcd);
  EXPECT_EQ(scanFormatFromPath("B.PLY"), ScanFormat::Ply);
  EXPECT_EQ(scanFormatFromPath("scan000.3d"), ScanFormat::ThreeDtk);
  EXPECT_EQ(scanFormatFromPath("scan000.3D"), ScanFormat::ThreeDtk);
  EXPECT_EQ(scanFormatFromPath("x.Ptx"), ScanFormat::Ptx);
  EXPECT_EQ(scanFormatFromPath("x.e57"), ScanFormat::E57);
  EXPECT_THROW((void)scanFormatFromPath("x.las"), std::invalid_argument);
  EXPECT_THROW((void)scanFormatFromPath("noextension"), std::invalid_argument);
  EXPECT_STREQ(scanFormatName(ScanFormat::ThreeDtk), "3DTK");
}

TEST(ScanFile, OrganisedPcdGivesViewpointPoseAndMissDirections) {
  TempDir dir;
  const ScanResult room = roomScan(roomPose());
  writeOrganisedCloud(dir.file("room.pcd"), room);
  const auto scans = readScans(dir.file("room.pcd"));
  ASSERT_EQ(scans.size(), 1u);
  const ScanCloud& s = scans[0];
  EXPECT_EQ(s.name, "room");
  // The VIEWPOINT holds the pose's doubles exactly.
  EXPECT_LT((s.pose.position - room.station.pose.position).norm(), 1e-5);
  EXPECT_LT(angleBetween(s.pose.orientation, room.station.pose.orientation), 1e-5);
  expectOnWalls(s, room.hits);
  const auto want = trueMisses(room);
  ASSERT_EQ(s.misses.size(), want.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < want.size(); ++i) worst = std::max(worst, directionAngle(s.misses[i], want[i]));
  EXPECT_LT(worst, 1e-3);  // the float points limit the inferred lattice
}

TEST(ScanFile, PlyHasThePoseOfItsCameraElementOrTheOneGiven) {
  TempDir dir;
  const ScanResult room = roomScan(roomPose());
  writeOrganisedCloud(dir.file("posed.ply"), room);  // returns only, the pose in PCL's camera element
  const auto posed = readScans(dir.file("posed.ply"));
  ASSERT_EQ(posed.size(), 1u);
  EXPECT_LT((posed[0].pose.position - room.station.pose.position).norm(), 1e-6);  // stored as floats
  PointSet returns;
  for (const auto& p : room.points) {
    if (p.allFinite()) returns.push_back(p);
  }
  writePointCloud(dir.file("room.ply"), returns);  // no pose: no camera element
  auto scans = readScans(dir.file("room.ply"));
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_TRUE(scans[0].pose.position.isZero());
  EXPECT_TRUE(scans[0].misses.empty());
  expectOnWalls(scans[0], room.hits);
  ScanReadOptions o;
  o.plyPose = room.station.pose;
  scans = readScans(dir.file("room.ply"), o);
  EXPECT_LT((scans[0].pose.position - room.station.pose.position).norm(), 1e-12);
  expectOnWalls(scans[0], room.hits);  // recorded, not applied: the points are world points
}

TEST(ScanFile, EveryFormatOfTheSameScanLandsOnTheRoom) {
  TempDir dir;
  const ScanResult room = roomScan(roomPose());
  const ScanCloud cloud = scanCloudFrom(room);
  writeOrganisedCloud(dir.file("room.pcd"), room);
  writePtx(dir.file("room.ptx"), {room});
  writeE57(dir.file("room.e57"), {cloud});
  writeThreeDtkScan(dir.file("scan000.3d"), cloud);
  for (const char* name : {"room.pcd", "room.ptx", "room.e57", "scan000.3d"}) {
    SCOPED_TRACE(name);
    const auto scans = readScans(dir.file(name));
    ASSERT_EQ(scans.size(), 1u);
    const ScanCloud& s = scans[0];
    expectOnWalls(s, room.hits);
    EXPECT_LT((s.pose.position - room.station.pose.position).norm(), 1e-5);
    EXPECT_LT(angleBetween(s.pose.orientation, room.station.pose.orientation), 1e-5);
    if (scanFormatFromPath(name) != ScanFormat::ThreeDtk) {
      EXPECT_EQ(s.misses.size(), cloud.misses.size());
      EXPECT_LT(worstNearestAngle(s.misses, cloud.misses), 1e-3);
    }
  }
}

TEST(ScanFile, ErrorsOfTheReadersComeThrough) {
  TempDir dir;
  {
    std::ofstream(dir.file("junk.pcd")) << "hello\n";
    std::ofstream(dir.file("junk.e57")) << "hello\n";
    std::ofstream(dir.file("scan007.3d")) << "1 2 3\n";
  }
  EXPECT_THROW((void)readScans(dir.file("junk.pcd")), InputError);
  EXPECT_THROW((void)readScans(dir.file("junk.e57")), InputError);
  EXPECT_THROW((void)readScans(dir.file("scan007.3d")), InputError);  // no scan007.pose
  EXPECT_THROW((void)readScans(dir.file("missing.ptx")), InputError);
  EXPECT_THROW((void)readScans(dir.file("x.txt")), std::invalid_argument);
}

TEST(ScanFile, DescriptionNamesEveryExtension) {
  const std::string d = describeScanFormats();
  for (const char* ext : {".pcd", ".ply", ".3d", ".ptx", ".e57"}) EXPECT_NE(d.find(ext), std::string::npos) << ext;
}

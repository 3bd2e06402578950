#include <gtest/gtest.h>

#include "../common/temp_dir.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include <voxnav/core/errors.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/organised_cloud.h>

using namespace voxnav;
using namespace voxnav::io;
using voxnav::test::TempDir;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 3 x 4 scan by hand: point (r, c) at (c, r, 1) in the world, every third beam without return.
ScanResult handMadeScan(bool withNormals = false) {
  ScanResult s;
  s.station.name = "hand";
  s.station.pose = Pose::fromYawPitchRoll(Eigen::Vector3d(1.5, -2.0, 1.25), 30.0, 0.0, 0.0);
  s.image.rows = 3;
  s.image.columns = 4;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const bool hit = (r * 4 + c) % 3 != 0;
      s.image.range.push_back(hit ? 1.0f + static_cast<float>(c) : kNaN);
      s.points.push_back(hit ? Eigen::Vector3f(static_cast<float>(c), static_cast<float>(r), 1.0f)
                             : Eigen::Vector3f(kNaN, kNaN, kNaN));
      if (withNormals) s.normals.push_back(hit ? Eigen::Vector3f(0, 0, -1) : Eigen::Vector3f(kNaN, kNaN, kNaN));
      s.hits += hit ? 1 : 0;
    }
  }
  s.beams = 12;
  return s;
}

std::string headerOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.substr(0, text.find("DATA"));
}

}  // namespace

TEST(OrganisedCloud, PcdKeepsLayoutNaNsAndViewpoint) {
  TempDir dir;
  const ScanResult scan = handMadeScan();
  const std::string path = dir.file("hand.pcd");
  writeOrganisedCloud(path, scan);
  EXPECT_EQ(dir.entries(), 1u) << "no temporary file left";
  const std::string header = headerOf(path);
  EXPECT_NE(header.find("FIELDS x y z\n"), std::string::npos) << header;
  EXPECT_NE(header.find("WIDTH 4\nHEIGHT 3\n"), std::string::npos) << header;
  EXPECT_NE(header.find("POINTS 12\n"), std::string::npos) << header;

  const OrganisedCloud back = readOrganisedCloud(path);
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  EXPECT_TRUE(back.organised());
  ASSERT_EQ(back.points.size(), 12u);
  EXPECT_EQ(back.finiteCount(), 8u);
  for (std::size_t i = 0; i < 12; ++i) {
    const bool hit = i % 3 != 0;
    EXPECT_EQ(back.points[i].allFinite(), hit) << i;
    if (hit) {
      EXPECT_EQ(back.points[i], scan.points[i]) << i;
    }
  }
  EXPECT_TRUE(back.viewpoint.position.isApprox(scan.station.pose.position, 1e-6));
  EXPECT_NEAR(std::abs(back.viewpoint.orientation.dot(scan.station.pose.orientation)), 1.0, 1e-6);
  // readPointCloud (cloud_export.h) reads the same file as the 8 returns with the pose.
  Eigen::Vector3f vp;
  EXPECT_EQ(readPointCloud(path, &vp).size(), 8u);
  EXPECT_TRUE(vp.isApprox(Eigen::Vector3f(1.5f, -2.0f, 1.25f)));
}

TEST(OrganisedCloud, ViewpointLineIsThePose) {
  TempDir dir;
  ScanResult scan = handMadeScan();
  scan.station.pose = Pose::fromYawPitchRoll(Eigen::Vector3d(6.5, 5.2, 1.6), 90.0, 0.0, 0.0);
  writeOrganisedCloud(dir.file("s.pcd"), scan);
  // qw = cos 45, qz = sin 45, in the shortest form that reads back to the same double.
  EXPECT_NE(headerOf(dir.file("s.pcd")).find("VIEWPOINT 6.5 5.2 1.6 0.7071067811865476 0 0 0.7071067811865475\n"),
            std::string::npos)
      << headerOf(dir.file("s.pcd"));
}

TEST(OrganisedCloud, NormalsAreWrittenInPointNormalLayout) {
  TempDir dir;
  writeOrganisedCloud(dir.file("n.pcd"), handMadeScan(true));
  EXPECT_NE(headerOf(dir.file("n.pcd")).find("FIELDS x y z normal_x normal_y normal_z curvature\n"), std::string::npos)
      << headerOf(dir.file("n.pcd"));
  const OrganisedCloud back = readOrganisedCloud(dir.file("n.pcd"));
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.finiteCount(), 8u);
  EXPECT_EQ(back.points[1], Eigen::Vector3f(1, 0, 1));
}

TEST(OrganisedCloud, PlyHoldsTheReturnsOnly) {
  TempDir dir;
  writeOrganisedCloud(dir.file("hand.ply"), handMadeScan());
  const OrganisedCloud back = readOrganisedCloud(dir.file("hand.ply"));
  EXPECT_EQ(back.points.size(), 8u);
  EXPECT_EQ(back.height, 1);
  EXPECT_FALSE(back.organised());
  EXPECT_EQ(back.finiteCount(), 8u);
}

TEST(OrganisedCloud, InconsistentScansAndBadFilesAreRefused) {
  TempDir dir;
  ScanResult bad = handMadeScan();
  bad.points.pop_back();
  EXPECT_THROW(writeOrganisedCloud(dir.file("bad.pcd"), bad), std::invalid_argument);
  EXPECT_THROW(writeOrganisedCloud(dir.file("bad.xyz"), handMadeScan()), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
  EXPECT_THROW((void)readOrganisedCloud(dir.file("missing.pcd")), InputError);
  std::ofstream(dir.file("junk.pcd")) << "not a point cloud\n";  // crashes PCL 1.13's reader unchecked
  try {
    (void)readOrganisedCloud(dir.file("junk.pcd"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("junk.pcd") + ":1: not a PCD file: unexpected header line 'not a point cloud'");
  }
  std::ofstream(dir.file("short.pcd")) << "VERSION 0.7\nFIELDS x y z\nDATA ascii\n";
  EXPECT_THROW((void)readOrganisedCloud(dir.file("short.pcd")), InputError);
}

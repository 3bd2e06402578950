// io's PCD and PLY codecs against PCL 1.13, the independent reference: files we write read in
// pcl::io::loadPCDFile / loadPLYFile identically, and files PCL's writers make read in ours as
// in PCL's own readers (ascii, binary, binary_compressed PCD; binary and ascii PLY), for an
// organised scan with NaN misses. The scans are a fifth of full size in each direction: PCL's
// readers and writers take 4-20 s for a full one (docs/benchmarks.md), ours are checked at full
// size in test_scan_codecs.cpp. The only test TU that includes PCL.
#include <gtest/gtest.h>

#include "../common/temp_dir.h"
#include "full_scan.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstring>

#include <voxnav/io/cloud_export.h>
#include <voxnav/io/organised_cloud.h>

using namespace voxnav;
using namespace voxnav::io;
using voxnav::test::TempDir;

namespace {

/// PCL's points as a PointSet, bit for bit.
template <typename PointT>
PointSet pointsOf(const pcl::PointCloud<PointT>& cloud) {
  PointSet out(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::memcpy(out[i].data(), &cloud[i].x, 4);
    std::memcpy(out[i].data() + 1, &cloud[i].y, 4);
    std::memcpy(out[i].data() + 2, &cloud[i].z, 4);
  }
  return out;
}

bool sameBits(const PointSet& a, const PointSet& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Eigen::Vector3f)) == 0;
}

pcl::PointCloud<pcl::PointXYZ> pclCloudOf(const ScanResult& scan) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(scan.points.size());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    cloud[i].x = scan.points[i].x(), cloud[i].y = scan.points[i].y(), cloud[i].z = scan.points[i].z();
  }
  cloud.width = static_cast<std::uint32_t>(scan.image.columns);
  cloud.height = static_cast<std::uint32_t>(scan.image.rows);
  cloud.is_dense = false;
  const Eigen::Vector3d& t = scan.station.pose.position;
  cloud.sensor_origin_ = Eigen::Vector4f(static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z()), 0.0f);
  cloud.sensor_orientation_ = scan.station.pose.orientation.cast<float>();
  return cloud;
}

}  // namespace

TEST(PcdFile, PclReadsOurFilesOfEveryEncodingIdentically) {
  TempDir dir;
  const ScanResult scan = test::fullSizeScan(720, 360);
  for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    CloudWriteOptions o;
    o.pcd = e;
    const std::string path = dir.file(std::string(pcdEncodingName(e)) + ".pcd");
    writeOrganisedCloud(path, scan, o);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0) << pcdEncodingName(e);
    EXPECT_EQ(cloud.width, 720u);
    EXPECT_EQ(cloud.height, 360u);
    EXPECT_TRUE(sameBits(pointsOf(cloud), scan.points)) << pcdEncodingName(e);
    EXPECT_TRUE(cloud.sensor_origin_.head<3>().isApprox(scan.station.pose.position.cast<float>())) << pcdEncodingName(e);
    EXPECT_TRUE(cloud.sensor_orientation_.isApprox(scan.station.pose.orientation.cast<float>())) << pcdEncodingName(e);
  }
}

TEST(PcdFile, PclWrittenFilesOfEveryEncodingReadAsInPcl) {
  TempDir dir;
  const ScanResult scan = test::fullSizeScan(720, 360);
  const pcl::PointCloud<pcl::PointXYZ> cloud = pclCloudOf(scan);
  const std::string paths[3] = {dir.file("ascii.pcd"), dir.file("binary.pcd"), dir.file("compressed.pcd")};
  ASSERT_EQ(pcl::io::savePCDFileASCII(paths[0], cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(paths[1], cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(paths[2], cloud), 0);
  for (const std::string& path : paths) {
    pcl::PointCloud<pcl::PointXYZ> theirs;
    ASSERT_EQ(pcl::io::loadPCDFile(path, theirs), 0) << path;
    const OrganisedCloud ours = readOrganisedCloud(path);
    EXPECT_EQ(ours.width, static_cast<int>(theirs.width)) << path;
    EXPECT_EQ(ours.height, static_cast<int>(theirs.height)) << path;
    EXPECT_TRUE(sameBits(ours.points, pointsOf(theirs))) << path;
    EXPECT_TRUE(ours.viewpoint.position.cast<float>().isApprox(theirs.sensor_origin_.head<3>(), 1e-5f)) << path;
    EXPECT_NEAR(ours.viewpoint.orientation.cast<float>().angularDistance(theirs.sensor_orientation_), 0.0f, 1e-5f) << path;
  }
}

TEST(PcdFile, PclPointNormalFilesWithPaddingReadTheirCoordinates) {
  TempDir dir;
  const ScanResult scan = test::fullSizeScan(120, 60);
  pcl::PointCloud<pcl::PointNormal> cloud;
  cloud.resize(scan.points.size());
  cloud.width = 120, cloud.height = 60, cloud.is_dense = false;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    cloud[i].x = scan.points[i].x(), cloud[i].y = scan.points[i].y(), cloud[i].z = scan.points[i].z();
    cloud[i].normal_x = 1.0f, cloud[i].normal_y = 0.0f, cloud[i].normal_z = 0.0f, cloud[i].curvature = 0.5f;
  }
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.file("b.pcd"), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(dir.file("c.pcd"), cloud), 0);
  for (const char* name : {"b.pcd", "c.pcd"}) EXPECT_TRUE(sameBits(readOrganisedCloud(dir.file(name)).points, scan.points)) << name;
}

TEST(PlyFile, PclAndOurPlyFilesReadTheSameInBoth) {
  TempDir dir;
  const ScanResult scan = test::fullSizeScan(360, 180);
  PointSet returns;
  for (const auto& p : scan.points) {
    if (p.allFinite()) returns.push_back(p);
  }
  // PCL's writer, binary and ascii, with its camera element: ours reads points and pose.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& p : returns) cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  cloud.sensor_origin_ = Eigen::Vector4f(1.0f, -2.0f, 0.5f, 0.0f);
  cloud.sensor_orientation_ = scan.station.pose.orientation.cast<float>();
  ASSERT_EQ(pcl::PLYWriter().write(dir.file("pcl_b.ply"), cloud, /*binary=*/true, /*use_camera=*/true), 0);
  ASSERT_EQ(pcl::PLYWriter().write(dir.file("pcl_a.ply"), cloud, /*binary=*/false, /*use_camera=*/true), 0);
  for (const char* name : {"pcl_b.ply", "pcl_a.ply"}) {
    pcl::PointCloud<pcl::PointXYZ> theirs;
    ASSERT_EQ(pcl::io::loadPLYFile(dir.file(name), theirs), 0) << name;
    const OrganisedCloud ours = readOrganisedCloud(dir.file(name));
    EXPECT_TRUE(sameBits(ours.points, pointsOf(theirs))) << name;
    EXPECT_TRUE(ours.viewpoint.position.isApprox(Eigen::Vector3d(1.0, -2.0, 0.5), 1e-6)) << name;
    EXPECT_NEAR(ours.viewpoint.orientation.angularDistance(scan.station.pose.orientation), 0.0, 1e-5) << name;
  }
  // Ours, every encoding: PCL reads the same returns.
  for (PlyEncoding e : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian}) {
    CloudWriteOptions o;
    o.ply = e;
    const std::string path = dir.file(std::string(plyEncodingName(e)) + ".ply");
    writeOrganisedCloud(path, scan, o);
    pcl::PointCloud<pcl::PointXYZ> theirs;
    ASSERT_EQ(pcl::io::loadPLYFile(path, theirs), 0) << path;
    EXPECT_TRUE(sameBits(pointsOf(theirs), returns)) << plyEncodingName(e);
  }
}

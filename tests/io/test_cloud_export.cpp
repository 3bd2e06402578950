#include <gtest/gtest.h>

#include "../common/temp_dir.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <voxnav/core/errors.h>
#include <voxnav/io/cloud_export.h>

using namespace voxnav;
using namespace voxnav::io;
namespace fs = std::filesystem;

using voxnav::test::TempDir;

namespace {


PointSet samplePoints() {
  return {{0.f, 0.f, 0.f}, {1.5f, -2.25f, 3.f}, {-100.125f, 42.f, 0.001f}, {7.f, 8.f, 9.f}};
}

bool lexLess(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

}  // namespace

TEST(PointCloud, PcdRoundTripKeepsPointsAndScannerPose) {
  TempDir dir;
  const std::string path = dir.file("scan.pcd");
  const Eigen::Vector3f viewpoint(1.f, 2.f, 1.5f);
  const Eigen::Quaternionf orientation(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ()));
  writePointCloud(path, samplePoints(), viewpoint, orientation);
  EXPECT_EQ(dir.entries(), 1u);

  std::ifstream in(path);
  std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("DATA binary"), std::string::npos);
  EXPECT_NE(header.find("POINTS 4"), std::string::npos);

  Eigen::Vector3f vp;
  Eigen::Quaternionf q;
  const PointSet back = readPointCloud(path, &vp, &q);
  EXPECT_EQ(back, samplePoints());
  EXPECT_TRUE(vp.isApprox(viewpoint)) << vp.transpose();
  EXPECT_TRUE(q.isApprox(orientation)) << q.coeffs().transpose();
}

TEST(PointCloud, PlyRoundTripKeepsPoints) {
  TempDir dir;
  const std::string path = dir.file("scan.ply");
  writePointCloud(path, samplePoints(), Eigen::Vector3f(-3.f, 0.5f, 1.75f));
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "ply");
  std::getline(in, first);
  EXPECT_EQ(first, "format binary_little_endian 1.0");
  EXPECT_EQ(readPointCloud(path), samplePoints());
}

TEST(PointCloud, ExtensionIsCaseInsensitive) {
  TempDir dir;
  writePointCloud(dir.file("UPPER.PCD"), samplePoints());
  EXPECT_EQ(readPointCloud(dir.file("UPPER.PCD")).size(), 4u);
  EXPECT_EQ(cloudFormatFromPath("a/b.Ply"), CloudFormat::Ply);
}

TEST(PointCloud, VoxelCloudHoldsTheCentresOfTheMatchingVoxels) {
  TempDir dir;
  VoxelModel m(GridGeometry({4, 3, 2}, {10.0, -1.0, 0.5}, 0.25), kAir);
  m.at(0, 0, 0) = kHard;
  m.at(3, 2, 1) = kHard;
  m.at(1, 2, 0) = kHard;
  m.at(2, 1, 1) = 2;  // another value: not exported
  for (const char* name : {"hard.pcd", "hard.ply"}) {
    writeVoxelCloud(dir.file(name), m, kHard);
    PointSet back = readPointCloud(dir.file(name));
    PointSet expected = {{10.125f, -0.875f, 0.625f}, {10.875f, -0.375f, 0.875f}, {10.375f, -0.375f, 0.625f}};
    ASSERT_EQ(back.size(), 3u) << name;
    std::sort(back.begin(), back.end(), lexLess);
    std::sort(expected.begin(), expected.end(), lexLess);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(back[i].isApprox(expected[i], 1e-6f)) << name << " " << back[i].transpose();
  }
}

TEST(PointCloud, EmptyCloudIsAValidFile) {
  TempDir dir;
  const VoxelModel m(GridGeometry({2, 2, 2}, {0, 0, 0}, 0.1), kAir);
  for (const char* name : {"none.pcd", "none.ply"}) {
    writeVoxelCloud(dir.file(name), m, kHard);
    EXPECT_TRUE(readPointCloud(dir.file(name)).empty()) << name;
  }
}

TEST(PointCloud, NonFinitePointsAreDroppedOnRead) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  writePointCloud(dir.file("holes.pcd"), {{1.f, 2.f, 3.f}, {nan, nan, nan}, {4.f, 5.f, 6.f}});
  const PointSet back = readPointCloud(dir.file("holes.pcd"));
  EXPECT_EQ(back, (PointSet{{1.f, 2.f, 3.f}, {4.f, 5.f, 6.f}}));
}

TEST(PointCloud, OtherExtensionsAreRefusedBeforeWriting) {
  TempDir dir;
  const VoxelModel m(GridGeometry({2, 2, 2}, {0, 0, 0}, 0.1), kHard);
  EXPECT_THROW(writeVoxelCloud(dir.file("cloud.xyz"), m, kHard), std::invalid_argument);
  EXPECT_THROW(writePointCloud(dir.file("cloud"), samplePoints()), std::invalid_argument);
  EXPECT_THROW((void)readPointCloud(dir.file("cloud.las")), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(PointCloud, UnreadableFilesAreInputErrorsNamingTheFile) {
  TempDir dir;
  const std::string missing = dir.file("missing.pcd");
  try {
    (void)readPointCloud(missing);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
  }
  const std::string garbage = dir.file("garbage.ply");
  std::ofstream(garbage) << "this is not a ply file\n";
  try {
    (void)readPointCloud(garbage);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), garbage);
    EXPECT_NE(std::string(e.what()).find(garbage), std::string::npos);
  }
  // A one-line text file named .pcd: PCL 1.13's reader crashes on it unless the header is checked first.
  const std::string junk = dir.file("junk.pcd");
  std::ofstream(junk) << "this is not a pcd file\n";
  try {
    (void)readPointCloud(junk);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), junk);
    EXPECT_NE(std::string(e.what()).find("not a PCD file"), std::string::npos) << e.what();
  }
}

TEST(PointCloud, WritingIntoAMissingDirectoryNamesThePath) {
  TempDir dir;
  const std::string path = dir.file("nope/scan.pcd");
  try {
    writePointCloud(path, samplePoints());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

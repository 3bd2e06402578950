#include <gtest/gtest.h>

#include "../common/input_error.h"

#include "../common/temp_dir.h"
#include "room_scan.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <voxnav/core/errors.h>
#include <voxnav/io/e57.h>

using namespace voxnav;
using namespace voxnav::io;
using namespace voxnav::test;

namespace {

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

/// Replaces the first occurrence of `from` by `to` (same length) in the file's bytes and fixes the
/// page checksums, so only the replaced content is wrong.
void patchFile(const std::string& path, const std::string& from, const std::string& to) {
  ASSERT_EQ(from.size(), to.size());
  std::vector<std::uint8_t> b = readBytes(path);
  const std::string s(b.begin(), b.end());
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  std::memcpy(b.data() + at, to.data(), to.size());
  fixE57PageChecksums(b);
  writeBytes(path, b);
}

ScanCloud roomCloud(const Pose& pose, const std::string& name = "room") { return scanCloudFrom(roomScan(pose, name)); }

void expectSameScan(const ScanCloud& got, const ScanCloud& want, double pointTolerance, double angleTolerance) {
  EXPECT_EQ(got.name, want.name);
  EXPECT_LT((got.pose.position - want.pose.position).norm(), 1e-9);
  EXPECT_LT(angleBetween(got.pose.orientation, want.pose.orientation), 1e-9);
  ASSERT_EQ(got.points.size(), want.points.size());
  ASSERT_EQ(got.misses.size(), want.misses.size());
  double worst = 0.0, worstWall = 0.0;
  for (std::size_t i = 0; i < got.points.size(); ++i) {
    worst = std::max(worst, static_cast<double>((got.points[i] - want.points[i]).norm()));
    worstWall = std::max(worstWall, wallDistance(got.points[i]));
  }
  EXPECT_LT(worst, pointTolerance);
  EXPECT_LT(worstWall, 1e-3);  // on the room's walls within 1 mm
  double worstAngle = 0.0;
  for (std::size_t i = 0; i < got.misses.size(); ++i) {
    worstAngle = std::max(worstAngle, directionAngle(got.misses[i], want.misses[i]));
    EXPECT_NEAR(got.misses[i].norm(), 1.0f, 1e-5f);
  }
  EXPECT_LT(worstAngle, angleTolerance);
}

}  // namespace

TEST(Crc32c, MatchesTheCastagnoliCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32c(reinterpret_cast<const std::uint8_t*>(s), 9), 0xE3069283u);
  EXPECT_EQ(crc32c(nullptr, 0), 0u);
}

TEST(E57, CartesianFloatRoundTripKeepsPoseReturnsAndMisses) {
  TempDir dir;
  const ScanCloud room = roomCloud(roomPose());
  ASSERT_GT(room.misses.size(), 10u);  // the window
  writeE57(dir.file("room.e57"), {room});
  std::vector<E57ScanInfo> info;
  const auto scans = readE57(dir.file("room.e57"), &info);
  ASSERT_EQ(scans.size(), 1u);
  expectSameScan(scans[0], room, 1e-5, 1e-5);
  ASSERT_EQ(info.size(), 1u);
  EXPECT_TRUE(info[0].hasPose);
  EXPECT_EQ(info[0].records, room.points.size() + room.misses.size());
  EXPECT_EQ(info[0].returns, room.points.size());
  EXPECT_EQ(info[0].misses, room.misses.size());
  EXPECT_EQ(info[0].invalid, 0u);
  EXPECT_EQ(info[0].fields,
            (std::vector<std::string>{"cartesianX", "cartesianY", "cartesianZ", "cartesianInvalidState"}));
  // Whole pages, each checked.
  EXPECT_EQ(std::filesystem::file_size(dir.file("room.e57")) % 1024, 0u);
}

TEST(E57, ScaledIntegerRoundTripIsWithinTheScale) {
  TempDir dir;
  const ScanCloud room = roomCloud(roomPose());
  E57WriteOptions o;
  o.coordinates = E57Coordinates::CartesianScaled;
  o.scale = 1e-4;  // 0.1 mm: about 17 bits per coordinate, not byte-aligned
  writeE57(dir.file("scaled.e57"), {room}, o);
  const auto scans = readE57(dir.file("scaled.e57"));
  ASSERT_EQ(scans.size(), 1u);
  expectSameScan(scans[0], room, 1e-4, 2e-4);  // misses are unit vectors to 1e-4
}

TEST(E57, SphericalRoundTripKeepsMissDirections) {
  TempDir dir;
  const ScanCloud room = roomCloud(roomPose());
  for (bool dbl : {false, true}) {
    E57WriteOptions o;
    o.coordinates = E57Coordinates::Spherical;
    o.doublePrecision = dbl;
    writeE57(dir.file("sph.e57"), {room}, o);
    std::vector<E57ScanInfo> info;
    const auto scans = readE57(dir.file("sph.e57"), &info);
    ASSERT_EQ(scans.size(), 1u);
    expectSameScan(scans[0], room, dbl ? 1e-9 : 1e-5, dbl ? 1e-9 : 1e-5);
    EXPECT_EQ(info[0].fields.front(), "sphericalRange");
  }
}

TEST(E57, SeveralScansKeepTheirOwnPoses) {
  TempDir dir;
  const ScanCloud a = roomCloud(roomPose(), "a");
  // A name that needs XML escaping.
  const ScanCloud b =
      roomCloud(Pose::fromYawPitchRoll(Eigen::Vector3d(4.5, 2.5, 2.0), -120.0, -15.0, 20.0), "b & <\"c\">");
  ScanCloud empty;
  empty.name = "empty";
  empty.pose = Pose::fromYawPitchRoll(Eigen::Vector3d(1, 1, 1), 45, 0, 0);
  writeE57(dir.file("three.e57"), {a, empty, b});
  const auto scans = readE57(dir.file("three.e57"));
  ASSERT_EQ(scans.size(), 3u);
  expectSameScan(scans[0], a, 1e-5, 1e-5);
  expectSameScan(scans[1], empty, 1e-9, 1e-9);
  expectSameScan(scans[2], b, 1e-5, 1e-5);
}

TEST(E57, MissesCanBeLeftOut) {
  TempDir dir;
  const ScanCloud room = roomCloud(roomPose());
  E57WriteOptions o;
  o.writeMisses = false;
  writeE57(dir.file("nomiss.e57"), {room}, o);
  const auto scans = readE57(dir.file("nomiss.e57"));
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].points.size(), room.points.size());
  EXPECT_TRUE(scans[0].misses.empty());
}

TEST(E57, ConstantIntegerFieldTakesNoBits) {
  // A scan without misses, its invalid state declared as the constant 0 (minimum = maximum):
  // the reader takes no bits for it and ignores the bytes the writer left in its stream.
  TempDir dir;
  const ScanCloud room = roomCloud(roomPose());
  E57WriteOptions o;
  o.writeMisses = false;
  writeE57(dir.file("const.e57"), {room}, o);
  patchFile(dir.file("const.e57"), "minimum=\"0\" maximum=\"2\"", "minimum=\"0\" maximum=\"0\"");
  const auto scans = readE57(dir.file("const.e57"));
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].points.size(), room.points.size());
  for (std::size_t i = 0; i < room.points.size(); ++i) ASSERT_LT((scans[0].points[i] - room.points[i]).norm(), 1e-5f);
}

TEST(E57, LargeScanSpansManyPackets) {
  // 400 x 200 beams: 80,000 records of 98 bits, about 17 data packets.
  TempDir dir;
  ScanCloud big;
  big.name = "big";
  big.pose = roomPose();
  ScannerModel s = roomScanner();
  s.columns = 400;
  s.rows = 200;
  s.azimuthStepDeg = 0.9;
  s.elevationStepDeg = 0.75;
  for (int r = 0; r < s.rows; ++r) {
    for (int c = 0; c < s.columns; ++c) {
      const Eigen::Vector3d d = big.pose.orientation * s.direction(r, c);
      if ((r + c) % 7 == 0)
        big.misses.push_back(d.cast<float>());
      else
        big.points.push_back((big.pose.position + (2.0 + 0.001 * c) * d).cast<float>());
    }
  }
  E57WriteOptions o;
  o.coordinates = E57Coordinates::CartesianScaled;
  writeE57(dir.file("big.e57"), {big}, o);
  const auto scans = readE57(dir.file("big.e57"));
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].points.size(), big.points.size());
  ASSERT_EQ(scans[0].misses.size(), big.misses.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < big.points.size(); ++i) {
    worst = std::max(worst, static_cast<double>((scans[0].points[i] - big.points[i]).norm()));
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(E57, BadChecksumNamesFileAndPage) {
  TempDir dir;
  writeE57(dir.file("crc.e57"), {roomCloud(roomPose())});
  std::vector<std::uint8_t> b = readBytes(dir.file("crc.e57"));
  ASSERT_GT(b.size(), 3000u);
  b[2 * 1024 + 100] ^= 0x40;  // a byte of page 2, checksum left as it was
  writeBytes(dir.file("crc.e57"), b);
  const std::string m = inputError([&] { (void)readE57(dir.file("crc.e57")); });
  EXPECT_NE(m.find("crc.e57"), std::string::npos) << m;
  EXPECT_NE(m.find("bad checksum on page 2"), std::string::npos) << m;
}

TEST(E57, TruncatedFileIsRejected) {
  TempDir dir;
  writeE57(dir.file("t.e57"), {roomCloud(roomPose())});
  std::vector<std::uint8_t> b = readBytes(dir.file("t.e57"));
  b.resize(b.size() - 1024);
  writeBytes(dir.file("t.e57"), b);
  EXPECT_NE(inputError([&] { (void)readE57(dir.file("t.e57")); }).find("truncated"), std::string::npos);
  b.resize(b.size() - 100);  // not a whole page
  writeBytes(dir.file("t.e57"), b);
  EXPECT_NE(inputError([&] { (void)readE57(dir.file("t.e57")); }).find("not a whole number of 1024-byte pages"),
            std::string::npos);
  writeBytes(dir.file("t.e57"), {});
  EXPECT_NE(inputError([&] { (void)readE57(dir.file("t.e57")); }).find("less than one 1024-byte page"),
            std::string::npos);
}

TEST(E57, WrongSignatureIsNotAnE57File) {
  TempDir dir;
  writeE57(dir.file("s.e57"), {roomCloud(roomPose())});
  patchFile(dir.file("s.e57"), "ASTM-E57", "ASTM-E58");
  EXPECT_NE(inputError([&] { (void)readE57(dir.file("s.e57")); }).find("no ASTM-E57 signature"), std::string::npos);
}

TEST(E57, RecordCountBeyondTheDataIsRejected) {
  TempDir dir;
  const ScanCloud room = roomCloud(roomPose());
  writeE57(dir.file("n.e57"), {room});
  const std::string count = std::to_string(room.points.size() + room.misses.size());
  std::string more = count;
  more[0] = static_cast<char>(more[0] + 1);  // same number of digits, larger
  patchFile(dir.file("n.e57"), "recordCount=\"" + count + "\"", "recordCount=\"" + more + "\"");
  const std::string m = inputError([&] { (void)readE57(dir.file("n.e57")); });
  EXPECT_NE(m.find("holds " + count + " of the " + more + " records"), std::string::npos) << m;
}

TEST(E57, UnknownPrototypeFieldTypeIsRejected) {
  TempDir dir;
  writeE57(dir.file("p.e57"), {roomCloud(roomPose())});
  patchFile(dir.file("p.e57"), "<cartesianInvalidState type=\"Integer\"", "<cartesianInvalidState type=\"Integra\"");
  const std::string m = inputError([&] { (void)readE57(dir.file("p.e57")); });
  EXPECT_NE(m.find("unknown prototype field type 'Integra' of 'cartesianInvalidState'"), std::string::npos) << m;
  EXPECT_NE(m.find("XML line "), std::string::npos) << m;
}

TEST(E57, PrototypeWithoutCoordinatesIsRejected) {
  TempDir dir;
  writeE57(dir.file("c.e57"), {roomCloud(roomPose())});
  patchFile(dir.file("c.e57"), "<cartesianX ", "<cartesianQ ");
  EXPECT_NE(inputError([&] { (void)readE57(dir.file("c.e57")); }).find("neither cartesianX/Y/Z nor sphericalRange"),
            std::string::npos);
}

TEST(E57, BrokenXmlNamesTheLine) {
  TempDir dir;
  writeE57(dir.file("x.e57"), {roomCloud(roomPose())});
  patchFile(dir.file("x.e57"), "</prototype>", "</prototypX>");
  const std::string m = inputError([&] { (void)readE57(dir.file("x.e57")); });
  EXPECT_NE(m.find("XML line 32: "), std::string::npos) << m;  // the line of </prototypX>
  EXPECT_NE(m.find("</prototypX> closes <prototype>"), std::string::npos) << m;
}

TEST(E57, BadNumberInPoseIsRejected) {
  TempDir dir;
  writeE57(dir.file("q.e57"), {roomCloud(roomPose())});
  patchFile(dir.file("q.e57"), "<w type=\"Float\">0", "<w type=\"Float\">#");
  EXPECT_NE(inputError([&] { (void)readE57(dir.file("q.e57")); }).find("<w> is not a number"), std::string::npos);
}

TEST(E57, MissingFileIsAnInputError) {
  EXPECT_NE(inputError([] { (void)readE57("/nonexistent/none.e57"); }).find("no such file"), std::string::npos);
}

TEST(E57, RealBunnyFileHasItsPointsAndBounds) {
  const std::string path = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/e57/bunnyDouble.e57";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared test data not present: " << path;
  std::vector<E57ScanInfo> info;
  const auto scans = readE57(path, &info);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].name, "bunny");
  EXPECT_FALSE(info[0].hasPose);
  EXPECT_EQ(info[0].records, 30571u);
  EXPECT_EQ(scans[0].points.size() + scans[0].misses.size() + info[0].invalid, 30571u);
  EXPECT_EQ(scans[0].points.size(), 30571u);
  Eigen::AlignedBox3f box;
  for (const auto& p : scans[0].points) box.extend(p);
  // The file's own cartesianBounds.
  EXPECT_NEAR(box.min().x(), -0.094689, 1e-6);
  EXPECT_NEAR(box.max().x(), 0.061009, 1e-6);
  EXPECT_NEAR(box.min().y(), 0.040011, 1e-6);
  EXPECT_NEAR(box.max().y(), 0.187321, 1e-6);
  EXPECT_NEAR(box.min().z(), -0.061873, 1e-6);
  EXPECT_NEAR(box.max().z(), 0.058799, 1e-6);
}

TEST(E57, RealColouredCubeFileHasItsPoints) {
  const std::string path = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/e57/ColouredCubeDouble.e57";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared test data not present: " << path;
  std::vector<E57ScanInfo> info;
  const auto scans = readE57(path, &info);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(info[0].records, 7680u);
  EXPECT_EQ(scans[0].points.size(), 7680u);
  EXPECT_EQ(info[0].fields.size(), 6u);  // x y z and the three colours (ignored)
  Eigen::AlignedBox3f box;
  for (const auto& p : scans[0].points) box.extend(p);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(box.min()[a], -0.5f, 1e-6f);
    EXPECT_NEAR(box.max()[a], 0.5f, 1e-6f);
  }
}

// Hostile files (issue 15): every reader refuses a coordinate of +-inf, 1e308 or 2^32, a PLY read
// in the wrong byte order, a NRRD voxel of 1e308 m, a PCD whose binary_compressed data claims to
// unpack to 0 bytes, a GeoJSON whose "type" is an array and a station at x = 1e308, each with an
// InputError naming the file (and the line, for text formats): exit code 3, never a grid sized
// from the numbers downstream. The bound is 1e6 m (modules/io/src/coordinates.h).

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <voxnav/core/errors.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/ptx.h>
#include <voxnav/io/routes_file.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/threedtk.h>

#include "../common/input_error.h"
#include "../common/temp_dir.h"
#include "../common/text_files.h"

namespace voxnav::io {
namespace {

using test::inputError;
using test::TempDir;
using test::writeText;

const std::string kBeyondBound = "is more than 1e6 m from the origin";

/// An ascii PCD of the given point lines (x y z as F4 unless `fieldType` says otherwise).
std::string hostileAsciiPcd(const std::string& points, int count, const std::string& size = "4 4 4") {
  return "VERSION 0.7\nFIELDS x y z\nSIZE " + size + "\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(count) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(count) + "\nDATA ascii\n" + points;
}

TEST(HostilePcd, InfinitePointIsRefusedNamingFileAndPoint) {
  TempDir dir;
  writeText(dir.file("inf.pcd"), hostileAsciiPcd("1 2 3\n-inf 0 0\n", 2));
  EXPECT_EQ(inputError([&] { (void)readPointCloud(dir.file("inf.pcd")); }),
            dir.file("inf.pcd") + ": point 1 (-inf, 0, 0) is not finite");
  EXPECT_EQ(inputError([&] { (void)readScans(dir.file("inf.pcd")); }),
            dir.file("inf.pcd") + ": point 1 (-inf, 0, 0) is not finite");
}

TEST(HostilePcd, PointsBeyondAThousandKilometresAreRefused) {
  TempDir dir;
  // 2^32 as a float, and 1e308 as a double field (it becomes +inf as a float point).
  writeText(dir.file("far.pcd"), hostileAsciiPcd("0 4294967296 0\n", 1));
  const std::string far = inputError([&] { (void)readPointCloud(dir.file("far.pcd")); });
  EXPECT_EQ(far.rfind(dir.file("far.pcd") + ": point 0 (0, 4294967296, 0) " + kBeyondBound, 0), 0u) << far;
  EXPECT_NE(far.find("shift the data to a local origin"), std::string::npos) << far;
  writeText(dir.file("huge.pcd"), hostileAsciiPcd("1e308 0 0\n", 1, "8 8 8"));
  EXPECT_EQ(inputError([&] { (void)readScans(dir.file("huge.pcd")); }),
            dir.file("huge.pcd") + ": point 0 (inf, 0, 0) is not finite");
}

TEST(HostilePcd, NanPointsStayHolesAndAMillionMetresIsAccepted) {
  TempDir dir;
  writeText(dir.file("ok.pcd"), hostileAsciiPcd("nan nan nan\n1000000 -1000000 2.5\n", 2));
  const PointSet points = readPointCloud(dir.file("ok.pcd"));
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0], Eigen::Vector3f(1e6f, -1e6f, 2.5f));
}

TEST(HostilePcd, BinaryCompressedThatUnpacksToZeroBytesIsRefusedBeforePcl) {
  // PCL's lzfDecompress crashed on such a file (issue 15); the sizes are checked before it runs.
  TempDir dir;
  const PointSet points = {{1, 2, 3}, {4, 5, 6}};
  CloudWriteOptions options;
  options.pcd = PcdEncoding::BinaryCompressed;
  writePointCloud(dir.file("c.pcd"), points, Pose{}, options);
  std::string bytes = test::readText(dir.file("c.pcd"));
  const std::size_t data = bytes.find("DATA binary_compressed\n") + std::strlen("DATA binary_compressed\n");
  const std::uint32_t zero = 0;
  std::memcpy(&bytes[data + 4], &zero, 4);  // the stored uncompressed size
  writeText(dir.file("c.pcd"), bytes);
  EXPECT_EQ(inputError([&] { (void)readScans(dir.file("c.pcd")); }),
            dir.file("c.pcd") + ": the compressed data unpacks to 0 bytes, the fields make 24 (corrupt header?)");
}

TEST(HostilePly, WrongByteOrderIsRefusedAsImplausiblePoints) {
  // 0.1f is 0x3dcccccd, stored cd cc cc 3d; read big-endian that is 0xcdcccc3d = -1.59996 * 2^28.
  TempDir dir;
  CloudWriteOptions options;
  options.ply = PlyEncoding::BinaryLittleEndian;
  writePointCloud(dir.file("le.ply"), PointSet{{0.1f, 0.1f, 0.1f}}, Pose{}, options);
  std::string bytes = test::readText(dir.file("le.ply"));
  const std::size_t at = bytes.find("binary_little_endian");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, std::strlen("binary_little_endian"), "binary_big_endian");
  writeText(dir.file("be.ply"), bytes);
  const std::string message = inputError([&] { (void)readScans(dir.file("be.ply")); });
  EXPECT_EQ(message.rfind(dir.file("be.ply") + ": point 0 (-429492128, -429492128, -429492128) " + kBeyondBound, 0), 0u)
      << message;
}

TEST(HostilePly, AnElementOfNoPropertiesAndAHugeCountCostsNothing) {
  // Found by fuzzing: 777777777777777773 records of no properties were walked one by one (a
  // timeout). They take no bytes, so the one vertex after them is read at once.
  TempDir dir;
  const float xyz[3] = {1.0f, 2.0f, 3.0f};
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement nothing 777777777777777773\nelement vertex 1\n"
                      "property float x\nproperty float y\nproperty float z\nend_header\n";
  bytes.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  writeText(dir.file("empty_elements.ply"), bytes);
  const std::vector<ScanCloud> scans = readScans(dir.file("empty_elements.ply"));
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].points.size(), 1u);
  EXPECT_EQ(scans[0].points[0], Eigen::Vector3f(1.0f, 2.0f, 3.0f));
}

/// A one-scan PTX of 1 x 1 points, with `matrixRow4` as the translation row and `point` as its point.
std::string hostilePtx(const std::string& matrixRow4, const std::string& point) {
  return "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n" + matrixRow4 + "\n" + point + "\n";
}

TEST(HostilePtx, InfOr1e308Or2To32AreRefusedWithTheLine) {
  TempDir dir;
  writeText(dir.file("inf.ptx"), hostilePtx("0 0 0 1", "inf 0 0 0.5"));
  EXPECT_EQ(inputError([&] { (void)readPtx(dir.file("inf.ptx")); }),
            dir.file("inf.ptx") + ":11: not a number: 'inf'");  // the text readers refuse inf and nan as words
  writeText(dir.file("far.ptx"), hostilePtx("0 0 0 1", "1e308 0 0 0.5"));
  const std::string far = inputError([&] { (void)readPtx(dir.file("far.ptx")); });
  EXPECT_EQ(far.rfind(dir.file("far.ptx") + ":11: the point (1e+308, 0, 0) " + kBeyondBound, 0), 0u) << far;
  writeText(dir.file("pose.ptx"), hostilePtx("4294967296 0 0 1", "1 0 0 0.5"));
  const std::string pose = inputError([&] { (void)readPtx(dir.file("pose.ptx")); });
  EXPECT_EQ(pose.rfind(dir.file("pose.ptx") + ":10: scan 1: the scanner position (4294967296, 0, 0) " + kBeyondBound, 0), 0u)
      << pose;
}

TEST(HostilePtx, HeaderDeclaringMorePointsThanTheFileHoldsIsRefusedBeforeAllocation) {
  // Found by fuzz_ptx: 46300436 x 4 points reserved 2.2 GB for a file of 1 KB.
  TempDir dir;
  writeText(dir.file("big.ptx"),
            "46300436\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 0 0 0.5\n");
  EXPECT_EQ(inputError([&] { (void)readPtx(dir.file("big.ptx")); }),
            dir.file("big.ptx") + ":10: scan 1: the header declares 185201744 points (46300436 columns x 4 rows), more "
                                  "than the 10 bytes after it can hold (truncated file?)");
}

TEST(HostileE57, PointsAndPoseBeyondAThousandKilometresAreRefused) {
  TempDir dir;
  ScanCloud scan;
  scan.name = "far";
  scan.points = {{1, 2, 3}, {4294967296.0f, 0, 0}};
  writeE57(dir.file("points.e57"), {scan});
  const std::string points = inputError([&] { (void)readE57(dir.file("points.e57")); });
  EXPECT_EQ(points.rfind(dir.file("points.e57") + ": data3D[0]: point 1 (4294967296, 0, 0) " + kBeyondBound, 0), 0u) << points;
  scan.points = {{1, 2, 3}};
  scan.pose.position = {0, 0, 1e308};
  writeE57(dir.file("pose.e57"), {scan});
  const std::string pose = inputError([&] { (void)readScans(dir.file("pose.e57")); });
  EXPECT_EQ(pose.rfind(dir.file("pose.e57") + ": data3D[0]: the pose translation (0, 0, 1e+308) " + kBeyondBound, 0), 0u)
      << pose;
}

TEST(HostileE57, XmlSectionBeyondTheFileIsRefusedBeforeAllocation) {
  // Found by fuzz_e57: a header claiming 989793194 bytes of XML in a 4 KB file (the reader cleared a
  // 1 GB string first, 10 s under ASan).
  TempDir dir;
  ScanCloud scan;
  scan.points = {{1, 2, 3}};
  writeE57(dir.file("x.e57"), {scan});
  const std::string text = test::readText(dir.file("x.e57"));
  std::vector<std::uint8_t> bytes(text.begin(), text.end());
  const std::uint64_t xmlLength = 989793194;
  std::memcpy(bytes.data() + 32, &xmlLength, 8);  // the header's xmlLength (little-endian)
  fixE57PageChecksums(bytes);
  writeText(dir.file("x.e57"), std::string(bytes.begin(), bytes.end()));
  const std::string message = inputError([&] { (void)readE57(dir.file("x.e57")); });
  EXPECT_EQ(message.rfind(dir.file("x.e57") + ": the XML section (989793194 bytes at logical offset ", 0), 0u) << message;
  EXPECT_NE(message.find(") reaches beyond the end of the file (" + std::to_string(bytes.size() / 1024 * 1020) +
                         " bytes of data)"),
            std::string::npos)
      << message;
}

TEST(HostileThreeDtk, PosesAndPointsThatAreNoCoordinatesAreRefusedWithTheLine) {
  TempDir dir;
  const std::string scan = dir.file("scan000.3d"), pose = dir.file("scan000.pose");
  writeText(scan, "100 0 0\n");
  writeText(pose, "1e308 0 0\n0 0 0\n");
  const std::string far = inputError([&] { (void)readThreeDtkScan(scan); });
  EXPECT_EQ(far.rfind(pose + ":1: the position (m) (1e+306, 0, 0) " + kBeyondBound, 0), 0u) << far;
  writeText(pose, "0 0 -inf\n0 0 0\n");
  EXPECT_EQ(inputError([&] { (void)readThreeDtkScan(scan); }), pose + ":1: not a number: '-inf'");
  writeText(pose, "# pose\n0 0 0\n0 1e308 0\n");
  EXPECT_EQ(inputError([&] { (void)readThreeDtkScan(scan); }),
            pose + ":3: the Euler angles (0, 1e+308, 0) are not finite angles in degrees");
  writeText(pose, "0 0 0\n0 0 0\n");
  writeText(scan, "100 0 0\n0 inf 0\n");
  EXPECT_EQ(inputError([&] { (void)readThreeDtkScan(scan); }), scan + ":2: not a number: 'inf'");
  // 2^32 cm is 42,950 km: no building.
  writeText(scan, "100 0 0\n0 0 4294967296\n");
  const std::string point = inputError([&] { (void)readThreeDtkScan(scan); });
  EXPECT_EQ(point.rfind(scan + ":2: the point in the world frame (m) (42949672.96, 0, 0) " + kBeyondBound, 0), 0u) << point;
}

TEST(HostileNrrd, VoxelsOf1e308MetresAreRefused) {
  TempDir dir;
  writeText(dir.file("huge.nrrd"),
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspace: right-anterior-superior\n"
            "space directions: (1e308,0,0) (0,1e308,0) (0,0,1e308)\nspace origin: (0,0,0)\nencoding: raw\n\n" +
                std::string(8, '\0'));
  const std::string message = inputError([&] { (void)readNrrdInfo(dir.file("huge.nrrd")); });
  EXPECT_EQ(message.rfind(dir.file("huge.nrrd") + ":6: implausible grid geometry (", 0), 0u) << message;
  EXPECT_NE(message.find("): the corner (-5e+307, -5e+307, -5e+307) " + kBeyondBound), std::string::npos) << message;
  EXPECT_EQ(inputError([&] { (void)readModel(dir.file("huge.nrrd")); }), message);
}

TEST(HostileRoutes, TypeThatIsAnArrayIsNotAFeatureCollection) {
  TempDir dir;
  writeText(dir.file("r.geojson"), R"({"type": ["FeatureCollection"], "features": []})");
  EXPECT_EQ(inputError([&] { (void)readRoutesGeoJson(dir.file("r.geojson"), "smoothed"); }),
            dir.file("r.geojson") + ": not a GeoJSON FeatureCollection");
  writeText(dir.file("f.geojson"), R"({"type": "FeatureCollection", "features": [{"geometry": {"type": [1]}}]})");
  const std::string feature = inputError([&] { (void)readRoutesGeoJson(dir.file("f.geojson"), "smoothed"); });
  EXPECT_EQ(feature.rfind(dir.file("f.geojson") + ": malformed feature: [json.exception.type_error.302]", 0), 0u)
      << feature;
}

TEST(HostileStations, StationAt1e308IsRefusedWithFileAndLine) {
  const std::string message = inputError([] {
    (void)parseStations("name,x,y,z\nhall,1,2,1.5\nfar,1e308,0,1.5\n", "st.csv");
  });
  EXPECT_EQ(message.rfind("st.csv:3: station 'far' at (1e+308, 0, 1.5) " + kBeyondBound, 0), 0u) << message;
}

}  // namespace
}  // namespace voxnav::io

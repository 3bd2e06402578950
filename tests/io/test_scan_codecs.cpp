// The PCD and PLY codecs (io/src/pcd_file.cpp, ply_file.cpp) at full size: every encoding round
// trips a 3600 x 1800 organised scan bit-identically (points, NaN misses, layout, pose); other
// field layouts read; truncated, corrupt and hostile files are refused with the file named.
// PCL as the independent reference: test_scan_codecs_pcl.cpp.
#include <gtest/gtest.h>

#include "../common/temp_dir.h"
#include "full_scan.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <voxnav/core/errors.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/organised_cloud.h>

using namespace voxnav;
using namespace voxnav::io;
using voxnav::test::TempDir;

namespace {

bool sameBits(const PointSet& a, const PointSet& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Eigen::Vector3f)) == 0;
}

PointSet finitePoints(const PointSet& p) {
  PointSet out;
  for (const auto& q : p) {
    if (q.allFinite()) out.push_back(q);
  }
  return out;
}

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

/// The InputError's message of reading `path`, or "" when it reads.
std::string readError(const std::string& path) {
  try {
    (void)readOrganisedCloud(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  return "";
}

/// Writes `scan` as `name` in `options`, cuts the last fifth off, and checks that reading it is
/// refused as truncated, naming the file. Returns the message.
std::string truncatedFileError(const TempDir& dir, const ScanResult& scan, const CloudWriteOptions& options, const std::string& name) {
  const std::string bad = dir.file(name);
  writeOrganisedCloud(bad, scan, options);
  const std::string bytes = bytesOf(bad);
  writeBytes(bad, bytes.substr(0, bytes.size() - bytes.size() / 5));
  const std::string why = readError(bad);
  EXPECT_NE(why.find(bad), std::string::npos) << why;
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;
  return why;
}

// Ascii files are checked at a quarter of the points (1800 x 900): formatting and parsing 19 M
// numbers takes about 2 s, beyond a unit test's budget; the binary encodings at full size.
constexpr int kAsciiColumns = 1800, kAsciiRows = 900;

/// `scan` written as `name` with `options` in a fresh directory and read back; checks that no
/// temporary file is left.
OrganisedCloud roundTrip(const ScanResult& scan, const std::string& name, const CloudWriteOptions& options) {
  TempDir dir;
  writeOrganisedCloud(dir.file(name), scan, options);
  EXPECT_EQ(dir.entries(), 1u) << "no temporary file left";
  return readOrganisedCloud(dir.file(name));
}

void expectPcdRoundTrip(PcdEncoding encoding, int columns = 3600, int rows = 1800) {
  const ScanResult scan = test::fullSizeScan(columns, rows);
  CloudWriteOptions o;
  o.pcd = encoding;
  const OrganisedCloud back = roundTrip(scan, "full.pcd", o);
  EXPECT_EQ(back.width, columns);
  EXPECT_EQ(back.height, rows);
  EXPECT_TRUE(sameBits(back.points, scan.points)) << "points and NaN misses bit for bit, " << pcdEncodingName(encoding);
  EXPECT_EQ(back.finiteCount(), scan.hits);
  EXPECT_EQ(back.viewpoint.position, scan.station.pose.position) << "the VIEWPOINT's doubles exactly";
  EXPECT_EQ(back.viewpoint.orientation.coeffs(), scan.station.pose.orientation.normalized().coeffs());
}

void expectPlyRoundTrip(PlyEncoding encoding, int columns = 3600, int rows = 1800) {
  const ScanResult scan = test::fullSizeScan(columns, rows);
  CloudWriteOptions o;
  o.ply = encoding;
  const OrganisedCloud back = roundTrip(scan, "full.ply", o);
  EXPECT_EQ(back.height, 1);
  EXPECT_TRUE(sameBits(back.points, finitePoints(scan.points))) << "the returns bit for bit, " << plyEncodingName(encoding);
  // The camera element holds the pose in floats.
  EXPECT_TRUE(back.viewpoint.position.isApprox(scan.station.pose.position, 1e-6));
  EXPECT_NEAR(back.viewpoint.orientation.angularDistance(scan.station.pose.orientation), 0.0, 1e-6);
}

}  // namespace

TEST(PcdFile, AsciiRoundTripIsBitIdentical) { expectPcdRoundTrip(PcdEncoding::Ascii, kAsciiColumns, kAsciiRows); }
TEST(PcdFile, BinaryRoundTripIsBitIdenticalAtFullSize) { expectPcdRoundTrip(PcdEncoding::Binary); }
TEST(PcdFile, BinaryCompressedRoundTripIsBitIdenticalAtFullSize) { expectPcdRoundTrip(PcdEncoding::BinaryCompressed); }
TEST(PlyFile, AsciiRoundTripIsBitIdentical) { expectPlyRoundTrip(PlyEncoding::Ascii, kAsciiColumns, kAsciiRows); }
TEST(PlyFile, BinaryLittleEndianRoundTripIsBitIdenticalAtFullSize) { expectPlyRoundTrip(PlyEncoding::BinaryLittleEndian); }
TEST(PlyFile, BinaryBigEndianRoundTripIsBitIdenticalAtFullSize) { expectPlyRoundTrip(PlyEncoding::BinaryBigEndian); }

TEST(PcdFile, NormalsRoundTripInEveryEncoding) {
  TempDir dir;
  ScanResult scan = test::fullSizeScan(90, 45);
  for (const auto& p : scan.points) scan.normals.push_back(p.allFinite() ? Eigen::Vector3f(0.6f, 0.0f, -0.8f) : p);
  for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    CloudWriteOptions o;
    o.pcd = e;
    const std::string path = dir.file(std::string(pcdEncodingName(e)) + ".pcd");
    writeOrganisedCloud(path, scan, o);
    EXPECT_NE(bytesOf(path).find("FIELDS x y z normal_x normal_y normal_z curvature\n"), std::string::npos);
    EXPECT_TRUE(sameBits(readOrganisedCloud(path).points, scan.points)) << pcdEncodingName(e);
  }
}

TEST(PcdFile, AnyFieldLayoutReadsXyzAndSkipsTheRest) {
  // intensity (U2), x y z as doubles, a float field with COUNT 3, and y before x.
  // x reaches 950 km: as far as a point may be (beyond 1e6 m it is refused, coordinates.h).
  TempDir dir;
  const std::string head =
      "# hand-made\nVERSION 0.7\nFIELDS intensity y x z normal\nSIZE 2 8 8 4 4\nTYPE U F F F F\nCOUNT 1 1 1 1 3\n"
      "WIDTH 2\nHEIGHT 1\nVIEWPOINT 1 2 3 0 0 0 1\nPOINTS 2\n";
  std::string binary = head + "DATA binary\n";
  const double ys[2] = {0.25, -7.5}, xs[2] = {1.125, 9.5e5};
  const float zs[2] = {-3.0f, 0.1f}, normal[3] = {1, 2, 3};
  for (int i = 0; i < 2; ++i) {
    const std::uint16_t intensity = 513;
    binary.append(reinterpret_cast<const char*>(&intensity), 2);
    binary.append(reinterpret_cast<const char*>(&ys[i]), 8);
    binary.append(reinterpret_cast<const char*>(&xs[i]), 8);
    binary.append(reinterpret_cast<const char*>(&zs[i]), 4);
    binary.append(reinterpret_cast<const char*>(normal), 12);
  }
  writeBytes(dir.file("b.pcd"), binary);
  writeBytes(dir.file("a.pcd"), head + "DATA ascii\n513 0.25 1.125 -3 1 2 3\n\n513 -7.5 9.5e5 0.1 1 2 3\n");
  for (const char* name : {"a.pcd", "b.pcd"}) {
    const OrganisedCloud c = readOrganisedCloud(dir.file(name));
    ASSERT_EQ(c.points.size(), 2u) << name;
    EXPECT_EQ(c.points[0], Eigen::Vector3f(1.125f, 0.25f, -3.0f)) << name;
    EXPECT_EQ(c.points[1], Eigen::Vector3f(9.5e5f, -7.5f, 0.1f)) << name;
    EXPECT_TRUE(c.viewpoint.position.isApprox(Eigen::Vector3d(1, 2, 3))) << name;
    EXPECT_TRUE(c.viewpoint.orientation.isApprox(Eigen::Quaterniond(0, 0, 0, 1))) << name;
  }
}

TEST(PlyFile, OtherPropertiesAndElementsAreSkipped) {
  // A face element before the vertices (lists), doubles, a colour after the coordinates, big-endian.
  TempDir dir;
  std::string ply =
      "ply\nformat binary_big_endian 1.0\ncomment test\nelement face 2\nproperty list uchar int vertex_indices\n"
      "element vertex 2\nproperty uchar flag\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
      "end_header\n";
  auto be = [&](const void* v, std::size_t n) {
    std::string b(static_cast<const char*>(v), n);
    ply.append(b.rbegin(), b.rend());
  };
  for (int f = 0; f < 2; ++f) {
    ply += static_cast<char>(3);
    for (std::int32_t k : {0, 1, 1}) be(&k, 4);
  }
  for (double v : {1.5, -2.0, 3.25}) ply += '\x01', be(&v, 8), be(&v, 8), be(&v, 8), ply += '\xff';
  writeBytes(dir.file("mesh.ply"), ply.substr(0, ply.size()));
  const OrganisedCloud c = readOrganisedCloud(dir.file("mesh.ply"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1.5f, 1.5f, 1.5f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(-2.0f, -2.0f, -2.0f));
}

TEST(PcdFile, TruncatedAndCorruptFilesOfEveryEncodingAreRefusedNamingTheFile) {
  TempDir dir;
  const ScanResult scan = test::fullSizeScan(40, 20);
  for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    CloudWriteOptions o;
    o.pcd = e;
    const std::string why = truncatedFileError(dir, scan, o, std::string("cut_") + pcdEncodingName(e) + ".pcd");
    if (e == PcdEncoding::Ascii) {
      EXPECT_NE(why.find("cut_ascii.pcd:"), std::string::npos) << "with the line: " << why;
    }
  }
  // Corrupt ascii: a word that is no number, named with its line (the header has 11 lines).
  CloudWriteOptions ascii;
  ascii.pcd = PcdEncoding::Ascii;
  writeOrganisedCloud(dir.file("a.pcd"), scan, ascii);
  std::string text = bytesOf(dir.file("a.pcd"));
  const std::size_t secondPoint = text.find('\n', text.find("DATA ascii\n") + 11) + 1;
  text.replace(secondPoint, 1, "q");
  writeBytes(dir.file("word.pcd"), text);
  EXPECT_NE(readError(dir.file("word.pcd")).find("word.pcd:13: not a number"), std::string::npos)
      << readError(dir.file("word.pcd"));
  // Corrupt LZF stream: the bytes after the sizes scrambled.
  CloudWriteOptions lzf;
  lzf.pcd = PcdEncoding::BinaryCompressed;
  writeOrganisedCloud(dir.file("c.pcd"), scan, lzf);
  std::string packed = bytesOf(dir.file("c.pcd"));
  const std::size_t data = packed.find("DATA binary_compressed\n") + 23 + 8;
  for (std::size_t i = data; i < data + 64; ++i) packed[i] = static_cast<char>(0xE0);
  writeBytes(dir.file("lzf.pcd"), packed);
  EXPECT_NE(readError(dir.file("lzf.pcd")).find("damaged"), std::string::npos) << readError(dir.file("lzf.pcd"));
}

TEST(PlyFile, TruncatedAndCorruptFilesOfEveryEncodingAreRefusedNamingTheFile) {
  TempDir dir;
  const ScanResult scan = test::fullSizeScan(40, 20);
  for (PlyEncoding e : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian}) {
    CloudWriteOptions o;
    o.ply = e;
    (void)truncatedFileError(dir, scan, o, std::string("cut_") + plyEncodingName(e) + ".ply");
  }
  writeBytes(dir.file("word.ply"), "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                   "property float z\nend_header\n1 2 3\n4 five 6\n");
  EXPECT_NE(readError(dir.file("word.ply")).find("word.ply:9: not a number: 'five'"), std::string::npos)
      << readError(dir.file("word.ply"));
  writeBytes(dir.file("magic.ply"), "plx\n");
  EXPECT_NE(readError(dir.file("magic.ply")).find("not a PLY file"), std::string::npos);
}

TEST(ScanFileSizes, AHugeDeclaredSizeIsRefusedBeforeAllocation) {
  // Terabytes declared by a few bytes: InputError (bad input), never an allocation attempt.
  TempDir dir;
  const std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2000000000\nHEIGHT 1000\n"
                          "POINTS 2000000000000\n";
  writeBytes(dir.file("binary.pcd"), pcd + "DATA binary\n0123456789ab");
  writeBytes(dir.file("ascii.pcd"), pcd + "DATA ascii\n1 2 3\n");
  std::string packed = pcd + "DATA binary_compressed\n";
  const std::uint32_t sizes[2] = {4, 0xFFFFFFF0u};
  packed.append(reinterpret_cast<const char*>(sizes), 8);
  writeBytes(dir.file("compressed.pcd"), packed + "abcd");
  writeBytes(dir.file("binary.ply"), "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
                                     "property float y\nproperty float z\nend_header\n0123456789ab");
  writeBytes(dir.file("ascii.ply"), "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n1 2 3\n");
  for (const char* name : {"binary.pcd", "ascii.pcd", "compressed.pcd", "binary.ply", "ascii.ply"}) {
    EXPECT_THROW((void)readOrganisedCloud(dir.file(name)), InputError) << name;
  }
  // One point fewer than a header's WIDTH x HEIGHT is a mismatch, not a read past the end.
  writeBytes(dir.file("mismatch.pcd"), "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA binary\n");
  EXPECT_NE(readError(dir.file("mismatch.pcd")).find("is not POINTS"), std::string::npos);
}

TEST(PointCloud, StreamWriterWritesTheFinitePointsOfEveryPart) {
  TempDir dir;
  const ScanResult a = test::fullSizeScan(60, 30), b = test::fullSizeScan(20, 10);
  {
    PcdStreamWriter w(dir.file("merged.pcd"));
    w.append(a.points);
    w.append(b.points);
    EXPECT_EQ(w.count(), a.hits + b.hits);
    w.close();
  }
  PointSet expected = finitePoints(a.points);
  const PointSet more = finitePoints(b.points);
  expected.insert(expected.end(), more.begin(), more.end());
  const OrganisedCloud c = readOrganisedCloud(dir.file("merged.pcd"));
  EXPECT_EQ(c.height, 1);
  EXPECT_TRUE(sameBits(c.points, expected));
  EXPECT_EQ(dir.entries(), 1u);
  {
    PcdStreamWriter unfinished(dir.file("never.pcd"));
    unfinished.append(a.points);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("never.pcd"))) << "nothing appears without close()";
  EXPECT_EQ(dir.entries(), 1u);
}

#include <gtest/gtest.h>

#include "../common/text_files.h"

#include "../common/temp_dir.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/nrrd.h>

using namespace voxnav;
using namespace voxnav::io;
namespace fs = std::filesystem;

using voxnav::test::readText;
using voxnav::test::TempDir;
using voxnav::test::writeText;

namespace {


struct LimitGuard {
  explicit LimitGuard(std::size_t bytes) { setMemoryLimit(bytes); }
  ~LimitGuard() { setMemoryLimit(0); }
};



std::string headerOf(const std::string& path) {
  const std::string all = readText(path);
  return all.substr(0, all.find("\n\n") + 2);
}

/// Replaces the first occurrence of `from` by `to` in the file (same length keeps the data offset).
void patchFile(const std::string& path, const std::string& from, const std::string& to) {
  std::string all = readText(path);
  const auto at = all.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  all.replace(at, from.size(), to);
  writeText(path, all);
}

/// The message of the InputError that f throws (fails the test when it throws nothing or something else).
template <typename F>
InputError inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return InputError("", "wrong exception");
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return InputError("", "nothing thrown");
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// A small building-like uint8 model: floor slab, two walls, a hard voxel in a corner.
VoxelModel smallModel() {
  VoxelModel m(GridGeometry({12, 9, 6}, {-0.3, 1.2, 0.0}, 0.1), kAir);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 12; ++x) m.at(x, y, 0) = kHard;
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 9; ++y) m.at(5, y, z) = kHard;
  m.at(11, 8, 5) = kHard;
  return m;
}

// A raw uint8 file with the given header lines (the magic and the blank line are added).
std::string rawFile(const std::string& fields, std::size_t dataBytes) {
  return "NRRD0004\n" + fields + "\n" + std::string(dataBytes, '\1');
}

const char* kGood = "type: uint8\ndimension: 3\nsizes: 2 3 4\nencoding: raw\n";

}  // namespace

// ---------------------------------------------------------------- round trips

template <typename T>
class NrrdRoundTrip : public ::testing::Test {};
using GridTypes = ::testing::Types<std::uint8_t, std::uint16_t, std::uint32_t, float>;
TYPED_TEST_SUITE(NrrdRoundTrip, GridTypes);

TYPED_TEST(NrrdRoundTrip, KeepsValuesGeometryAndKeyValuesWithBothEncodings) {
  using T = TypeParam;
  TempDir dir;
  const GridGeometry geometry({7, 5, 3}, {-1.25, 0.1, 3.3}, 0.05);
  DenseGrid<T> grid(geometry);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid[i] = std::is_floating_point<T>::value ? static_cast<T>(0.25 * static_cast<double>(i) - 7.0)
                                               : static_cast<T>(i * 37u);
  }
  grid[grid.size() - 1] = std::numeric_limits<T>::max();
  grid[0] = std::numeric_limits<T>::lowest();
  const std::map<std::string, std::string> kv = {
      {"voxnav_classes", "air/hard"}, {"note", "two\nlines \\ with a backslash"}, {"odd", "a:=b: c"}};

  for (NrrdEncoding enc : {NrrdEncoding::Raw, NrrdEncoding::Gzip}) {
    const std::string path = dir.file(std::string("grid_") + nrrdEncodingName(enc) + ".nrrd");
    writeNrrd(path, grid, kv, enc);
    std::map<std::string, std::string> back;
    const DenseGrid<T> read = readNrrd<T>(path, &back);
    EXPECT_EQ(read.geometry(), geometry) << read.geometry().describe();
    ASSERT_EQ(read.size(), grid.size());
    EXPECT_EQ(read.values(), grid.values()) << nrrdEncodingName(enc);
    EXPECT_EQ(back, kv);

    const NrrdInfo info = readNrrdInfo(path);
    EXPECT_EQ(info.type, scalarTypeOf<T>());
    EXPECT_EQ(info.encoding, enc);
    EXPECT_FALSE(info.bigEndian);
    EXPECT_EQ(info.dataBytes(), grid.size() * sizeof(T));
    EXPECT_EQ(info.dataOffset, headerOf(path).size());
    EXPECT_TRUE(contains(headerOf(path), std::string("type: ") + scalarTypeName(scalarTypeOf<T>()) + "\n"));
  }
}

TEST(Nrrd, GeometryRoundTripsBitForBitForAwkwardOrigins) {
  TempDir dir;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-200.0, 200.0);
  std::uniform_real_distribution<double> size(0.01, 0.5);
  const std::string path = dir.file("g.nrrd");
  for (int k = 0; k < 200; ++k) {
    const double s = size(rng);
    const GridGeometry g({1, 2, 1}, {coordinate(rng), coordinate(rng), k * s}, s);
    writeNrrd(path, DenseGrid<std::uint8_t>(g), {}, NrrdEncoding::Raw);
    const GridGeometry back = readNrrdInfo(path).geometry;
    ASSERT_EQ(back, g) << "origin " << g.origin.transpose() << " size " << s << " read as "
                       << back.origin.transpose() << " size " << back.voxelSize;
  }
}

TEST(Nrrd, SpaceOriginMovedByAnotherToolWinsOverTheExactCorner) {
  TempDir dir;
  const std::string path = dir.file("moved.nrrd");
  writeNrrd(path, VoxelModel(GridGeometry({2, 2, 2}, {1.0, 2.0, 3.0}, 0.5)), {{"other", "kept"}}, NrrdEncoding::Raw);
  std::map<std::string, std::string> kv;
  EXPECT_EQ(readNrrd<std::uint8_t>(path, &kv).geometry().origin, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(kv, (std::map<std::string, std::string>{{"other", "kept"}}));  // voxnav_grid_origin is geometry
  patchFile(path, "space origin: (1.25,2.25,3.25)", "space origin: (5.25,2.25,3.25)");  // as if moved in Slicer
  EXPECT_EQ(readNrrdInfo(path).geometry.origin, Eigen::Vector3d(5.0, 2.0, 3.0));
}

TEST(Nrrd, SpaceOriginInTheFileIsTheCentreOfVoxelZero) {
  TempDir dir;
  const std::string path = dir.file("o.nrrd");
  writeNrrd(path, VoxelModel(GridGeometry({4, 4, 4}, {1.0, 2.0, -3.0}, 0.5)), {}, NrrdEncoding::Raw);
  const std::string header = headerOf(path);
  EXPECT_TRUE(contains(header, "\nspace origin: (1.25,2.25,-2.75)\n")) << header;
  EXPECT_TRUE(contains(header, "\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,0.5)\n")) << header;
  EXPECT_TRUE(contains(header, "\nsizes: 4 4 4\n")) << header;
  EXPECT_TRUE(contains(header, "\nendian: little\n")) << header;
  EXPECT_TRUE(contains(header, "\nencoding: raw\n")) << header;
  EXPECT_EQ(header.rfind("NRRD0004\n", 0), 0u) << header;
}

TEST(Nrrd, ReadsThirdPartyHeaderWithCentreOriginAndSynonyms) {
  TempDir dir;
  const std::string path = dir.file("slicer.nrrd");
  // As 3D Slicer or pynrrd write it: other field order, comments, unknown fields, synonyms, CRLF.
  writeText(path, rawFile("# made by hand\r\ntype: unsigned char\r\ndimension: 3\r\nspace: left-posterior-superior\r\n"
                          "sizes: 2 3 4\r\nspace directions: (0.1,0,0) (0,0.1,0) (0,0,0.1)\r\n"
                          "kinds: domain domain domain\r\nspace units: \"mm\" \"mm\" \"mm\"\r\n"
                          "encoding: raw\r\nspace origin: (0,0,0)\r\nSlicer:=yes\r\n",
                          24));
  std::map<std::string, std::string> kv;
  const VoxelModel m = readNrrd<std::uint8_t>(path, &kv);
  EXPECT_EQ(m.dims(), Eigen::Vector3i(2, 3, 4));
  EXPECT_DOUBLE_EQ(m.geometry().voxelSize, 0.1);
  EXPECT_TRUE(m.geometry().origin.isApprox(Eigen::Vector3d::Constant(-0.05))) << m.geometry().origin.transpose();
  EXPECT_EQ(m.count(1), 24u);
  EXPECT_EQ(kv.at("Slicer"), "yes");
}

TEST(Nrrd, HeaderWithoutSpaceFieldsHasUnitVoxelsCentredOnTheOrigin) {
  TempDir dir;
  const std::string path = dir.file("bare.nrrd");
  writeText(path, rawFile(kGood, 24));
  const NrrdInfo info = readNrrdInfo(path);
  EXPECT_EQ(info.geometry.voxelSize, 1.0);
  EXPECT_EQ(info.geometry.origin, Eigen::Vector3d::Constant(-0.5));
  writeText(path, rawFile(std::string(kGood) + "spacings: 0.2 0.2 0.2\n", 24));
  EXPECT_EQ(readNrrdInfo(path).geometry.voxelSize, 0.2);
}

TEST(Nrrd, BigEndianDataIsSwapped) {
  TempDir dir;
  const std::string path = dir.file("be.nrrd");
  std::string data;
  for (int i = 0; i < 8; ++i) {
    data += static_cast<char>(0x01);  // 0x0100 + i, most significant byte first
    data += static_cast<char>(i);
  }
  writeText(path, "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\n\n" + data);
  const DenseGrid<std::uint16_t> g = readNrrd<std::uint16_t>(path);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(g[i], 0x0100 + i);
}

TEST(Nrrd, ReadInfoReadsOnlyTheHeader) {
  TempDir dir;
  const std::string path = dir.file("info.nrrd");
  writeText(path, rawFile(std::string(kGood) + "voxnav_classes:=unknown/transparent/hard\n", 0));  // no data at all
  const NrrdInfo info = readNrrdInfo(path);
  EXPECT_EQ(info.geometry.dims, Eigen::Vector3i(2, 3, 4));
  EXPECT_EQ(info.type, ScalarType::UInt8);
  EXPECT_EQ(info.encoding, NrrdEncoding::Raw);
  EXPECT_EQ(info.keyValues.at("voxnav_classes"), "unknown/transparent/hard");
  EXPECT_EQ(info.dataOffset, readText(path).size());
}

// ---------------------------------------------------------------- refused files

TEST(Nrrd, TruncatedRawDataIsRefusedNamingTheFile) {
  TempDir dir;
  const std::string path = dir.file("cut_raw.nrrd");
  const VoxelModel m = smallModel();
  writeNrrd(path, m, {}, NrrdEncoding::Raw);
  fs::resize_file(path, fs::file_size(path) - 10);
  const InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_TRUE(contains(e.what(), path)) << e.what();
  EXPECT_TRUE(contains(e.what(), "truncated")) << e.what();
  EXPECT_TRUE(contains(e.what(), "expected " + std::to_string(m.size()) + " bytes, found " +
                                     std::to_string(m.size() - 10)))
      << e.what();
}

TEST(Nrrd, TruncatedGzipDataIsRefusedNamingTheFile) {
  TempDir dir;
  const std::string path = dir.file("cut_gzip.nrrd");
  VoxelModel m(GridGeometry({64, 64, 64}, {0, 0, 0}, 0.1));
  std::mt19937 rng(3);
  for (auto& v : m.values()) v = static_cast<std::uint8_t>(rng() % 2);  // incompressible-ish: a long stream
  writeNrrd(path, m, {}, NrrdEncoding::Gzip);
  const auto full = fs::file_size(path);
  fs::resize_file(path, full / 2);
  InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_TRUE(contains(e.what(), "truncated")) << e.what();
  EXPECT_TRUE(contains(e.what(), "expected " + std::to_string(m.size()) + " bytes")) << e.what();
}

TEST(Nrrd, GzipWithoutItsTrailerIsRefusedAsTruncated) {
  TempDir dir;
  const std::string path = dir.file("no_trailer.nrrd");
  writeNrrd(path, smallModel(), {}, NrrdEncoding::Gzip);
  fs::resize_file(path, fs::file_size(path) - 4);  // the 4-byte length of the gzip trailer
  const InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_TRUE(contains(e.what(), "truncated")) << e.what();
}

TEST(Nrrd, CorruptGzipIsRefused) {
  TempDir dir;
  const std::string path = dir.file("corrupt.nrrd");
  writeNrrd(path, smallModel(), {}, NrrdEncoding::Gzip);
  const std::size_t offset = readNrrdInfo(path).dataOffset;
  {
    std::string all = readText(path);
    ASSERT_EQ(static_cast<unsigned char>(all[offset]), 0x1f);  // the gzip magic
    all[offset] = 'X';
    writeText(path, all);
  }
  InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_TRUE(contains(e.what(), "corrupt gzip")) << e.what();

  // Damage inside the compressed data is caught too (by the decoder or the CRC).
  writeNrrd(path, smallModel(), {}, NrrdEncoding::Gzip);
  {
    std::string all = readText(path);
    for (std::size_t i = offset + 12; i < all.size() - 8; ++i) all[i] = static_cast<char>(~all[i]);
    writeText(path, all);
  }
  e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.file(), path);
}

TEST(Nrrd, WrongMagicIsRefused) {
  TempDir dir;
  const std::string path = dir.file("image.nrrd");
  writeText(path, "P5\n3 3\n255\n" + std::string(9, '\0'));
  InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 1);
  EXPECT_TRUE(contains(e.what(), "not a NRRD file")) << e.what();

  writeText(path, std::string(100000, 'x'));  // no newline at all
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "not a NRRD file")) << e.what();

  writeText(path, "");
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "not a NRRD file")) << e.what();

  writeText(path, "NRRD0009\n");
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "version")) << e.what();
}

TEST(Nrrd, MissingFileIsAnInputErrorNamingIt) {
  TempDir dir;
  const std::string path = dir.file("absent.nrrd");
  const InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.file(), path);
}

TEST(Nrrd, BadHeaderLineIsRefusedWithItsLineNumber) {
  TempDir dir;
  const std::string path = dir.file("bad_line.nrrd");
  writeText(path, rawFile("type: uint8\ndimension: 3\nsizes 2 3 4\nencoding: raw\n", 24));
  InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.line(), 4);  // the magic is line 1
  EXPECT_TRUE(contains(e.what(), path + ":4: ")) << e.what();

  writeText(path, rawFile("type: uint8\ndimension: 3\nsizes: 2 -3 4\nencoding: raw\n", 24));
  e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_TRUE(contains(e.what(), "invalid size '-3'")) << e.what();

  writeText(path, rawFile("type: uint8\ndimension: 3\nsizes: 2 3 4\nencoding: rot13\n", 24));
  e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.line(), 5);
  EXPECT_TRUE(contains(e.what(), "encoding 'rot13'")) << e.what();

  writeText(path, rawFile("type: uint8\ndimension: 2\nsizes: 2 3\nencoding: raw\n", 6));
  e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_TRUE(contains(e.what(), "3-D")) << e.what();
}

TEST(Nrrd, UnsupportedTypeAndEncodingAreNamed) {
  TempDir dir;
  const std::string path = dir.file("double.nrrd");
  writeText(path, rawFile("type: double\ndimension: 3\nsizes: 1 1 1\nendian: little\nencoding: raw\n", 8));
  InputError e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_TRUE(contains(e.what(), "unsupported type 'double'")) << e.what();

  writeText(path, rawFile("type: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: bzip2\n", 8));
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "unsupported encoding 'bzip2'")) << e.what();
}

TEST(Nrrd, MissingRequiredFieldsAreNamed) {
  TempDir dir;
  const std::string path = dir.file("missing.nrrd");
  writeText(path, rawFile("type: uint8\ndimension: 3\nencoding: raw\n", 8));
  InputError e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "missing 'sizes'")) << e.what();

  writeText(path, rawFile("type: uint16\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n", 2));
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "missing 'endian'")) << e.what();

  writeText(path, "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n");  // no blank line
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "detached")) << e.what();
}

TEST(Nrrd, RotatedOrNonCubicSpaceDirectionsAreRefused) {
  TempDir dir;
  const std::string path = dir.file("dirs.nrrd");
  writeText(path, rawFile(std::string(kGood) + "space directions: (0,0.1,0) (0.1,0,0) (0,0,0.1)\n", 24));
  InputError e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_EQ(e.line(), 6);
  EXPECT_TRUE(contains(e.what(), "rotated")) << e.what();
  EXPECT_TRUE(contains(e.what(), "axis-aligned cubic voxels")) << e.what();

  writeText(path, rawFile(std::string(kGood) + "space directions: (0.1,0,0) (0,0.1,0) (0,0,0.2)\n", 24));
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "not cubic (0.1 x 0.1 x 0.2 m)")) << e.what();
  EXPECT_TRUE(contains(e.what(), "axis-aligned cubic voxels")) << e.what();

  writeText(path, rawFile(std::string(kGood) + "space directions: (-0.1,0,0) (0,0.1,0) (0,0,0.1)\n", 24));
  e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_TRUE(contains(e.what(), "negative")) << e.what();
}

TEST(Nrrd, DetachedHeaderIsRefusedSayingSo) {
  TempDir dir;
  const std::string path = dir.file("grid.nhdr");
  writeText(path, "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 3 4\nencoding: raw\ndata file: grid.raw\n");
  const InputError e = inputErrorOf([&] { (void)readNrrdInfo(path); });
  EXPECT_EQ(e.line(), 6);
  EXPECT_TRUE(contains(e.what(), "detached")) << e.what();
}

TEST(Nrrd, ReadingAnotherTypeIsRefusedNamingBothTypes) {
  TempDir dir;
  const std::string path = dir.file("field.nrrd");
  writeNrrd(path, DenseGrid<float>(GridGeometry({3, 3, 3}, {0, 0, 0}, 0.1), 1.5f));
  const InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_GT(e.line(), 1);
  EXPECT_TRUE(contains(e.message(), "float")) << e.what();
  EXPECT_TRUE(contains(e.message(), "uint8")) << e.what();
}

TEST(Nrrd, GridAboveTheMemoryLimitIsRefusedBeforeReadingData) {
  TempDir dir;
  const std::string path = dir.file("office.nrrd");
  // The header of an office-size model, followed by 10 bytes instead of 68 MB of data.
  writeText(path, rawFile("type: uint8\ndimension: 3\nsizes: 519 674 196\nencoding: raw\n", 10));
  {
    LimitGuard guard(1024 * 1024);
    EXPECT_THROW((void)readNrrd<std::uint8_t>(path), MemoryLimitError);
  }
  // Without the limit the same file gets as far as the data: the refusal above came first.
  const InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
  EXPECT_TRUE(contains(e.what(), "truncated")) << e.what();
}

TEST(Nrrd, DataLongerThanTheSizesIsRefused) {
  TempDir dir;
  const std::string path = dir.file("long.nrrd");
  for (NrrdEncoding enc : {NrrdEncoding::Raw, NrrdEncoding::Gzip}) {
    writeNrrd(path, VoxelModel(GridGeometry({4, 4, 4}, {0, 0, 0}, 0.1)), {}, enc);
    patchFile(path, "sizes: 4 4 4", "sizes: 4 4 2");
    const InputError e = inputErrorOf([&] { (void)readNrrd<std::uint8_t>(path); });
    EXPECT_TRUE(contains(e.what(), "sizes and type")) << e.what();
  }
}

TEST(Nrrd, BytesAfterTheGzipStreamAreIgnored) {
  TempDir dir;
  const std::string path = dir.file("padded.nrrd");
  const VoxelModel m = smallModel();
  writeNrrd(path, m, {}, NrrdEncoding::Gzip);
  std::ofstream(path, std::ios::binary | std::ios::app) << "\n\n";
  EXPECT_EQ(readNrrd<std::uint8_t>(path).values(), m.values());
}

// ---------------------------------------------------------------- writing

TEST(Nrrd, InvalidKeysAreRefusedOnWriteAndLeaveNoFile) {
  TempDir dir;
  const std::string path = dir.file("k.nrrd");
  const VoxelModel m = smallModel();
  EXPECT_THROW(writeNrrd(path, m, {{"a:=b", "x"}}), std::invalid_argument);
  EXPECT_THROW(writeNrrd(path, m, {{"", "x"}}), std::invalid_argument);
  EXPECT_THROW(writeNrrd(path, m, {{"two\nlines", "x"}}), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(Nrrd, WritingIntoAMissingDirectoryNamesThePath) {
  TempDir dir;
  const std::string path = dir.file("no/such/dir/m.nrrd");
  try {
    writeNrrd(path, smallModel());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), path)) << e.what();
  }
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(Nrrd, EmptyGridCannotBeWritten) {
  TempDir dir;
  EXPECT_THROW(writeNrrd(dir.file("e.nrrd"), VoxelModel(GridGeometry({0, 3, 3}, {0, 0, 0}, 0.1))),
               std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(Nrrd, GzipIsSmallerThanRawForABuildingModel) {
  TempDir dir;
  const VoxelModel m = smallModel();
  writeNrrd(dir.file("r.nrrd"), m, {}, NrrdEncoding::Raw);
  writeNrrd(dir.file("g.nrrd"), m, {}, NrrdEncoding::Gzip);
  EXPECT_EQ(fs::file_size(dir.file("r.nrrd")), headerOf(dir.file("r.nrrd")).size() + m.size());
  EXPECT_LT(fs::file_size(dir.file("g.nrrd")), fs::file_size(dir.file("r.nrrd")));
}

// ---------------------------------------------------------------- models

TEST(Model, RoundTripKeepsTheSchemeAndTheOtherKeys) {
  TempDir dir;
  const std::string path = dir.file("carved.nrrd");
  VoxelModel m(GridGeometry({3, 2, 2}, {0, 0, 0}, 0.2), kUnknown);
  m.at(1, 1, 1) = kCarvedHard;
  m.at(0, 0, 0) = kTransparent;
  m.at(2, 0, 0) = kInferredTransparent;
  m.at(2, 1, 0) = kInferredHard;
  writeModel(path, m, ClassScheme::Carved, {{"voxnav_source", "scan 1"}, {"voxnav_classes", "air/hard"}});
  EXPECT_TRUE(contains(headerOf(path), "\nvoxnav_classes:=unknown/transparent/hard/inferred-transparent/inferred-hard\n"))
      << headerOf(path);
  EXPECT_TRUE(contains(headerOf(path), "\nencoding: gzip\n"));
  const ModelFile f = readModel(path);
  EXPECT_EQ(f.scheme, ClassScheme::Carved);
  EXPECT_EQ(f.grid.values(), m.values());
  EXPECT_EQ(f.grid.geometry(), m.geometry());
  EXPECT_EQ(f.keyValues, (std::map<std::string, std::string>{{"voxnav_source", "scan 1"}}));
}

TEST(Model, FileWithoutTheClassesKeyIsAirHard) {
  TempDir dir;
  const std::string path = dir.file("plain.nrrd");
  writeNrrd(path, smallModel());
  const ModelFile f = readModel(path);
  EXPECT_EQ(f.scheme, ClassScheme::Model);
  EXPECT_EQ(f.grid.count(kHard), smallModel().count(kHard));
}

TEST(Model, ValueAboveTheSchemeIsRefusedNamingTheVoxel) {
  TempDir dir;
  const std::string path = dir.file("bad_values.nrrd");
  VoxelModel m = smallModel();
  m.at(3, 2, 1) = 2;  // a carved "hard" in an air/hard model
  writeNrrd(path, m, {{"voxnav_classes", "air/hard"}});
  const InputError e = inputErrorOf([&] { (void)readModel(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_TRUE(contains(e.what(), "voxel (3,2,1) holds 2")) << e.what();
  EXPECT_TRUE(contains(e.what(), "air/hard")) << e.what();
  // The same values are fine as a carved model, under the old name of the scheme too.
  writeNrrd(path, m, {{"voxnav_classes", "unknown/transparent/hard"}});
  EXPECT_EQ(readModel(path).scheme, ClassScheme::Carved);
  m.at(3, 2, 1) = 5;  // above inferred hard
  writeNrrd(path, m, {{"voxnav_classes", "unknown/transparent/hard/inferred-transparent/inferred-hard"}});
  EXPECT_TRUE(contains(inputErrorOf([&] { (void)readModel(path); }).what(), "voxel (3,2,1) holds 5"));
}

TEST(Model, UnknownSchemeIsRefused) {
  TempDir dir;
  const std::string path = dir.file("scheme.nrrd");
  writeNrrd(path, smallModel(), {{"voxnav_classes", "rock/paper"}});
  const InputError e = inputErrorOf([&] { (void)readModel(path); });
  EXPECT_TRUE(contains(e.what(), "rock/paper")) << e.what();
}

TEST(Model, WritingValuesOutsideTheSchemeIsRefused) {
  TempDir dir;
  VoxelModel m = smallModel();
  m[5] = 7;
  EXPECT_THROW(writeModel(dir.file("m.nrrd"), m, ClassScheme::Model), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}

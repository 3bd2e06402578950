// readIfc on the generated box house (tests/common/ifc_house.h) in both schemas and both length
// units, and on the shared Revit duplex when it is there.

#include <voxnav/io/ifc_import.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include <voxnav/core/errors.h>

#include "../common/ifc_house.h"
#include "../common/input_error.h"
#include "../common/temp_dir.h"

namespace voxnav::io {
namespace {

using test::IfcHouseParams;
using test::IfcSchema;
using test::IfcUnit;

constexpr double kMillimetre = 1e-3;
// Vertices are floats some 20 m from the origin (a few micrometres of rounding), so a volume is
// good to about 1e-5 m^3; the door's cut is 0.378 m^3, the stairwell's 0.6 m^3.
constexpr double kIfcVolumeTolerance = 1e-4;

struct IfcTestBox {
  Eigen::Vector3d lo, hi;
};

IfcTestBox ifcMeshBounds(const TriangleMesh& mesh) {
  IfcTestBox b{Eigen::Vector3d::Constant(1e30), Eigen::Vector3d::Constant(-1e30)};
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = mesh.vertices[static_cast<std::size_t>(t[k])].cast<double>();
      b.lo = b.lo.cwiseMin(v);
      b.hi = b.hi.cwiseMax(v);
    }
  }
  return b;
}

/// The enclosed volume of a closed mesh wound counter-clockwise seen from outside (> 0).
double ifcSignedVolume(const TriangleMesh& mesh) {
  double sum = 0.0;
  const Eigen::Vector3d ref = mesh.vertices.front().cast<double>();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>() - ref;
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>() - ref;
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>() - ref;
    sum += a.dot(b.cross(c)) / 6.0;
  }
  return sum;
}

const IfcElement& ifcElementNamed(const IfcModel& model, const std::string& name) {
  for (const auto& e : model.elements) {
    if (e.name == name) return e;
  }
  ADD_FAILURE() << "no element named '" << name << "'";
  static const IfcElement none;
  return none;
}

std::string writeIfcHouse(const test::TempDir& dir, const std::string& name, IfcSchema schema, const IfcHouseParams& p = {}) {
  const std::string path = dir.file(name);
  test::writeText(path, test::ifcBoxHouse(schema, p));
  return path;
}

/// Expects `actual` to be the box [lo, hi] (world metres) within a millimetre.
void expectIfcBox(const TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::string& what) {
  const IfcTestBox b = ifcMeshBounds(mesh);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.lo[k], lo[k], kMillimetre) << what << " min, axis " << k;
    EXPECT_NEAR(b.hi[k], hi[k], kMillimetre) << what << " max, axis " << k;
  }
}

class IfcImportSchemas : public ::testing::TestWithParam<IfcSchema> {};

INSTANTIATE_TEST_SUITE_P(Ifc, IfcImportSchemas, ::testing::Values(IfcSchema::Ifc2x3, IfcSchema::Ifc4),
                         [](const auto& param) { return param.param == IfcSchema::Ifc2x3 ? "IFC2X3" : "IFC4"; });

TEST_P(IfcImportSchemas, ReadsSchemaStoreysAndClasses) {
  test::TempDir dir;
  const IfcModel model = readIfc(writeIfcHouse(dir, "house.ifc", GetParam()));
  EXPECT_EQ(model.schema, GetParam() == IfcSchema::Ifc2x3 ? "IFC2X3" : "IFC4");
  EXPECT_DOUBLE_EQ(model.lengthUnitInMetres, 1.0);
  EXPECT_TRUE(model.warnings.empty()) << model.warnings.front();

  ASSERT_EQ(model.storeys.size(), 2u);
  EXPECT_EQ(model.storeys[0].name, "Ground floor");
  EXPECT_EQ(model.storeys[1].name, "First floor");
  EXPECT_NEAR(model.storeys[0].elevation, 0.0, 1e-9);
  EXPECT_NEAR(model.storeys[1].elevation, 3.0, 1e-9);
  EXPECT_EQ(model.storeys[0].globalId.size(), 22u);

  const std::map<std::string, std::size_t> expected = {
      {"IfcBuilding", 1}, {"IfcBuildingStorey", 2}, {"IfcDoor", 1},        {"IfcOpeningElement", 2},
      {"IfcSite", 1},     {"IfcSlab", 2},           {"IfcSpace", 2},       {"IfcStair", 1},
      {"IfcStairFlight", 1}, {"IfcWall", 4},        {"IfcWallStandardCase", 4}};
  EXPECT_EQ(model.classCounts, expected);

  // 8 walls, 2 slabs, the door and the flight (the stair has no shape of its own; spaces and
  // openings are never meshed), in entity-id order.
  ASSERT_EQ(model.elements.size(), 12u);
  std::map<std::string, int> perBase;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const IfcElement& e = model.elements[i];
    ++perBase[e.baseClass];
    EXPECT_FALSE(e.mesh.empty()) << e.name;
    if (i > 0) {
      EXPECT_LT(model.elements[i - 1].entityId, e.entityId);
    }
    const bool ground = e.name.find("(first)") == std::string::npos && e.name != "First floor slab";
    EXPECT_EQ(e.storey, ground ? 0 : 1) << e.name;
  }
  EXPECT_EQ(perBase, (std::map<std::string, int>{{"IfcWall", 8}, {"IfcSlab", 2}, {"IfcDoor", 1}, {"IfcStairFlight", 1}}));
  EXPECT_EQ(ifcElementNamed(model, "Wall south (ground)").ifcClass, "IfcWallStandardCase");
  EXPECT_EQ(ifcElementNamed(model, "Wall south (first)").ifcClass, "IfcWall");
  EXPECT_EQ(ifcElementNamed(model, "Flight").storey, 0);  // through its IfcStair
}

TEST_P(IfcImportSchemas, BoundsMatchTheParameters) {
  test::TempDir dir;
  const IfcHouseParams p;
  const IfcModel model = readIfc(writeIfcHouse(dir, "house.ifc", GetParam(), p));
  const Eigen::Vector3d o(p.originX, p.originY, 0.0);
  const double L = p.length, W = p.width, H = p.storeyHeight, t = p.wallThickness, s = p.slabThickness;
  for (int storey = 0; storey < 2; ++storey) {
    const std::string tag = storey == 0 ? " (ground)" : " (first)";
    const double z0 = storey * H;
    expectIfcBox(ifcElementNamed(model, "Wall south" + tag).mesh, o + Eigen::Vector3d(0, 0, z0), o + Eigen::Vector3d(L, t, z0 + H), "south" + tag);
    expectIfcBox(ifcElementNamed(model, "Wall north" + tag).mesh, o + Eigen::Vector3d(0, W - t, z0), o + Eigen::Vector3d(L, W, z0 + H), "north" + tag);
    expectIfcBox(ifcElementNamed(model, "Wall west" + tag).mesh, o + Eigen::Vector3d(0, t, z0), o + Eigen::Vector3d(t, W - t, z0 + H), "west" + tag);
    expectIfcBox(ifcElementNamed(model, "Wall east" + tag).mesh, o + Eigen::Vector3d(L - t, t, z0), o + Eigen::Vector3d(L, W - t, z0 + H), "east" + tag);
  }
  expectIfcBox(ifcElementNamed(model, "Ground slab").mesh, o + Eigen::Vector3d(0, 0, -s), o + Eigen::Vector3d(L, W, 0), "ground slab");
  expectIfcBox(ifcElementNamed(model, "First floor slab").mesh, o + Eigen::Vector3d(0, 0, H - s), o + Eigen::Vector3d(L, W, H), "first slab");
  expectIfcBox(ifcElementNamed(model, "Flight").mesh, o + Eigen::Vector3d(p.stairX, p.stairY, 0),
               o + Eigen::Vector3d(p.stairX + p.steps * p.tread, p.stairY + p.stairWidth, H), "flight");
  expectIfcBox(ifcElementNamed(model, "Door").mesh, o + Eigen::Vector3d(p.doorX, t / 2 - 0.025, 0),
               o + Eigen::Vector3d(p.doorX + p.doorWidth, t / 2 + 0.025, p.doorHeight), "door");

  // Solids wound outward: each volume is the box's (the north wall is uncut), the steps' sum.
  EXPECT_NEAR(ifcSignedVolume(ifcElementNamed(model, "Wall north (ground)").mesh), L * t * H, kIfcVolumeTolerance);
  const double riser = H / p.steps;
  const double stepsVolume = p.tread * p.stairWidth * riser * p.steps * (p.steps + 1) / 2.0;
  EXPECT_NEAR(ifcSignedVolume(ifcElementNamed(model, "Flight").mesh), stepsVolume, kIfcVolumeTolerance);
}

TEST_P(IfcImportSchemas, OpeningsAreCut) {
  test::TempDir dir;
  const IfcHouseParams p;
  const IfcModel model = readIfc(writeIfcHouse(dir, "house.ifc", GetParam(), p));
  const double L = p.length, W = p.width, H = p.storeyHeight, t = p.wallThickness, s = p.slabThickness;

  const TriangleMesh& wall = ifcElementNamed(model, "Wall south (ground)").mesh;
  EXPECT_NEAR(ifcSignedVolume(wall), L * t * H - p.doorWidth * t * p.doorHeight, kIfcVolumeTolerance);
  // No wall triangle inside the door opening (its box shrunk by a millimetre).
  const Eigen::Vector3d lo = Eigen::Vector3d(p.originX + p.doorX, p.originY, 0.0).array() + kMillimetre;
  const Eigen::Vector3d hi = Eigen::Vector3d(p.originX + p.doorX + p.doorWidth, p.originY + t, p.doorHeight).array() - kMillimetre;
  int inside = 0;
  for (const auto& tri : wall.triangles) {
    const Eigen::Vector3d c = (wall.vertices[static_cast<std::size_t>(tri[0])] + wall.vertices[static_cast<std::size_t>(tri[1])] +
                               wall.vertices[static_cast<std::size_t>(tri[2])]).cast<double>() / 3.0;
    if ((c.array() > lo.array()).all() && (c.array() < hi.array()).all()) ++inside;
  }
  EXPECT_EQ(inside, 0);

  // The stairwell cut from the first floor slab.
  EXPECT_NEAR(ifcSignedVolume(ifcElementNamed(model, "First floor slab").mesh),
              (L * W - p.steps * p.tread * p.stairWidth) * s, kIfcVolumeTolerance);
}

TEST_P(IfcImportSchemas, MillimetreFileGivesTheSameMeshes) {
  test::TempDir dir;
  IfcHouseParams mm;
  mm.unit = IfcUnit::Millimetre;
  const IfcModel metres = readIfc(writeIfcHouse(dir, "m.ifc", GetParam()));
  const IfcModel millimetres = readIfc(writeIfcHouse(dir, "mm.ifc", GetParam(), mm));
  EXPECT_DOUBLE_EQ(millimetres.lengthUnitInMetres, 0.001);
  ASSERT_EQ(millimetres.storeys.size(), 2u);
  EXPECT_NEAR(millimetres.storeys[1].elevation, 3.0, 1e-9);
  ASSERT_EQ(metres.elements.size(), millimetres.elements.size());
  for (std::size_t i = 0; i < metres.elements.size(); ++i) {
    const IfcTestBox a = ifcMeshBounds(metres.elements[i].mesh);
    const IfcTestBox b = ifcMeshBounds(millimetres.elements[i].mesh);
    EXPECT_EQ(metres.elements[i].name, millimetres.elements[i].name);
    EXPECT_LT((a.lo - b.lo).cwiseAbs().maxCoeff(), kMillimetre) << metres.elements[i].name;
    EXPECT_LT((a.hi - b.hi).cwiseAbs().maxCoeff(), kMillimetre) << metres.elements[i].name;
  }
}

TEST(IfcImport, SpacesAndOpeningsAreNeverMeshed) {
  test::TempDir dir;
  IfcReadOptions everything;
  std::set<std::string> offered;
  everything.mesh = [&](const std::string& base, const std::string&) {
    offered.insert(base);
    return true;
  };
  const IfcModel model = readIfc(writeIfcHouse(dir, "house.ifc", IfcSchema::Ifc4), everything);
  EXPECT_EQ(model.classCounts.at("IfcSpace"), 2u);
  EXPECT_EQ(offered.count("IfcSpace"), 0u);
  EXPECT_EQ(offered.count("IfcOpeningElement"), 0u);
  for (const auto& e : model.elements) {
    EXPECT_NE(e.baseClass, "IfcSpace");
    EXPECT_NE(e.baseClass, "IfcOpeningElement");
  }
  EXPECT_EQ(model.elements.size(), 12u);
}

TEST(IfcImport, FilterChoosesTheElements) {
  test::TempDir dir;
  const std::string path = writeIfcHouse(dir, "house.ifc", IfcSchema::Ifc2x3);
  IfcReadOptions stairs;
  stairs.mesh = [](const std::string& base, const std::string&) { return base == "IfcStairFlight"; };
  const IfcModel flight = readIfc(path, stairs);
  ASSERT_EQ(flight.elements.size(), 1u);
  EXPECT_EQ(flight.elements[0].ifcClass, "IfcStairFlight");
  EXPECT_EQ(flight.classCounts.at("IfcWall"), 4u);  // counted, not meshed

  IfcReadOptions standardWalls;
  standardWalls.mesh = [](const std::string& base, const std::string& cls) { return base == "IfcWall" && cls == "IfcWallStandardCase"; };
  const IfcModel walls = readIfc(path, standardWalls);
  ASSERT_EQ(walls.elements.size(), 4u);
  for (const auto& e : walls.elements) EXPECT_EQ(e.storey, 0) << e.name;
}

TEST(IfcImport, WithoutGeometryReadsStoreysAndCounts) {
  test::TempDir dir;
  IfcReadOptions census;
  census.geometry = false;
  const IfcModel model = readIfc(writeIfcHouse(dir, "house.ifc", IfcSchema::Ifc4), census);
  EXPECT_TRUE(model.elements.empty());
  EXPECT_EQ(model.storeys.size(), 2u);
  EXPECT_EQ(model.classCounts.at("IfcStairFlight"), 1u);

  IfcHouseParams empty;
  empty.elements = false;
  const IfcModel none = readIfc(writeIfcHouse(dir, "empty.ifc", IfcSchema::Ifc4, empty), census);
  EXPECT_EQ(none.storeys.size(), 2u);  // no geometry asked for: no error
}

TEST(IfcImport, StoreyElevationFromPlacementWhenMissing) {
  test::TempDir dir;
  IfcHouseParams p;
  p.storeyElevations = false;
  p.unit = IfcUnit::Millimetre;
  IfcReadOptions census;
  census.geometry = false;
  const IfcModel model = readIfc(writeIfcHouse(dir, "house.ifc", IfcSchema::Ifc2x3, p), census);
  ASSERT_EQ(model.storeys.size(), 2u);
  EXPECT_NEAR(model.storeys[0].elevation, 0.0, 1e-9);
  EXPECT_NEAR(model.storeys[1].elevation, 3.0, 1e-9);
}

TEST(IfcImport, AnElementIfcppCannotMakeIsAWarningNamingIt) {
  test::TempDir dir;
  IfcHouseParams p;
  p.brokenNorthWall = true;
  const IfcModel model = readIfc(writeIfcHouse(dir, "house.ifc", IfcSchema::Ifc2x3, p));
  EXPECT_EQ(model.elements.size(), 11u);
  for (const auto& e : model.elements) EXPECT_NE(e.name, "Wall north (ground)");
  ASSERT_FALSE(model.warnings.empty());
  const bool named = std::any_of(model.warnings.begin(), model.warnings.end(), [](const std::string& w) {
    return w.rfind("IfcWallStandardCase #", 0) == 0 && w.find("'Wall north (ground)': ") != std::string::npos;
  });
  EXPECT_TRUE(named) << model.warnings.front();
}

// IFC++'s reader messages (an unknown entity, a wrong attribute count) land in warnings; nothing
// is printed, and the rest of the file is read.
TEST(IfcImport, ReaderMessagesAreWarningsNotPrinted) {
  test::TempDir dir;
  std::string text = test::ifcBoxHouse(IfcSchema::Ifc4, {});
  text.insert(text.find("ENDSEC;\nEND-ISO"), "#99999=IFCNOSUCHENTITY('x',1.);\n#99998=IFCWALL(#77777);\n");
  const std::string path = dir.file("house.ifc");
  test::writeText(path, text);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const IfcModel model = readIfc(path);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  EXPECT_EQ(model.elements.size(), 12u);
  const auto warned = [&](const std::string& what) {
    return std::any_of(model.warnings.begin(), model.warnings.end(), [&](const std::string& w) { return w.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(warned("IFCNOSUCHENTITY"));
  EXPECT_TRUE(warned("Entity ID: 99998"));
}

TEST(IfcImport, BadFilesThrowInputErrorNamingTheFile) {
  test::TempDir dir;
  const std::string missing = dir.file("missing.ifc");
  EXPECT_NE(test::inputError([&] { (void)readIfc(missing); }).find(missing), std::string::npos);

  const std::string garbage = dir.file("garbage.ifc");
  test::writeText(garbage, "this is not a building\n#1=NOTHING;\n");
  const std::string notIfc = test::inputError([&] { (void)readIfc(garbage); });
  EXPECT_NE(notIfc.find(garbage), std::string::npos);
  EXPECT_NE(notIfc.find("not an IFC STEP file"), std::string::npos) << notIfc;

  IfcHouseParams empty;
  empty.elements = false;
  const std::string headerOnly = writeIfcHouse(dir, "empty.ifc", IfcSchema::Ifc2x3, empty);
  EXPECT_NE(test::inputError([&] { (void)readIfc(headerOnly); }).find("holds no geometry"), std::string::npos);

  IfcReadOptions nothing;
  nothing.mesh = [](const std::string&, const std::string&) { return false; };
  const std::string house = writeIfcHouse(dir, "house.ifc", IfcSchema::Ifc4);
  EXPECT_NE(test::inputError([&] { (void)readIfc(house, nothing); }).find("holds no geometry"), std::string::npos);

  std::string old = test::ifcBoxHouse(IfcSchema::Ifc2x3, {});
  old.replace(old.find("'IFC2X3'"), 8, "'IFC2X2_FINAL'");
  const std::string oldPath = dir.file("old.ifc");
  test::writeText(oldPath, old);
  const std::string oldSchema = test::inputError([&] { (void)readIfc(oldPath); });
  EXPECT_NE(oldSchema.find("IFC2X2_FINAL"), std::string::npos) << oldSchema;
}

// The Revit duplex (IFC2X3) of the shared data, when it is there.
TEST(IfcImport, ReadsTheRevitDuplex) {
  // Next to the source tree (../shared), or where the shared data lives on the team's machines.
  std::string path = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/ifc/duplex.ifc";
  if (!std::filesystem::exists(path)) path = "/work/shared/data/ifc/duplex.ifc";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no ../shared/data/ifc/duplex.ifc (the shared data is not there)";
  const auto start = std::chrono::steady_clock::now();
  const IfcModel model = readIfc(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(model.schema, "IFC2X3");
  EXPECT_DOUBLE_EQ(model.lengthUnitInMetres, 1.0);

  const auto hasStoreyAt = [&](double z) {
    return std::any_of(model.storeys.begin(), model.storeys.end(), [&](const IfcStorey& s) { return std::abs(s.elevation - z) < 0.01; });
  };
  EXPECT_TRUE(hasStoreyAt(0.0));
  EXPECT_TRUE(hasStoreyAt(3.1));
  EXPECT_TRUE(std::is_sorted(model.storeys.begin(), model.storeys.end(),
                             [](const IfcStorey& a, const IfcStorey& b) { return a.elevation < b.elevation; }));

  EXPECT_EQ(model.classCounts.at("IfcWall") + model.classCounts.at("IfcWallStandardCase"), 57u);
  EXPECT_EQ(model.classCounts.at("IfcDoor"), 14u);
  EXPECT_EQ(model.classCounts.at("IfcStair"), 2u);
  EXPECT_EQ(model.classCounts.at("IfcSlab"), 21u);

  std::map<std::string, int> perBase;
  std::size_t triangles = 0;
  IfcTestBox all{Eigen::Vector3d::Constant(1e30), Eigen::Vector3d::Constant(-1e30)};
  for (const auto& e : model.elements) {
    ++perBase[e.baseClass];
    ASSERT_FALSE(e.mesh.empty()) << e.ifcClass << " " << e.name;
    triangles += e.mesh.triangles.size();
    const IfcTestBox b = ifcMeshBounds(e.mesh);
    all.lo = all.lo.cwiseMin(b.lo);
    all.hi = all.hi.cwiseMax(b.hi);
  }
  EXPECT_EQ(perBase["IfcWall"], 57);
  EXPECT_EQ(perBase["IfcDoor"], 14);
  EXPECT_EQ(perBase["IfcStairFlight"], 2);
  EXPECT_EQ(perBase["IfcWindow"], 24);
  EXPECT_EQ(perBase["IfcSpace"], 0);
  EXPECT_EQ(perBase.count("IfcOpeningElement"), 0u);
  const Eigen::Vector3d size = all.hi - all.lo;
  // The house is 8.8 m x 17.8 m; its two slabs on grade (terraces) reach 26.6 m along y.
  EXPECT_GT(size.head<2>().minCoeff(), 8.0);
  EXPECT_LT(size.head<2>().maxCoeff(), 30.0);
  EXPECT_GT(size.z(), 5.0);
  EXPECT_LT(size.z(), 15.0);
  std::cout << "[ duplex   ] " << model.elements.size() << " elements, " << triangles << " triangles, "
            << model.warnings.size() << " warnings, size " << size.transpose() << " m, read in " << seconds << " s\n";
}

}  // namespace
}  // namespace voxnav::io

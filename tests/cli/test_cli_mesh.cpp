// `voxnav build mesh`: OBJ files written here, in z-up and y-up frames and in millimetres, give
// the same model; wrong units, garbage and empty meshes exit 3 naming the file.

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include <voxnav/io/nrrd.h>

#include "../common/ifc_house.h"
#include "../common/temp_dir.h"
#include "cli_runner.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

using Point = std::array<double, 3>;

/// An OBJ of two boxes (a 4 x 3 x 0.2 m slab and a 0.2 m wall 2.5 m high on it), each vertex
/// passed through `frame` (world metres -> file coordinates).
std::string houseObj(const std::function<Point(const Point&)>& frame) {
  const std::array<std::array<Point, 2>, 2> boxes{{{{{0, 0, 0}, {4, 3, 0.2}}}, {{{0, 0, 0.2}, {0.2, 3, 2.7}}}}};
  std::string obj = "# two boxes\n";
  int base = 1;
  for (const auto& b : boxes) {
    for (int i = 0; i < 8; ++i) {
      const Point p = frame({(i & 1) ? b[1][0] : b[0][0], (i & 2) ? b[1][1] : b[0][1], (i & 4) ? b[1][2] : b[0][2]});
      obj += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    }
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      obj += "f " + std::to_string(base + q[0]) + " " + std::to_string(base + q[1]) + " " + std::to_string(base + q[2]) +
             " " + std::to_string(base + q[3]) + "\n";
    }
    base += 8;
  }
  return obj;
}

std::string write(const TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.file(name)) << text;
  return dir.file(name);
}

}  // namespace

TEST(CliMesh, BuildsTheVoxelsOfAnObjHouse) {
  TempDir dir;
  const std::string obj = write(dir, "house.obj", houseObj([](const Point& p) { return p; }));
  const auto r = runCli("--json build mesh " + obj + " --voxel-size 0.1 -o " + dir.file("m.nrrd"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  // 40 x 30 x 27 voxels of house with one voxel of air around.
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({42, 32, 29}));
  EXPECT_EQ(j["hard_voxels"], 40 * 30 * 2 + 2 * 30 * 25);
  EXPECT_EQ(j["unclosed_columns"], 0);
  EXPECT_EQ(j["triangles"], 24);
}

TEST(CliMesh, YUpAndMillimetreFilesGiveTheSameModel) {
  TempDir dir;
  const std::string zUp = write(dir, "z.obj", houseObj([](const Point& p) { return p; }));
  const std::string yUp = write(dir, "y.obj", houseObj([](const Point& p) { return Point{p[0], p[2], -p[1]}; }));
  const std::string mm =
      write(dir, "mm.obj", houseObj([](const Point& p) { return Point{p[0] * 1000, p[1] * 1000, p[2] * 1000}; }));
  ASSERT_EQ(runCli("-q build mesh " + zUp + " --voxel-size 0.1 -o " + dir.file("z.nrrd")).exitCode, 0);
  ASSERT_EQ(runCli("-q build mesh " + yUp + " --up y --voxel-size 0.1 -o " + dir.file("y.nrrd")).exitCode, 0);
  ASSERT_EQ(runCli("-q build mesh " + mm + " --units mm --voxel-size 0.1 -o " + dir.file("mm.nrrd")).exitCode, 0);
  const auto z = voxnav::io::readModel(dir.file("z.nrrd"));
  for (const char* other : {"y.nrrd", "mm.nrrd"}) {
    const auto m = voxnav::io::readModel(dir.file(other));
    EXPECT_EQ(m.grid.dims(), z.grid.dims()) << other;
    EXPECT_TRUE(m.grid.geometry().origin.isApprox(z.grid.geometry().origin, 1e-9)) << other;
    EXPECT_TRUE(m.grid.values() == z.grid.values()) << other;
  }
}

TEST(CliMesh, ImplausibleExtentsEmptyMeshesAndGarbageExitThree) {
  TempDir dir;
  const std::string mm =
      write(dir, "mm.obj", houseObj([](const Point& p) { return Point{p[0] * 1000, p[1] * 1000, p[2] * 1000}; }));
  auto r = runCli("build mesh " + mm + " --voxel-size 0.1 -o " + dir.file("a.nrrd"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("mm.obj"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--units mm"), std::string::npos) << r.output;
  const std::string points = write(dir, "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  r = runCli("build mesh " + points + " -o " + dir.file("b.nrrd"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("points.obj"), std::string::npos) << r.output;
  const std::string garbage = write(dir, "garbage.stl", "this is not a mesh at all\n\x01\x02");
  r = runCli("build mesh " + garbage + " -o " + dir.file("c.nrrd"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("garbage.stl"), std::string::npos) << r.output;
  EXPECT_EQ(dir.entries(), 3u);  // no model written, no temporary left
}

// IFC through `build mesh` and `info`: the box house of tests/common/ifc_house.h in both schemas.

TEST(CliMesh, IfcHouseInBothSchemasBuildsWithItsStoreysAndInfoListsThem) {
  TempDir dir;
  for (const auto schema : {voxnav::test::IfcSchema::Ifc2x3, voxnav::test::IfcSchema::Ifc4}) {
    const std::string name = schema == voxnav::test::IfcSchema::Ifc2x3 ? "house2x3.ifc" : "house4.ifc";
    const std::string ifc = write(dir, name, voxnav::test::ifcBoxHouse(schema, {}));
    auto r = runCli("--json build mesh " + ifc + " -o " + dir.file(name + ".nrrd"), true);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["ifc_schema"], schema == voxnav::test::IfcSchema::Ifc2x3 ? "IFC2X3" : "IFC4");
    ASSERT_EQ(j["storeys"].size(), 2u);
    EXPECT_EQ(j["storeys"][0]["name"], "Ground floor");
    EXPECT_EQ(j["storeys"][1]["name"], "First floor");
    EXPECT_NEAR(j["storeys"][1]["floor_z_m"].get<double>(), 3.0, 1e-9);
    EXPECT_EQ(j["unclosed_columns"], 0);
    EXPECT_EQ(j["solid_classes"].count("IfcDoor"), 0u);  // doors open by default
    const std::size_t openHard = j["hard_voxels"].get<std::size_t>();
    // Doors closed: the 5 cm leaf in the middle of the 0.2 m wall (y in [0.075, 0.125] m, so in
    // two voxel layers) fills the 0.9 x 2.1 m doorway: 2 x 18 x 42 voxels more.
    r = runCli("--json build mesh " + ifc + " --doors closed -o " + dir.file(name + "_closed.nrrd"), true);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["hard_voxels"].get<std::size_t>(), openHard + 2 * 18 * 42);
    r = runCli("--json info " + ifc, true);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["storeys"].size(), 2u);
    EXPECT_EQ(j["classes"]["IfcDoor"], 1);
    EXPECT_EQ(j["classes"]["IfcStairFlight"], 1);
  }
  // A unit or up axis for an IFC file is bad usage: IFC states both.
  EXPECT_EQ(runCli("build mesh " + dir.file("house4.ifc") + " --units mm -o " + dir.file("x.nrrd")).exitCode, 2);
}

TEST(CliMesh, IfcWithoutGeometryExitsThreeNamingTheFile) {
  TempDir dir;
  voxnav::test::IfcHouseParams p;
  p.elements = false;
  const std::string ifc = write(dir, "empty.ifc", voxnav::test::ifcBoxHouse(voxnav::test::IfcSchema::Ifc4, p));
  const auto r = runCli("build mesh " + ifc + " -o " + dir.file("e.nrrd"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("empty.ifc"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("e.nrrd")));
  // info still lists what it has: the storeys.
  const auto info = runCli("--json info " + ifc, true);
  ASSERT_EQ(info.exitCode, 0) << info.output;
  EXPECT_EQ(nlohmann::json::parse(info.output)["storeys"].size(), 2u);
}

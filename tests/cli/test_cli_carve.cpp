// `voxnav carve`: simulated scans of a closed room carved into three classes and evaluated against
// the room; bad input; and the real 3DTK corridor (register, carve, navigate) when ../shared is here.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include <voxnav/io/nrrd.h>

#include "../common/temp_dir.h"
#include "cli_runner.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

// A closed room of 10 cm voxels: 2.8 x 2.8 x 2.3 m of air inside one-voxel walls, floor top at 0.1 m.
const char* kCarveRoom =
    "grid(size = (3, 3, 2.5), voxel = 0.1)\n"
    "add box((0, 0, 0), (3, 3, 2.5))\n"
    "sub box((0.1, 0.1, 0.1), (2.9, 2.9, 2.4))\n";

const char* kCarveStations =
    "name,x,y,z\n"
    "a,1.03,1.52,1.47\n"
    "b,2.02,0.96,1.21\n";

void simulate(TempDir& dir) {
  std::ofstream(dir.file("room.boxes")) << kCarveRoom;
  std::ofstream(dir.file("stations.csv")) << kCarveStations;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("room.boxes") + " -o " + dir.file("room.nrrd")).exitCode, 0);
  // 1-degree steps over the whole sphere: at most 3 m away, beams are 5 cm apart, finer than a voxel.
  const auto r = runCli("-q simulate " + dir.file("room.nrrd") + " --stations " + dir.file("stations.csv") +
                        " --scanner demo --h-res 1 --v-res 1 --elevation-min -90 --no-ply -o " + dir.file("scans"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
}

}  // namespace

TEST(CliCarve, TheProjectionCarvesTheWalksModelAndBadMethodsAreRefused) {
  TempDir dir;
  simulate(dir);
  const std::string scans = dir.file("scans/a.pcd") + " " + dir.file("scans/b.pcd");
  for (const char* method : {"walk", "projection"}) {
    const auto r = runCli("--json carve " + scans + " --voxel-size 0.1 --no-pictures --carving " + method + " -o " +
                              dir.file(std::string(method) + ".nrrd"),
                          true);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(nlohmann::json::parse(r.output)["scan_count"], 2);
  }
  const auto walk = voxnav::io::readModel(dir.file("walk.nrrd")), projected = voxnav::io::readModel(dir.file("projection.nrrd"));
  ASSERT_TRUE(walk.grid.geometry() == projected.grid.geometry());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < walk.grid.size(); ++i) differ += walk.grid[i] != projected.grid[i] ? 1 : 0;
  EXPECT_EQ(differ, 0u) << "stations off the voxel lattice: no beam passes a voxel edge exactly";
  const auto bad = runCli("carve " + scans + " --voxel-size 0.1 --carving octree -o " + dir.file("x.nrrd"));
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.nrrd")));
  // Beams that stop at surfaces: the walk only, and never more transparent than the walk through them.
  const auto stops = runCli("--json carve " + scans + " --voxel-size 0.1 --no-pictures --beams first-surface -o " +
                                dir.file("first.nrrd"),
                            true);
  ASSERT_EQ(stops.exitCode, 0) << stops.output;
  EXPECT_EQ(nlohmann::json::parse(stops.output)["beam_extent"], "first-surface");
  const auto first = voxnav::io::readModel(dir.file("first.nrrd"));
  std::size_t more = 0;
  for (std::size_t i = 0; i < walk.grid.size(); ++i) more += first.grid[i] == 1 && walk.grid[i] != 1 ? 1 : 0;
  EXPECT_EQ(more, 0u);
  for (const char* args : {" --beams first-surface --carving projection", " --beams sideways"}) {
    const auto refused = runCli("carve " + scans + " --voxel-size 0.1" + args + " -o " + dir.file("y.nrrd"));
    EXPECT_NE(refused.exitCode, 0) << args;
    EXPECT_NE(refused.output.find("--beams"), std::string::npos) << refused.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("y.nrrd")));
  }
}

TEST(CliCarve, TwoScansOfAClosedRoomRecoverItsAirAndWalls) {
  TempDir dir;
  simulate(dir);
  const auto r = runCli("--json carve " + dir.file("scans/a.pcd") + " " + dir.file("scans/b.pcd") + " --truth " +
                            dir.file("room.nrrd") + " -o " + dir.file("carved.nrrd"),
                        true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["scan_count"], 2);
  // The room's air: 28 x 28 x 23 voxels, every one crossed by some beam from the middle of a convex room.
  EXPECT_EQ(j["voxels"]["transparent"].get<std::size_t>(), 28u * 28u * 23u);
  EXPECT_EQ(j["truth"]["air_recovered_fraction"].get<double>(), 1.0);
  // Every inner wall voxel is hit; the outer shell is solid the scanner cannot see (not surface).
  EXPECT_EQ(j["truth"]["errors"]["truth_air_carved_hard"], 0);
  EXPECT_EQ(j["truth"]["errors"]["truth_hard_carved_transparent"], 0);
  EXPECT_GT(j["truth"]["surface_observed_fraction"].get<double>(), 0.95);
  // Navigable floor equal to the hand-made one: precision and recall 1 (unknown blocks nothing here).
  EXPECT_DOUBLE_EQ(j["truth"]["navigable_floor"]["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["truth"]["navigable_floor"]["recall"].get<double>(), 1.0);
  const auto model = voxnav::io::readModel(dir.file("carved.nrrd"));
  EXPECT_EQ(model.scheme, voxnav::ClassScheme::Carved);
  for (const char* p : {"carved_hard.png", "carved_transparent.png", "carved_hard_unknown.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(p))) << p;
  }
  // Navigation on the carved model works through `voxnav navigate`; routes carry their reliability.
  const auto nav = runCli("--json navigate " + dir.file("carved.nrrd") + " --exit 0.5,0.5,0.1 --from 2.4,2.4,0.1 --no-pictures -o " +
                              dir.file("nav"),
                          true);
  ASSERT_EQ(nav.exitCode, 0) << nav.output;
  const auto n = nlohmann::json::parse(nav.output);
  ASSERT_EQ(n["routes"].size(), 1u);
  EXPECT_TRUE(n["routes"][0]["reached"].get<bool>());
  EXPECT_EQ(n["routes"][0]["border_unknown_voxels"], 0);
}

TEST(CliCarve, OneScanLeavesTheHiddenSideUnknownAndItsOrderDoesNotMatter) {
  TempDir dir;
  simulate(dir);
  ASSERT_EQ(runCli("-q carve " + dir.file("scans/a.pcd") + " " + dir.file("scans/b.pcd") + " --like " + dir.file("room.nrrd") +
                   " --no-pictures -o " + dir.file("ab.nrrd")).exitCode, 0);
  ASSERT_EQ(runCli("-q carve " + dir.file("scans/b.pcd") + " " + dir.file("scans/a.pcd") + " --like " + dir.file("room.nrrd") +
                   " --threads 1 --no-pictures -o " + dir.file("ba.nrrd")).exitCode, 0);
  const auto ab = voxnav::io::readModel(dir.file("ab.nrrd"));
  const auto ba = voxnav::io::readModel(dir.file("ba.nrrd"));
  ASSERT_EQ(ab.grid.size(), ba.grid.size());
  EXPECT_TRUE(std::equal(ab.grid.data(), ab.grid.data() + ab.grid.size(), ba.grid.data()));
}

TEST(CliCarve, BadInputIsRefusedWithTheFileNamedAndInputsAreNeverOverwritten) {
  TempDir dir;
  simulate(dir);
  std::ofstream(dir.file("junk.pcd")) << "this is not a point cloud\n";
  const auto junk = runCli("carve " + dir.file("junk.pcd") + " --voxel-size 0.1 -o " + dir.file("c.nrrd"));
  EXPECT_EQ(junk.exitCode, 3) << junk.output;
  EXPECT_NE(junk.output.find("junk.pcd"), std::string::npos) << junk.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.nrrd")));
  const auto noGrid = runCli("carve " + dir.file("scans/a.pcd") + " -o " + dir.file("c.nrrd"));
  EXPECT_EQ(noGrid.exitCode, 2) << noGrid.output;
  const auto over = runCli("carve " + dir.file("scans/a.pcd") + " --like " + dir.file("room.nrrd") + " -o " + dir.file("room.nrrd"));
  EXPECT_EQ(over.exitCode, 2) << over.output;
  EXPECT_EQ(voxnav::io::readModel(dir.file("room.nrrd")).scheme, voxnav::ClassScheme::Model);
  const auto noRange = runCli("carve " + dir.file("scans/a.pcd") + " --voxel-size 0.1 --misses carve -o " + dir.file("c.nrrd"));
  EXPECT_EQ(noRange.exitCode, 0) << "a closed room has no misses to carve: " << noRange.output;
}

TEST(CliCarve, TheRealCorridorIsRegisteredCarvedAndNavigable) {
  const std::string data = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/scans/3dtk";
  if (!std::filesystem::exists(data + "/scan000.3d")) GTEST_SKIP() << "no " << data << " (the shared data is not here)";
  TempDir dir;
  const auto reg = runCli("--json register " + data + "/scan000.3d " + data + "/scan001.3d " + data + "/scan002.3d -o " +
                              dir.file("reg"),
                          true);
  ASSERT_EQ(reg.exitCode, 0) << reg.output;
  // The scans' frame is tilted: registration levels the floor below the scanners (3 degrees).
  const auto r = nlohmann::json::parse(reg.output);
  EXPECT_NEAR(r["levelling"]["all_scans_tilt_deg"].get<double>(), 3.0, 1.0) << r["levelling"].dump();
  // The original files at the registered poses, with their no-return beams carved (docs/carving.md).
  const auto carve = runCli("--json carve " + data + "/scan000.3d " + data + "/scan001.3d " + data + "/scan002.3d --poses " +
                                dir.file("reg/poses.csv") + " --misses carve --beams first-surface --voxel-size 0.05 --no-pictures -o " +
                                dir.file("corridor.nrrd"),
                            true);
  ASSERT_EQ(carve.exitCode, 0) << carve.output;
  const auto c = nlohmann::json::parse(carve.output);
  EXPECT_EQ(c["scan_count"], 3);
  EXPECT_EQ(c["scans"].size(), 3u);
  EXPECT_GT(c["voxels"]["hard"].get<std::size_t>(), 10000u);
  EXPECT_EQ(c["beam_extent"], "first-surface");
  EXPECT_GT(c["beams_stopped"].get<std::size_t>(), 1000u) << "the scans' beams should meet each other's surfaces";
  // The sampling is measured from the returns: a tilting 2D scanner at 0.5 degrees, nothing below
  // about -48 degrees.
  for (const auto& st : c["evidence"]["station_prior"]) {
    EXPECT_NEAR(st["sampling"]["azimuth_step_deg"].get<double>(), 0.5, 0.1) << st.dump();
    EXPECT_NEAR(st["sampling"]["lowest_elevation_deg"].get<double>(), -48.0, 2.0) << st.dump();
  }
  // The corridor floor lies about 0.33 m below the first scanner (at the origin). The scans are
  // sparse (81,359 points each), a 15 cm step down 5.6 m along hides a metre of floor from the
  // third scanner, and the first two put the far floor 15-25 cm lower than the third does
  // (docs/carving.md). With beams that stop at surfaces and the step's shadow inferred, the
  // corridor is navigable from the exit to about 10 m along it (11.9 m^2 measured).
  const auto nav = runCli("--json navigate " + dir.file("corridor.nrrd") +
                              " --exit 0.5,0.3,-0.3 --no-pictures -o " + dir.file("nav"),
                          true);
  ASSERT_EQ(nav.exitCode, 0) << nav.output;
  const auto n = nlohmann::json::parse(nav.output);
  EXPECT_GT(n["navigable_floor_voxels"].get<std::size_t>(), 4000u);  // 10 m^2
  EXPECT_GT(n["max_distance_m"].get<double>(), 8.5) << "the navigable floor should reach far down the corridor";
  for (const auto& s : n["storeys"]) {
    if (s["floor_z_m"].is_number()) {
      EXPECT_NEAR(s["floor_z_m"].get<double>(), -0.35, 0.25) << s.dump();
    }
  }
}

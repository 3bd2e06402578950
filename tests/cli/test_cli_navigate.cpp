#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include <voxnav/io/nrrd.h>

#include "../common/temp_dir.h"
#include "cli_runner.h"
#include "cli_worlds.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

using voxnav::test::kTwoRooms;

TEST(CliNavigate, WritesFieldLabelsRoutesAndASummaryWithTheGeometrysNumbers) {
  TempDir dir;
  std::ofstream(dir.file("rooms.boxes")) << kTwoRooms;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("rooms.boxes") + " -o " + dir.file("rooms.nrrd")).exitCode, 0);
  const auto r = runCli("--json navigate " + dir.file("rooms.nrrd") + " --exit 0.5,1.6,0.1 --exit-name west --from 5.5,0.4,0.1 "
                        "--random-sources 5 --seed 3 -o " + dir.file("nav"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["components_kept"], 1);
  EXPECT_EQ(j["routes"].size(), 6u);
  // The route from the east room's south side bends through the door (its navigable width is
  // y 1.3-1.9 m): longer than the straight line of sqrt(5^2 + 1.2^2) = 5.14 m.
  const auto& first = j["routes"][0];
  EXPECT_TRUE(first["reached"].get<bool>());
  EXPECT_GT(first["smoothed_length_m"].get<double>(), 5.15);
  EXPECT_LE(first["smoothed_length_m"].get<double>(), first["length_m"].get<double>() + 1e-9);
  EXPECT_NEAR(first["field_distance_m"].get<double>(), 5.2, 0.4);
  // Navigable floor: the slab minus 0.2 m of clearance along the walls, one storey.
  ASSERT_EQ(j["storeys"].size(), 1u);
  EXPECT_NEAR(j["storeys"][0]["floor_z_m"].get<double>(), 0.1, 1e-9);
  for (const char* f : {"navigable.nrrd", "navigable_floor.pcd", "distance.nrrd", "nearest_exit.nrrd", "routes.geojson",
                        "routes.csv", "navigable.png", "distance.png", "routes.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("nav/") + f))) << f;
  }
  const auto field = voxnav::io::readNrrd<float>(dir.file("nav/distance.nrrd"));
  EXPECT_EQ(field.dims(), Eigen::Vector3i(124, 64, 52));
  // The route overlay reads back into render.
  EXPECT_EQ(runCli("-q render " + dir.file("rooms.nrrd") + " --routes " + dir.file("nav/routes.geojson") + " --view plan --z 1 -o " +
                   dir.file("r.png")).exitCode, 0);
}

TEST(CliNavigate, AnExitAwayFromTheFloorIsBadUsageAndNamesTheExit) {
  TempDir dir;
  std::ofstream(dir.file("rooms.boxes")) << kTwoRooms;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("rooms.boxes") + " -o " + dir.file("rooms.nrrd")).exitCode, 0);
  const auto r = runCli("navigate " + dir.file("rooms.nrrd") + " --exit 1,1,2.0 --exit-name roof -o " + dir.file("nav"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("exit 0 'roof'"), std::string::npos) << r.output;
  EXPECT_EQ(runCli("navigate " + dir.file("rooms.nrrd") + " --exit 1,1 -o " + dir.file("nav")).exitCode, 2);
}

TEST(CliNavigate, BadRoutesFileIsBadInputNamingIt) {
  TempDir dir;
  std::ofstream(dir.file("rooms.boxes")) << kTwoRooms;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("rooms.boxes") + " -o " + dir.file("rooms.nrrd")).exitCode, 0);
  std::ofstream(dir.file("bad.geojson")) << "{\"type\": \"Feature\"}";
  const auto r = runCli("render " + dir.file("rooms.nrrd") + " --routes " + dir.file("bad.geojson") + " -o " + dir.file("r.png"));
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.output.find(dir.file("bad.geojson") + ": not a GeoJSON FeatureCollection"), std::string::npos) << r.output;
}

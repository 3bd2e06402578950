// `voxnav demo --dataset office`: the floor plan case end to end. The full-resolution demo (68 M
// voxels) takes longer than a test should on a 2-core machine, so this runs it at downscale 6
// (9.14 cm voxels, 260 x 337 x 98): the same plans, the same pipeline, every picture and file.

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include <voxnav/io/nrrd.h>

#include "../common/temp_dir.h"
#include "cli_runner.h"
#include "office_plans.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

// The checks of one demo run, in groups (ctest runs every TEST in its own process, so one run of
// the demo serves them all in one test).

void checkFiles(const nlohmann::json& summary, const std::filesystem::path& d) {
  EXPECT_EQ(summary["grid"]["dims"], nlohmann::json({260, 337, 98}));
  EXPECT_EQ(summary["downscale"], 6);
  EXPECT_NEAR(summary["grid"]["voxel_size_m"].get<double>(), 0.09144, 1e-9);
  for (const char* f : {"plans/office.json", "plans/slab_ground.png", "plans/walls_third.png", "office.nrrd", "report.md",
                        "office_fig8.png", "office_fig9.png", "office_fig10.png", "office_nearest_exit.png",
                        "office_routes.png", "paper_distance.nrrd", "pedestrian_routes.geojson", "view/index.html",
                        "view/scene.glb", "view/scene-data.js", "view/three.min.js"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(d / f)) << f;
  }
}

void checkStoreysJoinedByTheStairs(const nlohmann::json& summary) {
  for (const char* v : {"paper", "pedestrian"}) {
    const auto& c = summary["checks"][v];
    EXPECT_EQ(c["components_kept"], 1) << v;
    // Each storey has most of its ~610 m^2 inside the walls navigable (the pedestrian loses a
    // clearance strip along every wall), and both flights carry navigable treads: the one kept
    // component reaches the third floor only over stair A and then stair B.
    for (int s = 0; s < 3; ++s) EXPECT_GT(c["storey_area_m2"][s].get<double>(), 400.0) << v << " storey " << s;
    for (int k = 0; k < 2; ++k) EXPECT_GT(c["stair_area_m2"][k].get<double>(), 5.0) << v << " stair " << k;
    EXPECT_EQ(c["unreachable_voxels_one_exit"], 0) << v;
    EXPECT_EQ(c["unreachable_voxels_two_exits"], 0) << v;
    // Farther up is farther out: every walk from the third floor passes the second floor's stairs.
    const auto& far = c["storey_max_distance_one_exit_m"];
    EXPECT_GT(far[1].get<double>(), far[0].get<double>()) << v;
    EXPECT_GT(far[2].get<double>(), far[1].get<double>() + 15.0) << v;
  }
}

void checkBothExitsReached(const nlohmann::json& summary) {
  for (const char* v : {"paper", "pedestrian"}) {
    const auto& c = summary["checks"][v];
    EXPECT_GT(c["nearest_exit_floor_voxels"][0].get<std::size_t>(), 10000u) << v;  // main entrance
    EXPECT_GT(c["nearest_exit_floor_voxels"][1].get<std::size_t>(), 1000u) << v;   // emergency exit
    EXPECT_EQ(c["routes_reached"], 20) << v;
    const auto exits = c["route_exits"].get<std::vector<int>>();
    EXPECT_EQ(std::set<int>(exits.begin(), exits.end()), (std::set<int>{0, 1})) << v;
    // Adding the emergency exit never makes a place farther from an exit.
    EXPECT_LE(c["max_distance_two_exits_m"].get<double>(), c["max_distance_one_exit_m"].get<double>() + 1e-6) << v;
  }
  ASSERT_EQ(summary["exits"].size(), 2u);
  EXPECT_EQ(summary["exits"][0]["name"], "main entrance");
  EXPECT_EQ(summary["exits"][1]["name"], "emergency exit");
}

void checkElevatorHole(const nlohmann::json& summary, const std::filesystem::path& d) {
  const auto& hole = voxnav::office::officeFacts().elevatorHole;
  for (const char* v : {"paper", "pedestrian"}) {
    EXPECT_EQ(summary["checks"][v]["elevator_floor_voxels"], 0) << v;
    const auto labels = voxnav::io::readNrrd<std::uint8_t>((d / (std::string(v) + "_navigable.nrrd")).string());
    const voxnav::GridGeometry& g = labels.geometry();
    std::size_t inside = 0, floorNearby = 0;
    for (int y = 0; y < g.dims.y(); ++y) {
      for (int x = 0; x < g.dims.x(); ++x) {
        const Eigen::Vector3d c = g.center(Eigen::Vector3i(x, y, 0));
        const bool in = hole.contains(c.x(), c.y());
        const bool near = c.x() > hole.x0 - 2.0 && c.x() < hole.x1 + 2.0 && c.y() > hole.y0 - 2.0 && c.y() < hole.y1 + 2.0;
        for (int z = 0; z < g.dims.z(); ++z) {
          const bool floor = labels.at(x, y, z) == 2;  // NavLabel::Floor
          if (in && labels.at(x, y, z) != 0) ++inside;
          if (!in && near && floor) ++floorNearby;
        }
      }
    }
    EXPECT_EQ(inside, 0u) << v;
    EXPECT_GT(floorNearby, 100u) << v;  // the lobby around the shaft is navigable: the check can fail
  }
}

}  // namespace

TEST(CliOffice, DemoAtDownscale6JoinsTheStoreysByTheStairsReachesBothExitsAndSkipsTheElevatorHole) {
  TempDir dir;
  const auto r = runCli("--json demo --dataset office --downscale 6 -o " + dir.file("demo"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(r.output);
  const std::filesystem::path d = dir.path() / "demo";
  {
    SCOPED_TRACE("files");
    checkFiles(summary, d);
  }
  {
    SCOPED_TRACE("storeys and stairs");
    checkStoreysJoinedByTheStairs(summary);
  }
  {
    SCOPED_TRACE("exits");
    checkBothExitsReached(summary);
  }
  {
    SCOPED_TRACE("elevator");
    checkElevatorHole(summary, d);
  }
}

TEST(CliOffice, DownscaleIsRefusedForTheApartment) {
  TempDir dir;
  const auto r = runCli("demo --downscale 6 -o " + dir.file("demo"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--dataset office only"), std::string::npos) << r.output;
}

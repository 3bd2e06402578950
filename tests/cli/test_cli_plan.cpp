// `voxnav plan`: an L-shaped room planned with a 5 m scanner (two stations, verified by simulating
// and carving them), its stations.csv read back by `voxnav simulate`, and bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../common/temp_dir.h"
#include "cli_runner.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

// Arms of 8 x 2 m at 10 cm, walls 0.2 m thick, open at the top (tests/planning/planning_worlds.h).
const char* kLRoom =
    "grid(size = (9, 9, 3), voxel = 10cm)\n"
    "add box((0.3, 0.3, 0), (8.7, 2.7, 2.8))\n"
    "add box((0.3, 0.3, 0), (2.7, 8.7, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (8.5, 2.5, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (2.5, 8.5, 2.8))\n";

const std::string kScanner = " --scanner demo --h-res 1 --v-res 1 --elevation-min -90 --max-range 5 --floor-spacing 1";

}  // namespace

TEST(CliPlan, LShapedRoomGetsTwoStationsThatSimulateReads) {
  TempDir dir;
  std::ofstream(dir.file("l.boxes")) << kLRoom;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("l.boxes") + " -o " + dir.file("l.nrrd")).exitCode, 0);
  const auto r = runCli("--json plan " + dir.file("l.nrrd") + kScanner + " -o " + dir.file("plan"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["stations"].size(), 2u);
  EXPECT_TRUE(j["selection"]["targets_met"].get<bool>());
  ASSERT_EQ(j["verification"]["rows"].size(), 2u);
  const auto& last = j["verification"]["rows"][1];
  EXPECT_GE(last["floor_precision"].get<double>(), 0.999);
  EXPECT_GT(last["floor_recall"].get<double>(), 0.5);
  for (const char* f : {"stations.csv", "plan_storey0.png", "coverage.png", "plan.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("plan/") + f))) << f;
  }
  const auto s = runCli("-q simulate " + dir.file("l.nrrd") + " --stations " + dir.file("plan/stations.csv") +
                        " --scanner demo --h-res 2 --v-res 2 --no-pictures --no-ply -o " + dir.file("scans"));
  EXPECT_EQ(s.exitCode, 0) << s.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("scans/p01.pcd")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("scans/p02.pcd")));
}

TEST(CliPlan, BadInputAndBadOptions) {
  TempDir dir;
  std::ofstream(dir.file("l.boxes")) << kLRoom;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("l.boxes") + " -o " + dir.file("l.nrrd")).exitCode, 0);
  // A candidate inside a wall: bad input (3).
  std::ofstream(dir.file("walls.csv")) << "name,x,y,z\na,0.4,0.4,1.5\n";
  auto r = runCli("plan " + dir.file("l.nrrd") + kScanner + " --candidates-file " + dir.file("walls.csv") + " -o " + dir.file("p1"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("inside a hard voxel"), std::string::npos) << r.output;
  // A scanner that sees nothing within 0.2 m: an implausible result (3), said as such.
  r = runCli("plan " + dir.file("l.nrrd") + " --scanner demo --min-range 0.1 --max-range 0.2 -o " + dir.file("p2"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("no candidate sees any navigable floor"), std::string::npos) << r.output;
  // A bad parameter: usage (2).
  r = runCli("plan " + dir.file("l.nrrd") + kScanner + " --overlap 1.5 -o " + dir.file("p3"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  // A start that is not a point: usage (2), naming the option, before any planning.
  r = runCli("plan " + dir.file("l.nrrd") + kScanner + " --start 1,2 -o " + dir.file("p4"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--start"), std::string::npos) << r.output;
}

TEST(CliStudy, PlannedStationsAgainstHandPlacedAndRandomOnes) {
  // The L-shaped room: one hand-placed station at the end of one arm cannot see the other arm; the
  // plan's stations see both; a random pair of candidates does no better than the plan.
  TempDir dir;
  std::ofstream(dir.file("l.boxes")) << kLRoom;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("l.boxes") + " -o " + dir.file("l.nrrd")).exitCode, 0);
  std::ofstream(dir.file("hand.csv")) << "name,x,y,z\nend,7.5,1.5,1.6\n";
  const auto r = runCli("--json study " + dir.file("l.nrrd") + " --exit 1.5,1.5,0.1 --stations " + dir.file("hand.csv") +
                            " --scanners -60 --step 2 --random-draws 1 --sources 5 -o " + dir.file("study"),
                        true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["scanners"].size(), 1u);
  const auto& sets = j["scanners"][0]["sets"];
  ASSERT_EQ(sets.size(), 4u);  // planned, hand-placed, the plan's first as many as hand-placed, random 1
  const auto& planned = sets[0];
  const auto& hand = sets[1];
  const auto& random = sets[3];
  EXPECT_EQ(sets[2]["stations"], 1);
  EXPECT_EQ(planned["name"], "planned");
  EXPECT_EQ(hand["stations"], 1);
  EXPECT_EQ(random["stations"], planned["stations"]);
  EXPECT_GT(planned["floor_iou"].get<double>(), hand["floor_iou"].get<double>());
  EXPECT_GE(planned["floor_iou"].get<double>(), random["floor_iou"].get<double>());
  EXPECT_GE(planned["floor_precision"].get<double>(), 0.999);
  EXPECT_EQ(planned["routable_sources"], 5);
  for (const char* f : {"study.md", "study.json", "study_iou_60.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("study/") + f))) << f;
  }
  // A model file needs an exit.
  EXPECT_EQ(runCli("study " + dir.file("l.nrrd") + " -o " + dir.file("s2")).exitCode, 2);
}

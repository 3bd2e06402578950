#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <voxnav/io/cloud_export.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/organised_cloud.h>

#include "../common/json_schema.h"
#include "cli_runner.h"

namespace fs = std::filesystem;

namespace {

struct RunResult {
  int exitCode = -1;
  std::string output;      // stdout and stderr together (or stdout alone)
  std::string stdoutOnly;  // stdout, when stderr was not merged
};

/// Runs the voxnav program with `args` (a shell-quoted string).
RunResult runVoxnav(const std::string& args, bool mergeStderr = true) {
  const voxnav::test::CliRun run = voxnav::test::runCli(args, !mergeStderr);
  return {run.exitCode, run.output, mergeStderr ? "" : run.output};
}

/// A fresh directory per test, removed afterwards.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("voxnav_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return path(name);
  }
  fs::path dir_;
};

const char* kRoom =
    "grid(size = (2, 2, 1), voxel = 0.1)\n"
    "add box((0, 0, 0), (2, 2, 0.1))\n"
    "add box((0, 0, 0), (0.1, 2, 1))\n";

}  // namespace

TEST_F(Cli, BuildBoxesWritesTheModelAndAJsonSummary) {
  const std::string script = write("room.boxes", kRoom);
  const RunResult r = runVoxnav("--json build boxes " + script + " -o " + path("room.nrrd"), false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({20, 20, 10}));
  EXPECT_EQ(j["hard_voxels"].get<int>(), 20 * 20 + 1 * 20 * 9);
  EXPECT_EQ(j["command"], "build boxes");
  const auto model = voxnav::io::readModel(path("room.nrrd"));
  EXPECT_EQ(model.grid.count(voxnav::kHard), 580u);
}

TEST_F(Cli, InfoReportsDimsAndHistogram) {
  const std::string script = write("room.boxes", kRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const RunResult r = runVoxnav("--json info " + path("room.nrrd"), false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(j["scalar_type"], "uint8");
  EXPECT_EQ(j["histogram"]["1"].get<int>(), 580);
  EXPECT_EQ(j["histogram"]["0"].get<int>(), 4000 - 580);
  EXPECT_EQ(j["key_values"]["voxnav_classes"], "air/hard");
}

TEST_F(Cli, BrokenScriptExitsThreeWithFileLineAndColumn) {
  const std::string script = write("bad.boxes", "grid(dims = (4, 4, 4), voxel = 1)\nadd box((0,0,0), (1,1,q))\n");
  const RunResult r = runVoxnav("build boxes " + script + " -o " + path("out.nrrd"));
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.output.find(script + ":2:23: undefined variable 'q'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("out.nrrd")));
}

TEST_F(Cli, ModelAboveMaxMemoryExitsFourAndWritesNothing) {
  const std::string script = write("big.boxes", "grid(dims = (1000, 1000, 1000), voxel = 0.05)\n");
  const RunResult r = runVoxnav("--max-memory 64M build boxes " + script + " -o " + path("big.nrrd"));
  EXPECT_EQ(r.exitCode, 4) << r.output;
  EXPECT_NE(r.output.find("needs 953.67 MB"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("big.nrrd")));
}

TEST_F(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(runVoxnav("").exitCode, 2);
  EXPECT_EQ(runVoxnav("frobnicate").exitCode, 2);
  EXPECT_EQ(runVoxnav("build boxes").exitCode, 2);
  EXPECT_EQ(runVoxnav("build boxes /nonexistent.boxes -o x.nrrd").exitCode, 2);
  EXPECT_EQ(runVoxnav("--max-memory lots info x").exitCode, 2);
}

TEST_F(Cli, OutputThatIsAnInputIsRefused) {
  const std::string script = write("room.boxes", kRoom);
  const RunResult r = runVoxnav("build boxes " + script + " -o " + script);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("also an input"), std::string::npos) << r.output;
  std::ifstream in(script);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "grid(size = (2, 2, 1), voxel = 0.1)");
}

TEST_F(Cli, CorruptModelExitsThreeNamingTheFile) {
  const std::string bad = write("bad.nrrd", "NRRD0004\ntype: uint8\nsizes: 4 4\n");
  const RunResult r = runVoxnav("info " + bad);
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
}

TEST_F(Cli, RenderWritesAPngOfTheRequestedWidth) {
  const std::string script = write("room.boxes", kRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const RunResult r = runVoxnav("--json render " + path("room.nrrd") + " --width 640 -o " + path("room.png"), false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.stdoutOnly)["width_px"].get<int>(), 640);
  EXPECT_TRUE(fs::exists(path("room.png")));
  EXPECT_EQ(runVoxnav("render " + path("room.nrrd") + " --view plan -o " + path("p.png")).exitCode, 2);  // no --z
  EXPECT_EQ(runVoxnav("-q render " + path("room.nrrd") + " --view plan --z 0.5 -o " + path("p.png")).exitCode, 0);
}

TEST_F(Cli, EveryCommandHasHelp) {
  for (const char* c : {"demo", "build", "build boxes", "render", "info"}) {
    const RunResult r = runVoxnav(std::string(c) + " --help");
    EXPECT_EQ(r.exitCode, 0) << c;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << c;
  }
}

TEST_F(Cli, DemoWritesTheModelPicturesAndReport) {
  // The planned stations are DemoSimulatesTheSevenStations's; here the pictures and the report.
  const RunResult r = runVoxnav("--json demo --scan-step 1 --no-plan -o " + path("demo"), false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(voxnav::test::voxnavSummarySchema().explain(j), "");  // docs/voxnav-summary.schema.json
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({208, 240, 98}));
  for (const auto& f : j["outputs"]) EXPECT_TRUE(fs::exists(f["path"].get<std::string>())) << f;
  EXPECT_TRUE(fs::exists(path("demo/report.md")));
  EXPECT_TRUE(fs::exists(path("demo/view/index.html")));
  EXPECT_TRUE(fs::exists(path("demo/view/scene-data.js")));
  EXPECT_TRUE(fs::exists(path("demo/apartment.nrrd")));
  EXPECT_TRUE(fs::exists(path("demo/apartment_hard.pcd")));
  EXPECT_TRUE(fs::exists(path("demo/apartment_surface.ply")));
}

namespace {

// A closed room, 3 x 3 x 2.5 m outside, 10 cm walls, floor and ceiling: every beam from inside
// hits something.
const char* kClosedRoom =
    "grid(size = (3, 3, 2.5), voxel = 0.1)\n"
    "add box((0, 0, 0), (3, 3, 2.5))\n"
    "sub box((0.1, 0.1, 0.1), (2.9, 2.9, 2.4))\n"
    "add box((0.8, 0.8, 0.1), (1.2, 1.2, 0.8))   # a block on the floor\n";

// Off the voxel lattice: a beam straight up from (1.5, 0.8) would meet the ceiling mesh exactly
// at a vertex, where Embree (without its robust mode) may miss.
const char* kTwoStations =
    "# two stations in the closed room\n"
    "name,x,y,z,yaw_deg,pitch_deg,roll_deg\n"
    "north,1.52,2.23,1.57,0,0,0\n"
    "south,1.47,0.83,1.53,90,0,0\n";

}  // namespace

TEST_F(Cli, SimulateWritesOrganisedScansAndPicturesByDefault) {
  const std::string script = write("room.boxes", kClosedRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const std::string stations = write("stations.csv", kTwoStations);
  // 2-degree steps: 180 columns, rows from 90 down to -60 = 76.
  const RunResult r = runVoxnav("--json simulate " + path("room.nrrd") + " --stations " + stations +
                                    " --scanner demo --h-res 2 --v-res 2 -o " + path("scans"),
                                false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(j["command"], "simulate");
  EXPECT_EQ(j["scanner"]["columns"].get<int>(), 180);
  EXPECT_EQ(j["scanner"]["rows"].get<int>(), 76);
  EXPECT_EQ(j["beams"].get<std::size_t>(), 180u * 76u * 2u);
  EXPECT_EQ(j["returns"].get<std::size_t>(), j["beams"].get<std::size_t>()) << "a closed room returns every beam";
  EXPECT_GT(j["rays_per_second"].get<double>(), 0.0);
  ASSERT_EQ(j["stations"].size(), 2u);
  EXPECT_EQ(j["stations"][0]["name"], "north");
  EXPECT_GE(j["stations"][1]["simulate_s"].get<double>(), 0.0);
  for (const char* name : {"north", "south"}) {
    for (const char* suffix : {".pcd", "_range_colour.png"}) {
      EXPECT_TRUE(fs::exists(path("scans/" + std::string(name) + suffix))) << name << suffix;
    }
    for (const char* suffix : {".ply", "_range.png", "_range.tiff"}) {
      EXPECT_FALSE(fs::exists(path("scans/" + std::string(name) + suffix))) << name << suffix << ": not in the default --formats";
    }
  }
  for (const char* f : {"scan_north.png", "scans_all.png"}) EXPECT_TRUE(fs::exists(path("scans/") + f)) << f;
  for (const char* f : {"merged.pcd", "scans.e57"}) EXPECT_FALSE(fs::exists(path("scans/") + f)) << f;

  const voxnav::io::OrganisedCloud north = voxnav::io::readOrganisedCloud(path("scans/north.pcd"));
  EXPECT_EQ(north.width, 180);
  EXPECT_EQ(north.height, 76);
  EXPECT_EQ(north.finiteCount(), 180u * 76u);
  EXPECT_TRUE(north.viewpoint.position.isApprox(Eigen::Vector3d(1.52, 2.23, 1.57), 1e-6));
  const voxnav::io::OrganisedCloud south = voxnav::io::readOrganisedCloud(path("scans/south.pcd"));
  // Yaw 90 degrees: qw = qz = sqrt(1/2).
  EXPECT_NEAR(std::abs(south.viewpoint.orientation.w()), std::sqrt(0.5), 1e-5);
  EXPECT_NEAR(std::abs(south.viewpoint.orientation.z()), std::sqrt(0.5), 1e-5);
  // Every point lies inside the room's inner faces (hits are where beams enter a wall voxel).
  for (const auto& p : north.points) {
    ASSERT_TRUE(p.x() >= 0.1f - 1e-4f && p.x() <= 2.9f + 1e-4f && p.z() >= 0.1f - 1e-4f && p.z() <= 2.4f + 1e-4f)
        << p.transpose();
  }
}

TEST_F(Cli, SimulateWritesTheFormatsChosenAndOneE57OfAllStations) {
  const std::string script = write("room.boxes", kClosedRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const std::string stations = write("stations.csv", kTwoStations);
  const RunResult r = runVoxnav("--json simulate " + path("room.nrrd") + " --stations " + stations +
                                    " --scanner demo --h-res 4 --v-res 4 --no-pictures --formats e57,ply,tiff,png,merged,pcd"
                                    " --pcd-compression lzf -o " + path("scans"),
                                false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* name : {"north", "south"}) {
    for (const char* suffix : {".pcd", ".ply", "_range.png", "_range.tiff"}) {
      EXPECT_TRUE(fs::exists(path("scans/" + std::string(name) + suffix))) << name << suffix;
    }
    EXPECT_FALSE(fs::exists(path("scans/" + std::string(name) + "_range_colour.png"))) << "--no-pictures";
  }
  const voxnav::io::OrganisedCloud north = voxnav::io::readOrganisedCloud(path("scans/north.pcd"));
  EXPECT_EQ(north.width, 90);
  std::ifstream pcd(path("scans/north.pcd"), std::ios::binary);
  const std::string pcdText((std::istreambuf_iterator<char>(pcd)), std::istreambuf_iterator<char>());
  EXPECT_NE(pcdText.find("DATA binary_compressed\n"), std::string::npos);
  // One E57 of both stations with their poses; the merged cloud holds every return.
  std::vector<voxnav::io::E57ScanInfo> info;
  const auto scans = voxnav::io::readE57(path("scans/scans.e57"), &info);
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[0].name, "north");
  EXPECT_EQ(scans[1].name, "south");
  EXPECT_TRUE(scans[0].pose.position.isApprox(Eigen::Vector3d(1.52, 2.23, 1.57), 1e-9));
  EXPECT_TRUE(scans[1].pose.position.isApprox(Eigen::Vector3d(1.47, 0.83, 1.53), 1e-9));
  EXPECT_NEAR(std::abs(scans[1].pose.orientation.z()), std::sqrt(0.5), 1e-9) << "yaw 90 degrees";
  EXPECT_EQ(scans[0].points.size(), north.finiteCount());
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(voxnav::io::readPointCloud(path("scans/merged.pcd")).size(), j["returns"].get<std::size_t>());
}

TEST_F(Cli, SimulateRefusesBadFormatsWithTheReason) {
  const std::string script = write("room.boxes", kClosedRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const std::string stations = write("stations.csv", kTwoStations);
  const std::string base = "simulate " + path("room.nrrd") + " --stations " + stations + " --scanner demo -o " + path("scans");
  RunResult r = runVoxnav(base + " --formats pcd,las");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--formats: unknown format 'las'"), std::string::npos) << r.output;
  r = runVoxnav(base + " --formats ,");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--formats: no format given"), std::string::npos) << r.output;
  r = runVoxnav(base + " --pcd-compression zip");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--pcd-compression"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("scans"))) << "nothing written";
}

TEST_F(Cli, SimulateOnTheVoxelSurfaceMeshReturnsTheSameBeams) {
  const std::string script = write("room.boxes", kClosedRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const std::string stations = write("stations.csv", kTwoStations);
  const RunResult r = runVoxnav("--json simulate " + path("room.nrrd") + " --stations " + stations +
                                    " --scene-mesh --scanner demo --h-res 4 --v-res 4 --no-pictures --no-ply -o " +
                                    path("scans"),
                                false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(j["scene"]["kind"], "mesh (voxel surface)");
  EXPECT_EQ(j["beams"].get<std::size_t>(), 90u * 38u * 2u);
  // Every beam should return; at this writing Embree's 8-wide packets miss 6 of the near-vertical
  // beams of the south station (direction (-2e-17, -6e-17, 1)) that single rays hit, so allow 0.5%.
  EXPECT_GE(j["returns"].get<std::size_t>() * 1000, j["beams"].get<std::size_t>() * 995);
  EXPECT_LE(j["returns"].get<std::size_t>(), j["beams"].get<std::size_t>());
  EXPECT_FALSE(fs::exists(path("scans/north.ply")));
  EXPECT_FALSE(fs::exists(path("scans/scans_all.png")));
  EXPECT_TRUE(fs::exists(path("scans/north.pcd")));
}

TEST_F(Cli, SimulateRefusesABadStationsLineWithFileAndLine) {
  const std::string script = write("room.boxes", kClosedRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const std::string stations = write("bad.csv", "name,x,y,z\na,1.5,1.5,1.5\nb,1,2,3,4\n");
  const RunResult r = runVoxnav("simulate " + path("room.nrrd") + " --stations " + stations + " -o " + path("scans"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find(stations + ":3: expected 4 or 7 fields, got 5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("scans/a.pcd")));
  // A station inside a wall is bad input too.
  const std::string inWall = write("wall.csv", "name,x,y,z\nwall,0.05,1.5,1.5\n");
  const RunResult w = runVoxnav("simulate " + path("room.nrrd") + " --stations " + inWall + " -o " + path("scans"));
  EXPECT_EQ(w.exitCode, 3) << w.output;
  EXPECT_NE(w.output.find("station 'wall' lies inside a hard voxel"), std::string::npos) << w.output;
}

TEST_F(Cli, SimulateMissingMeshOrStationsExitsThree) {
  const std::string stations = write("stations.csv", kTwoStations);
  const RunResult r = runVoxnav("simulate " + path("missing.obj") + " --stations " + stations + " -o " + path("scans"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find(path("missing.obj") + ": no such file"), std::string::npos) << r.output;
  const RunResult s = runVoxnav("simulate " + path("missing.obj") + " --stations " + path("none.csv") + " -o " + path("scans"));
  EXPECT_EQ(s.exitCode, 3) << s.output;
  EXPECT_NE(s.output.find(path("none.csv")), std::string::npos) << s.output;
  // Scanner options out of range are usage errors.
  EXPECT_EQ(runVoxnav("simulate x.obj --stations " + stations + " --h-res 0 -o " + path("scans")).exitCode, 2);
  EXPECT_EQ(runVoxnav("simulate x.obj --stations " + stations + " --scanner lidar -o " + path("scans")).exitCode, 2);
}

TEST_F(Cli, SimulateMeshFileScene) {
  // A closed cube room 4 m on a side as an OBJ (assimp), the station in its middle.
  const std::string obj = write("cube.obj",
                                "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nv 0 0 4\nv 4 0 4\nv 4 4 4\nv 0 4 4\n"
                                "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const std::string stations = write("mid.csv", "name,x,y,z\nmid,2,2,2\n");
  const RunResult r = runVoxnav("--json simulate " + obj + " --stations " + stations +
                                    " --scanner demo --h-res 5 --v-res 5 --elevation-min -90 -o " + path("scans"),
                                false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(j["scene"]["kind"], "mesh");
  EXPECT_EQ(j["scene"]["triangles"].get<int>(), 12);
  EXPECT_EQ(j["scanner"]["rows"].get<int>(), 37);  // 90 .. -90 in 5-degree steps
  EXPECT_EQ(j["returns"].get<std::size_t>(), 72u * 37u);
  const voxnav::io::OrganisedCloud c = voxnav::io::readOrganisedCloud(path("scans/mid.pcd"));
  // Beam (row 18, column 0) is horizontal along +x: it hits the wall x = 4 at (4, 2, 2).
  EXPECT_TRUE(c.points[18 * 72].isApprox(Eigen::Vector3f(4, 2, 2), 1e-4f)) << c.points[18 * 72].transpose();
}

TEST_F(Cli, SimulateHelpDocumentsUnitsAndDefaults) {
  const RunResult r = runVoxnav("simulate --help");
  EXPECT_EQ(r.exitCode, 0);
  for (const char* s : {"--h-res", "--v-res", "--elevation-min", "--elevation-max", "--min-range", "--max-range",
                        "--noise", "--seed", "--normals", "--threads", "--scanner", "--scene-mesh", "degrees", "(m;"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
  }
}

TEST_F(Cli, DemoSimulatesTheSevenStations) {
  // A 1-degree scanner keeps the test quick (the demo's default is 0.2 degrees): 360 x 151 beams.
  const RunResult r = runVoxnav("--json demo --scan-step 1 -o " + path("demo"), false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(voxnav::test::voxnavSummarySchema().explain(j), "");  // with the planned section
  const auto& sim = j["simulation"];
  EXPECT_EQ(sim["station_count"].get<int>(), 7);
  EXPECT_EQ(sim["beams"].get<std::size_t>(), 7u * 360u * 151u);
  EXPECT_GT(sim["returns"].get<std::size_t>(), sim["beams"].get<std::size_t>() * 9 / 10);
  for (const char* f : {"scans/ground_hall.pcd", "scans/upper_hall_range.png", "scans/upper_hall_range_colour.png",
                        "scans/scan_ground_hall.png", "scans/scans_all.png", "scans/merged.pcd"}) {
    EXPECT_TRUE(fs::exists(path("demo/") + f)) << f;
  }
  std::ifstream report(path("demo/report.md"));
  const std::string text((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("## Scan simulation"), std::string::npos);
  EXPECT_NE(text.find("(scans/scans_all.png)"), std::string::npos);
  // Section 4's carving: every beam accounted for, three classes, the stations study grows.
  const auto& carving = j["carving"];
  EXPECT_EQ(carving["carving"]["beams"], sim["beams"]);
  // The hand-made model's grid padded in x and y for the doorway at its east face (by the
  // pedestrian's clearance disk plus one: 5 voxels at 5 cm).
  const std::size_t pad = carving["padding_voxels"].get<std::size_t>();
  EXPECT_EQ(pad, 5u);
  EXPECT_EQ(carving["carving"]["voxels"]["unknown"].get<std::size_t>() + carving["carving"]["voxels"]["transparent"].get<std::size_t>() +
                carving["carving"]["voxels"]["hard"].get<std::size_t>(),
            (208u + 2 * pad) * (240u + 2 * pad) * 98u);
  EXPECT_GT(carving["evidence"]["prior_floor_voxels"].get<std::size_t>(), 0u) << "the blind cones under the stations";
  // Section 4's planned stations, simulated and carved beside the hand-placed ones: more stations,
  // and on every figure at least as good.
  const auto& planned = carving["planned"]["planned"];
  const auto& hand = carving["planned"]["hand-placed"];
  EXPECT_EQ(hand["stations"], 7);
  EXPECT_GT(planned["stations"].get<int>(), 7);
  EXPECT_GT(planned["floor_iou"].get<double>(), hand["floor_iou"].get<double>());
  EXPECT_GT(planned["surface_observed"].get<double>(), hand["surface_observed"].get<double>());
  EXPECT_GE(planned["routable_sources"].get<int>(), hand["routable_sources"].get<int>());
  EXPECT_TRUE(fs::exists(path("demo/planned_stations.csv")));
  ASSERT_EQ(carving["stations_study"].size(), 7u);
  for (std::size_t k = 1; k < 7; ++k) {
    const auto& a = carving["stations_study"][k - 1];
    const auto& b = carving["stations_study"][k];
    EXPECT_LE(b["unknown"].get<std::size_t>(), a["unknown"].get<std::size_t>()) << "a station can only observe more";
    EXPECT_GE(b["hard"].get<std::size_t>(), a["hard"].get<std::size_t>());
  }
  EXPECT_GT(carving["truth"]["surface_observed_fraction"].get<double>(), 0.3);
  EXPECT_EQ(carving["truth"]["navigable_floor"]["precision"].get<double>() > 0.9, true)
      << "floor found on the carved model is floor of the hand-made one";
  for (const char* f : {"carved.nrrd", "carved_hard.png", "carved_transparent.png", "carved_hard_unknown.png"}) {
    EXPECT_TRUE(fs::exists(path("demo/") + f)) << f;
  }
  EXPECT_NE(text.find("## Carving the scans into three classes"), std::string::npos);
  EXPECT_NE(text.find("### More stations, more navigable space"), std::string::npos);
}

// `voxnav register`: simulated scans of a room, one moved off its pose, written as PCDs and
// registered back; outputs, exit codes (0, 2, 5) and messages.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <voxnav/io/e57.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/stations.h>

#include "../common/temp_dir.h"
#include "cli_runner.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

// An L-shaped room (6.4 x 4.4 x 2.9 m at 5 cm) with a window, a table, a cabinet, a sofa and a pillar.
const char* kRegisterRoom =
    "grid(size = (6.4, 4.4, 2.9), voxel = 5cm)\n"
    "add box((0, 0, 0), (6.4, 4.4, 0.2))\n"
    "add box((0, 0, 2.7), (6.4, 4.4, 2.9))\n"
    "add box((0, 0, 0), (0.2, 4.4, 2.9))\n"
    "add box((6.2, 0, 0), (6.4, 4.4, 2.9))\n"
    "add box((0, 0, 0), (6.4, 0.2, 2.9))\n"
    "add box((0, 4.2, 0), (6.4, 4.4, 2.9))\n"
    "add box((4.4, 3.0, 0.2), (6.2, 4.2, 2.7))\n"
    "sub box((0, 1.2, 1.0), (0.2, 2.4, 2.0))\n"
    "add box((1.0, 0.9, 0.7), (2.0, 1.5, 0.75))\n"
    "add box((0.2, 2.8, 0.2), (0.7, 4.0, 2.0))\n"
    "add box((3.0, 0.2, 0.2), (5.0, 1.1, 0.65))\n"
    "add box((2.8, 2.6, 0.2), (3.1, 2.9, 2.7))\n";
const char* kRegisterStations = "name,x,y,z,yaw_deg,pitch_deg,roll_deg\na,1.5,2.2,1.5,0,0,0\nb,4.0,1.9,1.3,40,0,0\n";

Eigen::Isometry3d iso(const voxnav::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = p.orientation.normalized().toRotationMatrix();
  t.translation() = p.position;
  return t;
}

/// Simulates the room's two stations (1 degree scanner, 2 mm noise) into dir/sim and writes
/// dir/given/{a,b}.pcd: a as simulated, b with its points and VIEWPOINT moved by `error`.
void makeScans(const TempDir& dir, const Eigen::Isometry3d& error) {
  std::ofstream(dir.file("room.boxes")) << kRegisterRoom;
  std::ofstream(dir.file("stations.csv")) << kRegisterStations;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("room.boxes") + " -o " + dir.file("room.nrrd")).exitCode, 0);
  const auto sim = runCli("-q simulate " + dir.file("room.nrrd") + " --stations " + dir.file("stations.csv") +
                          " --scanner demo --h-res 1 --v-res 1 --noise 0.002 --no-pictures --no-ply -o " + dir.file("sim"));
  ASSERT_EQ(sim.exitCode, 0) << sim.output;
  std::filesystem::create_directories(dir.file("given"));
  std::filesystem::copy_file(dir.file("sim/a.pcd"), dir.file("given/a.pcd"));
  const voxnav::io::OrganisedCloud b = voxnav::io::readOrganisedCloud(dir.file("sim/b.pcd"));
  voxnav::ScanResult r;
  r.station.name = "b";
  const Eigen::Isometry3d given = error * iso(b.viewpoint);
  r.station.pose.position = given.translation();
  r.station.pose.orientation = Eigen::Quaterniond(given.linear());
  r.image.rows = b.height;
  r.image.columns = b.width;
  r.points = b.points;
  for (auto& p : r.points) {
    if (p.allFinite()) p = (error * p.cast<double>()).cast<float>();
  }
  voxnav::io::writeOrganisedCloud(dir.file("given/b.pcd"), r);
}

/// 0.3 m and 5 degrees about b's scanner (4.0, 1.9, 1.3).
Eigen::Isometry3d roomError() {
  const Eigen::Vector3d c(4.0, 1.9, 1.3);
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.linear() = Eigen::AngleAxisd(5.0 * 3.14159265358979323846 / 180.0, Eigen::Vector3d(0.1, 0.2, 1).normalized())
                   .toRotationMatrix();
  e.translation() = c + 0.3 * Eigen::Vector3d(1, -0.7, 0.3).normalized() - e.linear() * c;
  return e;
}

double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180.0 / 3.14159265358979323846;
}

}  // namespace

TEST(CliRegister, RecoversAMovedScanAndWritesPosesReportAndCorrectedClouds) {
  TempDir dir;
  makeScans(dir, roomError());
  const auto r = runCli("--json register " + dir.file("given/a.pcd") + " " + dir.file("given/b.pcd") + " -o " +
                            dir.file("reg"),
                        true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["method"], "gicp");
  EXPECT_EQ(j["reference"], "a");
  EXPECT_TRUE(j["all_converged"].get<bool>());
  ASSERT_EQ(j["scans"].size(), 2u);
  const auto& b = j["scans"][1];
  EXPECT_EQ(b["name"], "b");
  EXPECT_TRUE(b["converged"].get<bool>());
  EXPECT_NEAR(b["rotation_deg"].get<double>(), 5.0, 0.2);
  EXPECT_NEAR(b["shift_m"].get<double>(), 0.3, 0.02);
  EXPECT_GT(b["inlier_fraction"].get<double>(), 0.6);
  EXPECT_LT(b["fitness_m2"].get<double>(), 0.005);
  EXPECT_TRUE(b["misses_written"].get<bool>());
  // registration.json holds the same report.
  std::ifstream rf(dir.file("reg/registration.json"));
  const auto file = nlohmann::json::parse(rf);
  EXPECT_EQ(file["scans"][1]["corrected"], b["corrected"]);

  // poses.csv is a stations file with b back at its station, within 2 cm and 0.2 degrees.
  const auto stations = voxnav::io::readStations(dir.file("reg/poses.csv"));
  ASSERT_EQ(stations.size(), 2u);
  const voxnav::Pose truth = voxnav::Pose::fromYawPitchRoll({4.0, 1.9, 1.3}, 40, 0, 0);
  EXPECT_TRUE(stations[0].pose.position.isApprox(Eigen::Vector3d(1.5, 2.2, 1.5), 1e-6));
  EXPECT_LT((stations[1].pose.position - truth.position).norm(), 0.02);
  EXPECT_LT(angleDeg(stations[1].pose.orientation, truth.orientation), 0.2);

  // reg/b.pcd: organised as the input (NaN beams kept), VIEWPOINT = corrected pose, points back
  // where the simulation put them.
  const auto sim = voxnav::io::readOrganisedCloud(dir.file("sim/b.pcd"));
  const auto out = voxnav::io::readOrganisedCloud(dir.file("reg/b.pcd"));
  ASSERT_EQ(out.width, 360);
  ASSERT_EQ(out.height, 151);
  EXPECT_EQ(out.finiteCount(), sim.finiteCount());
  EXPECT_LT((out.viewpoint.position - truth.position).norm(), 0.02);
  double worst = 0.0;
  for (std::size_t i = 0; i < sim.points.size(); ++i) {
    ASSERT_EQ(sim.points[i].allFinite(), out.points[i].allFinite()) << i;
    if (sim.points[i].allFinite()) worst = std::max(worst, static_cast<double>((sim.points[i] - out.points[i]).norm()));
  }
  // Within 2 cm + 0.2 degrees at the room's longest ranges (~6 m): 4 cm.
  EXPECT_LT(worst, 0.04);
  // The reference is written unchanged.
  const auto a = voxnav::io::readOrganisedCloud(dir.file("reg/a.pcd"));
  EXPECT_TRUE(a.viewpoint.position.isApprox(Eigen::Vector3d(1.5, 2.2, 1.5), 1e-6));
}

TEST(CliRegister, WritesTheRegisteredScansInTheFormatsChosen) {
  TempDir dir;
  makeScans(dir, roomError());
  const auto r = runCli("--json register " + dir.file("given/a.pcd") + " " + dir.file("given/b.pcd") +
                            " --formats e57,ply --pcd-compression lzf -o " + dir.file("reg"),
                        true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("reg/b.pcd"))) << "pcd not chosen";
  const auto stations = voxnav::io::readStations(dir.file("reg/poses.csv"));
  // scans.e57: both scans with their corrected poses, and b's misses (the room's window).
  const auto scans = voxnav::io::readE57(dir.file("reg/scans.e57"));
  ASSERT_EQ(scans.size(), 2u);
  const auto sim = voxnav::io::readOrganisedCloud(dir.file("sim/b.pcd"));
  EXPECT_EQ(scans[1].name, "b");
  EXPECT_LT((scans[1].pose.position - stations[1].pose.position).norm(), 1e-5);  // poses.csv: 6 decimals
  EXPECT_EQ(scans[1].points.size(), sim.finiteCount());
  EXPECT_FALSE(scans[1].misses.empty());
  // b.ply: the returns at the corrected pose (PCL's camera element, floats).
  const auto ply = voxnav::io::readOrganisedCloud(dir.file("reg/b.ply"));
  EXPECT_EQ(ply.points.size(), sim.finiteCount());
  EXPECT_LT((ply.viewpoint.position - stations[1].pose.position).norm(), 1e-5);
  const auto bad = runCli("register " + dir.file("given/a.pcd") + " " + dir.file("given/b.pcd") + " --formats pcd,png -o " +
                          dir.file("reg2"));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.output.find("--formats: unknown format 'png' (expected a comma-separated list of pcd, e57, ply)"),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("reg2")));
}

TEST(CliRegister, AScanThatDoesNotConvergeGivesExitFiveAndIsMarkedInTheOutputs) {
  TempDir dir;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(30, 0, 0);  // no overlap left
  makeScans(dir, far);
  const auto r = runCli("register " + dir.file("given/a.pcd") + " " + dir.file("given/b.pcd") + " --voxel-size 0.2 -o " +
                        dir.file("reg"));
  EXPECT_EQ(r.exitCode, 5) << r.output;
  EXPECT_NE(r.output.find("voxnav: scan 'b' did not converge: "), std::string::npos) << r.output;
  for (const char* f : {"poses.csv", "registration.json", "a.pcd", "b.pcd"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("reg/") + f))) << f;
  }
  std::ifstream rf(dir.file("reg/registration.json"));
  const auto j = nlohmann::json::parse(rf);
  EXPECT_FALSE(j["all_converged"].get<bool>());
  EXPECT_FALSE(j["scans"][1]["converged"].get<bool>());
  EXPECT_FALSE(j["scans"][1]["reason"].get<std::string>().empty());
  // Its pose stays as given.
  const auto stations = voxnav::io::readStations(dir.file("reg/poses.csv"));
  EXPECT_LT((stations[1].pose.position - Eigen::Vector3d(34.0, 1.9, 1.3)).norm(), 1e-5);
}

TEST(CliRegister, BadUsageIsExitTwoWithTheReason) {
  TempDir dir;
  makeScans(dir, Eigen::Isometry3d::Identity());
  const std::string a = dir.file("given/a.pcd"), b = dir.file("given/b.pcd");
  auto one = runCli("register " + a + " -o " + dir.file("reg"));
  EXPECT_EQ(one.exitCode, 2);
  EXPECT_NE(one.output.find("register needs at least two scans, got 1"), std::string::npos) << one.output;
  auto ref = runCli("register " + a + " " + b + " --reference c -o " + dir.file("reg"));
  EXPECT_EQ(ref.exitCode, 2);
  EXPECT_NE(ref.output.find("--reference 'c' names no scan (scans: a, b)"), std::string::npos) << ref.output;
  EXPECT_EQ(runCli("register " + a + " " + b + " --method sac -o " + dir.file("reg")).exitCode, 2);
  auto vox = runCli("register " + a + " " + b + " --voxel-size 0 -o " + dir.file("reg"));
  EXPECT_EQ(vox.exitCode, 2);
  EXPECT_NE(vox.output.find("ScanRegistration: parameter 'voxelSize' must be a positive number of metres"), std::string::npos)
      << vox.output;
  // Writing the registered scans into the inputs' directory would overwrite them.
  auto over = runCli("register " + a + " " + b + " -o " + dir.file("given"));
  EXPECT_EQ(over.exitCode, 2);
  EXPECT_NE(over.output.find("is also an input"), std::string::npos) << over.output;
  auto same = runCli("register " + a + " " + a + " -o " + dir.file("reg"));
  EXPECT_EQ(same.exitCode, 2);
  EXPECT_NE(same.output.find("two scans are named 'a'"), std::string::npos) << same.output;
  EXPECT_EQ(runCli("register " + dir.file("missing.pcd") + " " + b + " -o " + dir.file("reg")).exitCode, 3);
}

TEST(CliRegister, HelpDocumentsTheOptionsAndExitCodeFive) {
  const auto h = runCli("register --help");
  EXPECT_EQ(h.exitCode, 0);
  for (const char* s : {"--method", "--voxel-size", "--max-distance", "--reference", "--max-iterations", "--max-fitness",
                        "--min-inliers", "--min-observability", "Exit code 5"}) {
    EXPECT_NE(h.output.find(s), std::string::npos) << s;
  }
  EXPECT_NE(runCli("--help").output.find("5 a scan did not converge"), std::string::npos);
}

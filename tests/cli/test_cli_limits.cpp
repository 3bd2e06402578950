// `--max-memory` bounds the whole process (issue 15, docs/memory.md): `voxnav carve` of simulated
// scans of a room at 2 cm voxels either fits the limit, with the peak resident set the `--json`
// summary reports at most the limit, or stops early with exit 4 saying what needed how much.
// Also the other limits a user can reach from the command line: absurd scan coordinates and
// `--random-sources`.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../common/temp_dir.h"
#include "cli_runner.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

// A room of 6 x 6 x 2.5 m inside 2 cm walls: at 2 cm voxels the carved grid is about 310 x 310 x 135
// voxels (13 MB a byte per voxel), and carving holds a few of them.
const char* kLimitsRoom =
    "grid(size = (6, 6, 2.6), voxel = 0.1)\n"
    "add box((0, 0, 0), (6, 6, 2.6))\n"
    "sub box((0.1, 0.1, 0.1), (5.9, 5.9, 2.5))\n";

const char* kLimitsStations =
    "name,x,y,z\n"
    "a,2.03,2.52,1.47\n"
    "b,4.02,3.96,1.21\n";

void simulateRoom(TempDir& dir) {
  std::ofstream(dir.file("room.boxes")) << kLimitsRoom;
  std::ofstream(dir.file("stations.csv")) << kLimitsStations;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("room.boxes") + " -o " + dir.file("room.nrrd")).exitCode, 0);
  const auto r = runCli("-q simulate " + dir.file("room.nrrd") + " --stations " + dir.file("stations.csv") +
                        " --scanner demo --h-res 1 --v-res 1 --elevation-min -90 --no-ply --no-pictures -o " +
                        dir.file("scans"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
}

std::string carveArgs(const TempDir& dir, const std::string& out) {
  return "carve " + dir.file("scans/a.pcd") + " " + dir.file("scans/b.pcd") + " --voxel-size 0.02 --no-pictures -o " +
         dir.file(out);
}

/// For the sanitizer build: AddressSanitizer keeps freed blocks in a quarantine (256 MB by
/// default), resident but not the program's, so a child's peak would measure ASan as much as the
/// carve's budget. Set for the children of one test, restored after it.
class NoAsanQuarantine {
 public:
  NoAsanQuarantine() {
    const char* old = std::getenv("ASAN_OPTIONS");
    had_ = old != nullptr;
    if (had_) old_ = old;
    const std::string next = (had_ && !old_.empty() ? old_ + ":" : std::string()) + "quarantine_size_mb=0";
    ::setenv("ASAN_OPTIONS", next.c_str(), 1);
  }
  ~NoAsanQuarantine() {
    if (had_) ::setenv("ASAN_OPTIONS", old_.c_str(), 1);
    else ::unsetenv("ASAN_OPTIONS");
  }
  NoAsanQuarantine(const NoAsanQuarantine&) = delete;
  NoAsanQuarantine& operator=(const NoAsanQuarantine&) = delete;

 private:
  bool had_ = false;
  std::string old_;
};

}  // namespace

TEST(CliLimits, MaxMemoryBoundsThePeakOfTheWholeCarveOrStopsItEarly) {
  const NoAsanQuarantine noQuarantine;
  TempDir dir;
  simulateRoom(dir);
  // Without a limit (75% of physical memory): the peak this carve needs.
  const auto free = runCli("--json " + carveArgs(dir, "free.nrrd"), true);
  ASSERT_EQ(free.exitCode, 0) << free.output;
  const auto peak = nlohmann::json::parse(free.output)["peak_memory_bytes"].get<std::uint64_t>();
  ASSERT_GT(peak, 40u << 20) << "the carve should need some tens of MB";

  // Just above what the program holds before its first grid (its libraries' pages are resident
  // too): the grid of the scans' bounds, 314 x 314 x 144 voxels of a byte, stops the run there.
  const auto idle = runCli("--json info " + dir.file("room.nrrd"), true);
  ASSERT_EQ(idle.exitCode, 0) << idle.output;
  const auto base = nlohmann::json::parse(idle.output)["peak_memory_bytes"].get<std::uint64_t>();
  const auto low = runCli("--max-memory " + std::to_string(base + (6u << 20)) + " " + carveArgs(dir, "low.nrrd"));
  EXPECT_EQ(low.exitCode, 4) << low.output;
  EXPECT_NE(low.output.find("voxnav: error: the grid around the scans (from (0.0999995, 0.0999997, 0.0999998) to (5.9, 5.9, "
                            "2.5) m at 0.02 m): a grid of 314 x 314 x 144 voxels needs 13.54 MB more, and the process "
                            "already uses "),
            std::string::npos)
      << low.output;
  EXPECT_NE(low.output.find(": over the memory limit of "), std::string::npos) << low.output;
  EXPECT_EQ(low.output.find("carved 2 scans"), std::string::npos) << "stopped before carving: " << low.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("low.nrrd")));

  // For every limit, the run fits (peak at most the limit) or stops with exit 4, nothing else.
  int fitted = 0, stopped = 0;
  for (const double fraction : {0.8, 0.95, 1.05, 1.3}) {
    const auto limit = static_cast<std::uint64_t>(fraction * static_cast<double>(peak));
    const std::string out = "f" + std::to_string(static_cast<int>(fraction * 100)) + ".nrrd";
    const auto r = runCli("--json --max-memory " + std::to_string(limit) + " " + carveArgs(dir, out), true);
    if (r.exitCode == 0) {
      ++fitted;
      const auto used = nlohmann::json::parse(r.output)["peak_memory_bytes"].get<std::uint64_t>();
      EXPECT_LE(used, limit) << "limit " << fraction << " x the free run's peak " << peak;
    } else {
      ++stopped;
      EXPECT_EQ(r.exitCode, 4) << "limit " << fraction << " x " << peak << ": " << r.output;
      EXPECT_FALSE(std::filesystem::exists(dir.file(out)));
    }
  }
  EXPECT_GE(fitted, 1) << "1.3 times the peak fits";
  EXPECT_GE(stopped, 1) << "0.8 times the peak does not";
}

TEST(CliLimits, AbsurdScanCoordinatesNameTheFileAndTheRandomSourcesAreBounded) {
  TempDir dir;
  // An ASCII PCD with a point at 3e38 m (what a float read with the wrong byte order gives): an
  // absurd coordinate, refused by the reader naming the file and the point, exit 3, before a grid is
  // sized from it (it used to wrap an int and exit 2 with "invalid grid geometry: -2147483647 x ...").
  std::ofstream(dir.file("far.pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                        "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 1 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                                        "1 2 0.5\n3e38 2 0.5\n";
  const auto far = runCli("carve " + dir.file("far.pcd") + " --voxel-size 0.05 --no-pictures -o " + dir.file("far.nrrd"));
  EXPECT_EQ(far.exitCode, 3) << far.output;
  EXPECT_NE(far.output.find("far.pcd: point 1 (3.0000000055e+38, 2, 0.5) is more than 1e6 m from the origin"),
            std::string::npos)
      << far.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("far.nrrd")));

  // --random-sources beyond pipeline::kMaxRandomSources is refused before any work.
  std::ofstream(dir.file("room.boxes")) << kLimitsRoom;
  ASSERT_EQ(runCli("-q build boxes " + dir.file("room.boxes") + " -o " + dir.file("room.nrrd")).exitCode, 0);
  const auto many = runCli("navigate " + dir.file("room.nrrd") + " --exit 3,3,0.1 --random-sources 4000000000 -o " +
                           dir.file("nav"));
  EXPECT_EQ(many.exitCode, 2) << many.output;
  EXPECT_NE(many.output.find("--random-sources: at most 10000 random route sources (pipeline::kMaxRandomSources), got "
                             "4000000000"),
            std::string::npos)
      << many.output;
  // More than the floor holds: the room's 58 x 58 interior voxels less the pedestrian's 0.2 m
  // clearance (2 voxels) from each wall leave 54 x 54 = 2916.
  const auto more = runCli("navigate " + dir.file("room.nrrd") + " --exit 3,3,0.1 --random-sources 5000 -o " + dir.file("nav"));
  EXPECT_EQ(more.exitCode, 2) << more.output;
  EXPECT_NE(more.output.find("--random-sources: 5000 random route sources, more than the 2916 navigable floor voxels with "
                             "a way to an exit"),
            std::string::npos)
      << more.output;
}

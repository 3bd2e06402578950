// A failed run of each writing command leaves no output file and no temporary file (issue 10:
// every output goes through io's atomic writer, and a command checks its inputs before it
// writes). Inputs live in in/, outputs are asked for in out/; after each failed run out/ must hold
// no regular file at any depth (a directory the command created for its outputs may remain).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/pgm.h"
#include "../common/temp_dir.h"
#include "cli_runner.h"

using voxnav::test::CliRun;
using voxnav::test::runCli;
using voxnav::test::writePgm;

namespace fs = std::filesystem;

namespace {

const char* kFailuresRoom =
    "grid(size = (3, 2, 2), voxel = 0.1)\n"
    "add box((0, 0, 0), (3, 2, 0.1))\n"
    "add box((0, 0, 0), (0.1, 2, 2))\n";

class CliFailures : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_.path() / "in");
    fs::create_directories(dir_.path() / "out");
  }
  [[nodiscard]] std::string in(const std::string& name) const { return (dir_.path() / "in" / name).string(); }
  [[nodiscard]] std::string out(const std::string& name) const { return (dir_.path() / "out" / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(in(name), std::ios::binary) << text;
    return in(name);
  }
  /// in/room.nrrd, built by the program.
  std::string room() const {
    const std::string script = write("room.boxes", kFailuresRoom);
    const CliRun r = runCli("-q build boxes " + script + " -o " + in("room.nrrd"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return in("room.nrrd");
  }
  /// The regular files under out/ (temporary ones included: they are hidden dot files).
  [[nodiscard]] std::vector<std::string> outputs() const {
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir_.path() / "out")) {
      if (!e.is_directory()) files.push_back(fs::relative(e.path(), dir_.path() / "out").string());
    }
    return files;
  }
  /// Runs `args`, expects exit code `code` and no file in out/.
  void expectFailureLeavesNothing(const std::string& args, int code) const {
    const CliRun r = runCli(args);
    EXPECT_EQ(r.exitCode, code) << args << "\n" << r.output;
    const std::vector<std::string> left = outputs();
    std::string names;
    for (const auto& f : left) names += f + " ";
    EXPECT_TRUE(left.empty()) << args << "\nleft behind: " << names;
  }

  voxnav::test::TempDir dir_;
};

}  // namespace

TEST_F(CliFailures, BuildBoxesWithASyntaxErrorWritesNothing) {
  const std::string script = write("bad.boxes", "grid(size = (1, 1, 1), voxel = 0.1)\nadd box((0, 0, 0), (1, 1)\n");
  expectFailureLeavesNothing("build boxes " + script + " -o " + out("m.nrrd"), 3);
}

TEST_F(CliFailures, BuildFloorplanWithAMissingImageWritesNeitherModelNorSurfaceNorCloud) {
  writePgm(in("slab.pgm"), 40, 30, [](int, int) { return 0; });
  const std::string plan = write("plan.json", R"({"scale": {"pixels_per_metre": 20},
  "slabs": [{"image": "slab.pgm", "elevation": 0.2, "thickness": 0.2}],
  "storeys": [{"walls": "missing.pgm", "slab": 0, "height": 2.5}]})");
  expectFailureLeavesNothing("build floorplan " + plan + " -o " + out("m.nrrd") + " --surface " + out("s.ply") + " --cloud " +
                                 out("c.pcd"),
                             3);
}

TEST_F(CliFailures, RenderOfABadModelOrRoutesFileOrIntoAMissingDirectoryWritesNothing) {
  const std::string model = room();
  const std::string junk = write("junk.nrrd", "NRRD0004\nthis is not a header\n");
  expectFailureLeavesNothing("render " + junk + " -o " + out("r.png"), 3);
  const std::string routes = write("bad.geojson", "{\"type\": \"Feature\"}");
  expectFailureLeavesNothing("render " + model + " --routes " + routes + " -o " + out("r.png"), 3);
  expectFailureLeavesNothing("render " + model + " --view sideways -o " + out("r.png"), 2);
  // An output whose folder cannot be made (a file is in the way): refused before rendering (exit 2
  // naming the option), nothing written. A missing folder is made (test_cli_hostile.cpp).
  write("afile", "");
  const CliRun r = runCli("render " + model + " --width 200 -o " + in("afile") + "/r.png");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("-o: cannot create the folder of"), std::string::npos) << r.output;
  EXPECT_TRUE(outputs().empty());
}

TEST_F(CliFailures, NavigateWithAnExitAwayFromTheFloorWritesNothing) {
  const std::string model = room();
  expectFailureLeavesNothing("navigate " + model + " --exit 1,1,1.8 --from 2,1,0.1 -o " + out("nav"), 2);
  expectFailureLeavesNothing("navigate " + model + " --exit 1,1 -o " + out("nav"), 2);
}

TEST_F(CliFailures, SimulateWithABadStationsFileWritesNothing) {
  const std::string model = room();
  const std::string bad = write("bad.csv", "name,x,y,z\na,1.5,1,1\nb,1,2,3,4\n");
  expectFailureLeavesNothing("simulate " + model + " --stations " + bad + " -o " + out("scans"), 3);
  const std::string inWall = write("wall.csv", "name,x,y,z\nwall,0.05,1,1\n");
  expectFailureLeavesNothing("simulate " + model + " --stations " + inWall + " -o " + out("scans"), 3);
}

TEST_F(CliFailures, CarveOfAJunkCloudWritesNothing) {
  const std::string junk = write("junk.pcd", "this is not a point cloud\n");
  expectFailureLeavesNothing("carve " + junk + " --voxel-size 0.1 -o " + out("c.nrrd"), 3);
}

TEST_F(CliFailures, RegisterOfJunkScansWritesNothing) {
  const std::string a = write("a.pcd", "this is not a point cloud\n");
  const std::string b = write("b.pcd", "nor is this\n");
  expectFailureLeavesNothing("register " + a + " " + b + " -o " + out("reg"), 3);
}

TEST_F(CliFailures, FloorplanWallsWithATruthOfAnotherSizeWritesNeitherWallsNorOverlay) {
  // The walls were written before the truth was read and found to differ in size (fixed in
  // cmd_floorplan.cpp: the truth is checked first).
  writePgm(in("d.pgm"), 60, 40, [](int c, int) { return c < 5 ? 0 : 255; });
  writePgm(in("truth.pgm"), 30, 20, [](int, int) { return 255; });
  expectFailureLeavesNothing("floorplan walls " + in("d.pgm") + " --pixels-per-metre 100 --truth " + in("truth.pgm") +
                                 " --overlay " + out("o.png") + " -o " + out("w.png"),
                             3);
  expectFailureLeavesNothing("floorplan walls " + in("missing.png") + " --pixels-per-metre 100 -o " + out("w.png"), 2);
  std::ofstream(in("junk.png"), std::ios::binary) << "not a png";
  expectFailureLeavesNothing("floorplan walls " + in("junk.png") + " --pixels-per-metre 100 -o " + out("w.png"), 3);
}

TEST_F(CliFailures, FloorplanMlstructOfAMissingOrBrokenPlanWritesNothing) {
  expectFailureLeavesNothing("floorplan mlstruct " + in("none.json") + " -o " + out("ml"), 2);  // checked by the parser
  const std::string plan = write("fp.json", R"({"floor": {"7": {"image": "missing.png", "scale": 100}}})");
  expectFailureLeavesNothing("floorplan mlstruct " + plan + " -o " + out("ml"), 3);
}

TEST_F(CliFailures, DemoWithABadOptionOrTooLittleMemoryWritesNothing) {
  expectFailureLeavesNothing("demo --dataset nonsense -o " + out("demo"), 2);
  expectFailureLeavesNothing("demo --downscale 2 -o " + out("demo"), 2);
  expectFailureLeavesNothing("--max-memory 1M demo -o " + out("demo"), 4);
}

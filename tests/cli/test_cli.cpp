#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <voxnav/io/nrrd.h>

namespace fs = std::filesystem;

namespace {

struct RunResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
  std::string stdoutOnly;
};

/// Runs the voxnav program with `args` (a shell-quoted string).
RunResult runVoxnav(const std::string& args, bool mergeStderr = true) {
  const std::string cmd = std::string(VOXNAV_EXE) + " " + args + (mergeStderr ? " 2>&1" : " 2>/dev/null");
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.stdoutOnly = mergeStderr ? "" : r.output;
  return r;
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
  EXPECT_EQ(j["dims"], nlohmann::json({20, 20, 10}));
  EXPECT_EQ(j["hard_voxels"].get<int>(), 20 * 20 + 1 * 20 * 9);
  EXPECT_EQ(j["command"], "build");
  const auto model = voxnav::io::readModel(path("room.nrrd"));
  EXPECT_EQ(model.grid.count(voxnav::kHard), 580u);
}

TEST_F(Cli, InfoReportsDimsAndHistogram) {
  const std::string script = write("room.boxes", kRoom);
  ASSERT_EQ(runVoxnav("-q build boxes " + script + " -o " + path("room.nrrd")).exitCode, 0);
  const RunResult r = runVoxnav("--json info " + path("room.nrrd"), false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(j["type"], "uint8");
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
  EXPECT_EQ(nlohmann::json::parse(r.stdoutOnly)["width"].get<int>(), 640);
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
  const RunResult r = runVoxnav("--json demo -o " + path("demo"), false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.stdoutOnly);
  EXPECT_EQ(j["dims"], nlohmann::json({208, 240, 98}));
  for (const auto& p : j["pictures"]) EXPECT_TRUE(fs::exists(path("demo/" + p.get<std::string>()))) << p;
  EXPECT_TRUE(fs::exists(path("demo/report.md")));
  EXPECT_TRUE(fs::exists(path("demo/apartment.nrrd")));
  EXPECT_TRUE(fs::exists(path("demo/apartment_hard.pcd")));
  EXPECT_TRUE(fs::exists(path("demo/apartment_surface.ply")));
}

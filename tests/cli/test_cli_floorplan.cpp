#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include <voxnav/io/nrrd.h>

#include "../common/pgm.h"
#include "../common/temp_dir.h"
#include "cli_runner.h"

using voxnav::test::runCli;
using voxnav::test::writePgm;
using voxnav::test::TempDir;

namespace {

/// One storey of 4 x 3 m at 20 px/m: a slab with a 2-step platform (grey 100 = 0.2 m) and
/// walls 0.2 m thick around it, 2.5 m high.
std::string writePlan(const TempDir& dir, const std::string& extra = "") {
  writePgm(dir.file("slab.pgm"), 80, 60, [](int c, int r) { return c >= 50 && c < 70 && r >= 20 && r < 40 ? 100 : 0; });
  writePgm(dir.file("walls.pgm"), 80, 60, [](int c, int r) { return c < 4 || c >= 76 || r < 4 || r >= 56 ? 0 : 255; });
  std::ofstream(dir.file("plan.json")) << R"({"scale": {"pixels_per_metre": 20}, )" << extra
                                       << R"("slabs": [{"image": "slab.pgm", "elevation": 0.2, "thickness": 0.2, "steps": {"100": 0.2}}],
  "storeys": [{"walls": "walls.pgm", "slab": 0, "height": 2.5}]})";
  return dir.file("plan.json");
}

}  // namespace

TEST(CliFloorplan, BuildsAModelWithTheSummaryOfItsGeometry) {
  TempDir dir;
  const std::string plan = writePlan(dir);
  const auto r = runCli("--json build floorplan " + plan + " -o " + dir.file("m.nrrd") + " --surface " + dir.file("s.ply") +
                            " --cloud " + dir.file("c.pcd"),
                        true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({80, 60, 54}));  // z: 0.0 .. 0.2 + 2.5 m at 5 cm
  EXPECT_DOUBLE_EQ(j["grid"]["voxel_size_m"].get<double>(), 0.05);
  // Slab 80 x 60 x 4, the platform 20 x 20 x 4 more, walls (80*60 - 72*52) columns x 50 above the slab.
  EXPECT_EQ(j["hard_voxels"], 80 * 60 * 4 + 20 * 20 * 4 + (80 * 60 - 72 * 52) * 50);
  EXPECT_EQ(j["step_columns"], 400);
  for (const char* k : {"read", "build", "write", "total"}) EXPECT_TRUE(j["seconds"].contains(k)) << k;
  const auto model = voxnav::io::readModel(dir.file("m.nrrd"));
  EXPECT_EQ(model.grid.count(1), j["hard_voxels"].get<std::size_t>());
  EXPECT_TRUE(std::filesystem::exists(dir.file("s.ply")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("c.pcd")));
}

TEST(CliFloorplan, DownscaleOptionOverridesTheConfig) {
  TempDir dir;
  const auto r = runCli("--json build floorplan " + writePlan(dir, R"("downscale": 1, )") + " --downscale 2 -o " + dir.file("m.nrrd"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({40, 30, 27}));
  EXPECT_DOUBLE_EQ(j["grid"]["voxel_size_m"].get<double>(), 0.1);
}

TEST(CliFloorplan, BadConfigsAndImagesAreExitCode3NamingTheFile) {
  TempDir dir;
  const std::string plan = writePlan(dir, R"("downscale": 0, )");
  auto r = runCli("build floorplan " + plan + " -o " + dir.file("m.nrrd"));
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.output.find(plan + ": downscale: expected an integer >= 1"), std::string::npos) << r.output;
  writePlan(dir);
  writePgm(dir.file("slab.pgm"), 80, 60, [](int c, int row) { return c == 7 && row == 9 ? 50 : 0; });
  r = runCli("build floorplan " + plan + " -o " + dir.file("m.nrrd"));
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.output.find(dir.file("slab.pgm") + ": grey level 50 at pixel (column 7, row 9)"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.nrrd")));
  EXPECT_EQ(runCli("build floorplan " + plan + " -o " + plan).exitCode, 2);  // the output would overwrite the input
}

TEST(CliFloorplan, WallsCommandKeepsThickStrokesAndScoresAgainstATruth) {
  TempDir dir;
  // A drawing at 100 px/m: a 20 px wall stroke and a 1 px dimension line 0.6 m below it (farther
  // than the thickest wall, so the measured closing does not take the two for a wall's outlines).
  writePgm(dir.file("d.pgm"), 200, 120, [](int c, int r) { return (r >= 20 && r < 40 && c >= 10 && c < 190) || (r == 100 && c >= 10) ? 0 : 255; });
  writePgm(dir.file("t.pgm"), 200, 120, [](int c, int r) { return r >= 20 && r < 40 && c >= 10 && c < 190 ? 0 : 255; });
  // One straight stroke encloses no room: --force writes it anyway (the plausibility check is tested below).
  const auto r = runCli("--json floorplan walls " + dir.file("d.pgm") + " --pixels-per-metre 100 --min-wall-thickness 0.1 --force -o " +
                            dir.file("w.png") + " --truth " + dir.file("t.pgm") + " --overlay " + dir.file("o.png"),
                        true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["score"]["false_positive_pixels"], 0);
  EXPECT_GT(j["score"]["iou"].get<double>(), 0.99);  // only the stroke's four corners are rounded off
  EXPECT_TRUE(std::filesystem::exists(dir.file("o.png")));
  EXPECT_EQ(runCli("floorplan walls " + dir.file("d.pgm") + " -o " + dir.file("w2.png")).exitCode, 2);  // no scale
}

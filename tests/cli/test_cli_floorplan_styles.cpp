// `voxnav floorplan` with its defaults on drawings made in the tests (tests/common/plan_drawing.h):
// the ink found without --colour, every floor of an fp.json with --stack, a missing drawing, a
// blank drawing refused, and the scale given two ways.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>

#include "../common/plan_drawing.h"
#include "../common/temp_dir.h"
#include "../common/text_files.h"
#include "cli_runner.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

/// An MLStructFP-style fp.json for `drawings` (floor ids 1, 2, ...): each drawing's walls as rects
/// and the flat's outline as the slab, in the dataset's frame (pixel (c, r) = world (c / S, -r / S)).
std::string writeFpJson(const TempDir& dir, const std::vector<voxnav::test::PlanDrawing>& drawings,
                        const std::vector<std::string>& images) {
  nlohmann::json floors = nlohmann::json::object(), rects = nlohmann::json::object(), slabs = nlohmann::json::object();
  int id = 0;
  for (std::size_t f = 0; f < drawings.size(); ++f) {
    const auto& d = drawings[f];
    const std::string floorId = std::to_string(f + 1);
    floors[floorId] = {{"image", images[f]}, {"scale", d.pixelsPerMetre}};
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (const auto& w : d.walls) {
      nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array();
      for (const auto& p : w) {
        xs.push_back(p.x());
        ys.push_back(p.y() - d.topLeft.y());  // our frame has y = H at the top row; the dataset's 0
        xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
        ymin = std::min(ymin, p.y() - d.topLeft.y()), ymax = std::max(ymax, p.y() - d.topLeft.y());
      }
      rects[std::to_string(++id)] = {{"floorID", f + 1}, {"x", xs}, {"y", ys}};
    }
    slabs[std::to_string(++id)] = {{"floorID", f + 1}, {"x", {xmin, xmax, xmax, xmin}}, {"y", {ymin, ymin, ymax, ymax}}};
  }
  const std::string path = dir.file("fp.json");
  voxnav::test::writeText(path, nlohmann::json{{"floor", floors}, {"rect", rects}, {"slab", slabs}}.dump());
  return path;
}

}  // namespace

TEST(CliFloorplanStyles, EveryFloorOfAnFpJsonWithTheInkFoundAndStackedIntoOneModel) {
  TempDir dir;
  const auto styles = voxnav::test::planStyles();
  const voxnav::test::PlanDrawing ground = voxnav::test::drawPlan(styles[1]);  // cyan outlines
  voxnav::test::PlanStyle upper = styles[1];
  upper.wall = {0, 160, 0};  // the upper floor drawn in green: another colour, the same walls
  const voxnav::test::PlanDrawing first = voxnav::test::drawPlan(upper);
  voxnav::io::writePng(dir.file("ground.png"), ground.image);
  voxnav::io::writePng(dir.file("first.png"), first.image);
  const std::string fp = writeFpJson(dir, {ground, first}, {"ground.png", "first.png"});
  auto r = runCli("--json floorplan mlstruct " + fp + " --stack -o " + dir.file("out"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["floors"].size(), 2u);
  for (const auto& f : j["floors"]) {
    EXPECT_GE(f["score"]["iou"].get<double>(), 0.7) << f.dump();
    EXPECT_EQ(f["ink"]["chosen_by"], "drawing");
    EXPECT_TRUE(std::filesystem::exists(f["config"].get<std::string>()));
  }
  EXPECT_EQ(j["floors"][0]["ink"]["colours"][0], "#00ffff");
  EXPECT_EQ(j["floors"][1]["ink"]["colours"][0], "#00a000");
  EXPECT_GE(j["mean_iou"].get<double>(), 0.7);
  // The stacked config builds one model of two storeys: slabs at 0 and 2.8 m, walls 2.6 m high.
  const std::string stacked = j["stack"]["config"].get<std::string>();
  r = runCli("--json build floorplan " + stacked + " -o " + dir.file("house.nrrd"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto b = nlohmann::json::parse(r.output);
  EXPECT_EQ(b["storeys"].size(), 2u);
  EXPECT_NEAR(b["grid"]["dims"][2].get<int>() * b["grid"]["voxel_size_m"].get<double>(), 2 * 2.8, 0.21);
  // One floor only.
  r = runCli("--json floorplan mlstruct " + fp + " --floor 2 -o " + dir.file("two"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["floors"][0]["floor"], "2");
  EXPECT_EQ(runCli("floorplan mlstruct " + fp + " --floor 7 -o " + dir.file("seven")).exitCode, 3);
}

TEST(CliFloorplanStyles, AMissingDrawingIsNamedAndABlankOneRefused) {
  TempDir dir;
  const voxnav::test::PlanDrawing d = voxnav::test::drawPlan(voxnav::test::planStyles()[0]);
  const std::string fp = writeFpJson(dir, {d}, {"nowhere.png"});
  auto r = runCli("floorplan mlstruct " + fp + " -o " + dir.file("out"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("nowhere.png"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
  // A blank drawing: no ink; refused with what was found and what to try, unless --force.
  voxnav::io::writePng(dir.file("blank.png"), voxnav::Image(600, 400, voxnav::Rgb{255, 255, 255}));
  r = runCli("floorplan walls " + dir.file("blank.png") + " --pixels-per-metre 50 -o " + dir.file("w.png"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("--colour"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("w.png")));
  EXPECT_EQ(runCli("floorplan walls " + dir.file("blank.png") + " --pixels-per-metre 50 --force -o " + dir.file("w.png")).exitCode, 0);
}

TEST(CliFloorplanStyles, TheScaleGivenTwoWaysGivesTheSameWalls) {
  TempDir dir;
  const voxnav::test::PlanDrawing d = voxnav::test::drawPlan(voxnav::test::planStyles()[3]);  // 80 px/m
  voxnav::io::writePng(dir.file("d.png"), d.image);
  ASSERT_EQ(runCli("-q floorplan walls " + dir.file("d.png") + " --scale 80 -o " + dir.file("a.png")).exitCode, 0);
  // Two pixels 800 apart along a diagonal (480, 640: 3-4-5), 10 m apart.
  ASSERT_EQ(runCli("-q floorplan walls " + dir.file("d.png") + " --reference 100,50,580,690,10 -o " + dir.file("b.png")).exitCode, 0);
  EXPECT_EQ(voxnav::test::readText(dir.file("a.png")), voxnav::test::readText(dir.file("b.png")));
  EXPECT_EQ(runCli("floorplan walls " + dir.file("d.png") + " --reference 1,2,3 -o " + dir.file("c.png")).exitCode, 2);
}

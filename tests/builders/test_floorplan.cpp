#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include <voxnav/builders/floorplan.h>
#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/navigable_space.h>

#include "../common/temp_dir.h"

using namespace voxnav;
using voxnav::test::TempDir;

namespace {

/// Fills pixels [c0, c1) x [r0, r1) (columns, rows; row 0 = north edge) with v.
void fill(GreyImage& im, int c0, int r0, int c1, int r1, std::uint8_t v) {
  for (int r = std::max(0, r0); r < std::min(im.height, r1); ++r)
    for (int c = std::max(0, c0); c < std::min(im.width, c1); ++c) im.at(c, r) = v;
}
/// The same with a rectangle in metres of the plan (x east, y north) at 20 px/m on a 120-row image.
constexpr double kPpm = 20.0;  // 5 cm pixels: the pedestrian's kernel is the paper's
constexpr int kCols = 200, kRows = 120;  // 10 m x 6 m
void fillM(GreyImage& im, double x0, double y0, double x1, double y1, std::uint8_t v) {
  fill(im, static_cast<int>(std::lround(x0 * kPpm)), kRows - static_cast<int>(std::lround(y1 * kPpm)),
       static_cast<int>(std::lround(x1 * kPpm)), kRows - static_cast<int>(std::lround(y0 * kPpm)), v);
}

// The toy plan: two storeys of 10 x 6 m. Slab 0 top at 0.2 m (0.2 thick), slab 1 top at 3.2 m
// (0.2 thick). A straight stair of 14 steps of 0.20 m rise and 0.30 m tread climbs along +x from
// x = 2.0 m at y 1.0-2.2 m; its 15th rise (0.20 m) is onto slab 1, which is open above the run.
// An elevator hole of 1 x 1 m at x 8-9, y 4-5 goes through both slabs.
constexpr int kSteps = 14;
std::uint8_t stepLevel(int k) { return static_cast<std::uint8_t>(16 * k); }  // k = 1..14

struct ToyPlan {
  GreyImage slab0{kCols, kRows, 0}, slab1{kCols, kRows, 0}, walls0{kCols, kRows, 255}, walls1{kCols, kRows, 255};
  explicit ToyPlan(bool stairs = true) {
    for (int k = 1; k <= kSteps && stairs; ++k) fillM(slab0, 2.0 + 0.3 * (k - 1), 1.0, 2.0 + 0.3 * k, 2.2, stepLevel(k));
    fillM(slab1, 2.0, 1.0, 2.0 + 0.3 * kSteps, 2.2, 255);  // the stair opening
    for (GreyImage* s : {&slab0, &slab1}) fillM(*s, 8.0, 4.0, 9.0, 5.0, 255);  // elevator hole
    for (GreyImage* w : {&walls0, &walls1}) {  // outer walls 0.2 m
      fillM(*w, 0, 0, 10, 0.2, 0);
      fillM(*w, 0, 5.8, 10, 6, 0);
      fillM(*w, 0, 0, 0.2, 6, 0);
      fillM(*w, 9.8, 0, 10, 6, 0);
    }
    fillM(walls0, 7.0, 0.2, 7.1, 5.8, 0);  // storey 0: a room to the east with a 1 m door
    fillM(walls0, 7.0, 2.5, 7.1, 3.5, 255);
    fillM(walls1, 0.2, 3.5, 6.0, 3.6, 0);  // storey 1: a wall along y = 3.5 m with a door
    fillM(walls1, 3.0, 3.5, 4.0, 3.6, 255);
  }
  std::string json(int downscale = 1) const {
    std::string steps;
    for (int k = 1; k <= kSteps; ++k) {
      steps += (k > 1 ? ", " : "") + std::string("\"") + std::to_string(stepLevel(k)) + "\": " + std::to_string(0.2 * k);
    }
    return "{ \"name\": \"toy\", \"scale\": {\"pixels_per_metre\": 20}, \"downscale\": " + std::to_string(downscale) +
           ",\n  // two storeys\n  \"slabs\": [ {\"image\": \"slab0.png\", \"elevation\": 0.2, \"thickness\": 0.2, \"steps\": {" + steps +
           "}},\n             {\"image\": \"slab1.png\", \"elevation\": 3.2, \"thickness\": 0.2} ],\n"
           "  \"storeys\": [ {\"walls\": \"walls0.png\", \"slab\": 0, \"height\": 2.8},\n"
           "               {\"walls\": \"walls1.png\", \"slab\": 1, \"height\": 2.6} ],\n  \"roof\": {\"slab\": 1} }\n";
  }
  /// Writes the images and the config into dir; returns the config's path.
  std::string write(const TempDir& dir, int downscale = 1) const {
    io::writePng(dir.file("slab0.png"), slab0);
    io::writePng(dir.file("slab1.png"), slab1);
    io::writePng(dir.file("walls0.png"), walls0);
    io::writePng(dir.file("walls1.png"), walls1);
    std::ofstream(dir.file("toy.json")) << json(downscale);
    return dir.file("toy.json");
  }
};

VoxelModel buildToy(const TempDir& dir, const ToyPlan& plan = ToyPlan(), int downscale = 1) {
  FloorplanBuilder b;
  b.setInputFile(plan.write(dir, downscale), io::tryReadTextFile);
  b.setImageReader(io::readGreyImage);
  VoxelModel m;
  b.compute(m);
  return m;
}

/// The first z where column (x, y) changes from `from`, starting at z0.
int runEnd(const VoxelModel& m, int x, int y, int z0) {
  const std::uint8_t v = m.at(x, y, z0);
  int z = z0;
  while (z < m.dims().z() && m.at(x, y, z) == v) ++z;
  return z;
}

/// The voxel column of plan point (x, y) m at 5 cm voxels.
int vx(double x) { return static_cast<int>(std::floor(x / 0.05)); }

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST(FloorplanBuilder, GridFollowsTheImagesAndTheHighestWall) {
  TempDir dir;
  const VoxelModel m = buildToy(dir);
  // 200 x 120 pixels at 5 cm; z from the lowest slab bottom (0.0 m) to the storey-1 wall top
  // 3.2 + 2.6 = 5.8 m = 116 voxels.
  EXPECT_EQ(m.dims(), Eigen::Vector3i(200, 120, 116));
  EXPECT_DOUBLE_EQ(m.geometry().voxelSize, 0.05);
  EXPECT_EQ(m.geometry().origin, Eigen::Vector3d(0, 0, 0));
}

TEST(FloorplanBuilder, SlabsHaveTheirElevationAndThickness) {
  TempDir dir;
  const VoxelModel m = buildToy(dir);
  const int x = vx(5.0), y = vx(4.5);  // a room on both storeys
  EXPECT_EQ(m.at(x, y, 0), kHard);
  EXPECT_EQ(runEnd(m, x, y, 0), 4);   // slab 0: 0.0-0.2 m
  EXPECT_EQ(runEnd(m, x, y, 4), 60);  // air up to slab 1's bottom, 3.0 m
  EXPECT_EQ(m.at(x, y, 60), kHard);
  EXPECT_EQ(runEnd(m, x, y, 60), 64);  // slab 1: 3.0-3.2 m
  EXPECT_EQ(runEnd(m, x, y, 64), 116);  // air to the top
}

TEST(FloorplanBuilder, WallsRiseFromTheirSlabToTheirHeight) {
  TempDir dir;
  const VoxelModel m = buildToy(dir);
  // The outer wall: storey 0's wall (slab 0 bottom to 0.2 + 2.8 m), slab 1, storey 1's wall
  // (from slab 1's bottom to 3.2 + 2.6 m): hard from z 0 to the top.
  EXPECT_EQ(runEnd(m, vx(0.1), vx(3.0), 0), 116);
  // Storey 0's east wall (x 7.0-7.1 m) stops under slab 1 (z 60); above slab 1 it is air.
  EXPECT_EQ(runEnd(m, vx(7.05), vx(1.0), 0), 64);
  EXPECT_EQ(m.at(vx(7.05), vx(1.0), 64), kAir);
  // Storey 1's wall along y = 3.5 m stands on slab 1: air in storey 0, hard 3.0-5.8 m.
  EXPECT_EQ(runEnd(m, vx(1.0), vx(3.55), 4), 60);
  EXPECT_EQ(runEnd(m, vx(1.0), vx(3.55), 60), 116);
  // The door in it: slab 1 only.
  EXPECT_EQ(runEnd(m, vx(3.5), vx(3.55), 60), 64);
}

TEST(FloorplanBuilder, StairStepsTakeTheirHeightsFromTheGreyLevels) {
  TempDir dir;
  const VoxelModel m = buildToy(dir);
  FloorplanBuildReport r;
  for (int k = 1; k <= kSteps; ++k) {
    // Step k's top: 0.2 + 0.2 k m = voxel boundary 4 + 4 k.
    const int x = vx(2.0 + 0.3 * (k - 1) + 0.15), y = vx(1.6);
    EXPECT_EQ(runEnd(m, x, y, 0), 4 + 4 * k) << "step " << k;
  }
  // 14 steps of 6 x 24 voxels.
  FloorplanBuilder b;
  b.setInputFile(dir.file("toy.json"), io::tryReadTextFile);
  b.setImageReader(io::readGreyImage);
  VoxelModel again;
  b.compute(again);
  EXPECT_EQ(b.report().stepColumns, 14u * 6u * 24u);
  EXPECT_EQ(b.report().hardVoxels, again.count(kHard));
}

TEST(FloorplanBuilder, StairsJoinTheStoreysAndTheElevatorHoleHasNoFloor) {
  TempDir dir;
  auto model = std::make_shared<VoxelModel>(buildToy(dir));
  NavigableSpace nav;
  nav.setInputGrid(model);
  NavigableSpaceResult r;
  nav.compute(r);
  // The largest component holds both storeys' floors (slab tops: voxels z 3 and 63) and the
  // steps: storey 2 is reached from storey 1 through the stairs.
  EXPECT_TRUE(r.isFloor(vx(5.0), vx(4.5), 3));
  EXPECT_TRUE(r.isFloor(vx(5.0), vx(4.5), 63));
  EXPECT_TRUE(r.isFloor(vx(1.0), vx(5.0), 63));  // behind storey 1's wall, through its door
  for (int k = 1; k <= kSteps; ++k) EXPECT_TRUE(r.isFloor(vx(2.15 + 0.3 * (k - 1)), vx(1.6), 3 + 4 * k)) << "step " << k;
  // No floor voxel over the elevator hole (x 8-9, y 4-5 m), at any height.
  std::size_t overHole = 0;
  for (const Eigen::Vector3i& v : r.floor()) overHole += v.x() >= vx(8.0) && v.x() < vx(9.0) && v.y() >= vx(4.0) && v.y() < vx(5.0);
  EXPECT_EQ(overHole, 0u);

  // Without the steps, the storeys are separate: the larger one (storey 1) is kept alone.
  TempDir dir2;
  auto flat = std::make_shared<VoxelModel>(buildToy(dir2, ToyPlan(false)));
  NavigableSpace nav2;
  nav2.setInputGrid(flat);
  NavigableSpaceResult r2;
  nav2.compute(r2);
  EXPECT_GE(r2.components.size(), 2u);
  EXPECT_NE(r2.isFloor(vx(5.0), vx(4.5), 3), r2.isFloor(vx(5.0), vx(4.5), 63));
}

TEST(FloorplanBuilder, DownscalingKeepsAOnePixelWallOneVoxelThick) {
  GreyImage slab(30, 30, 0), walls(30, 30, 255);
  fill(walls, 13, 0, 14, 30, 0);  // one pixel wide, in the 5th block of 3 pixels
  std::map<std::string, GreyImage> images = {{"s.png", slab}, {"w.png", walls}};
  FloorplanConfig c;
  c.pixelsPerMetre = 20;
  c.downscale = 3;
  c.slabs = {{"s.png", 0.15, 0.15, {}}};
  c.storeys = {{"w.png", 0, 1.5}};
  FloorplanBuilder b;
  b.setConfig(c);
  b.setImageReader([&](const std::string& p) { return images.at(p); });
  VoxelModel m;
  b.compute(m);
  ASSERT_EQ(m.dims(), Eigen::Vector3i(10, 10, 11));  // 15 cm voxels; walls up to 0.15 + 1.5 m = 11 voxels
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) EXPECT_EQ(m.at(x, y, 5), x == 4 ? kHard : kAir) << x << "," << y;
  }
}

TEST(FloorplanBuilder, ASlabVoxelNeedsMoreThanHalfOfItsPixels) {
  // Blocks of 3 x 3 pixels: the first with 5 black pixels is slab, the second with 4 is not.
  GreyImage slab(6, 3, 255);
  fill(slab, 0, 0, 3, 1, 0);
  fill(slab, 0, 1, 2, 2, 0);  // 5 black in block 0
  fill(slab, 3, 0, 6, 1, 0);
  fill(slab, 3, 1, 4, 2, 0);  // 4 black in block 1
  FloorplanConfig c;
  c.pixelsPerMetre = 10;
  c.downscale = 3;
  c.slabs = {{"s.png", 0.3, 0.3, {}}};
  const VoxelModel m = buildFloorplanModel(c, [&](const std::string&) { return slab; });
  ASSERT_EQ(m.dims(), Eigen::Vector3i(2, 1, 1));
  EXPECT_EQ(m.at(0, 0, 0), kHard);
  EXPECT_EQ(m.at(1, 0, 0), kAir);
}

TEST(FloorplanConfig, ThePapersTwentyPixelsPerFootReducedByThreeGive4point55CentimetreVoxels) {
  TempDir dir;
  io::writePng(dir.file("s.png"), GreyImage(300, 150, 0));
  std::ofstream(dir.file("p.json")) << R"({"scale": {"pixels_per_foot": 20}, "downscale": 3,
    "slabs": [{"image": "s.png", "elevation": 0, "thickness": 0.3}]})";
  const FloorplanConfig c = readFloorplanConfig(dir.file("p.json"), io::tryReadTextFile);
  EXPECT_NEAR(c.pixelsPerMetre, 20 / 0.3048, 1e-9);
  EXPECT_NEAR(c.voxelSize(), 0.04572, 1e-12);  // 0.3048 / 20 * 3
  const VoxelModel m = buildFloorplanModel(c, io::readGreyImage);
  EXPECT_EQ(m.dims(), Eigen::Vector3i(100, 50, 7));  // 0.30 m / 4.572 cm = 6.56 -> 7 voxels
  EXPECT_NEAR(m.geometry().origin.z(), -0.3, 1e-12);
}

TEST(FloorplanConfig, ResolvesPathsAndReadsEveryKey) {
  TempDir dir;
  const ToyPlan plan;
  const FloorplanConfig c = readFloorplanConfig(plan.write(dir, 2), io::tryReadTextFile);
  EXPECT_EQ(c.name, "toy");
  EXPECT_EQ(c.downscale, 2);
  ASSERT_EQ(c.slabs.size(), 2u);
  EXPECT_EQ(c.slabs[0].image, dir.file("slab0.png"));
  EXPECT_EQ(c.slabs[0].steps.size(), 14u);
  EXPECT_NEAR(c.slabs[0].steps.at(32), 0.4, 1e-12);
  EXPECT_EQ(c.storeys[1].walls, dir.file("walls1.png"));
  EXPECT_EQ(c.roofSlab, 1);
}

// ---- bad inputs, each with its message --------------------------------------------------------

namespace {
std::string configError(const std::string& json) {
  TempDir dir;
  std::ofstream(dir.file("office.json")) << json;
  try {
    (void)readFloorplanConfig(dir.file("office.json"), io::tryReadTextFile);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("office.json"));
    return e.message();
  }
  return "(no InputError)";
}
const char* kSlab = R"({"image": "s.png", "elevation": 0, "thickness": 0.3})";
}  // namespace

TEST(FloorplanConfig, BadValuesNameTheKeyPath) {
  const std::string slabs = std::string("[") + kSlab + ", " + kSlab + ", " + kSlab + "]";
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "slabs": [)" + std::string(kSlab) + ", " + kSlab +
                        R"(, {"image": "s.png", "elevation": 3, "thickness": -0.3}]})"),
            "slabs[2].thickness: expected a positive number");
  EXPECT_EQ(configError(R"({"slabs": )" + slabs + "}"),
            "scale: missing (required): give {\"pixels_per_metre\": S} or {\"pixels_per_foot\": S}");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20, "pixels_per_foot": 6}, "slabs": )" + slabs + "}"),
            "scale: give exactly one of pixels_per_metre and pixels_per_foot, not both");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "downscale": 0, "slabs": )" + slabs + "}"),
            "downscale: expected an integer >= 1");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "downscale": 2.5, "slabs": )" + slabs + "}"),
            "downscale: expected an integer >= 1");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "slabs": )" + slabs +
                        R"(, "storeys": [{"walls": "w.png", "slab": 3, "height": 2.6}]})"),
            "storeys[0].slab: slab 3 does not exist (the config has 3 slabs, 0..2)");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "slabs": [{"image": "s.png", "elevation": 0, "thickness": 0.3,
            "steps": {"0": 0.2}}]})"),
            "slabs[0].steps.\"0\": expected a grey level 1..254 as the key (0 is the slab, 255 is nothing)");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "slabs": [{"image": "s.png", "elevation": 0, "thicknes": 0.3}]})"),
            "slabs[0].thicknes: unknown key (expected one of: elevation, image, steps, thickness)");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "slabs": []})"), "slabs: expected a non-empty array of slabs");
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 20}, "slabs": )" + slabs + R"(, "roof": {"slab": 7}})"),
            "roof.slab: slab 7 does not exist");
  EXPECT_NE(configError("{\"scale\": \n").find("invalid JSON: parse error at line 2"), std::string::npos);
  // A number beyond a double (found by fuzz_floorplan_config: nlohmann's out_of_range escaped, exit 1).
  EXPECT_EQ(configError(R"({"scale": {"pixels_per_metre": 1e400}})"), "invalid JSON: number overflow parsing '1e400'");
}

TEST(FloorplanBuilder, ImagesOfDifferentSizesAreRefusedNamingBothFiles) {
  TempDir dir;
  ToyPlan plan;
  const std::string config = plan.write(dir);
  io::writePng(dir.file("walls1.png"), GreyImage(201, 120, 255));
  const std::string m = messageOf([&] { (void)buildFloorplanModel(readFloorplanConfig(config, io::tryReadTextFile), io::readGreyImage); });
  EXPECT_EQ(m, dir.file("walls1.png") + ": is 201 x 120 pixels but " + dir.file("slab0.png") +
                   " is 200 x 120 pixels; all images of a plan must have the same size");
}

TEST(FloorplanBuilder, MissingAndUnreadableImagesAreInputErrorsNamingTheFile) {
  TempDir dir;
  ToyPlan plan;
  const std::string config = plan.write(dir);
  std::filesystem::remove(dir.file("walls0.png"));
  EXPECT_EQ(messageOf([&] { (void)buildFloorplanModel(readFloorplanConfig(config, io::tryReadTextFile), io::readGreyImage); }),
            dir.file("walls0.png") + ": cannot open the image: no such file");
  std::ofstream(dir.file("walls0.png")) << "not a png";
  EXPECT_EQ(messageOf([&] { (void)buildFloorplanModel(readFloorplanConfig(config, io::tryReadTextFile), io::readGreyImage); }),
            dir.file("walls0.png") + ": cannot read the image (not an image format OpenCV reads, or damaged)");
  EXPECT_THROW((void)buildFloorplanModel(readFloorplanConfig(config, io::tryReadTextFile), io::readGreyImage), InputError);
  EXPECT_EQ(messageOf([&] { (void)readFloorplanConfig(dir.file("nothing.json"), io::tryReadTextFile); }),
            dir.file("nothing.json") + ": cannot open the floor plan config");
}

TEST(FloorplanBuilder, AnUnmappedGreyLevelNamesTheLevelTheFileAndAPixel) {
  TempDir dir;
  ToyPlan plan;
  plan.slab1.at(5, 7) = 100;
  plan.slab1.at(6, 7) = 100;
  const std::string config = plan.write(dir);
  EXPECT_EQ(messageOf([&] { (void)buildFloorplanModel(readFloorplanConfig(config, io::tryReadTextFile), io::readGreyImage); }),
            dir.file("slab1.png") + ": grey level 100 at pixel (column 5, row 7) is not mapped by slabs[1].steps in " + config +
                " (2 pixels have it; mapped levels: none; 0 is the slab, 255 is nothing)");
}

TEST(FloorplanBuilder, MisuseNamesTheClassAndTheBudgetIsCheckedFirst) {
  FloorplanBuilder b;
  VoxelModel m;
  EXPECT_EQ(messageOf([&] { b.compute(m); }), "FloorplanBuilder: no config; call setInputFile() or setConfig() first");
  // The downscale is checked when compute() starts: BadParameterNamesClassAndParameter.
  // The toy plan needs 200 * 120 * 116 bytes = 2.78 MB: refused under a 1 MB budget.
  TempDir dir;
  const std::string config = ToyPlan().write(dir);
  setMemoryLimit(1 << 20);
  EXPECT_THROW((void)buildFloorplanModel(readFloorplanConfig(config, io::tryReadTextFile), io::readGreyImage), MemoryLimitError);
  setMemoryLimit(0);
}

TEST(FloorplanBuilder, DownscaleOverrideChangesTheVoxelSize) {
  TempDir dir;
  FloorplanBuilder b;
  b.setInputFile(ToyPlan().write(dir), io::tryReadTextFile);
  b.setImageReader(io::readGreyImage);
  b.setDownscale(4);
  VoxelModel m;
  b.compute(m);
  EXPECT_DOUBLE_EQ(m.geometry().voxelSize, 0.2);
  EXPECT_EQ(m.dims(), Eigen::Vector3i(50, 30, 29));  // 5.8 m / 0.2 m
  EXPECT_EQ(b.config().downscale, 4);
}

TEST(FloorplanBuilder, BadParameterNamesClassAndParameter) {
  TempDir dir;
  const std::string config = ToyPlan().write(dir);
  FloorplanBuilder b;
  b.setInputFile(config, io::tryReadTextFile);
  b.setImageReader(io::readGreyImage);
  b.setDownscale(0);
  VoxelModel m;
  EXPECT_EQ(messageOf([&] { b.compute(m); }),
            "FloorplanBuilder: parameter 'downscale' must be >= 1 image pixels per voxel, got 0");
  b.setInputFile("", io::tryReadTextFile);
  EXPECT_EQ(messageOf([&] { b.compute(m); }), "FloorplanBuilder: parameter 'path' (of setInputFile) is empty: give the config file");
}

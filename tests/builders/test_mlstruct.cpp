#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

#include <voxnav/builders/wall_extraction.h>
#include <voxnav/core/errors.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>

using namespace voxnav;

namespace {
const std::string kDir = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/floorplans/mlstruct";
}  // namespace

// The real CAD plan of docs/floorplans.md: a 9500 x 6714 RGBA drawing at 188.445 px/m, walls drawn
// as green outlines, 80 wall rectangles of 0.16 m as ground truth. The options are the building
// defaults (buildingWallOptions: reduced by 2 to 94.2 px/m, the closing measured from the ink)
// and the ink is chosen from the drawing, as `voxnav floorplan mlstruct` does with no option.
// Measured: green chosen, outline spacing 0.170 m, IoU 0.760, precision 0.895, recall 0.834.
TEST(Mlstruct, DefaultsFindTheWallInkAndMatchTheWallRectangles) {
  if (!std::filesystem::exists(kDir + "/fp.json")) {
    GTEST_SKIP() << "the MLStructFP plan is not here (" << kDir << "): /work/shared is not mounted";
  }
  const MlstructPlan plan = readMlstructPlan(kDir + "/fp.json", io::tryReadTextFile);
  ASSERT_EQ(plan.walls.size(), 80u);
  ASSERT_EQ(plan.slabs.size(), 1u);
  EXPECT_EQ(plan.floorId, "302");
  EXPECT_DOUBLE_EQ(plan.pixelsPerMetre, 188.445);
  const Image drawing = io::readImage(plan.image);
  WallExtractionOptions o = buildingWallOptions(plan.pixelsPerMetre);
  const InkChoice ink = chooseWallInks(drawing, plan.pixelsPerMetre, o);
  ASSERT_EQ(ink.colours.size(), 1u) << ink.why;
  EXPECT_EQ(ink.colours[0], (Rgb{0, 255, 0})) << ink.why;
  o.colours = ink.colours;
  WallExtractionReport rep;
  const GreyImage walls = extractWalls(drawing, plan.pixelsPerMetre, o, &rep);
  EXPECT_EQ(walls.width, 4750);
  EXPECT_EQ(walls.height, 3357);
  EXPECT_NEAR(rep.outlineSpacing, 0.17, 0.03);  // the walls are 0.16 m: outlines 2 px wide, their centres ~0.17 m apart
  const GreyImage truth = rasterizePolygons(plan.walls, walls.width, walls.height, rep.pixelsPerMetre);
  const WallScore s = scoreWalls(walls, truth);
  EXPECT_GE(s.iou, 0.75);
  EXPECT_GT(s.precision, 0.85);
  EXPECT_GT(s.recall, 0.80);
  EXPECT_TRUE(judgeWalls(walls, rep.pixelsPerMetre, inkBoundingBox(drawing, o.reduce)).plausible);
  // The truth's area: 80 rectangles of 0.16 m, 210.6 m of wall in all: 33.7 m^2 less overlaps.
  const double truthArea = static_cast<double>(s.truePositive + s.falseNegative) / (rep.pixelsPerMetre * rep.pixelsPerMetre);
  EXPECT_GT(truthArea, 30.0);
  EXPECT_LT(truthArea, 33.75);
}

TEST(Mlstruct, ANumberBeyondADoubleIsBadInputNamingTheFile) {
  // Found by fuzz_mlstruct: nlohmann's out_of_range.406 escaped the reader (exit 1).
  const TextReader reader = [](const std::string&) -> std::optional<std::string> {
    return std::string(R"({"floor": {"1": {"scale": 1e400}}})");
  };
  try {
    (void)readMlstructPlans("fp.json", reader);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "fp.json");
    EXPECT_NE(e.message().find("invalid JSON: [json.exception.out_of_range.406] number overflow parsing '1e400'"), std::string::npos)
        << e.what();
  }
}

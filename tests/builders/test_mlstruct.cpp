#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <voxnav/builders/wall_extraction.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>

using namespace voxnav;

namespace {
const std::string kDir = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/floorplans/mlstruct";
}  // namespace

// The real CAD plan of docs/floorplans.md: a 9500 x 6714 RGBA drawing at 188.445 px/m, walls drawn
// as green outlines, 80 wall rectangles of 0.16 m as ground truth. The options are the defaults of
// `voxnav floorplan mlstruct` (reduced by 3 to 62.8 px/m, 3167 x 2238 pixels; decoding the PNG
// dominates the time). Measured: IoU 0.747, precision 0.859, recall 0.852 (unreduced: 0.793 /
// 0.929 / 0.844; the ANY rule of the reduction thickens walls by up to 2 source pixels per side).
TEST(Mlstruct, ExtractedWallsMatchTheWallRectangles) {
  if (!std::filesystem::exists(kDir + "/fp.json")) {
    GTEST_SKIP() << "the MLStructFP plan is not here (" << kDir << "): /work/shared is not mounted";
  }
  const MlstructPlan plan = readMlstructPlan(kDir + "/fp.json", io::tryReadTextFile);
  ASSERT_EQ(plan.walls.size(), 80u);
  ASSERT_EQ(plan.slabs.size(), 1u);
  EXPECT_DOUBLE_EQ(plan.pixelsPerMetre, 188.445);
  WallExtractionOptions o;
  o.colours = {parseColour("#00ff00")};
  o.reduce = 3;
  o.closeGap = 0.25;
  o.maxWallThickness = 0.30;
  o.minWallThickness = 0.12;
  o.minArea = 0.05;
  WallExtractionReport rep;
  const GreyImage walls = extractWalls(io::readImage(plan.image), plan.pixelsPerMetre, o, &rep);
  EXPECT_EQ(walls.width, 3167);
  EXPECT_EQ(walls.height, 2238);
  const GreyImage truth = rasterizePolygons(plan.walls, walls.width, walls.height, rep.pixelsPerMetre);
  const WallScore s = scoreWalls(walls, truth);
  EXPECT_GT(s.iou, 0.73);
  EXPECT_GT(s.precision, 0.84);
  EXPECT_GT(s.recall, 0.83);
  // The truth's area: 80 rectangles of 0.16 m, 210.6 m of wall in all: 33.7 m^2 less overlaps.
  const double truthArea = static_cast<double>(s.truePositive + s.falseNegative) / (rep.pixelsPerMetre * rep.pixelsPerMetre);
  EXPECT_GT(truthArea, 30.0);
  EXPECT_LT(truthArea, 33.75);
}

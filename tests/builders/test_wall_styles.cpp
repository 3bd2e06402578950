// Wall extraction with the defaults on drawings in six styles (tests/common/plan_drawing.h): the
// ink is chosen from the drawing, the walls reach IoU 0.7 against the drawn rectangles, and the
// result is judged plausible; drawings without walls are refused.

#include <voxnav/builders/wall_extraction.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../common/plan_drawing.h"

namespace voxnav {
namespace {

double colourDistance(const Rgb& a, const Rgb& b) {
  return std::sqrt(std::pow(a.r - b.r, 2) + std::pow(a.g - b.g, 2) + std::pow(a.b - b.b, 2));
}

class WallStyles : public ::testing::TestWithParam<int> {};

INSTANTIATE_TEST_SUITE_P(Drawings, WallStyles, ::testing::Range(0, 6));

TEST_P(WallStyles, DefaultsChooseTheWallInkAndFindTheWalls) {
  const test::PlanStyle style = test::planStyles()[static_cast<std::size_t>(GetParam())];
  const test::PlanDrawing d = test::drawPlan(style);
  WallExtractionOptions o = buildingWallOptions(d.pixelsPerMetre);
  const InkChoice choice = chooseWallInks(d.image, d.pixelsPerMetre, o);
  ASSERT_FALSE(choice.colours.empty()) << style.name << ": " << choice.why;
  EXPECT_LT(colourDistance(choice.colours[0], style.wall), 60.0) << style.name << ": " << choice.why;
  o.colours = choice.colours;
  WallExtractionReport rep;
  const GreyImage walls = extractWalls(d.image, d.pixelsPerMetre, o, &rep);
  const GreyImage truth = rasterizePolygons(d.walls, walls.width, walls.height, rep.pixelsPerMetre, d.topLeft);
  const WallScore score = scoreWalls(walls, truth);
  std::printf("%-55s IoU %.3f precision %.3f recall %.3f; %s\n", style.name.c_str(), score.iou, score.precision,
              score.recall, choice.why.c_str());
  EXPECT_GE(score.iou, 0.7) << style.name << ": precision " << score.precision << ", recall " << score.recall << "; "
                            << choice.why;
  const WallPlausibility judged = judgeWalls(walls, rep.pixelsPerMetre, inkBoundingBox(d.image, o.reduce));
  EXPECT_TRUE(judged.plausible) << style.name << ": " << judged.problem;
  EXPECT_GE(judged.rooms, 3) << style.name;  // four rooms and a corridor, doorways closed
}

TEST(WallStyles, DrawingsWithoutWallsAreRefused) {
  // Blank paper: no ink at all.
  const Image blank(400, 300, Rgb{255, 255, 255});
  EXPECT_TRUE(chooseWallInks(blank, 50.0, buildingWallOptions(50.0)).colours.empty());
  // Annotation and furniture only: the walls drawn in white (not drawn).
  test::PlanStyle noWalls = test::planStyles()[1];
  noWalls.wall = Rgb{255, 255, 255};
  const test::PlanDrawing d = test::drawPlan(noWalls);
  const InkChoice choice = chooseWallInks(d.image, d.pixelsPerMetre, buildingWallOptions(d.pixelsPerMetre));
  WallExtractionOptions o = buildingWallOptions(d.pixelsPerMetre);
  o.colours = choice.colours.empty() ? std::vector<Rgb>{Rgb{0, 0, 0}} : choice.colours;
  WallExtractionReport rep;
  const GreyImage walls = extractWalls(d.image, d.pixelsPerMetre, o, &rep);
  const WallPlausibility judged = judgeWalls(walls, rep.pixelsPerMetre, inkBoundingBox(d.image, o.reduce));
  EXPECT_TRUE(choice.colours.empty() || !judged.plausible) << choice.why << "; " << judged.problem;
  // A page filled with ink: walls everywhere.
  GreyImage full(400, 300, 0);
  const WallPlausibility all = judgeWalls(full, 50.0);
  EXPECT_FALSE(all.plausible);
  EXPECT_NE(all.problem.find("everything"), std::string::npos) << all.problem;
  const WallPlausibility none = judgeWalls(GreyImage(400, 300, 255), 50.0);
  EXPECT_FALSE(none.plausible);
}

}  // namespace
}  // namespace voxnav

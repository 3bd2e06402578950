#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <voxnav/builders/wall_extraction.h>

using namespace voxnav;

namespace {

/// A white drawing at 100 px/m (1 cm pixels).
struct Drawing {
  Image im;
  Drawing(int w, int h) : im(w, h, Rgb{255, 255, 255}) {}
  /// Paints pixels [c0, c1) x [r0, r1) with colour c.
  Drawing& paint(int c0, int r0, int c1, int r1, Rgb c) {
    for (int r = r0; r < r1; ++r)
      for (int col = c0; col < c1; ++col)
        im.at(col, r) = c;
    return *this;
  }
  /// The outline (1 px lines) of the rectangle [c0, c1) x [r0, r1).
  Drawing& outline(int c0, int r0, int c1, int r1, Rgb c) {
    paint(c0, r0, c1, r0 + 1, c).paint(c0, r1 - 1, c1, r1, c).paint(c0, r0, c0 + 1, r1, c).paint(c1 - 1, r0, c1, r1, c);
    return *this;
  }
};
constexpr Rgb kGreen{0, 255, 0}, kBlack{0, 0, 0}, kMagenta{255, 0, 255};

std::size_t wallPixels(const GreyImage& g, int c0, int r0, int c1, int r1) {
  std::size_t n = 0;
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) n += g.at(c, r) < 128;
  return n;
}

}  // namespace

TEST(WallExtraction, OpeningKeepsStrokesAtLeastTheMinimumThicknessAndDropsThinnerOnes) {
  // Dark strokes 80 px long: 12, 10, 8 and 2 px wide (text and dimension lines are thin).
  Drawing d(200, 200);
  d.paint(20, 20, 100, 32, kBlack).paint(20, 60, 100, 70, kBlack).paint(20, 100, 100, 108, kBlack).paint(20, 140, 100, 142, kBlack);
  WallExtractionOptions o;
  o.minWallThickness = 0.10;  // 10 px at 100 px/m
  const GreyImage w = extractWalls(d.im, 100.0, o);
  // A straight stroke of width >= D survives whole (the disc's corners cut nothing off a straight
  // run except at the ends' corners); thinner ones vanish.
  EXPECT_GT(wallPixels(w, 20, 20, 100, 32), 80u * 12u - 40u);
  EXPECT_GT(wallPixels(w, 20, 60, 100, 70), 80u * 10u - 40u);
  EXPECT_EQ(wallPixels(w, 0, 95, 200, 200), 0u);
  EXPECT_EQ(wallPixels(w, 0, 0, 200, 200), wallPixels(w, 20, 20, 100, 32) + wallPixels(w, 20, 60, 100, 70));
}

TEST(WallExtraction, ColourSelectsTheWallLayerAndAntiAliasedInkCounts) {
  Drawing d(120, 60);
  d.paint(10, 10, 110, 25, kGreen).paint(10, 35, 110, 50, kMagenta);
  d.paint(10, 25, 110, 27, {120, 255, 120});  // green at ~53% coverage on white: ink
  d.paint(10, 27, 110, 29, {200, 255, 200});  // ~22%: not
  WallExtractionOptions o;
  o.colours = {parseColour("#00FF00")};
  o.minWallThickness = 0.0;  // no opening: the ink itself
  const GreyImage w = extractWalls(d.im, 100.0, o);
  EXPECT_EQ(wallPixels(w, 10, 35, 110, 50), 0u);          // furniture colour
  EXPECT_EQ(wallPixels(w, 10, 10, 110, 27), 100u * 17u);  // the stroke and its anti-aliased edge
  EXPECT_EQ(wallPixels(w, 10, 27, 110, 29), 0u);
}

TEST(WallExtraction, OutlinedWallsAreFilledAndRoomsAreNot) {
  // A wall drawn as an outline 16 px wide (two 1-px lines 14 px apart, closed) and a room
  // outlined 60 x 60 px: with maxWallThickness 0.3 m the wall's pocket is filled, the room's not.
  Drawing d(200, 120);
  d.outline(10, 10, 190, 26, kBlack).outline(60, 40, 120, 100, kBlack);
  WallExtractionOptions o;
  o.maxWallThickness = 0.30;
  o.minWallThickness = 0.10;
  WallExtractionReport rep;
  const GreyImage w = extractWalls(d.im, 100.0, o, &rep);
  EXPECT_EQ(rep.filledPixels, 178u * 14u);
  EXPECT_GT(wallPixels(w, 10, 10, 190, 26), 180u * 16u - 40u);
  EXPECT_EQ(wallPixels(w, 40, 30, 200, 120), 0u);  // the room's 1-px outline is opened away
}

TEST(WallExtraction, ClosingBridgesOutlinesOpenAtTheirEnds) {
  // Two parallel 2-px lines 12 px apart, not closed at the ends: closing with a 0.2 m disc fills them.
  Drawing d(200, 60);
  d.paint(20, 20, 180, 22, kBlack).paint(20, 34, 180, 36, kBlack);
  WallExtractionOptions o;
  o.closeGap = 0.20;
  o.minWallThickness = 0.12;
  const GreyImage w = extractWalls(d.im, 100.0, o);
  EXPECT_GT(wallPixels(w, 30, 20, 170, 36), 140u * 16u - 10u);
  WallExtractionOptions none = o;
  none.closeGap = 0.0;
  EXPECT_EQ(wallPixels(extractWalls(d.im, 100.0, none), 0, 0, 200, 60), 0u);
}

TEST(WallExtraction, ReduceUsesTheAnyRuleAndScalesThePixelsPerMetre) {
  Drawing d(100, 40);
  d.paint(0, 10, 100, 11, kBlack);  // one row of ink
  WallExtractionOptions o;
  o.reduce = 4;
  o.minWallThickness = 0.0;
  WallExtractionReport rep;
  const GreyImage w = extractWalls(d.im, 100.0, o, &rep);
  EXPECT_EQ(w.width, 25);
  EXPECT_EQ(w.height, 10);
  EXPECT_DOUBLE_EQ(rep.pixelsPerMetre, 25.0);
  EXPECT_EQ(wallPixels(w, 0, 2, 25, 3), 25u);
  EXPECT_EQ(wallPixels(w, 0, 0, 25, 10), 25u);
}

TEST(WallExtraction, SmallPiecesAreDroppedByArea) {
  Drawing d(200, 100);
  d.paint(10, 10, 190, 26, kBlack).paint(50, 60, 66, 76, kBlack);  // a wall and a 16 x 16 px column symbol
  WallExtractionOptions o;
  o.minArea = 0.05;  // 500 px at 100 px/m: the symbol (256 px) goes, the wall (2880 px) stays
  const GreyImage w = extractWalls(d.im, 100.0, o);
  EXPECT_EQ(wallPixels(w, 40, 50, 80, 90), 0u);
  EXPECT_GT(wallPixels(w, 10, 10, 190, 26), 2800u);
}

TEST(WallExtraction, BadOptionsNameTheFunction) {
  Drawing d(10, 10);
  WallExtractionOptions o;
  o.reduce = 0;
  EXPECT_THROW((void)extractWalls(d.im, 100.0, o), std::invalid_argument);
  EXPECT_THROW((void)extractWalls(d.im, 0.0, WallExtractionOptions{}), std::invalid_argument);
  EXPECT_THROW((void)parseColour("greenish"), std::invalid_argument);
  EXPECT_EQ(parseColour("#10a0FF"), (Rgb{0x10, 0xa0, 0xff}));
}

TEST(WallScore, CountsAgreementAndRasterizedRectanglesHaveTheirArea) {
  // A 2 x 1 m rectangle at 10 px/m, from (1, -1) to (3, -2) in a frame where rows run south.
  const GreyImage truth = rasterizePolygons({{{1, -1}, {3, -1}, {3, -2}, {1, -2}}}, 40, 30, 10.0);
  std::size_t inside = 0;
  for (auto v : truth.pixels) inside += v < 128;
  EXPECT_EQ(inside, 200u);
  EXPECT_EQ(wallPixels(truth, 10, 10, 30, 20), 200u);
  GreyImage extracted(40, 30, 255);
  for (int r = 10; r < 20; ++r)
    for (int c = 20; c < 35; ++c) extracted.at(c, r) = 0;  // 150 px, 100 inside
  const WallScore s = scoreWalls(extracted, truth);
  EXPECT_EQ(s.truePositive, 100u);
  EXPECT_EQ(s.falsePositive, 50u);
  EXPECT_EQ(s.falseNegative, 100u);
  EXPECT_DOUBLE_EQ(s.iou, 100.0 / 250.0);
  EXPECT_DOUBLE_EQ(s.precision, 100.0 / 150.0);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_THROW((void)scoreWalls(GreyImage(3, 3), truth), std::invalid_argument);
}

// renderPlanCut and renderHeightMap: pixel positions follow the frame, walls are dark where they
// are, cuts outside the model are empty, heights map to colours.

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include <voxnav/render/plan.h>

#include "test_worlds.h"

namespace voxnav {
namespace {

int luminance(Rgb c) { return (299 * c.r + 587 * c.g + 114 * c.b) / 1000; }

Rgb pixelAt(const Image& im, const PlanFrame& f, double x, double y) {
  const Eigen::Vector2d p = f.toPixel({x, y, 0});
  return im.at(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
}

// 4 m x 3 m x 2 m of 10 cm voxels: a wall x in [1.0, 1.2) m, y in [0, 3) m, 1.5 m high; no floor.
VoxelModel wallWorld() {
  VoxelModel m(GridGeometry({40, 30, 20}, {0, 0, 0}, 0.1), kAir);
  test::box(m, 10, 12, 0, 30, 0, 15);
  return m;
}

TEST(PlanFrame, AutomaticScaleMakesThePictureAbout1200PixelsWide) {
  const GridGeometry g({208, 240, 98}, {0, 0, 0}, 0.05);
  const PlanFrame f = planFrame(g, PlanView{});
  EXPECT_EQ(f.width, 1200);
  EXPECT_NEAR(f.pixelsPerMetre * 208 * 0.05, 1200 - 2 * f.topLeft.x(), 2.0);
}

TEST(PlanFrame, MapsTheFootprintCornersAtTheGivenScale) {
  const GridGeometry g({40, 30, 20}, {2.0, -1.0, 0}, 0.1);
  PlanView v;
  v.pixelsPerMetre = 50;
  const PlanFrame f = planFrame(g, v);
  const Eigen::Vector2d a = f.toPixel({2.0, 2.0, 0}), b = f.toPixel({6.0, -1.0, 0});
  EXPECT_DOUBLE_EQ(b.x() - a.x(), 200.0);  // 4 m at 50 px/m
  EXPECT_DOUBLE_EQ(b.y() - a.y(), 150.0);  // north up: y = -1 m is 150 px lower than y = 2 m
  EXPECT_DOUBLE_EQ(a.y(), f.sceneTop);
  EXPECT_EQ(f.sceneHeight, 150);
  v.pixelsPerMetre = -1.0;
  EXPECT_THROW((void)planFrame(g, v), std::invalid_argument);
}

TEST(RenderPlanCut, AWallCutThroughIsDarkAtItsPixels) {
  const VoxelModel m = wallWorld();
  PlanView v;
  v.pixelsPerMetre = 50;  // 5 px per voxel
  const Image im = renderPlanCut(m, ClassScheme::Model, 0.75, v);
  const PlanFrame f = planFrame(m.geometry(), v);
  EXPECT_EQ(im.width, f.width);
  for (double y = 0.05; y < 3.0; y += 0.1) {
    EXPECT_LT(luminance(pixelAt(im, f, 1.02, y)), 80) << "wall at y = " << y;
    EXPECT_LT(luminance(pixelAt(im, f, 1.18, y)), 80);
    EXPECT_EQ(pixelAt(im, f, 0.5, y), (Rgb{255, 255, 255})) << "air, nothing below";
    EXPECT_EQ(pixelAt(im, f, 1.3, y), (Rgb{255, 255, 255}));
  }
  // Exactly the wall's 10 px wide band is dark on a row through the middle.
  const int row = static_cast<int>(f.toPixel({0, 1.5, 0}).y());
  int dark = 0;
  for (int x = 0; x < im.width; ++x) dark += luminance(im.at(x, row)) < 80 ? 1 : 0;
  EXPECT_EQ(dark, 10);
}

TEST(RenderPlanCut, ACutAboveTheModelShowsOnlyTheBackgroundAndTheLegend) {
  const VoxelModel m = wallWorld();
  PlanView v;
  v.pixelsPerMetre = 50;
  const Image im = renderPlanCut(m, ClassScheme::Model, 2.5, v);  // the grid ends at 2.0 m
  const PlanFrame f = planFrame(m.geometry(), v);
  std::size_t scene = 0, legend = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      if (im.at(x, y) == Rgb{255, 255, 255}) continue;
      (y < f.sceneTop + f.sceneHeight ? scene : legend) += 1;
    }
  }
  EXPECT_EQ(scene, 0u);
  EXPECT_GT(legend, 100u) << "the scale bar is drawn";
  // The same cut at 0.75 m does draw the wall.
  const Image through = renderPlanCut(m, ClassScheme::Model, 0.75, v);
  EXPECT_GT(through.count(pixelAt(through, f, 1.1, 1.5)), 1000u);
}

TEST(RenderPlanCut, ShowsColouredVoxelsAndFaintlyWhatLiesBelow) {
  VoxelModel m(GridGeometry({20, 20, 20}, {0, 0, 0}, 0.1), kAir);
  test::box(m, 0, 20, 0, 20, 0, 1);  // floor
  DenseGrid<std::uint32_t> labels(m.geometry(), 0);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 10; ++x) labels.at(x, y, 0) = 1;  // west half of the floor
  }
  VoxelColouring col;
  col.labels = &labels;
  col.labelColours[1] = Rgb{0, 160, 0};
  PlanView v;
  v.pixelsPerMetre = 40;
  const PlanFrame f = planFrame(m.geometry(), v);
  // Cut through the floor layer: the label colour itself.
  const Image atFloor = renderPlanCut(m, ClassScheme::Model, 0.05, v, col);
  EXPECT_EQ(pixelAt(atFloor, f, 0.5, 1.0), (Rgb{0, 160, 0}));
  EXPECT_LT(luminance(pixelAt(atFloor, f, 1.5, 1.0)), 80);  // unlabelled floor is cut hard
  // Cut 1 m above: lighter versions below, white without showBelow.
  const Image above = renderPlanCut(m, ClassScheme::Model, 1.0, v, col);
  const Rgb tint = pixelAt(above, f, 0.5, 1.0);
  EXPECT_GT(tint.g, tint.r);
  EXPECT_GT(tint.r, 0);
  EXPECT_NE(pixelAt(above, f, 1.5, 1.0), (Rgb{255, 255, 255}));
  v.showBelow = false;
  const Image plain = renderPlanCut(m, ClassScheme::Model, 1.0, v, col);
  EXPECT_EQ(pixelAt(plain, f, 0.5, 1.0), (Rgb{255, 255, 255}));
}

TEST(RenderHeightMap, AHigherBlockIsColouredDifferentlyFromALowerOne) {
  VoxelModel m(GridGeometry({40, 20, 20}, {0, 0, 0}, 0.1), kAir);
  test::box(m, 2, 12, 5, 15, 0, 5);    // 0.5 m high, west
  test::box(m, 26, 36, 5, 15, 0, 15);  // 1.5 m high, east
  PlanView v;
  v.pixelsPerMetre = 40;
  const Image im = renderHeightMap(m, ClassScheme::Model, v);
  const PlanFrame f = planFrame(m.geometry(), v);
  const Rgb low = pixelAt(im, f, 0.7, 1.0), high = pixelAt(im, f, 3.1, 1.0);
  EXPECT_NE(low, high);
  // The range of the colour bar is the data's: the low block is its low end, the high its high end.
  EXPECT_EQ(low, mapColour(ColourMap::Viridis, 0.0));
  EXPECT_EQ(high, mapColour(ColourMap::Viridis, 1.0));
  EXPECT_EQ(pixelAt(im, f, 2.0, 1.0), (Rgb{255, 255, 255})) << "no voxel: background";
  // Cut below 1.0 m, the high block's top is at 1.0 m: it is now the highest, still the high end.
  v.maxZ = 1.0;
  const Image cut = renderHeightMap(m, ClassScheme::Model, v);
  EXPECT_EQ(pixelAt(cut, f, 3.1, 1.0), mapColour(ColourMap::Viridis, 1.0));
  EXPECT_EQ(pixelAt(cut, f, 0.7, 1.0), mapColour(ColourMap::Viridis, 0.0));
}

TEST(RenderHeightMap, ColouredTopVoxelsTakeTheirColour) {
  VoxelModel m(GridGeometry({20, 20, 5}, {0, 0, 0}, 0.1), kAir);
  test::box(m, 0, 20, 0, 20, 0, 1);
  DenseGrid<float> field(m.geometry(), NAN);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) field.at(x, y, 0) = static_cast<float>(x);
  }
  VoxelColouring col;
  col.field = &field;
  col.fieldName = "distance (m)";
  col.colourMap = ColourMap::Inferno;
  PlanView v;
  v.pixelsPerMetre = 40;
  const Image im = renderHeightMap(m, ClassScheme::Model, v, col);
  const PlanFrame f = planFrame(m.geometry(), v);
  EXPECT_EQ(pixelAt(im, f, 0.05, 1.0), mapColour(ColourMap::Inferno, 0.0));
  EXPECT_EQ(pixelAt(im, f, 1.95, 1.0), mapColour(ColourMap::Inferno, 1.0));
}

}  // namespace
}  // namespace voxnav

// renderPoints: depth order, cut-away, colourings, framing, and validation.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <voxnav/render/point_view.h>

namespace voxnav {
namespace {

// A dense square of points in the plane z = `z`, [x0, x0 + size) x [y0, y0 + size), `step` apart.
PointSet square(double x0, double y0, double size, double z, double step = 0.01) {
  PointSet p;
  for (double y = y0; y < y0 + size - 1e-9; y += step) {
    for (double x = x0; x < x0 + size - 1e-9; x += step) p.emplace_back(x, y, z);
  }
  return p;
}

std::size_t countColour(const Image& im, Rgb c) { return im.count(c); }

// Looking straight down, no shading: pixels show the colours of the points unchanged.
PointView topView() {
  PointView v;
  v.elevationDeg = 90;
  v.azimuthDeg = 270;  // camera on the -y side tilted to vertical: +x right, +y up on the screen
  v.width = 400;
  v.shading = false;
  return v;
}

}  // namespace

TEST(PointView, NearerPointsHideFartherOnes) {
  // Two squares on top of each other, seen from above: only the upper one's colour shows.
  PointSet pts = square(0, 0, 1, 0.0);
  const std::size_t lower = pts.size();
  const PointSet upper = square(0, 0, 1, 0.5);
  pts.insert(pts.end(), upper.begin(), upper.end());
  std::vector<std::uint32_t> labels(pts.size(), 1);
  std::fill(labels.begin() + static_cast<std::ptrdiff_t>(lower), labels.end(), 2u);
  PointColouring c;
  c.labels = &labels;
  const Image im = renderPoints(pts, topView(), c);
  EXPECT_GT(countColour(im, paletteColour(2)), 10000u);
  EXPECT_EQ(countColour(im, paletteColour(1)), 0u);
  // The same with the points in the other order: the picture does not depend on draw order.
  PointSet swapped(pts.begin() + static_cast<std::ptrdiff_t>(lower), pts.end());
  swapped.insert(swapped.end(), pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(lower));
  std::vector<std::uint32_t> swappedLabels(upper.size(), 2);
  swappedLabels.resize(pts.size(), 1);
  c.labels = &swappedLabels;
  const Image again = renderPoints(swapped, topView(), c);
  EXPECT_EQ(countColour(again, paletteColour(2)), countColour(im, paletteColour(2)));
  EXPECT_EQ(countColour(again, paletteColour(1)), 0u);
}

TEST(PointView, CutAwayDropsPointsAboveMaxZ) {
  PointSet pts = square(0, 0, 1, 0.0);
  const std::size_t lower = pts.size();
  const PointSet upper = square(0, 0, 1, 3.0);
  pts.insert(pts.end(), upper.begin(), upper.end());
  std::vector<std::uint32_t> labels(pts.size(), 1);
  std::fill(labels.begin() + static_cast<std::ptrdiff_t>(lower), labels.end(), 2u);
  PointColouring c;
  c.labels = &labels;
  PointView v = topView();
  v.maxZ = 2.0;
  const Image im = renderPoints(pts, v, c);
  EXPECT_EQ(countColour(im, paletteColour(2)), 0u);
  EXPECT_GT(countColour(im, paletteColour(1)), 10000u);
}

TEST(PointView, HeightColoursSpanTheDrawnRange) {
  // Two squares side by side at z 0 and z 1: the low end and the high end of the colour map.
  PointSet pts = square(0, 0, 1, 0.0);
  const PointSet high = square(1.5, 0, 1, 1.0);
  pts.insert(pts.end(), high.begin(), high.end());
  PointColouring c;
  c.colourMap = ColourMap::Viridis;
  const Image im = renderPoints(pts, topView(), c);
  // Sampled on the colour bar too, so at least the squares' areas (about 170 x 170 px each).
  EXPECT_GT(countColour(im, mapColour(ColourMap::Viridis, 0.0)), 20000u);
  EXPECT_GT(countColour(im, mapColour(ColourMap::Viridis, 1.0)), 20000u);
}

TEST(PointView, ValuesColourPointsAndNaNIsGrey) {
  // Left square value 0, right square value 10 (e.g. ranges), a third square without value.
  PointSet pts = square(0, 0, 1, 0.0);
  std::vector<float> values(pts.size(), 0.0f);
  const PointSet right = square(1.5, 0, 1, 0.0);
  pts.insert(pts.end(), right.begin(), right.end());
  values.resize(pts.size(), 10.0f);
  const PointSet none = square(3.0, 0, 1, 0.0);
  pts.insert(pts.end(), none.begin(), none.end());
  values.resize(pts.size(), std::nanf(""));
  PointColouring c;
  c.values = &values;
  c.colourMap = ColourMap::Turbo;
  c.valueName = "range (m)";
  const Image im = renderPoints(pts, topView(), c);
  EXPECT_GT(countColour(im, mapColour(ColourMap::Turbo, 0.0)), 8000u);
  EXPECT_GT(countColour(im, mapColour(ColourMap::Turbo, 1.0)), 8000u);
  EXPECT_GT(countColour(im, Rgb{200, 200, 196}), 8000u);
  std::vector<float> tooFew(3, 1.0f);
  c.values = &tooFew;
  EXPECT_THROW((void)renderPoints(pts, topView(), c), std::invalid_argument);
}

TEST(PointView, TheFrameFixesScaleAndPosition) {
  PointView v = topView();
  v.frame = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 2, 1));
  const Image a = renderPoints(square(0, 0, 1, 0.0), v);
  const Image b = renderPoints(square(2.5, 0.5, 0.5, 0.0), v);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  // Without the frame, the picture fits the (square) cloud instead: taller.
  const Image c = renderPoints(square(0, 0, 1, 0.0), topView());
  EXPECT_GT(c.height, a.height);
}

TEST(PointView, ShadingDarkensTheFootOfAStep) {
  // A low square with a higher square on its left half, seen obliquely: EDL darkens the pixels of
  // the low square next to the step, while pixels far from it keep their colour.
  PointSet pts = square(0, 0, 2, 0.0);
  const PointSet step = square(0, 0, 1, 0.3);
  pts.insert(pts.end(), step.begin(), step.end());
  std::vector<std::uint32_t> labels(pts.size(), 1);
  PointColouring c;
  c.labels = &labels;
  PointView v = topView();
  v.shading = true;
  v.pointRadiusPx = 2.0;  // the 1 cm spacing is about 1.8 px: no gaps
  const Image im = renderPoints(pts, v, c);
  const Rgb full = paletteColour(1);
  std::size_t darker = 0;
  for (const Rgb& p : im.pixels) {
    if (p != full && p.r < full.r && p.g < full.g && p.b <= full.b) ++darker;
  }
  EXPECT_GT(im.count(full), 50000u) << "flat parts are not darkened";
  EXPECT_GT(darker, 100u) << "the foot of the step is";
}

TEST(PointView, MarkersAndEmptyCloudsDraw) {
  Overlay ov;
  ov.markers.push_back({0.5, 0.5, 1.0});
  ov.markerLabels.push_back("station");
  const Image im = renderPoints(square(0, 0, 1, 0.0), topView(), {}, ov);
  EXPECT_FALSE(im.empty());
  const Image empty = renderPoints({}, topView());
  EXPECT_FALSE(empty.empty());
}

TEST(PointView, BadParametersThrow) {
  PointView v;
  v.elevationDeg = 95;
  EXPECT_THROW((void)renderPoints(square(0, 0, 1, 0), v), std::invalid_argument);
  v = PointView{};
  v.width = 10;
  EXPECT_THROW((void)renderPoints(square(0, 0, 1, 0), v), std::invalid_argument);
  std::vector<std::uint32_t> labels(3, 1);
  PointColouring c;
  c.labels = &labels;
  EXPECT_THROW((void)renderPoints(square(0, 0, 1, 0), PointView{}, c), std::invalid_argument);
}

}  // namespace voxnav

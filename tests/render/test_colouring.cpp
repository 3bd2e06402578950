// overlayBetweenHeights: one storey's share of the markers and route pieces.

#include <gtest/gtest.h>

#include <limits>

#include <voxnav/render/colouring.h>

using namespace voxnav;

TEST(OverlayBetweenHeights, KeepsMarkersAndPolylinePiecesInsideTheBand) {
  Overlay all;
  all.markers = {{1, 1, 0.5}, {2, 2, 3.0}, {3, 3, 1.3}};
  all.markerLabels = {"low", "high", "at the cut"};
  // A route that climbs from the ground (z 0.3) to the upper floor (z 2.8) and comes back down.
  all.polylines = {{{0, 0, 0.3}, {1, 0, 0.3}, {2, 0, 1.0}, {3, 0, 2.8}, {4, 0, 2.8}, {5, 0, 0.3}, {6, 0, 0.3}}};
  all.lineWidthPx = 3.0;
  const Overlay ground = overlayBetweenHeights(all, -std::numeric_limits<double>::infinity(), 1.3);
  ASSERT_EQ(ground.markers.size(), 2u);
  EXPECT_EQ(ground.markerLabels[0], "low");
  EXPECT_EQ(ground.markerLabels[1], "at the cut");  // z <= zMax is kept
  ASSERT_EQ(ground.polylines.size(), 2u);          // cut where the route leaves the band
  EXPECT_EQ(ground.polylines[0].size(), 3u);
  EXPECT_EQ(ground.polylines[1].size(), 2u);
  EXPECT_DOUBLE_EQ(ground.lineWidthPx, 3.0);
  const Overlay upper = overlayBetweenHeights(all, 1.3, 3.7);
  ASSERT_EQ(upper.markers.size(), 1u);  // z > zMin: the marker at 1.3 belongs to the ground
  EXPECT_EQ(upper.markerLabels[0], "high");
  ASSERT_EQ(upper.polylines.size(), 1u);
  EXPECT_EQ(upper.polylines[0].size(), 2u);  // a single point in the band would be no line
}

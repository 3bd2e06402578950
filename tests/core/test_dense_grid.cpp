#include <gtest/gtest.h>

#include <voxnav/core/dense_grid.h>
#include <voxnav/core/voxel_class.h>

using namespace voxnav;

TEST(DenseGrid, StartsFilledAndAddressesXFastest) {
  DenseGrid<float> g(GridGeometry({3, 2, 2}, {0, 0, 0}, 0.1), 7.0f);
  EXPECT_EQ(g.size(), 12u);
  EXPECT_EQ(g.count(7.0f), 12u);
  g.at(2, 1, 1) = 1.0f;
  EXPECT_EQ(g[11], 1.0f);
  EXPECT_EQ(g.get(3, 0, 0, -1.0f), -1.0f);
  EXPECT_EQ(g.get(2, 1, 1, -1.0f), 1.0f);
  DenseGrid<float> copy = g.clone();
  copy.fill(0.0f);
  EXPECT_EQ(g[11], 1.0f);
}

#include <gtest/gtest.h>

#include <voxnav/core/dense_grid.h>
#include <voxnav/core/sparse_grid.h>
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

TEST(SparseVoxelSet, RoundTripsTheHardVoxelsOfADenseModel) {
  VoxelModel m(GridGeometry({5, 4, 3}, {0, 0, 0}, 0.05), kAir);
  m.at(0, 0, 0) = kHard;
  m.at(4, 3, 2) = kHard;
  m.at(2, 1, 1) = kHard;
  const SparseVoxelSet s = SparseVoxelSet::fromDense(m, kHard);
  EXPECT_EQ(s.size(), 3u);
  EXPECT_TRUE(s.contains(2, 1, 1));
  EXPECT_FALSE(s.contains(2, 1, 0));
  EXPECT_FALSE(s.contains(5, 0, 0));
  const VoxelModel back = s.toDense<std::uint8_t>(kHard, kAir);
  EXPECT_EQ(back.values(), m.values());
}

TEST(SparseVoxelSet, NormalizeSortsAndRemovesDuplicates) {
  SparseVoxelSet s(GridGeometry({4, 4, 4}, {0, 0, 0}, 1.0));
  s.insert({3, 3, 3});
  s.insert({0, 0, 0});
  s.insert({3, 3, 3});
  s.insert({9, 0, 0});  // outside: ignored
  s.normalize();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.voxel(0), Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(s.voxel(1), Eigen::Vector3i(3, 3, 3));
}

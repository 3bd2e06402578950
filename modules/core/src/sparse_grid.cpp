#include <voxnav/core/sparse_grid.h>

#include <algorithm>

namespace voxnav {

void SparseVoxelSet::normalize() {
  std::sort(indices_.begin(), indices_.end());
  indices_.erase(std::unique(indices_.begin(), indices_.end()), indices_.end());
}

bool SparseVoxelSet::contains(int x, int y, int z) const {
  if (!geometry_.contains(x, y, z)) return false;
  return std::binary_search(indices_.begin(), indices_.end(), std::uint64_t{geometry_.index(x, y, z)});
}

}  // namespace voxnav

#pragma once
/// \file sparse_grid.h
/// \brief SparseVoxelSet: a grid geometry plus the sorted linear indices of its non-default
///        voxels (the paper's "sparse representation": only the non-air voxels are stored).
///
/// Lookup is a binary search, O(log n); conversion from and to a DenseGrid is a linear pass.
/// For a building model the hard voxels are typically 5-15% of the grid, so the set takes
/// 8 bytes per hard voxel against 1 byte per voxel for the dense uint8 model.

#include <cstdint>
#include <vector>

#include <voxnav/core/dense_grid.h>
#include <voxnav/core/grid_geometry.h>

namespace voxnav {

class SparseVoxelSet {
 public:
  SparseVoxelSet() = default;
  explicit SparseVoxelSet(const GridGeometry& geometry) : geometry_(geometry) {}

  /// The voxels of `grid` whose value equals `value`.
  template <typename T>
  [[nodiscard]] static SparseVoxelSet fromDense(const DenseGrid<T>& grid, T value) {
    SparseVoxelSet s(grid.geometry());
    const T* d = grid.data();
    for (std::size_t i = 0, n = grid.size(); i < n; ++i) {
      if (d[i] == value) s.indices_.push_back(i);
    }
    return s;
  }
  /// A dense grid holding `inside` at the set's voxels and `outside` elsewhere.
  template <typename T>
  [[nodiscard]] DenseGrid<T> toDense(T inside, T outside = T{}) const {
    DenseGrid<T> g(geometry_, outside);
    for (std::uint64_t i : indices_) g[static_cast<std::size_t>(i)] = inside;
    return g;
  }

  /// Adds voxel v (ignored when outside the grid). Call normalize() after a batch of inserts.
  void insert(const Eigen::Vector3i& v) {
    if (geometry_.contains(v)) indices_.push_back(geometry_.index(v));
  }
  /// Sorts and removes duplicates; contains() requires a normalized set.
  void normalize();

  [[nodiscard]] bool contains(int x, int y, int z) const;
  [[nodiscard]] std::size_t size() const { return indices_.size(); }
  [[nodiscard]] bool empty() const { return indices_.empty(); }
  [[nodiscard]] const GridGeometry& geometry() const { return geometry_; }
  /// Sorted linear indices (x fastest).
  [[nodiscard]] const std::vector<std::uint64_t>& indices() const { return indices_; }
  [[nodiscard]] Eigen::Vector3i voxel(std::size_t k) const { return geometry_.coords(indices_[k]); }

 private:
  GridGeometry geometry_;
  std::vector<std::uint64_t> indices_;
};

}  // namespace voxnav

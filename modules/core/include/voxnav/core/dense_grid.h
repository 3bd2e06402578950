#pragma once
/// \file dense_grid.h
/// \brief DenseGrid<T>: one value per voxel, stored x-fastest (the paper's "dense representation").

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/memory.h>

namespace voxnav {

/// A dense voxel grid of values of type T. The storage is checked against the memory budget
/// (memory.h) before it is allocated, so constructing a grid that does not fit throws
/// MemoryLimitError and allocates nothing.
///
/// Copying is allowed but explicit through clone(); moving is cheap.
template <typename T>
class DenseGrid {
 public:
  using value_type = T;
  using Ptr = std::shared_ptr<DenseGrid<T>>;
  using ConstPtr = std::shared_ptr<const DenseGrid<T>>;

  DenseGrid() = default;
  /// \param[in] geometry dims, origin and voxel size; validated.
  /// \param[in] fill     the initial value of every voxel.
  explicit DenseGrid(const GridGeometry& geometry, T fill = T{}) : geometry_(geometry) {
    geometry_.validate("DenseGrid");
    requireMemory(checkedBytes(geometry_.voxelCount(), sizeof(T), "DenseGrid"),
                  "a grid of " + geometry_.describe());
    data_.assign(geometry_.voxelCount(), fill);
  }

  DenseGrid(DenseGrid&&) noexcept = default;
  DenseGrid& operator=(DenseGrid&&) noexcept = default;
  DenseGrid(const DenseGrid&) = delete;             // copies of large grids are explicit:
  DenseGrid& operator=(const DenseGrid&) = delete;  // use clone()
  [[nodiscard]] DenseGrid clone() const {
    DenseGrid g;
    g.geometry_ = geometry_;
    g.data_ = data_;
    return g;
  }

  [[nodiscard]] const GridGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const Eigen::Vector3i& dims() const { return geometry_.dims; }
  [[nodiscard]] std::size_t size() const { return data_.size(); }
  [[nodiscard]] bool empty() const { return data_.empty(); }

  [[nodiscard]] T& operator[](std::size_t i) { return data_[i]; }
  [[nodiscard]] const T& operator[](std::size_t i) const { return data_[i]; }
  [[nodiscard]] T& at(int x, int y, int z) { return data_[geometry_.index(x, y, z)]; }
  [[nodiscard]] const T& at(int x, int y, int z) const { return data_[geometry_.index(x, y, z)]; }
  [[nodiscard]] T& at(const Eigen::Vector3i& v) { return data_[geometry_.index(v)]; }
  [[nodiscard]] const T& at(const Eigen::Vector3i& v) const { return data_[geometry_.index(v)]; }
  /// The value at v, or `outside` when v lies outside the grid.
  [[nodiscard]] T get(int x, int y, int z, T outside) const {
    return geometry_.contains(x, y, z) ? data_[geometry_.index(x, y, z)] : outside;
  }

  [[nodiscard]] T* data() { return data_.data(); }
  [[nodiscard]] const T* data() const { return data_.data(); }
  [[nodiscard]] std::vector<T>& values() { return data_; }
  [[nodiscard]] const std::vector<T>& values() const { return data_; }

  void fill(T v) { std::fill(data_.begin(), data_.end(), v); }
  /// Number of voxels equal to v.
  [[nodiscard]] std::size_t count(T v) const {
    return static_cast<std::size_t>(std::count(data_.begin(), data_.end(), v));
  }

 private:
  GridGeometry geometry_;
  std::vector<T> data_;
};

/// The geometry of `g` grown by `xy` voxels on each side in x and y and `z` voxels below and
/// above (the origin moves out by as much); e.g. to leave room outside a doorway at a grid's edge.
[[nodiscard]] inline GridGeometry paddedGeometry(const GridGeometry& g, int xy, int z = 0) {
  return GridGeometry(g.dims + Eigen::Vector3i(2 * xy, 2 * xy, 2 * z),
                      g.origin - g.voxelSize * Eigen::Vector3d(xy, xy, z), g.voxelSize);
}

/// `grid` inside a grid grown by paddedGeometry(grid.geometry(), xy, z), the new voxels `fill`.
template <class T>
[[nodiscard]] DenseGrid<T> paddedGrid(const DenseGrid<T>& grid, int xy, int z, T fill) {
  const GridGeometry& g = grid.geometry();
  DenseGrid<T> out(paddedGeometry(g, xy, z), fill);
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i) out.at(i + xy, j + xy, k + z) = grid.at(i, j, k);
  return out;
}

}  // namespace voxnav

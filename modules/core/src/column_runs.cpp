#include <voxnav/core/column_runs.h>

#include <algorithm>
#include <stdexcept>

#include <voxnav/core/memory.h>

namespace voxnav {

ColumnRuns::ColumnRuns(const GridGeometry& geometry) : geometry_(geometry) {
  geometry_.validate("ColumnRuns");
  const std::size_t columns = static_cast<std::size_t>(geometry_.dims.x()) * static_cast<std::size_t>(geometry_.dims.y());
  requireMemory(checkedBytes(columns + 1, sizeof(std::uint32_t), "ColumnRuns"), "a column index of " + geometry_.describe());
  columnStart_.reserve(columns + 1);
}

void ColumnRuns::append(int x, int y, int z0, int z1) {
  if (z1 <= z0) return;
  const std::size_t c = column(x, y);
  if (c + 1 < nextColumn_) throw std::logic_error("ColumnRuns::append: columns must be appended in order");
  while (nextColumn_ <= c) {
    columnStart_.push_back(static_cast<std::uint32_t>(runs_.size()));
    ++nextColumn_;
  }
  if (runs_.size() > columnStart_.back()) {  // this column already has runs
    Run& last = runs_.back();
    if (z0 < last.z1) throw std::logic_error("ColumnRuns::append: runs must increase in z and not overlap");
    if (z0 == last.z1) {
      last.z1 = z1;
      voxels_ += static_cast<std::size_t>(z1 - z0);
      return;
    }
  }
  if (voxels_ + static_cast<std::size_t>(z1 - z0) >= npos) throw std::length_error("ColumnRuns: more than 2^32 voxels");
  runs_.push_back({z0, z1, static_cast<std::uint32_t>(voxels_)});
  voxels_ += static_cast<std::size_t>(z1 - z0);
}

void ColumnRuns::finish() {
  const std::size_t columns = static_cast<std::size_t>(geometry_.dims.x()) * static_cast<std::size_t>(geometry_.dims.y());
  while (nextColumn_ <= columns) {
    columnStart_.push_back(static_cast<std::uint32_t>(runs_.size()));
    ++nextColumn_;
  }
  runs_.shrink_to_fit();
}

std::uint32_t ColumnRuns::runOf(std::uint32_t i) const {
  auto it = std::upper_bound(runs_.begin(), runs_.end(), i, [](std::uint32_t v, const Run& r) { return v < r.first; });
  return static_cast<std::uint32_t>(it - runs_.begin()) - 1;
}

Eigen::Vector2i ColumnRuns::columnOfRun(std::uint32_t r) const {
  auto it = std::upper_bound(columnStart_.begin(), columnStart_.end(), r);
  const auto c = static_cast<std::size_t>(it - columnStart_.begin()) - 1;
  const auto nx = static_cast<std::size_t>(geometry_.dims.x());
  return {static_cast<int>(c % nx), static_cast<int>(c / nx)};
}

Eigen::Vector3i ColumnRuns::voxel(std::uint32_t i) const {
  const std::uint32_t r = runOf(i);
  const Eigen::Vector2i c = columnOfRun(r);
  return {c.x(), c.y(), runs_[r].z0 + static_cast<int>(i - runs_[r].first)};
}

}  // namespace voxnav

#pragma once
/// \file column_runs.h
/// \brief ColumnRuns: a voxel set stored as vertical runs, column by column (compressed sparse
///        columns). The working representation of navigable space.
///
/// Indoor navigable space is thin and horizontal: a floor voxel with a layer of air above it,
/// one run per storey in most columns. Stored as runs, the office-size grid's navigable space
/// (~5 M voxels in a 68 M voxel grid) takes ~10 bytes per *run* plus 4 bytes per *column*,
/// against 4 bytes per *grid voxel* for a dense label or distance grid. Every voxel of the set
/// has a compact index (0 .. voxelCount()-1, column-major, z ascending within a run), so
/// per-voxel data (distances, labels) lives in plain vectors indexed by it.
///
/// find(x, y, z) scans the runs of one column: O(runs per column), in practice 1-3.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <voxnav/core/grid_geometry.h>

namespace voxnav {

class ColumnRuns {
 public:
  /// One run: voxels z0 .. z1-1 of a column; `first` is the compact index of voxel z0.
  struct Run {
    std::int32_t z0 = 0, z1 = 0;
    std::uint32_t first = 0;
  };
  static constexpr std::uint32_t npos = std::numeric_limits<std::uint32_t>::max();

  ColumnRuns() = default;
  explicit ColumnRuns(const GridGeometry& geometry);

  /// Builder interface: columns must be appended in order (column = x + nx * y, increasing), and
  /// runs within a column by increasing z, not overlapping and not touching (touching runs are
  /// merged). Call finish() once after the last run.
  void append(int x, int y, int z0, int z1);
  void finish();

  [[nodiscard]] const GridGeometry& geometry() const { return geometry_; }
  [[nodiscard]] std::size_t voxelCount() const { return voxels_; }
  [[nodiscard]] std::size_t runCount() const { return runs_.size(); }
  [[nodiscard]] bool empty() const { return voxels_ == 0; }

  /// The runs of column (x, y) as [begin, end) indices into runs(). Precondition: x, y inside.
  [[nodiscard]] std::uint32_t columnBegin(int x, int y) const { return columnStart_[column(x, y)]; }
  [[nodiscard]] std::uint32_t columnEnd(int x, int y) const { return columnStart_[column(x, y) + 1]; }
  [[nodiscard]] const std::vector<Run>& runs() const { return runs_; }

  /// Compact index of voxel (x,y,z), or npos when it is not in the set (or outside the grid).
  [[nodiscard]] std::uint32_t find(int x, int y, int z) const {
    if (x < 0 || y < 0 || x >= geometry_.dims.x() || y >= geometry_.dims.y()) return npos;
    const std::size_t c = column(x, y);
    for (std::uint32_t r = columnStart_[c], e = columnStart_[c + 1]; r < e; ++r) {
      const Run& run = runs_[r];
      if (z < run.z0) return npos;
      if (z < run.z1) return run.first + static_cast<std::uint32_t>(z - run.z0);
    }
    return npos;
  }
  [[nodiscard]] bool contains(int x, int y, int z) const { return find(x, y, z) != npos; }

  /// Voxel coordinates of compact index i (O(log runs)).
  [[nodiscard]] Eigen::Vector3i voxel(std::uint32_t i) const;
  /// The index of the run holding compact index i (O(log runs)).
  [[nodiscard]] std::uint32_t runOf(std::uint32_t i) const;
  /// The column (x, y) of run r (O(log columns)).
  [[nodiscard]] Eigen::Vector2i columnOfRun(std::uint32_t r) const;

  /// Calls f(x, y, run) for every run, columns in order.
  template <typename F>
  void forEachRun(F&& f) const {
    const int nx = geometry_.dims.x(), ny = geometry_.dims.y();
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const std::size_t c = column(x, y);
        for (std::uint32_t r = columnStart_[c]; r < columnStart_[c + 1]; ++r) f(x, y, runs_[r]);
      }
    }
  }

 private:
  [[nodiscard]] std::size_t column(int x, int y) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(geometry_.dims.x()) * static_cast<std::size_t>(y);
  }
  GridGeometry geometry_;
  std::vector<std::uint32_t> columnStart_;  // nx*ny + 1 entries once finished
  std::vector<Run> runs_;
  std::size_t voxels_ = 0;
  std::size_t nextColumn_ = 0;  // builder: first column whose start is not yet written
};

}  // namespace voxnav

#pragma once
/// \file grid_geometry.h
/// \brief The geometry of a regular voxel grid: dims, origin, cubic voxel size, and the
///        conversions between voxel indices, linear indices and world coordinates.
///
/// Conventions (shared by every module):
///  - world frame in metres, z up;
///  - `origin` is the world position of the *corner* of voxel (0,0,0);
///  - voxel (x,y,z) has its centre at `origin + (x+0.5, y+0.5, z+0.5) * voxelSize`;
///  - memory is x-fastest: `i = x + nx * (y + ny * z)`.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Core>

namespace voxnav {

struct GridGeometry {
  Eigen::Vector3i dims{0, 0, 0};            ///< voxels along x, y, z
  Eigen::Vector3d origin{0.0, 0.0, 0.0};    ///< world position (m) of the corner of voxel (0,0,0)
  double voxelSize = 1.0;                   ///< edge length (m) of the cubic voxels

  GridGeometry() = default;
  GridGeometry(const Eigen::Vector3i& d, const Eigen::Vector3d& o, double size)
      : dims(d), origin(o), voxelSize(size) {}

  /// Number of voxels, nx*ny*nz (64-bit: office-size grids exceed 2^31 bytes of some types).
  [[nodiscard]] std::size_t voxelCount() const {
    return static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
           static_cast<std::size_t>(dims.z());
  }
  [[nodiscard]] bool empty() const { return voxelCount() == 0; }

  /// True when dims are non-negative, voxelSize is finite and positive and origin is finite.
  [[nodiscard]] bool valid() const;
  /// Throws std::invalid_argument naming `who` when !valid().
  void validate(const char* who) const;

  [[nodiscard]] bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims.x() && y < dims.y() && z < dims.z();
  }
  [[nodiscard]] bool contains(const Eigen::Vector3i& v) const { return contains(v.x(), v.y(), v.z()); }

  /// Linear index of voxel (x,y,z), x fastest. Precondition: contains(x,y,z).
  [[nodiscard]] std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(dims.x()) *
               (static_cast<std::size_t>(y) + static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(z));
  }
  [[nodiscard]] std::size_t index(const Eigen::Vector3i& v) const { return index(v.x(), v.y(), v.z()); }

  /// Voxel coordinates of linear index i. Precondition: i < voxelCount().
  [[nodiscard]] Eigen::Vector3i coords(std::size_t i) const;

  /// World position (m) of the centre of voxel v.
  [[nodiscard]] Eigen::Vector3d center(const Eigen::Vector3i& v) const {
    return origin + (v.cast<double>() + Eigen::Vector3d::Constant(0.5)) * voxelSize;
  }
  /// World position (m) of the corner of voxel v with the smallest coordinates.
  [[nodiscard]] Eigen::Vector3d corner(const Eigen::Vector3i& v) const {
    return origin + v.cast<double>() * voxelSize;
  }
  /// The voxel whose half-open cell [corner, corner + size) contains world point p (m):
  /// floor((p - origin) / size) per axis. A point on a face between two voxels belongs to the
  /// voxel above it; the result may lie outside the grid (check with contains()).
  [[nodiscard]] Eigen::Vector3i voxelOf(const Eigen::Vector3d& p) const;
  /// The voxel nearest to p, clamped into the grid. Precondition: !empty().
  [[nodiscard]] Eigen::Vector3i clampedVoxelOf(const Eigen::Vector3d& p) const;

  /// World extent (m) of the grid: the corner of voxel (0,0,0) and the far corner.
  [[nodiscard]] Eigen::Vector3d minCorner() const { return origin; }
  [[nodiscard]] Eigen::Vector3d maxCorner() const { return origin + dims.cast<double>() * voxelSize; }
  [[nodiscard]] Eigen::Vector3d extent() const { return dims.cast<double>() * voxelSize; }

  /// Converts a length in metres to a whole number of voxels, rounding to nearest
  /// (lengths within 1e-6 voxel of a half are rounded up). Throws on negative lengths.
  [[nodiscard]] int metresToVoxels(double metres) const;

  [[nodiscard]] bool operator==(const GridGeometry& o) const {
    return dims == o.dims && origin == o.origin && voxelSize == o.voxelSize;
  }
  [[nodiscard]] bool operator!=(const GridGeometry& o) const { return !(*this == o); }

  /// "208 x 240 x 98 voxels of 0.05 m at (0, 0, 0)".
  [[nodiscard]] std::string describe() const;

  /// The grid of cubic voxels of `voxelSize` (m) around the box [min, max] (m, world frame), on
  /// the lattice of multiples of voxelSize: from the voxel holding `min` to the one holding `max`
  /// (GridGeometry::voxelOf's rule), `padding` (>= 0) voxels more on every side. The dims are
  /// computed in double and checked (checkedGridDims, `bytesPerVoxel` per voxel), so absurd bounds
  /// throw MemoryLimitError with the size they need instead of wrapping an int.
  /// \throws std::invalid_argument when voxelSize is not finite and > 0, padding < 0, or a bound is
  ///         not finite (a caller that read the bounds from a file should refuse those first,
  ///         naming the file).
  [[nodiscard]] static GridGeometry fromBounds(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double voxelSize,
                                               int padding, const std::string& what, std::size_t bytesPerVoxel = 1);
};

/// The dims of a grid of `counts` voxels along x, y and z, counted in double from an extent and a
/// voxel size so that nothing wraps, checked before anything is allocated: every count must be a
/// finite whole number >= 1 and at most INT_MAX (GridGeometry's int indices), and the voxels times
/// `bytesPerVoxel` must fit the memory budget (requireMemory, memory.h). Every grid whose size comes
/// from data (scans' bounds, a mesh, a floor plan, a box script) is sized through it.
/// \throws MemoryLimitError naming `what`, the dims and the bytes needed, when too big;
///         std::invalid_argument naming `what` when a count is NaN or < 1.
[[nodiscard]] Eigen::Vector3i checkedGridDims(const Eigen::Vector3d& counts, const std::string& what,
                                              std::size_t bytesPerVoxel = 1);

}  // namespace voxnav

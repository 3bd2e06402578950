#pragma once
/// \file point_set.h
/// \brief Points as plain Eigen vectors (no PCL types in the algorithmic modules; io converts),
///        and their voxelization into a model.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/voxel_class.h>

namespace voxnav {

/// World points in metres, z up.
using PointSet = std::vector<Eigen::Vector3f>;

/// The grid that holds every point with `padding` empty voxels on each side; the grid is aligned
/// to multiples of voxelSize so that voxelizing overlapping clouds gives aligned grids.
/// Throws std::invalid_argument for voxelSize <= 0, an empty set or a non-finite point, and
/// MemoryLimitError when the grid would not fit (GridGeometry::fromBounds).
[[nodiscard]] GridGeometry boundingGeometry(const PointSet& points, double voxelSize, int padding = 1);

/// A model with every voxel that contains a point hard, the rest air. Points outside the
/// geometry are ignored; returns how many were ignored through `outside` when not null.
[[nodiscard]] VoxelModel voxelizePoints(const PointSet& points, const GridGeometry& geometry,
                                        std::size_t* outside = nullptr);

/// The centres of the voxels of `grid` that hold `value`.
[[nodiscard]] PointSet voxelCenters(const VoxelModel& grid, std::uint8_t value);

}  // namespace voxnav

#pragma once
// Small hand-made worlds for the navigation tests: 5 cm voxels, boxes of voxels set to a value.

#include <cstdint>

#include <Eigen/Core>

#include <voxnav/core/voxel_class.h>

namespace voxnav::test {

constexpr double kS = 0.05;  ///< voxel size (m)

/// Sets the voxels of [lo, hi) that lie inside the grid to `v`.
inline void box(VoxelModel& m, Eigen::Vector3i lo, Eigen::Vector3i hi, std::uint8_t v = kHard) {
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x)
        if (m.geometry().contains(x, y, z)) m.at(x, y, z) = v;
}

}  // namespace voxnav::test

#pragma once
// Small box worlds for the pipeline tests.

#include <memory>

#include <voxnav/core/voxel_class.h>

namespace voxnav::test {

constexpr double kVoxel = 0.1;  // m

inline void box(VoxelModel& m, Eigen::Vector3i lo, Eigen::Vector3i hi, std::uint8_t v = kHard) {
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x) m.at(x, y, z) = v;
}

/// A 4 m x 2 m room of 10 cm voxels: a floor slab (top at z = 0.1 m) and 2.5 m of air above it,
/// open at the sides; no ceiling, so the pedestrian fits everywhere.
inline VoxelModel room() {
  VoxelModel m(GridGeometry({40, 20, 27}, {0, 0, 0}, kVoxel), kAir);
  box(m, {0, 0, 0}, {40, 20, 1});
  return m;
}

}  // namespace voxnav::test

// Dense label grids painted from the run-length sets of the navigation results: one pass over
// the runs, O(grid voxels) for the output's fill.

#include <voxnav/navigation/label_grids.h>

namespace voxnav {

DenseGrid<std::uint32_t> navigableLabels(const NavigableSpaceResult& space, NavigableVoxels which) {
  DenseGrid<std::uint32_t> out(space.geometry, 0u);
  if (which == NavigableVoxels::FloorAndLayer) {
    space.rejected.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
      for (int z = run.z0; z < run.z1; ++z) out.at(x, y, z) = 2;
    });
    space.space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
      for (int z = run.z0; z < run.z1; ++z) out.at(x, y, z) = 1;
    });
    return out;
  }
  const auto floorKind = static_cast<std::uint8_t>(NavLabel::Floor);
  const auto rejectedFloorKind = static_cast<std::uint8_t>(NavLabel::RejectedFloor);
  space.space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      if (space.kind[run.first + static_cast<std::uint32_t>(z - run.z0)] == floorKind) out.at(x, y, z) = 1;
    }
  });
  space.rejected.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      if (space.rejectedKind[run.first + static_cast<std::uint32_t>(z - run.z0)] == rejectedFloorKind) out.at(x, y, z) = 2;
    }
  });
  return out;
}

DenseGrid<std::uint32_t> nearestExitLabels(const DistanceFieldResult& field) {
  DenseGrid<std::uint32_t> out(field.geometry, 0u);
  field.space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      const std::uint16_t e = field.nearestExit[run.first + static_cast<std::uint32_t>(z - run.z0)];
      if (e != kNoExit) out.at(x, y, z) = e + 1u;
    }
  });
  return out;
}

}  // namespace voxnav

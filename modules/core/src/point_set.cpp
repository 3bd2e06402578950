#include <voxnav/core/point_set.h>

#include <cmath>
#include <stdexcept>

namespace voxnav {

GridGeometry boundingGeometry(const PointSet& points, double voxelSize, int padding) {
  if (!(voxelSize > 0.0)) throw std::invalid_argument("boundingGeometry: voxel size must be > 0");
  if (points.empty()) throw std::invalid_argument("boundingGeometry: no points");
  if (padding < 0) throw std::invalid_argument("boundingGeometry: padding must be >= 0");
  Eigen::Vector3d lo = points.front().cast<double>(), hi = lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  return GridGeometry::fromBounds(lo, hi, voxelSize, padding, "boundingGeometry");
}

VoxelModel voxelizePoints(const PointSet& points, const GridGeometry& geometry, std::size_t* outside) {
  VoxelModel m(geometry, kAir);
  std::size_t out = 0;
  for (const auto& p : points) {
    const Eigen::Vector3i v = geometry.voxelOf(p.cast<double>());
    if (geometry.contains(v)) m.at(v) = kHard;
    else ++out;
  }
  if (outside) *outside = out;
  return m;
}

PointSet voxelCenters(const VoxelModel& grid, std::uint8_t value) {
  PointSet pts;
  const auto& g = grid.geometry();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid[i] == value) pts.push_back(g.center(g.coords(i)).cast<float>());
  }
  return pts;
}

}  // namespace voxnav

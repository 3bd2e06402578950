#include <voxnav/core/grid_geometry.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

namespace voxnav {

bool GridGeometry::valid() const {
  return dims.minCoeff() >= 0 && std::isfinite(voxelSize) && voxelSize > 0.0 && origin.allFinite();
}

void GridGeometry::validate(const char* who) const {
  if (!valid()) {
    throw std::invalid_argument(std::string(who) + ": invalid grid geometry: " + describe());
  }
}

Eigen::Vector3i GridGeometry::coords(std::size_t i) const {
  const auto nx = static_cast<std::size_t>(dims.x());
  const auto ny = static_cast<std::size_t>(dims.y());
  const std::size_t x = i % nx;
  const std::size_t rest = i / nx;
  return {static_cast<int>(x), static_cast<int>(rest % ny), static_cast<int>(rest / ny)};
}

Eigen::Vector3i GridGeometry::voxelOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin) / voxelSize;
  // Clamp to the int range before converting so far-away points stay well defined.
  auto toInt = [](double v) {
    const double f = std::floor(v);
    return static_cast<int>(std::clamp(f, -2.0e9, 2.0e9));
  };
  return {toInt(q.x()), toInt(q.y()), toInt(q.z())};
}

Eigen::Vector3i GridGeometry::clampedVoxelOf(const Eigen::Vector3d& p) const {
  Eigen::Vector3i v = voxelOf(p);
  for (int a = 0; a < 3; ++a) v[a] = std::clamp(v[a], 0, std::max(0, dims[a] - 1));
  return v;
}

int GridGeometry::metresToVoxels(double metres) const {
  if (!(metres >= 0.0) || !std::isfinite(metres)) {
    throw std::invalid_argument("GridGeometry::metresToVoxels: length must be finite and >= 0, got " +
                                std::to_string(metres));
  }
  return static_cast<int>(std::floor(metres / voxelSize + 0.5 + 1e-6));
}

std::string GridGeometry::describe() const {
  std::ostringstream s;
  s << dims.x() << " x " << dims.y() << " x " << dims.z() << " voxels of " << voxelSize << " m at ("
    << origin.x() << ", " << origin.y() << ", " << origin.z() << ")";
  return s.str();
}

GridGeometry GridGeometry::fromBounds(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double voxelSize,
                                      int padding, const std::string& what, std::size_t bytesPerVoxel) {
  if (!(voxelSize > 0.0) || !std::isfinite(voxelSize)) {
    throw std::invalid_argument(what + ": the voxel size must be finite and > 0 m, got " + std::to_string(voxelSize));
  }
  if (padding < 0) throw std::invalid_argument(what + ": the padding must be >= 0 voxels, got " + std::to_string(padding));
  if (!min.allFinite() || !max.allFinite()) throw std::invalid_argument(what + ": the bounds are not finite");
  GridGeometry g;
  g.voxelSize = voxelSize;
  Eigen::Vector3d first, counts;
  for (int a = 0; a < 3; ++a) {
    // In double: 1e308 / 0.05 is inf, 2^32 / 0.05 is 8.6e10; both are caught by checkedGridDims.
    first[a] = std::floor(std::min(min[a], max[a]) / voxelSize) - padding;
    const double last = std::floor(std::max(min[a], max[a]) / voxelSize) + padding;
    counts[a] = last - first[a] + 1.0;
  }
  g.dims = checkedGridDims(counts, what, bytesPerVoxel);
  g.origin = first * voxelSize;
  return g;
}

Eigen::Vector3i checkedGridDims(const Eigen::Vector3d& counts, const std::string& what, std::size_t bytesPerVoxel) {
  constexpr double kMaxAxis = static_cast<double>(std::numeric_limits<int>::max());
  std::ostringstream dims;
  dims << counts.x() << " x " << counts.y() << " x " << counts.z() << " voxels";
  double total = static_cast<double>(std::max<std::size_t>(bytesPerVoxel, 1));
  for (int a = 0; a < 3; ++a) {
    if (std::isnan(counts[a]) || counts[a] < 1.0) {
      throw std::invalid_argument(what + ": a grid of " + dims.str() + " (at least one voxel per axis)");
    }
    total *= counts[a];
  }
  // Saturated to the largest size_t: the message then says "needs 16.00 EB", what it is, too big.
  const std::size_t bytes = total >= 1.8e19 ? std::numeric_limits<std::size_t>::max() : static_cast<std::size_t>(total);
  for (int a = 0; a < 3; ++a) {
    if (!(counts[a] <= kMaxAxis)) {
      throw MemoryLimitError(what + ": a grid of " + dims.str() + " (more than " + std::to_string(std::numeric_limits<int>::max()) +
                                 " along " + std::string(1, "xyz"[a]) + ")",
                             bytes, memoryLimit());
    }
  }
  const Eigen::Vector3i out(static_cast<int>(counts.x()), static_cast<int>(counts.y()), static_cast<int>(counts.z()));
  requireMemory(checkedBytes(static_cast<std::size_t>(out.x()) * static_cast<std::size_t>(out.y()),
                             static_cast<std::size_t>(out.z()) * std::max<std::size_t>(bytesPerVoxel, 1), what),
                what + ": a grid of " + dims.str());
  return out;
}

}  // namespace voxnav

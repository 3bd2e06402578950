#include <voxnav/core/grid_geometry.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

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

}  // namespace voxnav

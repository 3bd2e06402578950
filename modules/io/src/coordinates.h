#pragma once
// Plausible coordinates: what every scan reader (PCD, PLY, PTX, E57, 3DTK) and the stations reader
// accept as a point or a position, so that a file holding 1e308, inf or 2^32 is refused as bad
// input (InputError naming the file, exit code 3) instead of sizing a grid whose dimensions
// overflow `int` far downstream. Internal to the io module.
//
// The bound, kMaxCoordinate = 1e6 m (1000 km from the origin), is where the data stops meaning
// anything to voxnav, for two reasons. (1) Points are float32 (PointSet): between 2^19 and 2^20 m
// (524 to 1049 km) consecutive floats are 6.25 cm apart, more than a voxel of 5 cm, so farther out
// a scan is quantised coarser than the model it is carved into. (2) Grids are sized in int voxels:
// points within +-1e6 m span at most 2e6 m, which is 2e9 voxels of 1 mm, still below INT_MAX
// (2.147e9), so no dimension computed from accepted points overflows. Georeferenced scans (UTM
// northings of several 1e6 m) are refused with a message that says to shift them to a local origin.

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include <voxnav/core/errors.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav::io::detail {

/// The largest |x|, |y| or |z| (m) a point or position may have (see the file comment).
inline constexpr double kMaxCoordinate = 1e6;

/// "" when `p` is finite with every |coordinate| <= kMaxCoordinate, else what is wrong, e.g.
/// "(1e+308, 0, 0) is more than 1e6 m from the origin ...".
template <typename Derived>
std::string coordinateProblem(const Eigen::MatrixBase<Derived>& p) {
  bool finite = true, near = true;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double v = static_cast<double>(p[i]);
    if (!std::isfinite(v)) finite = false;
    else if (std::abs(v) > kMaxCoordinate) near = false;
  }
  if (finite && near) return {};
  std::ostringstream s;
  s.precision(12);
  s << '(';
  for (Eigen::Index i = 0; i < p.size(); ++i) s << (i ? ", " : "") << static_cast<double>(p[i]);
  s << ')';
  if (!finite) return s.str() + " is not finite";
  return s.str() + " is more than 1e6 m from the origin (float32 points resolve 6 cm or worse there, and " +
         "no building is that large): shift the data to a local origin";
}

/// Throws InputError(path, "<what> <problem>", line) when coordinateProblem(p) is not empty.
template <typename Derived>
void requirePlausible(const Eigen::MatrixBase<Derived>& p, const std::string& path, const std::string& what,
                      int line = 0) {
  const std::string problem = coordinateProblem(p);
  if (!problem.empty()) throw InputError(path, what + ' ' + problem, line);
}

/// A pose as read from a file: a plausible position and a finite, non-zero orientation.
inline void requirePlausiblePose(const Pose& pose, const std::string& path, const std::string& what, int line = 0) {
  requirePlausible(pose.position, path, what + " position", line);
  const Eigen::Vector4d q = pose.orientation.coeffs();
  if (!q.allFinite() || !(q.norm() > 1e-9)) {
    throw InputError(path, what + " orientation (quaternion " + std::to_string(q.w()) + ", " + std::to_string(q.x()) +
                               ", " + std::to_string(q.y()) + ", " + std::to_string(q.z()) + ") is not a rotation",
                     line);
  }
}

/// Every point of `points[0..count)` plausible; with `nanIsHole`, a point with a NaN coordinate is
/// a hole of an organised cloud (a beam without a return) and passes. The first bad one throws
/// InputError("<path>: <what> <index> (x, y, z) is ...").
inline void requirePlausiblePoints(const Eigen::Vector3f* points, std::size_t count, const std::string& path,
                                   bool nanIsHole, const std::string& what = "point") {
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3f& p = points[i];
    // One branch per point on the fast path: |x| <= bound is false for NaN and inf too.
    if (std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate && std::abs(p.z()) <= kMaxCoordinate) {
      continue;
    }
    if (nanIsHole && p.hasNaN()) continue;
    requirePlausible(p, path, what + ' ' + std::to_string(i));
  }
}

}  // namespace voxnav::io::detail

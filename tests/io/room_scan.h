#pragma once
// A scan of a known box room for the scan-file tests, computed by hand (no ray scene): the room's
// air is [0, 6] x [0, 4] x [0, 3] m; a window [1, 3] x [0.5, 2.5] m in the wall x = 6 lets beams
// out, so they return nothing (NaN points, "misses"). Every return lies exactly on a wall.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav::test {

inline const Eigen::Vector3d kRoomLo(0.0, 0.0, 0.0);
inline const Eigen::Vector3d kRoomHi(6.0, 4.0, 3.0);

/// Distance (m) of p to the nearest of the room's six wall planes.
inline double wallDistance(const Eigen::Vector3f& p) {
  double d = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    d = std::min(d, std::abs(static_cast<double>(p[a]) - kRoomLo[a]));
    d = std::min(d, std::abs(static_cast<double>(p[a]) - kRoomHi[a]));
  }
  return d;
}

/// Whether p lies in the room's box (to 1 mm).
inline bool insideRoom(const Eigen::Vector3f& p) {
  for (int a = 0; a < 3; ++a) {
    if (p[a] < kRoomLo[a] - 1e-3 || p[a] > kRoomHi[a] + 1e-3) return false;
  }
  return true;
}

/// A small spherical scanner: 72 columns of 5 degrees, 31 rows from +75 to -75 degrees.
inline ScannerModel roomScanner() {
  ScannerModel s;
  s.name = "room";
  s.columns = 72;
  s.rows = 31;
  s.azimuthStartDeg = 0.0;
  s.azimuthStepDeg = 5.0;
  s.elevationMaxDeg = 75.0;
  s.elevationStepDeg = 5.0;
  s.minRange = 0.1;
  s.maxRange = 30.0;
  return s;
}

/// A pose with rotation and translation: at (2.2, 1.7, 1.4), yaw 30, pitch 10, roll -5 degrees.
inline Pose roomPose() { return Pose::fromYawPitchRoll(Eigen::Vector3d(2.2, 1.7, 1.4), 30.0, 10.0, -5.0); }

/// The scan of the room from `pose`: world points on the walls, NaN through the window.
inline ScanResult roomScan(const Pose& pose, const std::string& name = "room") {
  ScanResult s;
  s.station.name = name;
  s.station.pose = pose;
  s.scanner = roomScanner();
  s.image.rows = s.scanner.rows;
  s.image.columns = s.scanner.columns;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d o = pose.position;
  for (int r = 0; r < s.scanner.rows; ++r) {
    for (int c = 0; c < s.scanner.columns; ++c) {
      const Eigen::Vector3d d = pose.orientation * s.scanner.direction(r, c);
      double t = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (d[a] > 1e-12) t = std::min(t, (kRoomHi[a] - o[a]) / d[a]);
        if (d[a] < -1e-12) t = std::min(t, (kRoomLo[a] - o[a]) / d[a]);
      }
      const Eigen::Vector3d p = o + t * d;
      const bool window =
          std::abs(p.x() - kRoomHi.x()) < 1e-9 && p.y() > 1.0 && p.y() < 3.0 && p.z() > 0.5 && p.z() < 2.5;
      if (window) {
        s.points.emplace_back(nan, nan, nan);
        s.image.range.push_back(nan);
      } else {
        s.points.push_back(p.cast<float>());
        s.image.range.push_back(static_cast<float>(t));
        ++s.hits;
      }
    }
  }
  s.beams = s.points.size();
  return s;
}

/// The rotation angle (radians) between two orientations.
inline double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.normalized().angularDistance(b.normalized());
}

/// The angle (radians) between two directions (atan2 of cross and dot, in double: acos of a float
/// dot product cannot resolve angles below 3e-4).
inline double directionAngle(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3d x = a.cast<double>(), y = b.cast<double>();
  return std::atan2(x.cross(y).norm(), x.dot(y));
}

/// For each direction in `got`, the angle to the nearest of `want` (the lists' orders may differ).
inline double worstNearestAngle(const std::vector<Eigen::Vector3f>& got, const std::vector<Eigen::Vector3f>& want) {
  double worst = 0.0;
  for (const auto& g : got) {
    double best = 10.0;
    for (const auto& w : want) best = std::min(best, directionAngle(g, w));
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace voxnav::test

#pragma once
// A full-size organised scan for the scan-file codec tests and the scan I/O benchmark, made in
// memory: 3600 x 1800 beams (0.1 degree steps, the terrestrial scanner's lattice) from a tilted,
// turned station, each return on an ellipsoid-like surface whose range varies with azimuth and
// elevation (so every coordinate has many significant digits), and a pattern of misses (NaN
// points): the sky above 80 degrees, a window, and every 97th beam.

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav::test {

/// The scan: `columns` x `rows` beams (default: full size), points in the world frame.
inline ScanResult fullSizeScan(int columns = 3600, int rows = 1800) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ScanResult s;
  s.station.name = "full";
  s.station.pose = Pose::fromYawPitchRoll(Eigen::Vector3d(12.345678901, -3.21, 1.5123), 33.3, 1.2, -0.7);
  s.image.rows = rows;
  s.image.columns = columns;
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns);
  s.image.range.resize(n);
  s.points.resize(n);
  const Eigen::Matrix3d r = s.station.pose.orientation.toRotationMatrix();
  // The trigonometry per column and per row, so that making the scan costs little next to the I/O.
  std::vector<double> cosAz(columns), sinAz(columns), cos2Az(columns);
  for (int c = 0; c < columns; ++c) {
    const double az = 360.0 * c / columns * kDeg;
    cosAz[c] = std::cos(az), sinAz[c] = std::sin(az), cos2Az[c] = std::cos(2.0 * az);
  }
  for (int row = 0; row < rows; ++row) {
    const double el = (90.0 - 180.0 * row / rows) * kDeg;
    const double cosEl = std::cos(el), sinEl = std::sin(el), wave = 0.37 * std::sin(7.0 * el);
    for (int c = 0; c < columns; ++c) {
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(c);
      const double az = 360.0 * c / columns * kDeg;
      const bool window = az > 1.0 && az < 1.4 && el > 0.1 && el < 0.5;
      if (el > 80.0 * kDeg || window || i % 97 == 0) {
        s.image.range[i] = nan;
        s.points[i] = Eigen::Vector3f(nan, nan, nan);
        continue;
      }
      const double range = 4.0 + 2.5 * cos2Az[c] * cosEl + wave + 1e-3 * static_cast<double>(i % 13);
      const Eigen::Vector3d d(cosEl * cosAz[c], cosEl * sinAz[c], sinEl);
      s.image.range[i] = static_cast<float>(range);
      s.points[i] = (s.station.pose.position + r * (range * d)).cast<float>();
      ++s.hits;
    }
  }
  s.beams = n;
  return s;
}

}  // namespace voxnav::test

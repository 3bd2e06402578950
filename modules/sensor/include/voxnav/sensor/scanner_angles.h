#pragma once
// Beam angles shared by ScannerModel::direction() and the simulator's per-row and per-column
// tables, so that both produce the same directions bit for bit.

#include <Eigen/Core>

namespace voxnav::detail {

constexpr double kPi = 3.14159265358979323846;

/// start + index * step, in degrees, converted to radians (index never accumulated).
[[nodiscard]] inline double beamAngleRad(double startDeg, double stepDeg, int index) {
  return (startDeg + static_cast<double>(index) * stepDeg) * (kPi / 180.0);
}

}  // namespace voxnav::detail

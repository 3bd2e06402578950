#pragma once
/// \file scanner.h
/// \brief A terrestrial laser scanner: its pose, angular sampling, range limits and noise.
///
/// Angle conventions (scanner frame: x forward, y left, z up, right-handed):
///  - azimuth theta: angle about +z, counter-clockwise seen from above, 0 along +x (the scanner's
///    forward direction), in degrees;
///  - elevation phi: angle above the horizontal plane, +90 straight up, -90 straight down;
///  - beam direction = (cos phi cos theta, cos phi sin theta, sin phi) in the scanner frame,
///    rotated into the world by the pose's orientation.
/// Range images: row 0 is the highest elevation (the top of the picture), rows go down; column 0
/// is the first azimuth and columns go counter-clockwise. Beam (row r, column c) has
///   theta = azimuthStart + c * azimuthStep,   phi = elevationMax - r * elevationStep.

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace voxnav {

/// Scanner frame to world: p_world = position + orientation * p_scanner (m).
struct Pose {
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  /// yaw about world z, then pitch about the new y, then roll about the new x (degrees, z-y'-x''
  /// intrinsic, the aerospace convention): R = Rz(yaw) * Ry(pitch) * Rx(roll).
  [[nodiscard]] static Pose fromYawPitchRoll(const Eigen::Vector3d& position, double yawDeg, double pitchDeg,
                                             double rollDeg);
};

struct ScannerModel {
  std::string name = "generic";
  int columns = 3600;            ///< azimuth samples
  int rows = 1800;               ///< elevation samples
  double azimuthStartDeg = 0.0;  ///< theta of column 0
  double azimuthStepDeg = 0.1;
  double elevationMaxDeg = 90.0;  ///< phi of row 0
  double elevationStepDeg = 0.1;
  double minRange = 0.5;         ///< returns nearer than this are dropped (m)
  double maxRange = 120.0;       ///< beams travel at most this far (m)
  double rangeNoiseSigma = 0.0;  ///< Gaussian range noise, standard deviation (m)
  std::uint64_t seed = 1;        ///< noise seed; the same seed gives the same noise whatever the thread count

  /// A generic terrestrial scanner: 0.1 x 0.1 degrees over the full dome (3600 x 1800 = 6.48 M
  /// beams, elevation 90 .. -89.9), 0.5-120 m, 2 mm noise.
  [[nodiscard]] static ScannerModel terrestrial();
  /// The coarse scanner of the demo: 0.5 x 0.5 degrees, elevation 90 .. -60 (720 x 301 beams),
  /// 0.3-30 m, no noise.
  [[nodiscard]] static ScannerModel demo();

  [[nodiscard]] std::size_t beams() const { return static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows); }
  /// Unit direction of beam (row, column) in the scanner frame.
  [[nodiscard]] Eigen::Vector3d direction(int row, int column) const;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

}  // namespace voxnav

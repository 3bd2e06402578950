// The scanner model: beam directions, validation, presets, and poses from yaw/pitch/roll.
//
// What: a terrestrial laser scanner samples a regular (azimuth, elevation) lattice, as the
// paper's section 4 describes ("the (virtual) scanner emits laser beams into many discrete
// (theta, phi)-directions"). Beam (row r, column c) has theta = azimuthStart + c * azimuthStep
// and phi = elevationMax - r * elevationStep (degrees), and the unit direction
// (cos phi cos theta, cos phi sin theta, sin phi) in the scanner frame (scanner.h).
//
// How: angles are formed in double from the integer indices (never accumulated, so beam 3599
// is as accurate as beam 0); the simulator precomputes the same sines and cosines per row and
// per column with detail::beamAngleRad(), so its directions equal direction() bit for bit.
//
// Cost: direction() is two sin/cos pairs; validate() is O(1).

#include <voxnav/sensor/scanner.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <voxnav/sensor/scanner_angles.h>

namespace voxnav {

Pose Pose::fromYawPitchRoll(const Eigen::Vector3d& position, double yawDeg, double pitchDeg, double rollDeg) {
  const double k = detail::kPi / 180.0;
  Pose p;
  p.position = position;
  p.orientation = Eigen::AngleAxisd(yawDeg * k, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitchDeg * k, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(rollDeg * k, Eigen::Vector3d::UnitX());
  p.orientation.normalize();
  return p;
}

ScannerModel ScannerModel::terrestrial() {
  ScannerModel s;
  s.name = "terrestrial";
  s.columns = 3600;
  s.rows = 1800;
  s.azimuthStartDeg = 0.0;
  s.azimuthStepDeg = 0.1;
  s.elevationMaxDeg = 90.0;
  s.elevationStepDeg = 0.1;
  s.minRange = 0.5;
  s.maxRange = 120.0;
  s.rangeNoiseSigma = 0.002;
  s.seed = 1;
  return s;
}

ScannerModel ScannerModel::demo() {
  ScannerModel s;
  s.name = "demo";
  s.columns = 720;
  s.rows = 301;
  s.azimuthStartDeg = 0.0;
  s.azimuthStepDeg = 0.5;
  s.elevationMaxDeg = 90.0;
  s.elevationStepDeg = 0.5;
  s.minRange = 0.3;
  s.maxRange = 30.0;
  s.rangeNoiseSigma = 0.0;
  s.seed = 1;
  return s;
}

Eigen::Vector3d ScannerModel::direction(int row, int column) const {
  const double theta = detail::beamAngleRad(azimuthStartDeg, azimuthStepDeg, column);
  const double phi = detail::beamAngleRad(elevationMaxDeg, -elevationStepDeg, row);
  const double cp = std::cos(phi);
  return {cp * std::cos(theta), cp * std::sin(theta), std::sin(phi)};
}

void ScannerModel::validate() const {
  auto fail = [this](const std::string& what) {
    std::ostringstream os;
    os << "ScannerModel '" << name << "': " << what;
    throw std::invalid_argument(os.str());
  };
  if (columns <= 0) fail("columns must be positive (got " + std::to_string(columns) + ")");
  if (rows <= 0) fail("rows must be positive (got " + std::to_string(rows) + ")");
  if (!std::isfinite(azimuthStartDeg)) fail("azimuthStartDeg must be finite");
  if (!(azimuthStepDeg > 0.0) || !std::isfinite(azimuthStepDeg)) fail("azimuthStepDeg must be positive and finite");
  if (!(elevationStepDeg > 0.0) || !std::isfinite(elevationStepDeg)) fail("elevationStepDeg must be positive and finite");
  // Columns may cover less than a full turn, never more: beams 360 degrees apart would repeat.
  if (static_cast<double>(columns) * azimuthStepDeg > 360.0 + 1e-9) {
    fail("columns * azimuthStepDeg exceeds 360 degrees");
  }
  if (!(elevationMaxDeg <= 90.0 + 1e-9) || !(elevationMaxDeg >= -90.0 - 1e-9)) {
    fail("elevationMaxDeg must lie in [-90, 90]");
  }
  const double lowest = elevationMaxDeg - static_cast<double>(rows - 1) * elevationStepDeg;
  if (lowest < -90.0 - 1e-9) fail("the lowest row (elevationMaxDeg - (rows - 1) * elevationStepDeg) is below -90 degrees");
  if (!(minRange >= 0.0) || !std::isfinite(minRange)) fail("minRange must be finite and >= 0");
  if (!(maxRange > minRange) || !std::isfinite(maxRange)) fail("maxRange must be finite and > minRange");
  if (!(rangeNoiseSigma >= 0.0) || !std::isfinite(rangeNoiseSigma)) fail("rangeNoiseSigma must be finite and >= 0");
}

}  // namespace voxnav

// ScannerModel and Pose: beam directions follow the documented conventions, presets have the
// stated sizes, validation names the bad field, yaw/pitch/roll turn the axes as stated.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <voxnav/sensor/scanner.h>

namespace voxnav {
namespace {

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

TEST(ScannerModel, DemoPresetIs720By301Beams) {
  const ScannerModel s = ScannerModel::demo();
  EXPECT_EQ(s.columns, 720);
  EXPECT_EQ(s.rows, 301);
  EXPECT_EQ(s.beams(), 216720u);
  EXPECT_DOUBLE_EQ(s.elevationMaxDeg - (s.rows - 1) * s.elevationStepDeg, -60.0);
  EXPECT_NO_THROW(s.validate());
}

TEST(ScannerModel, TerrestrialPresetIs648MillionBeamsOverTheDome) {
  const ScannerModel s = ScannerModel::terrestrial();
  EXPECT_EQ(s.beams(), 6480000u);
  EXPECT_NEAR(s.elevationMaxDeg - (s.rows - 1) * s.elevationStepDeg, -89.9, 1e-9);
  EXPECT_DOUBLE_EQ(s.rangeNoiseSigma, 0.002);
  EXPECT_NO_THROW(s.validate());
}

TEST(ScannerModel, DirectionsFollowTheAngleConventions) {
  const ScannerModel s = ScannerModel::demo();  // 0.5 degree steps, row 0 at +90
  expectNear(s.direction(0, 0), Eigen::Vector3d(0, 0, 1));       // straight up
  expectNear(s.direction(180, 0), Eigen::Vector3d(1, 0, 0));     // phi 0, theta 0: forward (+x)
  expectNear(s.direction(180, 180), Eigen::Vector3d(0, 1, 0));   // theta 90: left (+y), counter-clockwise
  expectNear(s.direction(180, 360), Eigen::Vector3d(-1, 0, 0));  // theta 180
  expectNear(s.direction(180, 540), Eigen::Vector3d(0, -1, 0));  // theta 270
  const double r = std::sqrt(0.5);
  expectNear(s.direction(270, 0), Eigen::Vector3d(r, 0, -r));    // phi -45: rows go down
  expectNear(s.direction(300, 0), Eigen::Vector3d(0.5, 0, -std::sqrt(3.0) / 2));  // the last row, -60
  for (int row : {0, 77, 300}) {
    for (int col : {0, 333, 719}) EXPECT_NEAR(s.direction(row, col).norm(), 1.0, 1e-15);
  }
}

TEST(ScannerModel, AzimuthStartShiftsTheFirstColumn) {
  ScannerModel s = ScannerModel::demo();
  s.azimuthStartDeg = -90.0;
  expectNear(s.direction(180, 0), Eigen::Vector3d(0, -1, 0));
}

TEST(ScannerModel, ValidateNamesTheBadField) {
  auto message = [](const ScannerModel& s) {
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ScannerModel s = ScannerModel::demo();
  s.columns = 0;
  EXPECT_NE(message(s).find("columns"), std::string::npos);
  EXPECT_NE(message(s).find("ScannerModel"), std::string::npos);
  s = ScannerModel::demo();
  s.rows = 400;  // 90 - 399 * 0.5 = -109.5
  EXPECT_NE(message(s).find("-90"), std::string::npos);
  s = ScannerModel::demo();
  s.azimuthStepDeg = 0.6;  // 720 * 0.6 = 432 degrees
  EXPECT_NE(message(s).find("360"), std::string::npos);
  s = ScannerModel::demo();
  s.maxRange = 0.2;
  EXPECT_NE(message(s).find("maxRange"), std::string::npos);
  s = ScannerModel::demo();
  s.minRange = -1;
  EXPECT_NE(message(s).find("minRange"), std::string::npos);
  s = ScannerModel::demo();
  s.rangeNoiseSigma = NAN;
  EXPECT_NE(message(s).find("rangeNoiseSigma"), std::string::npos);
  s = ScannerModel::demo();
  s.elevationStepDeg = 0;
  EXPECT_NE(message(s).find("elevationStepDeg"), std::string::npos);
}

TEST(Pose, YawNinetyTurnsXIntoY) {
  const Pose p = Pose::fromYawPitchRoll(Eigen::Vector3d(1, 2, 3), 90, 0, 0);
  expectNear(p.orientation * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
  expectNear(p.orientation * Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX());
  expectNear(p.orientation * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ());
  expectNear(p.position, Eigen::Vector3d(1, 2, 3));
}

TEST(Pose, PitchNinetyTurnsXDownAndRollNinetyTurnsYUp) {
  // Ry(+90) maps +x to -z (nose down for a positive pitch about y, right-handed); Rx(+90) maps +y to +z.
  expectNear(Pose::fromYawPitchRoll({0, 0, 0}, 0, 90, 0).orientation * Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ());
  expectNear(Pose::fromYawPitchRoll({0, 0, 0}, 0, 0, 90).orientation * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
}

TEST(Pose, AnglesComposeAsZYX) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): roll first about x, then pitch about y, then yaw about z.
  const Pose p = Pose::fromYawPitchRoll({0, 0, 0}, 90, 90, 0);
  expectNear(p.orientation * Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ());  // Ry sends x to -z; Rz keeps z
  expectNear(p.orientation * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());   // Ry sends z to x, Rz x to y
  const Pose q = Pose::fromYawPitchRoll({0, 0, 0}, 30, -20, 10);
  const double k = 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(30 * k, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-20 * k, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(10 * k, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((q.orientation.toRotationMatrix() - expected).norm(), 1e-12);
}

}  // namespace
}  // namespace voxnav

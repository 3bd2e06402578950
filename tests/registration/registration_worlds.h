#pragma once
// Worlds for the registration tests: an L-shaped room with furniture and a window (not symmetric,
// so every pose is determined) and a long featureless corridor (where sliding along it is not),
// built from box scripts and scanned with a coarse 1-degree scanner so that ASan runs stay short.

#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <voxnav/builders/box_script.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

namespace voxnav::test {

/// 6.4 x 4.4 x 2.9 m at 5 cm: slab, ceiling, walls 0.2 m thick, a block cut out of the north-east
/// corner (the room is an L), a window in the west wall (beams leave through it), a table, a
/// cabinet, a sofa and a pillar.
inline const char* kRoomScript =
    "grid(size = (6.4, 4.4, 2.9), voxel = 5cm)\n"
    "add box((0, 0, 0), (6.4, 4.4, 0.2))\n"
    "add box((0, 0, 2.7), (6.4, 4.4, 2.9))\n"
    "add box((0, 0, 0), (0.2, 4.4, 2.9))\n"
    "add box((6.2, 0, 0), (6.4, 4.4, 2.9))\n"
    "add box((0, 0, 0), (6.4, 0.2, 2.9))\n"
    "add box((0, 4.2, 0), (6.4, 4.4, 2.9))\n"
    "add box((4.4, 3.0, 0.2), (6.2, 4.2, 2.7))\n"
    "sub box((0, 1.2, 1.0), (0.2, 2.4, 2.0))\n"
    "add box((1.0, 0.9, 0.7), (2.0, 1.5, 0.75))\n"
    "add box((1.0, 0.9, 0.2), (1.05, 0.95, 0.7))\n"
    "add box((1.95, 0.9, 0.2), (2.0, 0.95, 0.7))\n"
    "add box((1.0, 1.45, 0.2), (1.05, 1.5, 0.7))\n"
    "add box((1.95, 1.45, 0.2), (2.0, 1.5, 0.7))\n"
    "add box((0.2, 2.8, 0.2), (0.7, 4.0, 2.0))\n"
    "add box((3.0, 0.2, 0.2), (5.0, 1.1, 0.65))\n"
    "add box((2.8, 2.6, 0.2), (3.1, 2.9, 2.7))\n";

/// 40 x 2.4 x 3 m at 10 cm: a corridor along x with nothing in it (2 m wide, 2.6 m high inside).
inline const char* kCorridorScript =
    "grid(size = (40, 2.4, 3.0), voxel = 10cm)\n"
    "add box((0, 0, 0), (40, 2.4, 0.2))\n"
    "add box((0, 0, 2.8), (40, 2.4, 3.0))\n"
    "add box((0, 0, 0), (40, 0.2, 3.0))\n"
    "add box((0, 2.2, 0), (40, 2.4, 3.0))\n";

inline RayScene::ConstPtr sceneOf(const char* script) {
  auto model = std::make_shared<const VoxelModel>(rasterizeBoxes(evaluateBoxScript(script, "world.boxes")));
  return std::make_shared<VoxelScene>(model, ClassScheme::Model);
}

/// 1 x 1 degree, elevation 90 .. -60 (360 x 151 beams), 0.3 - 30 m, 2 mm range noise.
inline ScannerModel coarseScanner(double maxRange = 30.0) {
  ScannerModel s = ScannerModel::demo();
  s.name = "coarse";
  s.columns = 360;
  s.rows = 151;
  s.azimuthStepDeg = 1.0;
  s.elevationStepDeg = 1.0;
  s.maxRange = maxRange;
  s.rangeNoiseSigma = 0.002;
  return s;
}

inline ScanResult simulate(const RayScene::ConstPtr& scene, const ScannerModel& scanner, const std::string& name,
                           const Pose& pose) {
  ScanSimulator sim;
  sim.setScene(scene);
  sim.setScanner(scanner);
  ScanResult r;
  sim.simulate(Station{name, pose}, r);
  return r;
}

/// The true stations of the room scans.
inline Pose roomStationA() { return Pose::fromYawPitchRoll({1.5, 2.2, 1.5}, 0, 0, 0); }
inline Pose roomStationB() { return Pose::fromYawPitchRoll({4.0, 1.9, 1.3}, 40, 0, 0); }
inline Pose roomStationC() { return Pose::fromYawPitchRoll({2.4, 3.6, 1.6}, -120, 0, 0); }

/// A world-frame error of 0.3 m and 5 degrees about the scanner: the given pose is
/// T(shift) * pose * R(5 deg about a tilted axis), so the scan's points are moved by
/// error = given * pose^-1.
inline Eigen::Isometry3d poseError(const Pose& truth, const Eigen::Vector3d& shiftDirection,
                                   const Eigen::Vector3d& axis, double shiftM = 0.3, double angleDeg = 5.0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = truth.orientation.toRotationMatrix();
  t.translation() = truth.position;
  Eigen::Isometry3d given = t;
  given.translation() += shiftM * shiftDirection.normalized();
  given.linear() = Eigen::AngleAxisd(angleDeg * 3.14159265358979323846 / 180.0, axis.normalized()).toRotationMatrix() *
                   t.linear();
  return given * t.inverse();
}

/// Angle (degrees) between two orientations.
inline double angleBetweenDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180.0 / 3.14159265358979323846;
}

}  // namespace voxnav::test

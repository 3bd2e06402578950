#pragma once
/// \file levelling.h
/// \brief Levelling: the rotation that makes the floor the scans stand on horizontal.
///
/// Navigation works in a z-up world: a floor is a run of voxels at one height. Scans whose frame
/// is tilted (a robot's scanner mounted a few degrees off, a terrestrial scanner without its
/// compensator) put a level floor on a slope: 3.7 degrees is 0.65 m over a 10 m corridor, so the
/// floor spreads over 13 voxel layers and every gap in it is a step. Terrestrial scanners level
/// their scans with an inclinometer; scans without one are levelled here from their geometry.
///
/// The floor: among the returns at least 0.1 m below the lowest scanner (a floor lies below the
/// scanners, a ceiling above), downsampled to one point per 5 cm voxel, the plane with the most
/// inliers within `distance` whose normal is within `maxTiltDeg` of z (RANSAC,
/// pcl::SACSegmentation with SACMODEL_PERPENDICULAR_PLANE, then refined on its inliers). It is
/// accepted when it holds at least `minShare` of those points. The correction rotates the world
/// about the reference scanner's position so that the plane's normal becomes +z (the smallest
/// such rotation: no turn about z), so the reference scanner keeps its position and heading.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <voxnav/sensor/scan_cloud.h>

namespace voxnav {

struct LevellingSettings {
  double maxTiltDeg = 10.0;   ///< floors tilted more than this are not looked for (ramps are)
  double distance = 0.03;     ///< RANSAC inlier distance (m): a floor's flatness plus noise
  double minShare = 0.2;      ///< of the points below the scanners
  std::size_t reference = 0;  ///< the scan whose scanner position is the pivot
};

struct LevellingResult {
  bool found = false;
  std::string reason;                      ///< when not found: why not
  Eigen::Vector3d normal{0, 0, 1};         ///< the floor's normal before levelling (z >= 0)
  double tiltDeg = 0.0;                    ///< angle between the normal and z
  double floorZ = 0.0;                     ///< the floor's height under the pivot after levelling (m)
  std::size_t points = 0, inliers = 0;     ///< downsampled points below the scanners, and on the floor
  /// World-frame rotation about the pivot: p_levelled = correction * p (identity when not found).
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
};

/// Finds the floor of `scans` (world frame) and the rotation that levels it.
[[nodiscard]] LevellingResult findLevelling(const std::vector<ScanCloud>& scans, const LevellingSettings& settings = {});

}  // namespace voxnav

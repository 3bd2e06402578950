#pragma once
/// \file threedtk.h
/// \brief 3DTK ("uos") scans: `scanNNN.3d` point files with their `scanNNN.pose` files, as
///        ScanClouds in our frame (metres, right-handed, z up).
///
/// The files, as 3DTK (The 3D Toolkit, slam6d) reads them with its `uos` format:
///  - `scanNNN.3d`: ASCII, one point per line, `x y z [more columns]` in **centimetres** in the
///    scanner's frame; extra columns (reflectance, colour, ...) are ignored. An optional first
///    line `W x H` (3DTK's old header) is skipped, as are blank lines and `#` comments.
///  - `scanNNN.pose` beside it: line 1 the scanner position (cm), line 2 three Euler angles
///    (degrees), both in 3DTK's world frame.
///  - `config.ini` beside them (optional): `min=` and `max=` point distances (cm), 3DTK's range
///    filter, used as the defaults of ThreeDtkOptions.
///
/// 3DTK's frame is LEFT-handed: x right, y up, z forward. Its pose (EulerToMatrix4 and
/// transform3 in 3DTK's slam6d/globals.icc) maps a scanner point s to the 3DTK world as
///   w3 = M3 * s + t3,   M3 = Rx(rx) * Ry(ry) * Rz(rz),
/// with the textbook matrices Rx(a) = [1 0 0; 0 cos -sin; 0 sin cos], Ry(a) = [cos 0 sin; 0 1 0;
/// -sin 0 cos], Rz(a) = [cos -sin 0; sin cos 0; 0 0 1] and (rx, ry, rz) the angles of line 2.
///
/// Our frame from 3DTK's (the inverse of 3DTK's own xyz importer, ScanDataTransform_xyz):
///   p = C * p3,   C = 0.01 * P,   P = [ 0  0  1 ]     x =  z3 / 100   (forward)
///                                     [-1  0  0 ]     y = -x3 / 100   (left)
///                                     [ 0  1  0 ]     z =  y3 / 100   (up)
/// P is a reflection (det P = -1), which turns the left-handed frame into a right-handed one.
/// Applied to both frames, a scan's pose becomes
///   p_world = R * p_scanner + t,   R = P * M3 * P^T (a proper rotation),   t = 0.01 * P * t3,
/// with p_scanner = 0.01 * P * s: the scanner frame becomes x forward, y left, z up, like ours
/// (scanner.h). This is what readThreeDtkScan() returns: world points and the pose (R, t). A .3d
/// file keeps no beam layout, so the only misses are the points at the maximum range.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav::io {

/// The reflection P above: our axes from 3DTK's (unitless; multiply by 0.01 for cm to m).
[[nodiscard]] Eigen::Matrix3d threeDtkAxes();

/// 3DTK's rotation M3 = Rx(rx) Ry(ry) Rz(rz) of the Euler angles (rx, ry, rz) in degrees.
[[nodiscard]] Eigen::Matrix3d threeDtkRotation(const Eigen::Vector3d& eulerDeg);

/// A 3DTK point (cm, 3DTK's left-handed y-up frame) in our frame (m, right-handed, z up): C * p3.
[[nodiscard]] Eigen::Vector3d fromThreeDtk(const Eigen::Vector3d& pointCm);

/// A 3DTK pose (position in cm, Euler angles in degrees, 3DTK's frame) as our Pose (see above).
[[nodiscard]] Pose poseFromThreeDtk(const Eigen::Vector3d& positionCm, const Eigen::Vector3d& eulerDeg);

/// The inverse: the 3DTK position (cm) and Euler angles (degrees) of `pose` (3DTK's
/// Matrix4ToEuler branch choice: ry in [-90, 90] degrees when M3(0,0) > 0, else 180 - asin).
void poseToThreeDtk(const Pose& pose, Eigen::Vector3d& positionCm, Eigen::Vector3d& eulerDeg);

/// What becomes of a point at (or beyond) the maximum range. Scanners such as the SICK LMS of
/// 3DTK's sample data report "no echo" as a point at the maximum range (3276 cm there), so
/// such a point is no surface, but its beam went that far.
enum class MaxRangePoints {
  Miss,  ///< a beam without a return: its world direction goes to ScanCloud::misses (default)
  Drop,  ///< dropped
  Keep,  ///< kept as a return
};

struct ThreeDtkOptions {
  /// Points nearer to the scanner than this (m) are dropped (3DTK's data has the robot's own
  /// body at 13 cm); unset: config.ini's `min` when the file is there, else 0.
  std::optional<double> minRange;
  /// The scanner's maximum range (m), kept as ScanCloud::maxRange; unset: config.ini's `max`
  /// when present, else 0 (unknown: no point counts as at the maximum range).
  std::optional<double> maxRange;
  /// Points at least maxRange - maxRangeTolerance from the scanner.
  MaxRangePoints atMaxRange = MaxRangePoints::Miss;
  double maxRangeTolerance = 0.01;  ///< m
  /// Read config.ini beside the scan for the unset ranges.
  bool useConfigIni = true;
};

/// Reads one 3DTK scan: `path` is the `scanNNN.3d` file, its pose is `scanNNN.pose` beside it.
/// The name of the ScanCloud is the file stem (`scan000`).
/// \param[in] path    the .3d file.
/// \param[in] options range limits (see ThreeDtkOptions).
/// \return world points (m), the pose, and as misses the directions of the points at the maximum
///         range (ThreeDtkOptions::atMaxRange). Throws InputError naming the file and line for
///         a missing pose file, a line that is not numbers, fewer than 3 columns, or a bad pose.
[[nodiscard]] ScanCloud readThreeDtkScan(const std::string& path, const ThreeDtkOptions& options = {});

/// Reads `scan000.3d`, `scan001.3d`, ... of a directory until the first number without a file
/// (3DTK's own rule). Throws InputError when the directory holds no scan000.3d.
[[nodiscard]] std::vector<ScanCloud> readThreeDtkDirectory(const std::string& directory,
                                                           const ThreeDtkOptions& options = {});

/// Writes a ScanCloud as `path` (.3d, cm, 3DTK's frame, scanner coordinates, 4 decimals) and the
/// `.pose` beside it (for tests and for handing our scans to 3DTK). Misses are not written.
/// Atomic per file. Throws std::invalid_argument when `path` does not end in `.3d`.
void writeThreeDtkScan(const std::string& path, const ScanCloud& scan);

}  // namespace voxnav::io

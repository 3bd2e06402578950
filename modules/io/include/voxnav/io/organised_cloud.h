#pragma once
/// \file organised_cloud.h
/// \brief Simulated or real scans as organised point clouds: one point per beam, in the layout of
///        the range image, with the scanner pose (PCL types stay inside io's .cpp).
///
/// A PCD written by writeOrganisedCloud() reads in PCL (pcl::io::loadPCDFile into a
/// pcl::PointCloud<pcl::PointXYZ>, `cloud.isOrganized()` is true, `cloud.at(column, row)`),
/// CloudCompare and Open3D:
/// \code
///   # .PCD v0.7 - Point Cloud Data file format
///   VERSION 0.7
///   FIELDS x y z                     (x y z normal_x normal_y normal_z curvature with normals)
///   SIZE 4 4 4
///   TYPE F F F
///   COUNT 1 1 1
///   WIDTH 720                        range image columns (azimuth samples)
///   HEIGHT 301                       range image rows (elevation samples, row 0 highest)
///   VIEWPOINT 6.5 5.2 1.6 1 0 0 0    the station pose: tx ty tz qw qx qy qz (m; scanner to world)
///   POINTS 216720
///   DATA binary
/// \endcode
/// Point (row r, column c) is number r * WIDTH + c; beams without a return are NaN points
/// (is_dense false). Coordinates are world positions (m, z up), not scanner-frame ones, so the
/// scans of a project overlay without transforming; the VIEWPOINT says where each was taken.

#include <string>

#include <voxnav/core/point_set.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/sensor/scan_result.h>

namespace voxnav::io {

/// Writes one scan, atomically, by the extension of `path`:
///  - `.pcd`: the organised cloud described above, binary; with the normals when the scan has
///    them (ScanResult::normals, one per point), as x y z normal_x normal_y normal_z curvature
///    (curvature 0), PCL's PointNormal layout;
///  - `.ply`: the points with a return only (an unorganised binary PLY, the pose in PCL's camera element, see
///    cloud_export.h).
/// Throws std::invalid_argument for another extension or when scan.points does not hold
/// rows x columns points (or normals, when present, not one per point); std::runtime_error
/// naming the path when the file cannot be written.
/// \param[in] path the output file.
/// \param[in] scan the scan: its points (organised), normals (optional) and station pose.
void writeOrganisedCloud(const std::string& path, const ScanResult& scan);

/// writeOrganisedCloud in the encodings of `options` (PCD ascii, binary or binary_compressed; PLY
/// ascii or binary, with the pose in PCL's camera element). Same contract as above.
/// \param[in] path    the output file (.pcd or .ply).
/// \param[in] scan    the scan.
/// \param[in] options the encodings.
void writeOrganisedCloud(const std::string& path, const ScanResult& scan, const CloudWriteOptions& options);

/// An organised cloud as read back.
struct OrganisedCloud {
  int width = 0;   ///< points per row (range image columns)
  int height = 0;  ///< rows (1 for an unorganised cloud)
  PointSet points;  ///< width * height points, row-major; NaN where a beam returned nothing
  Pose viewpoint;   ///< the PCD VIEWPOINT or the PLY camera element (identity pose when absent)
  [[nodiscard]] bool organised() const { return height > 1; }
  /// Points with finite coordinates.
  [[nodiscard]] std::size_t finiteCount() const;
};

/// Reads a PCD or PLY cloud keeping its layout, NaN points and viewpoint (x, y, z fields, float or
/// double; other fields ignored; PCD in any encoding, PLY's pose from PCL's camera element).
/// The size the header declares is checked against the file's size before anything is allocated.
/// \param[in] path a .pcd or .ply file.
/// \return the cloud; throws InputError naming the file when it cannot be read or has no x, y, z.
[[nodiscard]] OrganisedCloud readOrganisedCloud(const std::string& path);

}  // namespace voxnav::io

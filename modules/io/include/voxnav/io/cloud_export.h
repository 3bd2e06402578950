#pragma once
/// \file cloud_export.h
/// \brief Point clouds in PCD and PLY files, through PCL (PCL types stay inside io's .cpp).
///
/// The format follows the extension, case-insensitively: `.pcd` (binary PCD, the scanner pose in
/// its VIEWPOINT line) or `.ply` (binary little-endian PLY of x, y, z, without the scanner pose:
/// PCL 1.13's PLY reader cannot return the pose of PCL's `camera` element and warns about it on
/// every read, so the PLY writer leaves it out; keep scans with poses in PCD). Points are world
/// positions in metres (z up). Writes are atomic (atomic_file.h).

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <voxnav/core/point_set.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav::io {

enum class CloudFormat { Pcd, Ply };

/// The format of `path` from its extension. Throws std::invalid_argument naming the path for
/// any extension other than .pcd / .ply.
/// \param[in] path a file name.
[[nodiscard]] CloudFormat cloudFormatFromPath(const std::string& path);

/// Writes `points` as a binary PCD or PLY file (by extension), atomically. An empty set gives a
/// valid file with no points.
/// \param[in] path        the output file (.pcd or .ply).
/// \param[in] points      world positions (m).
/// \param[in] viewpoint   the scanner position (m), stored as the PCD's VIEWPOINT (not in PLY).
/// \param[in] orientation the scanner orientation, stored as the PCD's VIEWPOINT (not in PLY).
void writePointCloud(const std::string& path, const PointSet& points,
                     const Eigen::Vector3f& viewpoint = Eigen::Vector3f::Zero(),
                     const Eigen::Quaternionf& orientation = Eigen::Quaternionf::Identity());

/// Writes the centres of the voxels of `grid` that hold `value` as a point cloud (by extension).
/// \param[in] path  the output file (.pcd or .ply).
/// \param[in] grid  the model.
/// \param[in] value the voxel value to export (e.g. kHard).
void writeVoxelCloud(const std::string& path, const VoxelModel& grid, std::uint8_t value);

/// Reads the x, y, z fields of a PCD or PLY file (by extension; float or double fields).
/// Points with a non-finite coordinate (the holes of organized scans) are dropped.
/// \param[in]  path        a .pcd or .ply file.
/// \param[out] viewpoint   when not null, receives the sensor origin (m; zero when absent, and
///                         always zero for PLY, see above).
/// \param[out] orientation when not null, receives the sensor orientation (identity when absent
///                         and for PLY).
/// \return the points; throws InputError naming the file when it cannot be read or has no x, y, z.
[[nodiscard]] PointSet readPointCloud(const std::string& path, Eigen::Vector3f* viewpoint = nullptr,
                                      Eigen::Quaternionf* orientation = nullptr);

}  // namespace voxnav::io

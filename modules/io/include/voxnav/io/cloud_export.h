#pragma once
/// \file cloud_export.h
/// \brief Point clouds in PCD and PLY files, read and written by our own codecs at disk speed
///        (PCL's LZF for binary_compressed PCD; docs/formats.md).
///
/// The format follows the extension, case-insensitively: `.pcd` (binary PCD by default, the
/// scanner pose in its VIEWPOINT line) or `.ply` (binary little-endian PLY of x, y, z by default;
/// the scanner pose, when it is not the identity, in PCL's `camera` element: view_px/py/pz and
/// the rows of the rotation as x_axis, y_axis, z_axis). Points are world positions in metres
/// (z up). Writes are atomic (atomic_file.h). The readers take any PCD field layout (x y z as F4
/// or F8, other fields skipped) in ascii, binary or binary_compressed, and PLY in ascii, binary
/// little- or big-endian (vertex x y z float or double, other properties and elements skipped).

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <voxnav/core/point_set.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav::io {

enum class CloudFormat { Pcd, Ply };

/// How a PCD file stores its points (the DATA line).
enum class PcdEncoding {
  Ascii,             ///< one point per line, numbers in their shortest exact form, NaN as "nan"
  Binary,            ///< the points' bytes as in memory (little-endian), row-major
  BinaryCompressed,  ///< field after field (x of every point, then y, ...), LZF-compressed (PCL's lzf)
};

/// How a PLY file stores its vertices (the format line).
enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

/// The encodings writePointCloud and writeOrganisedCloud use.
struct CloudWriteOptions {
  PcdEncoding pcd = PcdEncoding::Binary;
  PlyEncoding ply = PlyEncoding::BinaryLittleEndian;
};

/// "ascii", "binary" or "binary_compressed" (the PCD DATA keyword).
[[nodiscard]] const char* pcdEncodingName(PcdEncoding encoding);
/// "ascii", "binary_little_endian" or "binary_big_endian" (the PLY format keyword).
[[nodiscard]] const char* plyEncodingName(PlyEncoding encoding);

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

/// writePointCloud in the encodings of `options`, with the pose as a Pose (position m, orientation
/// scanner to world; stored in double precision in the PCD VIEWPOINT).
/// \param[in] path    the output file (.pcd or .ply).
/// \param[in] points  world positions (m).
/// \param[in] pose    the scanner pose (PLY: the camera element, left out when it is the identity).
/// \param[in] options the PCD / PLY encoding.
void writePointCloud(const std::string& path, const PointSet& points, const Pose& pose, const CloudWriteOptions& options);

/// A binary unorganised PCD written in parts: the returns of many scans in one file without
/// holding them at once (`voxnav simulate`'s merged.pcd). The header is written by close(), at
/// a fixed size reserved at the start (padded with blanks in its first comment line), so the
/// points stream straight to the file. Atomic: nothing appears at `path` unless close() succeeds.
class PcdStreamWriter {
 public:
  /// \param[in] path the output .pcd file; throws std::runtime_error when it cannot be created.
  explicit PcdStreamWriter(const std::string& path);
  ~PcdStreamWriter();
  PcdStreamWriter(const PcdStreamWriter&) = delete;
  PcdStreamWriter& operator=(const PcdStreamWriter&) = delete;
  /// Appends the points of `points` whose coordinates are finite.
  void append(const PointSet& points);
  /// Points appended so far.
  [[nodiscard]] std::size_t count() const;
  /// Writes the header and renames the file into place.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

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

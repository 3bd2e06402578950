#pragma once
/// \file scan_file.h
/// \brief Real (and simulated) scan files of every supported format as ScanClouds: one entry
///        point for carving, registration and `voxnav info`.
///
/// | format | extension | scans per file | pose | misses (no-return beams) |
/// |---|---|---|---|---|
/// | PCD | `.pcd` | 1 | VIEWPOINT (tx ty tz qw qx qy qz) | organised PCD (HEIGHT > 1): NaN points, directions inferred
/// | | PLY | `.ply` | 1 | PCL's `camera` element when present, else ScanReadOptions::plyPose, else identity | none | |
/// 3DTK | `.3d` (+ `.pose`) | 1 | the `.pose` file (converted, threedtk.h) | none | | PTX | `.ptx` | 1 or more | the
/// 4x4 matrix of each scan's header | `0 0 0` points, directions inferred | | E57 | `.e57` | 0 or more | each `/data3D`
/// child's pose | invalid state 1 (direction known) |
///
/// Frames: a ScanCloud holds world points (m, z up) and the scanner-to-world pose. PCD and PLY
/// files hold world points already (our writers put world coordinates in them and the pose in the
/// VIEWPOINT, organised_cloud.h); the pose is not applied to them again. 3DTK, PTX and E57 files
/// hold scanner-frame points, which the reader maps into the world with the file's pose.
/// See docs/scans.md for every format's details and error messages.

#include <optional>
#include <string>
#include <vector>

#include <voxnav/io/threedtk.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav::io {

enum class ScanFormat { Pcd, Ply, ThreeDtk, Ptx, E57 };

/// The format of `path` by its extension, case-insensitively: .pcd, .ply, .3d (3DTK), .ptx, .e57.
/// Throws std::invalid_argument naming the path and the supported extensions otherwise.
/// \param[in] path a file name.
[[nodiscard]] ScanFormat scanFormatFromPath(const std::string& path);

/// The format's name ("PCD", "PLY", "3DTK", "PTX", "E57").
[[nodiscard]] const char* scanFormatName(ScanFormat format);

struct ScanReadOptions {
  ThreeDtkOptions threeDtk;  ///< range limits of 3DTK scans
  /// The pose of a PLY scan whose file has none (a sidecar pose, e.g. the station of the same
  /// name from a stations file): PLY files keep world points, so it is recorded, not applied.
  std::optional<Pose> plyPose;
};

/// Reads every scan of a scan file (by extension, scanFormatFromPath).
/// \param[in] path    the file.
/// \param[in] options format-specific options.
/// \return the scans in file order (E57 and PTX files may hold several, an E57 file none).
///         Throws InputError naming the file (and line, for text formats) for bad data,
///         std::invalid_argument for an unknown extension.
[[nodiscard]] std::vector<ScanCloud> readScans(const std::string& path, const ScanReadOptions& options = {});

/// One paragraph for `--help`: the formats, their extensions, poses and units.
[[nodiscard]] std::string describeScanFormats();

}  // namespace voxnav::io

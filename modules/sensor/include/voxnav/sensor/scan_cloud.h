#pragma once
/// \file scan_cloud.h
/// \brief One scan as carving and registration see it: where the scanner stood, where each beam
///        ended, and which way the beams went that returned nothing.
///
/// Every scan source becomes a ScanCloud: simulated scans (ScanResult), range images with their
/// scanner model and pose, organised clouds (PCD with VIEWPOINT, PTX), 3DTK scans and E57 files
/// (io/scan_file.h). Coordinates are world positions in metres, z up; `pose` maps the scanner
/// frame to the world (scanner.h).
///
/// No-return beams ("misses"): a carver may carve them as transparent up to a maximum range, so
/// their world directions are kept when the source knows them: simulated scans and range images
/// (from the scanner model), E57 spherical coordinates with an invalid range, and organised
/// clouds, where the direction of a NaN/zero point at (row r, column c) is inferred from the
/// spherical lattice of the returns (scanCloudFromOrganised below).

#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/point_set.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scan_sampling.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav {

struct ScanCloud {
  std::string name;                       ///< station name or file stem, for messages and outputs
  Pose pose;                              ///< scanner to world
  PointSet points;                        ///< the returns (world frame, m), all finite
  std::vector<Eigen::Vector3f> misses;    ///< unit world directions of beams without a return (when known)
  double maxRange = 0.0;                  ///< the scanner's maximum range (m) when known, else 0
  ScanSampling sampling;                  ///< the scanner's angular steps and blind cone when the source states them
  /// False when the file stated no pose and `pose` is the identity by default (a PLY, or a PCD
  /// without VIEWPOINT): carving it from the origin is then most likely wrong.
  bool poseStated = true;

  [[nodiscard]] Eigen::Vector3f origin() const { return pose.position.cast<float>(); }
  [[nodiscard]] std::size_t beams() const { return points.size() + misses.size(); }
};

/// A simulated scan: its returns, and the scanner-model directions of its NaN beams.
[[nodiscard]] ScanCloud scanCloudFrom(const ScanResult& scan);

/// A range image (rows x columns of ranges in metres, NaN = no return) taken with `scanner` at `pose`.
/// Throws std::invalid_argument when the image size does not match the scanner.
[[nodiscard]] ScanCloud scanCloudFromRangeImage(const RangeImage& image, const ScannerModel& scanner,
                                                const Pose& pose, const std::string& name);

/// An organised cloud of `width` x `height` world points (row-major; a non-finite point is a
/// beam without a return) taken from `pose`. The directions of the misses are inferred from the
/// returns: in the scanner frame, every row of a spherical scanner has one elevation and every
/// column one azimuth (or, for column-major scanners such as PTX's, the other way round; whichever
/// fits the returns better is used), taken as the mean over the row's / column's returns (azimuths
/// weighted by the cosine of the elevation). The lattice's angular sampling (steps, lowest and
/// highest elevation) becomes the scan's `sampling` when the returns lie on a spherical lattice
/// (scan_cloud.cpp says when). A miss
/// whose row or column holds no return gets no direction and is dropped (counted in `*dropped`).
/// An unorganised cloud (height 1) keeps no misses. The lattice is taken by value: moved in, its
/// storage becomes the returns (compacted in place), so a scan is never held twice.
[[nodiscard]] ScanCloud scanCloudFromOrganised(PointSet organised, int width, int height, const Pose& pose,
                                               const std::string& name, std::size_t* dropped = nullptr);

}  // namespace voxnav

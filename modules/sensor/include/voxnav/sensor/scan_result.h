#pragma once
/// \file scan_result.h
/// \brief What one scanner station records: a range image and an organised point cloud, with the
///        station (name and pose) and the scanner model that took it. Simulated scans
///        (simulation/scan_simulator.h) and scan files (io/organised_cloud.h) both produce it.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/point_set.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav {

/// A range image: rows x columns of ranges (m), NaN where the beam returned nothing.
struct RangeImage {
  int rows = 0, columns = 0;
  std::vector<float> range;  ///< row-major, row 0 = highest elevation (scanner.h)
  [[nodiscard]] float at(int row, int column) const {
    return range[static_cast<std::size_t>(row) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(column)];
  }
};

/// A scanner position: a name for messages and file names, and the scanner-to-world pose.
struct Station {
  std::string name;
  Pose pose;
};

struct ScanResult {
  Station station;
  ScannerModel scanner;
  RangeImage image;
  /// Organised cloud: width = columns, height = rows, point (r, c) at index r * columns + c, in
  /// the world frame (m); NaN coordinates where the beam returned nothing.
  PointSet points;
  std::vector<Eigen::Vector3f> normals;  ///< per point, when requested (NaN where no return)
  std::vector<float> incidenceDeg;       ///< angle between beam and surface normal (degrees), when requested
  std::size_t beams = 0, hits = 0;
  double seconds = 0.0;
};

/// The hit points of several scans in one cloud (NaNs dropped).
[[nodiscard]] PointSet mergeScans(const std::vector<ScanResult>& scans);

}  // namespace voxnav

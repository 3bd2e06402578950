#pragma once
/// \file scan_simulator.h
/// \brief Simulated laser scans: one station = one range image and one organised point cloud.

#include <memory>
#include <string>
#include <vector>

#include <voxnav/core/point_set.h>
#include <voxnav/scan/ray_scene.h>
#include <voxnav/scan/scanner.h>

namespace voxnav {

/// A range image: rows x columns of ranges (m), NaN where the beam returned nothing.
struct RangeImage {
  int rows = 0, columns = 0;
  std::vector<float> range;  ///< row-major, row 0 = highest elevation (scanner.h)
  [[nodiscard]] float at(int row, int column) const {
    return range[static_cast<std::size_t>(row) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(column)];
  }
};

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

class ScanSimulator {
 public:
  void setScene(RayScene::ConstPtr scene) { scene_ = std::move(scene); }
  void setScanner(const ScannerModel& s) { scanner_ = s; }
  /// 0 (default): all cores.
  void setThreads(int n) { threads_ = n; }
  /// Compute the hit normals and incidence angles too.
  void setWantNormals(bool w) { normals_ = w; }

  /// Casts every beam of the scanner from the station. Noise (if any) is drawn per beam from a
  /// counter-based generator keyed by (seed, beam index), so results do not depend on threads.
  void simulate(const Station& station, ScanResult& result) const;
  [[nodiscard]] const char* className() const { return "ScanSimulator"; }

 private:
  RayScene::ConstPtr scene_;
  ScannerModel scanner_ = ScannerModel::demo();
  int threads_ = 0;
  bool normals_ = false;
};

/// The hit points of several scans in one cloud (NaNs dropped).
[[nodiscard]] PointSet mergeScans(const std::vector<ScanResult>& scans);

}  // namespace voxnav

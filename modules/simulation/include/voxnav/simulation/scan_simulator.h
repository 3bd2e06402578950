#pragma once
/// \file scan_simulator.h
/// \brief Simulated laser scans: one station = one range image and one organised point cloud.

#include <memory>
#include <string>
#include <vector>

#include <voxnav/core/point_set.h>
#include <voxnav/simulation/ray_scene.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav {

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

}  // namespace voxnav

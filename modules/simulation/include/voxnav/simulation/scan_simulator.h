#pragma once
/// \file scan_simulator.h
/// \brief Simulated laser scans: one station = one range image and one organised point cloud.

#include <memory>
#include <string>
#include <vector>

#include <voxnav/core/operator.h>
#include <voxnav/core/point_set.h>
#include <voxnav/simulation/ray_scene.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav {

/// The algorithm behind ScanSimulator: casts every beam of `scanner` from `station` into `scene`.
/// Noise (if any) is drawn per beam from a counter-based generator keyed by (seed, beam index), so
/// results do not depend on threads.
/// \param[in]  scene       the ray scene.
/// \param[in]  scanner     a valid scanner (ScannerModel::validate()).
/// \param[in]  station     the pose (finite position, non-zero quaternion).
/// \param[in]  wantNormals also the hit normals and incidence angles.
/// \param[in]  threads     0: all cores; >= 1.
/// \param[out] result      overwritten.
/// Throws std::invalid_argument("simulateScan: ...") for an invalid scanner, station or thread count.
void simulateScan(const RayScene& scene, const ScannerModel& scanner, const Station& station, bool wantNormals,
                  int threads, ScanResult& result);

/// The operator (core/operator.h): a scene and a scanner in, one station's scan out.
class ScanSimulator : public Operator {
 public:
  using Ptr = std::shared_ptr<ScanSimulator>;
  using ConstPtr = std::shared_ptr<const ScanSimulator>;

  /// The scene to scan (shared).
  void setScene(RayScene::ConstPtr scene) { scene_.share(std::move(scene)); }
  /// The scene, borrowed: the caller keeps it alive while simulate() is called.
  void setScene(const RayScene& scene) { scene_.borrow(scene); }
  void setScene(const RayScene&& scene) = delete;
  void setScanner(const ScannerModel& s) { scanner_ = s; }
  /// 0 (default): all cores.
  void setThreads(int n) { threads_ = n; }
  /// Compute the hit normals and incidence angles too.
  void setWantNormals(bool w) { normals_ = w; }

  /// Checks the input (std::logic_error without a scene) and the parameters ('scanner' valid,
  /// 'threads' >= 0; std::invalid_argument naming the class and the parameter).
  void validate() const;
  /// Validates, then casts every beam of the scanner from the station (simulateScan());
  /// `result` is overwritten. std::invalid_argument for a station that is not finite.
  void simulate(const Station& station, ScanResult& result) const;
  [[nodiscard]] const char* className() const override { return "ScanSimulator"; }

 private:
  InputPtr<RayScene> scene_;
  ScannerModel scanner_ = ScannerModel::demo();
  int threads_ = 0;
  bool normals_ = false;
};

}  // namespace voxnav

#pragma once
/// \file study_job.h
/// \brief One station set measured as `voxnav study` and `voxnav demo` report it: simulated in the
///        model, carved with the evidence (pipeline::evaluateStations), navigated from the exit.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/navigation/navigable_space.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/simulation/voxel_scene.h>

namespace voxnav::cli {

/// One station set, measured.
struct SetResult {
  std::string name;
  std::size_t stations = 0;
  double surfaceObserved = 0.0;            ///< truth surface voxels observed hard (fraction)
  FloorAgreement floors;                   ///< navigable floor at the exit against the truth's, after all stations
  bool storeysJoined = false;              ///< the component at the exit holds floor at every storey height
  std::size_t routable = 0;                ///< sources with a route to the exit on the carved model
  std::size_t forIou90 = 0, forIou95 = 0;  ///< first station count with IoU >= 0.9 / 0.95 (0: never)
  std::vector<double> iou;                 ///< after the station counts `iouAt`
  std::vector<std::size_t> iouAt;          ///< 1, 2, ... (or only the last, without everyStep)
  double seconds = 0.0;
};

/// Simulates `stations` in `scene` (the model `model`) with `scanner`, carves them with the
/// evidence, and compares each step with the model at `exit`; routes from `sources` on the final
/// carved model; storeys at the heights `storeyZ` (m, floor tops). Without `everyStep` only the
/// final station count is compared (forIou90 / forIou95 then say only whether the set reaches it).
[[nodiscard]] SetResult measureStations(const std::string& name, const std::vector<Station>& stations,
                                        const std::shared_ptr<const VoxelModel>& model, const VoxelScene& scene,
                                        const ScannerModel& scanner, const Eigen::Vector3d& exit,
                                        const std::vector<Eigen::Vector3d>& sources, const std::vector<double>& storeyZ,
                                        int threads, bool everyStep = true);

/// "not reached" for 0, else the number.
[[nodiscard]] std::string countOrNever(std::size_t n);

}  // namespace voxnav::cli

#pragma once
/// \file simulation_job.h
/// \brief The scan simulation of `voxnav simulate` and `voxnav demo` (cmd_simulate.cpp): every
///        station simulated, and the clouds, range images and point views written.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scanner.h>
#include <voxnav/simulation/ray_scene.h>

namespace voxnav::cli {

/// What the scan simulation of `voxnav simulate` and `voxnav demo` writes (cmd_simulate.cpp).
struct SimulationOptions {
  int threads = 0;             ///< 0: all cores
  bool normals = false;        ///< compute normals (written to the PCDs) and incidence angles
  bool clouds = true;          ///< <name>.pcd (organised, VIEWPOINT) per station and merged.pcd
  bool ply = true;             ///< <name>.ply per station (the returns)
  bool rangePng16 = true;      ///< <name>_range.png (16-bit millimetres)
  bool rangeColour = true;     ///< <name>_range_colour.png
  bool pointViews = true;      ///< scan_<first>.png and scans_all.png
  bool keepScans = false;      ///< keep every ScanResult in the outcome (memory: ~16 bytes per beam)
  std::string prefix;          ///< file name prefix inside the output directory
  std::vector<std::string> inputs;  ///< files the run reads: never overwritten
};

struct SimulationOutcome {
  std::vector<ScanResult> scans;      ///< with keepScans; else empty
  std::vector<std::string> files;     ///< written, relative to the output directory
  std::vector<std::string> pictures;  ///< written PNGs, relative to the output directory
  nlohmann::json summary;             ///< beams, hits, rays per second, per-station figures
};

/// Simulates every station in `scene` with `scanner` and writes the files of `o` into `outDir`.
/// \param[in] sceneBounds the box the point views frame (m; the scene's bounds).
[[nodiscard]] SimulationOutcome runSimulation(const RayScene::ConstPtr& scene, const Eigen::AlignedBox3d& sceneBounds,
                                              const std::vector<Station>& stations, const ScannerModel& scanner,
                                              const SimulationOptions& o, const std::string& outDir);

}  // namespace voxnav::cli

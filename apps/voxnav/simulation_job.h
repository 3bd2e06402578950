#pragma once
/// \file simulation_job.h
/// \brief The scan simulation of `voxnav simulate` and `voxnav demo` (cmd_simulate.cpp): every
///        station simulated, and the clouds, range images and point views written.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <voxnav/io/cloud_export.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scanner.h>
#include <voxnav/simulation/ray_scene.h>

namespace voxnav::cli {

/// What the scan simulation of `voxnav simulate` and `voxnav demo` writes (cmd_simulate.cpp).
/// The defaults are `voxnav simulate`'s: the organised PCDs and the pictures.
struct SimulationOptions {
  int threads = 0;             ///< 0: all cores
  bool normals = false;        ///< compute normals (written to the PCDs) and incidence angles
  bool clouds = true;          ///< <name>.pcd per station (organised, VIEWPOINT)
  bool merged = false;         ///< merged.pcd: every return of every station (streamed)
  bool ply = false;            ///< <name>.ply per station (the returns, the pose in PCL's camera element)
  bool e57 = false;            ///< scans.e57: every station with its pose (streamed)
  bool rangeTiff = false;      ///< <name>_range.tiff (float32 metres)
  bool rangePng16 = false;     ///< <name>_range.png (16-bit millimetres)
  bool rangeColour = true;     ///< <name>_range_colour.png
  bool pointViews = true;      ///< scan_<first>.png and scans_all.png
  io::CloudWriteOptions cloudEncoding;  ///< PCD DATA (binary or binary_compressed) and PLY encoding
  bool keepScans = false;      ///< keep every ScanResult in the outcome (memory: ~16 bytes per beam)
  std::string prefix;          ///< file name prefix inside the output directory
  std::vector<std::string> inputs;  ///< files the run reads: never overwritten
};

struct SimulationOutcome {
  std::vector<ScanResult> scans;      ///< with keepScans; else empty
  std::vector<std::string> files;     ///< written, relative to the output directory
  std::vector<std::string> pictures;  ///< written PNGs, relative to the output directory
  nlohmann::json summary;             ///< beams, returns, rays per second, per-station figures (docs/json.md)
};

/// About how many bytes runSimulation() writes for `stations` scans of `beams` beams each (an upper
/// estimate from the encodings: PCD 12 or, with normals, 28 bytes a beam; PLY and merged PCD 12 a
/// return, counted as a beam; E57 13; TIFF 4; 16-bit PNG at most 2; the colour range picture at
/// most 3), so that a run can warn before filling a disk.
[[nodiscard]] std::size_t estimatedOutputBytes(const SimulationOptions& o, std::size_t stations, std::size_t beams);

/// Simulates every station in `scene` with `scanner` and writes the files of `o` into `outDir`,
/// station by station: each scan is simulated, written and dropped before the next (unless
/// keepScans), so the memory held does not grow with the number of stations.
/// \param[in] sceneBounds the box the point views frame (m; the scene's bounds).
[[nodiscard]] SimulationOutcome runSimulation(const RayScene::ConstPtr& scene, const Eigen::AlignedBox3d& sceneBounds,
                                              const std::vector<Station>& stations, const ScannerModel& scanner,
                                              const SimulationOptions& o, const std::string& outDir);

}  // namespace voxnav::cli

#pragma once
/// \file demo_carving.h
/// \brief The demo's part of the paper's section 4 after the scans: the seven simulated scans
///        carved into three classes, navigation on the carved model, the comparison with the
///        hand-made model, and the number-of-stations study (1 to 7 stations).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/sensor/scan_result.h>

#include "cli.h"
#include "navigation_job.h"

namespace voxnav::cli {

struct CarvingDemoInputs {
  const VoxelModel* truth = nullptr;              ///< the hand-made model the scans were taken in
  const std::vector<ScanResult>* scans = nullptr;  ///< the simulated scans, in station order
  const NavigationOutcome* truthNavigation = nullptr;  ///< navigation on the hand-made model
  NavigationOptions navigation;                   ///< the settings it used (exits, actor)
  std::vector<double> storeyFloorZ;               ///< top of each storey's floor (m), for cut-aways
  ScannerModel scanner;                           ///< the scanner of the simulated scans (for the plan)
};

/// Runs the section, writes its files and pictures into outDir, appends to `report` and `pictures`,
/// and returns its JSON summary.
nlohmann::json runCarvingDemo(Context& ctx, MarkdownReport& report, const CarvingDemoInputs& in,
                              const std::string& outDir, std::vector<std::string>& pictures);

/// The section's second half: stations planned for the same scanner (voxnav plan) simulated,
/// carved with the evidence and compared, beside the hand-placed ones. Writes
/// planned_stations.csv and planned_iou.png.
nlohmann::json runPlannedDemo(Context& ctx, MarkdownReport& report, const CarvingDemoInputs& in, const std::string& outDir,
                              std::vector<std::string>& pictures);

}  // namespace voxnav::cli

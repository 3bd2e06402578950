#pragma once
/// \file plan_job.h
/// \brief The planning run of `voxnav plan` (cmd_plan.cpp), shared with `voxnav study`: the
///        navigable floor, targets, candidates, visibility and selection for one model and scanner.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/navigation/actor.h>

#include "actor_options.h"
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/pipeline/station_evaluation.h>
#include <voxnav/planning/candidates.h>
#include <voxnav/planning/station_planner.h>
#include <voxnav/planning/visibility.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/simulation/voxel_scene.h>

#include "scanner_options.h"

namespace voxnav::cli {

/// The options of `voxnav plan` (their defaults are the command's).
struct PlanArgs {
  std::string model, outDir, candidatesFile;
  ScannerArgs scanner;  // the same options as `voxnav simulate`
  double spacing = NAN;
  std::size_t candidates = 0;
  double scannerHeight = 1.5, clearance = NAN, incidence = 80.0, floorSpacing = NAN;
  double floorTarget = 0.95, surfaceTarget = 0.9, overlap = 0.3;
  std::size_t maxStations = 0;
  double cellSize = 0.10, doorHalfWidth = 0.45;
  int surfaceStride = 4;
  // The actor, as `voxnav navigate` has it (its --clearance is --actor-clearance here: --clearance
  // is the tripod's).
  ActorArgs actor;
  std::string keep = "largest", seedPoint;
  std::string start;  ///< X,Y,Z where the survey starts; empty: the seed point with keep "seed", else anywhere
  double minArea = 1.0;
  bool noVerify = false, noImprove = false, strict = false;
  // The completion by carving (pipeline::completeByCarving): off with --no-carved-completion.
  bool noCarvedCompletion = false;
  std::size_t completionTrials = 8, completionMax = 8;
  int threads = 0;
};

/// The actor of the options (a preset with overrides).
[[nodiscard]] Actor actorFrom(const PlanArgs& a);

/// What one planning run made (steps 1 to 4 of `voxnav plan`).
struct PlanOutcome {
  std::shared_ptr<NavigableSpaceResult> space;  ///< the model's navigable floor
  PlanTargets targets;
  std::vector<Station> candidates;
  nlohmann::json candidatesJson;
  std::shared_ptr<VoxelScene> scene;  ///< the model as a ray scene
  Visibility vis;
  StationPlan plan;
  std::vector<Station> chosen;  ///< the planned stations in order, named p01, p02, ... (the cover's, then
                                ///< those the completion by carving added)
  pipeline::CarvedCompletion completion;  ///< what the completion by carving did (nothing when off)
  std::string summary;          ///< one line: candidates and targets
  double navSeconds = 0.0, candSeconds = 0.0, planSeconds = 0.0;
};

/// Plans stations for `model` (air/hard) with `scanner` and the options `a`; `modelName` names the
/// model in errors. Throws InputError when nothing can be planned.
[[nodiscard]] PlanOutcome makePlan(const std::shared_ptr<const VoxelModel>& model, const PlanArgs& a,
                                   const ScannerModel& scanner, const std::string& modelName);

}  // namespace voxnav::cli

#pragma once
/// \file station_evaluation.h
/// \brief How good is a set of stations? Their scans carved one after the other into the truth
///        model's grid, and after each the carved model's navigable floor compared with the
///        truth's: floor IoU, precision, recall and recovered floor against the station count.
///
/// This is the one place where "scans -> carved model -> navigable floor -> comparison" happens
/// for a plan (`voxnav plan`'s verification and the station study): the scans are carved into the
/// truth's grid padded by the doorway padding (carve_scans.h), and after each step the evidence
/// the stations leave is added (EvidenceCompletion: station prior, floor and air inference) unless
/// the settings ask for the paper's strict rule.
///
/// The scans come from a callback so that this module does not ray-cast (the module graph keeps
/// Embree out of pipeline): the app passes one that simulates station k with the simulation module.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include <voxnav/carving/evidence_completion.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/sensor/scan_cloud.h>

namespace voxnav::pipeline {

/// After the first `stations` scans.
struct StationEvaluationRow {
  std::size_t stations = 0;
  FloorAgreement floors;          ///< carved navigable floor against the truth's (voxels)
  double floorArea = 0.0;         ///< carved navigable floor (m^2, the kept component)
  double truthFloorArea = 0.0;    ///< the truth's (m^2)
  /// Every component of at least `minArea` in both models (storeys the carving did not join count):
  FloorAgreement allFloors;
  double allFloorArea = 0.0;      ///< carved navigable floor in those components (m^2)
  double surfaceObserved = 0.0;   ///< truth surface voxels observed hard (fraction)
  double seconds = 0.0;           ///< carving and comparing this step
};

struct StationEvaluationSettings {
  MissPolicy misses = MissPolicy::CarveToMaxRange;  ///< a simulated miss met nothing: carve it
  /// Keep, in both models, the navigable component at this point (m); none: the largest.
  std::optional<Eigen::Vector3d> keepAt;
  bool everyStep = true;  ///< compare after every scan (else only after the last)
  double minArea = 1.0;   ///< the components of allFloors (m^2)
  int threads = 0;        ///< carving threads, 0: all cores
  bool stationPrior = true, floorInference = true, airInference = true;  ///< EvidenceCompletion's steps
  int padding = -1;       ///< voxels around the truth's grid in x and y; -1: doorwayPadding(pedestrian)
  /// The evidence steps on (else the paper's strict rule: observed classes only).
  [[nodiscard]] bool completes() const { return stationPrior || floorInference || airInference; }
};

struct StationEvaluation {
  std::vector<StationEvaluationRow> rows;  ///< one per compared step, ascending station count
  CarvedModel carved;                      ///< every scan carved (observed classes, the padded grid)
  CompletedModel completed;                ///< with the evidence of every station (when settings.completes())
  int padding = 0;                         ///< voxels the truth's grid was padded by in x and y
};

/// The scan of station k (0-based), e.g. simulated.
using ScanSource = std::function<ScanCloud(std::size_t k)>;

/// Carves the scans of stations 0 .. stations-1 (ThreeClassCarver::addScans, the truth's grid
/// padded), completes the evidence of the stations so far, and compares each step with `truth`
/// (padded with air) (compareWithTruth, carving_study.h: the component at keepAt,
/// or the largest, in both), and, all components of at least minArea in both, with compareFloors.
/// When keepAt lies in no component of the carved model the row has zero floor there.
/// \param[in] truth    the model the scans were taken of (ClassScheme::Model).
/// \param[in] stations how many scans `scan` delivers.
/// \param[in] scan     the scan of station k.
[[nodiscard]] StationEvaluation evaluateStations(const VoxelModel& truth, std::size_t stations, const ScanSource& scan,
                                                 const StationEvaluationSettings& settings = {});

/// Parameters of completeByCarving().
struct CarvedCompletionSettings {
  double targetIoU = 0.95;    ///< stop once the carved floor at keepAt reaches this IoU with the truth's
  std::size_t trials = 8;     ///< candidates carved per round (the best ranked)
  std::size_t maxAdded = 8;   ///< rounds: stations added at most
  double minGain = 0.005;     ///< IoU a station must add to be kept
  double reach = 3.0;         ///< m: a candidate ranks by the missing floor whose edge lies this near
};

/// What completeByCarving() did.
struct CarvedCompletion {
  double iouBefore = 0.0;            ///< the stations' carved floor IoU at keepAt
  double iouAfter = 0.0;             ///< with the added ones
  std::vector<std::size_t> added;    ///< candidate indices, in the order added
  std::vector<double> iou;           ///< the IoU after each added station
  std::size_t trials = 0;            ///< candidate scans carved and compared
  double seconds = 0.0;
};

/// Completes a plan by what carving recovers (issue 11: "until a target coverage ... of the
/// navigable floor recovered after carving is reached"). The `stations` scans are carved once;
/// then, while the carved navigable floor at keepAt (or the largest) is short of targetIoU, the
/// truth's navigable floor the carved one misses is grouped into pieces (neighbours within a step
/// height), each candidate is ranked by the size of the pieces whose edge (missing voxels next to
/// the carved floor) lies within `reach` of it, each weighted by 1 - (distance to that edge) /
/// reach, the `trials` best are each carved into a copy of
/// the model and compared, and the best is added when it raises the IoU by at least minGain
/// (ties: the lower index). A station on a flight of stairs whose upper treads were not observed
/// joins the storeys this way, which a cover of floor cells seen does not guarantee
/// (docs/planning.md). Deterministic: no randomness, and every step's result is independent of
/// threads.
/// \param[in] candidates    positions (m) of the stations candidateScan can deliver.
/// \param[in] candidateScan the scan of candidate i.
[[nodiscard]] CarvedCompletion completeByCarving(const VoxelModel& truth, std::size_t stations, const ScanSource& scan,
                                                 const std::vector<Eigen::Vector3d>& candidates,
                                                 const ScanSource& candidateScan, const StationEvaluationSettings& settings,
                                                 const CarvedCompletionSettings& completion = {});

}  // namespace voxnav::pipeline

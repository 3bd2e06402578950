// Stations evaluated against a truth model (station_evaluation.h): incremental carving
// (ThreeClassCarver::addScans: after k scans the model of the first k) into the truth's padded grid,
// evidence completion of the stations so far, and per step a class comparison and the carved
// model's navigable space against the truth's (computed once). Cost per step: the scan's beams
// walked through the grid, the completion, two NavigableSpace runs and one class comparison over
// the grid.

#include <voxnav/pipeline/station_evaluation.h>

#include <chrono>
#include <stdexcept>

#include <voxnav/pipeline/carve_scans.h>
#include <voxnav/pipeline/carving_study.h>

namespace voxnav::pipeline {

StationEvaluation evaluateStations(const VoxelModel& truth, std::size_t stations, const ScanSource& scan,
                                   const StationEvaluationSettings& settings) {
  if (!scan) throw std::invalid_argument("evaluateStations: no scan source");
  StationEvaluation out;
  out.padding = settings.padding >= 0 ? settings.padding : doorwayPadding(Actor::pedestrian(), truth.geometry().voxelSize);
  const VoxelModel padded = paddedGrid(truth, out.padding, 0, kAir);
  ThreeClassCarver carver;
  carver.setGeometry(padded.geometry());
  carver.setMissPolicy(settings.misses);
  carver.setThreads(settings.threads);
  const double cell = truth.geometry().voxelSize * truth.geometry().voxelSize;
  NavigableSpace all;
  all.keepAllAbove(settings.minArea);
  NavigableSpaceResult truthAll;
  all.setInputGrid(padded, ClassScheme::Model);
  all.compute(truthAll);
  // The truth's navigable space at keepAt (or its largest), once: compared with every step.
  NavigableSpace kept;
  if (settings.keepAt) kept.keepContaining(*settings.keepAt);
  kept.setInputGrid(padded, ClassScheme::Model);
  NavigableSpaceResult truthKept;
  kept.compute(truthKept);
  std::vector<EvidenceStation> evidence;
  EvidenceCompletion completion;
  completion.setStationPrior(settings.stationPrior);
  completion.setFloorInference(settings.floorInference);
  completion.setAirInference(settings.airInference);
  completion.setThreads(settings.threads);
  for (std::size_t k = 0; k < stations; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const ScanCloud cloud = scan(k);
    carver.setInputScan(cloud);
    carver.addScans(out.carved);
    if (settings.completes()) evidence.push_back(evidenceStation(cloud, settings.airInference));
    if (!settings.everyStep && k + 1 < stations) continue;
    const VoxelModel* model = &out.carved.model;
    if (settings.completes()) {
      completion.setInputGrid(out.carved.model, ClassScheme::Carved);
      completion.setStations(evidence);
      completion.compute(out.completed);
      model = &out.completed.model;
    }
    StationEvaluationRow row;
    row.stations = k + 1;
    TruthComparison cmp;
    cmp.classes = evaluateCarving(*model, padded);
    kept.setInputGrid(*model, ClassScheme::Carved);
    cmp.carvedSpace = std::make_shared<NavigableSpaceResult>();
    try {
      kept.compute(*cmp.carvedSpace);
      cmp.floors = compareFloors(*cmp.carvedSpace, truthKept);
    } catch (const std::invalid_argument&) {
      // keepAt lies in no component of the carved model: nothing navigable there yet.
      cmp.floors = FloorAgreement{0, truthKept.floorVoxels, 0};
      cmp.carvedSpace.reset();
    }
    row.floors = cmp.floors;
    row.floorArea = static_cast<double>(cmp.floors.found) * cell;
    row.truthFloorArea = static_cast<double>(cmp.floors.truth) * cell;
    row.surfaceObserved = cmp.classes.surfaceObservedFraction();
    NavigableSpaceResult carvedAll;
    all.setInputGrid(*model, ClassScheme::Carved);
    all.compute(carvedAll);
    row.allFloors = compareFloors(carvedAll, truthAll);
    row.allFloorArea = carvedAll.floorArea();
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.rows.push_back(row);
  }
  return out;
}

}  // namespace voxnav::pipeline

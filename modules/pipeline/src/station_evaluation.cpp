// Stations evaluated against a truth model (station_evaluation.h): incremental carving
// (ThreeClassCarver::addScans: after k scans the model of the first k) and compareWithTruth per
// step. Cost per step: the scan's beams walked through the grid, plus two NavigableSpace runs and
// one class comparison over the grid (compareWithTruth).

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
    try {
      cmp = compareWithTruth(*model, padded, settings.keepAt);
    } catch (const std::invalid_argument&) {
      // keepAt lies in no component of the carved model: nothing navigable there yet.
      cmp = compareWithTruth(*model, padded);
      cmp.floors = FloorAgreement{0, cmp.truthSpace ? cmp.truthSpace->floorVoxels : 0, 0};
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

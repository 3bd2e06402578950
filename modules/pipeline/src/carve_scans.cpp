// carveScans: ThreeClassCarver then EvidenceCompletion (carve_scans.h).

#include <voxnav/pipeline/carve_scans.h>

namespace voxnav::pipeline {

int doorwayPadding(const Actor& actor, double voxelSize) { return ActorKernel::of(actor, voxelSize).reach() + 1; }

CarvedScans carveScans(const std::vector<ScanCloud>& scans, const GridGeometry& geometry, const CarveSettings& settings) {
  CarvedScans out;
  ThreeClassCarver carver;
  carver.setGeometry(geometry);
  carver.setMissPolicy(settings.misses, settings.maxRange);
  carver.setThreads(settings.threads);
  carver.setInputScans(scans);
  carver.compute(out.carved);
  if (!settings.completes()) return out;
  EvidenceCompletion completion;
  completion.setInputGrid(out.carved.model, ClassScheme::Carved);
  completion.setStations(evidenceStations(scans));
  completion.setStationPrior(settings.stationPrior);
  completion.setFloorInference(settings.floorInference);
  completion.setAirInference(settings.airInference);
  completion.setMargin(settings.margin);
  completion.setThreads(settings.threads);
  completion.compute(out.completed);
  return out;
}

}  // namespace voxnav::pipeline

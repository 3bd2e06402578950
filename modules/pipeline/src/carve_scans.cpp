// carveScans: ThreeClassCarver then EvidenceCompletion (carve_scans.h).

#include <voxnav/pipeline/carve_scans.h>

namespace voxnav::pipeline {

int doorwayPadding(const Actor& actor, double voxelSize) { return ActorKernel::of(actor, voxelSize).reach() + 1; }

ScanCarving::ScanCarving(const GridGeometry& geometry, const CarveSettings& settings) : settings_(settings) {
  carver_.setGeometry(geometry);
  carver_.setMissPolicy(settings.misses, settings.maxRange);
  carver_.setThreads(settings.threads);
  carver_.setMethod(settings.method);
  out_.carved.model = VoxelModel(geometry, kUnknown);
}

void ScanCarving::add(const ScanCloud& scan) {
  carver_.setInputScan(scan);
  carver_.addScans(out_.carved);
  if (settings_.completes()) stations_.push_back(evidenceStation(scan));
}

void ScanCarving::add(ScanCloud& scan) {
  if (!scan.sampling.known()) scan.sampling = estimateSampling(scan);
  add(static_cast<const ScanCloud&>(scan));
}

CarvedScans ScanCarving::finish() && {
  if (!settings_.completes()) return std::move(out_);
  EvidenceCompletion completion;
  completion.setInputGrid(out_.carved.model, ClassScheme::Carved);
  completion.setStations(stations_);
  completion.setStationPrior(settings_.stationPrior);
  completion.setFloorInference(settings_.floorInference);
  completion.setAirInference(settings_.airInference);
  completion.setMargin(settings_.margin);
  completion.setThreads(settings_.threads);
  completion.compute(out_.completed);
  return std::move(out_);
}

CarvedScans carveScans(const std::vector<ScanCloud>& scans, const GridGeometry& geometry, const CarveSettings& settings) {
  ScanCarving carving(geometry, settings);
  for (const ScanCloud& s : scans) carving.add(s);
  return std::move(carving).finish();
}

}  // namespace voxnav::pipeline

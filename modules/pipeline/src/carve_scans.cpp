// carveScans: ThreeClassCarver then EvidenceCompletion (carve_scans.h); ScanBounds, the grid
// around scans found before carving, sized through GridGeometry::fromBounds so that absurd points
// are a named input error or a memory limit, never an int that wraps.

#include <voxnav/pipeline/carve_scans.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

namespace voxnav::pipeline {
namespace {
constexpr std::size_t kEvidenceBytesPerVoxel = 8;    // EvidenceCompletion's work, measured (ScanCarving::finish)
constexpr std::size_t kSamplingBytesPerReturn = 8;  // estimateSampling's heights (its directions are made when needed)
}  // namespace

void ScanBounds::add(const ScanCloud& scan, const std::string& file) {
  auto check = [&](const Eigen::Vector3f& p, const char* what, std::size_t index) {
    const bool finite = p.allFinite();
    if (finite && p.cast<double>().cwiseAbs().maxCoeff() <= kMaxCoordinate) return;
    std::ostringstream m;
    m << "scan '" << scan.name << "': " << what;
    if (index > 0) m << " " << index;
    m << " at (" << p.x() << ", " << p.y() << ", " << p.z() << ") "
      << (finite ? "lies more than 10,000 km from the origin" : "is not finite")
      << " (a damaged file, or one read with the wrong byte order?)";
    throw InputError(file, m.str());
  };
  const Eigen::Vector3f origin = scan.origin();
  check(origin, "the scanner position", 0);
  Eigen::Vector3f lo = origin, hi = origin;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector3f& p = scan.points[i];
    // Comparisons first, the message only for the one point that fails (NaN fails them all).
    if (!(std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate && std::abs(p.z()) <= kMaxCoordinate)) {
      check(p, "return", i + 1);
    }
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d lod = lo.cast<double>(), hid = hi.cast<double>();
  min_ = any_ ? Eigen::Vector3d(min_.cwiseMin(lod)) : lod;
  max_ = any_ ? Eigen::Vector3d(max_.cwiseMax(hid)) : hid;
  any_ = true;
}

GridGeometry ScanBounds::geometry(double voxelSize, int padding) const {
  if (!any_) throw std::invalid_argument("ScanBounds: no scans to take the grid's bounds from");
  std::ostringstream what;
  what << "the grid around the scans (from (" << min_.x() << ", " << min_.y() << ", " << min_.z() << ") to ("
       << max_.x() << ", " << max_.y() << ", " << max_.z() << ") m at " << voxelSize << " m)";
  return GridGeometry::fromBounds(min_, max_, voxelSize, padding, what.str());
}

int doorwayPadding(const Actor& actor, double voxelSize) { return ActorKernel::of(actor, voxelSize).reach() + 1; }

ScanCarving::ScanCarving(const GridGeometry& geometry, const CarveSettings& settings) : settings_(settings) {
  carver_.setGeometry(geometry);
  carver_.setMissPolicy(settings.misses, settings.maxRange);
  carver_.setThreads(settings.threads);
  carver_.setMethod(settings.method);
  carver_.setBeamExtent(settings.beams);
  out_.carved.model = VoxelModel(geometry, kUnknown);
}

void ScanCarving::addSurfaces(const ScanCloud& scan) {
  if (carving_) throw std::logic_error("ScanCarving::addSurfaces: every scan's surfaces go before the first add()");
  carver_.setInputScan(scan);
  carver_.addSurfaces(out_.carved);
}

void ScanCarving::add(const ScanCloud& scan) {
  carving_ = true;
  carver_.setInputScan(scan);
  carver_.addScans(out_.carved);
  if (settings_.completes()) {
    // With beams that stop at surfaces, a beam map of the lengths they carved (the surfaces are all
    // marked before the first add: the same for any order).
    const VoxelModel* surfaces = settings_.beams == BeamExtent::ToFirstSurface ? &out_.carved.model : nullptr;
    stations_.push_back(evidenceStation(scan, true, settings_.threads, surfaces));
  }
}

void ScanCarving::add(ScanCloud& scan) {
  if (!scan.sampling.known()) {
    // estimateSampling holds every return's height (8 bytes) without asking.
    requireMemory(checkedBytes(scan.points.size(), kSamplingBytesPerReturn, "sampling"),
                  "measuring the angular steps of scan '" + scan.name + "'");
    scan.sampling = estimateSampling(scan, settings_.threads);
  }
  add(static_cast<const ScanCloud&>(scan));
}

CarvedScans ScanCarving::finish() && {
  carver_.releaseWorkspace();  // the last scan's binned beams go before the evidence's buffers come
  if (!settings_.completes()) return std::move(out_);
  // EvidenceCompletion allocates its work buffers without asking the budget: besides the carved
  // model, the completed one and up to three more byte copies of the grid (the observed classes,
  // the voxels near an observation and the previous sweep of that dilation), and the air
  // candidates' indices. Measured: 90 MB for 14.2 M voxels (a 6 x 6 x 2.6 m room at 2 cm), 6.3
  // bytes per voxel; asked for here as 8, before the work starts, so that a run over the limit
  // stops now rather than after the limit is passed (tests/cli/test_cli_limits.cpp).
  requireMemory(checkedBytes(out_.carved.model.size(), kEvidenceBytesPerVoxel, "evidence completion"),
                "the evidence completion of " + out_.carved.model.geometry().describe());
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
  if (settings.beams == BeamExtent::ToFirstSurface) {
    for (const ScanCloud& s : scans) carving.addSurfaces(s);
  }
  for (const ScanCloud& s : scans) carving.add(s);
  return std::move(carving).finish();
}

}  // namespace voxnav::pipeline

#pragma once
/// \file carve_scans.h
/// \brief "Scans in, a model to navigate out": the scans carved into three classes
///        (ThreeClassCarver), then the evidence the scanners leave added (EvidenceCompletion:
///        the station prior and floor inference from sparse sampling), on a grid padded so that
///        a doorway at its edge keeps the air outside it. The one place where the app, the demo,
///        the planner's verification and the examples turn scans into a model.

#include <string>
#include <vector>

#include <voxnav/carving/evidence_completion.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/navigation/actor.h>
#include <voxnav/sensor/scan_cloud.h>

namespace voxnav::pipeline {

struct CarveSettings {
  CarvingMethod method = CarvingMethod::Walk;  ///< ThreeClassCarver::setMethod
  /// ThreeClassCarver::setBeamExtent. ToFirstSurface: ScanCarving::addSurfaces() of every scan
  /// before the first add().
  BeamExtent beams = BeamExtent::ThroughSurfaces;
  MissPolicy misses = MissPolicy::Ignore;
  double maxRange = 0.0;        ///< m; 0: each scan's own (CarveToMaxRange)
  bool stationPrior = true;     ///< EvidenceCompletion::setStationPrior
  bool floorInference = true;   ///< EvidenceCompletion::setFloorInference
  bool airInference = true;     ///< EvidenceCompletion::setAirInference
  double margin = 1.0;          ///< EvidenceCompletion::setMargin (voxels)
  int threads = 0;              ///< 0: all cores
  /// The evidence steps on: the model navigation should use. Off: the paper's strict rule (only
  /// observed hard floor, unknown blocks).
  [[nodiscard]] bool completes() const { return stationPrior || floorInference || airInference; }
};

struct CarvedScans {
  CarvedModel carved;         ///< what the beams observed (values 0..2), with the carving stats
  CompletedModel completed;   ///< with the inferred classes; empty when !settings.completes()
  /// The model to navigate: completed.model when completed, else carved.model.
  [[nodiscard]] const VoxelModel& model() const { return completed.model.empty() ? carved.model : completed.model; }
};

/// The bounds of scans' returns and positions, gathered one scan at a time (`voxnav carve
/// --voxel-size` makes a first pass over its files with it, so that no two scans are in memory),
/// and the grid around them, sized in 64 bits and checked before anything is allocated.
class ScanBounds {
 public:
  /// Coordinates farther than this from the origin (m; 10,000 km, beyond any building's local or
  /// projected frame, and where a float has no centimetres left) are refused as absurd: a file
  /// read with the wrong byte order, or damaged.
  static constexpr double kMaxCoordinate = 1e7;
  /// Adds the returns and the position of `scan`. Throws InputError naming `file` and the scan when
  /// a coordinate is not finite or farther than kMaxCoordinate.
  void add(const ScanCloud& scan, const std::string& file);
  [[nodiscard]] bool empty() const { return !any_; }
  [[nodiscard]] const Eigen::Vector3d& min() const { return min_; }
  [[nodiscard]] const Eigen::Vector3d& max() const { return max_; }
  /// The grid of `voxelSize` (m) voxels holding every point added, `padding` voxels around
  /// (boundingGeometry's lattice: GridGeometry::fromBounds). Throws MemoryLimitError with the size
  /// it needs when the grid would not fit the budget, std::invalid_argument when empty().
  [[nodiscard]] GridGeometry geometry(double voxelSize, int padding) const;

 private:
  Eigen::Vector3d min_{0, 0, 0}, max_{0, 0, 0};
  bool any_ = false;
};

/// Voxels to pad a grid by on each side in x and y so that an actor standing in a doorway at the
/// grid's edge has its clearance disk inside the grid: the kernel's reach plus one.
[[nodiscard]] int doorwayPadding(const Actor& actor, double voxelSize);

/// Scans carved one at a time, then completed: in memory are the grid, the scan being added and,
/// for evidence completion, each station's pose, sampling and beam map (a fraction of its scan).
/// \code
///   pipeline::ScanCarving carving(geometry, settings);
///   for (const std::string& file : files)
///     for (const ScanCloud& scan : io::readScans(file)) carving.add(scan);  // each scan dropped after
///   const pipeline::CarvedScans result = std::move(carving).finish();
/// \endcode
class ScanCarving {
 public:
  /// Throws MemoryLimitError when the grid would exceed the memory budget.
  ScanCarving(const GridGeometry& geometry, const CarveSettings& settings);
  /// With BeamExtent::ToFirstSurface, a first pass: marks the voxels `scan`'s returns end in hard,
  /// so that the beams of every scan added later stop there. Call it for every scan before the
  /// first add(); std::logic_error after it (the result would depend on the order).
  void addSurfaces(const ScanCloud& scan);
  /// Carves `scan` (throws what ThreeClassCarver throws) and keeps its station for the evidence.
  void add(const ScanCloud& scan);
  /// The same; a scan whose file states no sampling gets the measured one (estimateSampling), so
  /// that carving and the evidence measure it once.
  void add(ScanCloud& scan);
  /// The scans added so far.
  [[nodiscard]] std::size_t scans() const { return out_.carved.stats.scans; }
  /// The carved model, completed with the evidence of every station added (settings).
  [[nodiscard]] CarvedScans finish() &&;

 private:
  CarveSettings settings_;
  ThreeClassCarver carver_;
  CarvedScans out_;
  std::vector<EvidenceStation> stations_;
  bool carving_ = false;  ///< add() has been called
};

/// Carves `scans` into `geometry` and completes the evidence (settings): ScanCarving over them.
/// Throws what ThreeClassCarver and EvidenceCompletion throw.
[[nodiscard]] CarvedScans carveScans(const std::vector<ScanCloud>& scans, const GridGeometry& geometry,
                                     const CarveSettings& settings);

}  // namespace voxnav::pipeline

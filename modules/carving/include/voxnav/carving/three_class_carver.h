#pragma once
/// \file three_class_carver.h
/// \brief Scans carved into a three-class model: unknown, transparent, hard (the paper's section 4).
///
/// Every beam of a scan runs from the scanner to its end point. The voxels it crosses become
/// *transparent* (the beam passed through them, so they are empty), the voxel it ends in becomes
/// *hard* (something reflected it), and every voxel no beam reached stays *unknown*. Hard wins over
/// transparent: a voxel that one beam ends in stays hard however many other beams cross it, in any
/// order of scans and beams and for any number of threads, so the result is the same bit for bit.
/// (OctoMap's log-odds update would call a voxel hit once and crossed three times free; the paper's
/// rule, and ours, keeps it hard, because a thin wall grazed by other beams is still a wall.)
///
/// \code
///   voxnav::ThreeClassCarver carver;
///   carver.setGeometry(truth.geometry());            // or setVoxelSize(0.05): the scans' bounds
///   carver.setMissPolicy(MissPolicy::CarveToMaxRange, 30.0);
///   carver.setInputScans(scans);                    // shared_ptrs, or borrowed: a std::vector<ScanCloud>
///   CarvedModel carved;
///   carver.compute(carved);                          // a fresh model from the scans
///   for (auto& more : later) {                       // or scan by scan ...
///     carver.setInputScan(more);
///     carver.addScans(carved);                       // ... each call adds the input to `carved`
///   }
/// \endcode
///
/// A return usually lies on a surface, and often exactly on a voxel face (floors at multiples of the
/// voxel size): its end point is taken 1/1000 of a voxel further along the beam, so it lands in the
/// voxel behind the face, where the solid is, rather than in the empty voxel in front of it.
///
/// Beams without a return (ScanCloud::misses): with MissPolicy::Ignore they carve nothing (the
/// default: a missing return may be a dark or specular surface as well as open space); with
/// MissPolicy::CarveToMaxRange every voxel along the miss direction up to the maximum range becomes
/// transparent (right for scans that see the sky through windows or doors; wrong for a black
/// wall).

#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/operator.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/sensor/scan_cloud.h>

namespace voxnav {

using ScanCloudConstPtr = std::shared_ptr<const ScanCloud>;

enum class MissPolicy {
  Ignore,           ///< beams without a return carve nothing (default)
  CarveToMaxRange,  ///< beams without a return carve transparent up to the maximum range
};

/// How a scan's beams become voxels. Both give the paper's classes; they differ only where a beam
/// passes exactly through a voxel edge or corner (docs/carving.md counts the voxels).
enum class CarvingMethod {
  Walk,        ///< every beam walked through the voxels it crosses (Amanatides and Woo): the default
  Projection,  ///< every unknown voxel within reach tested against the beams of its directions
               ///< (carveScanByProjection): cost grows with the voxels a station sees, not with beams
};

/// How far a beam carves (docs/carving.md, "Beams that stop at surfaces").
enum class BeamExtent {
  /// The paper's rule (default): every voxel a beam crosses becomes transparent, even one that
  /// another beam ended in (that voxel stays hard; the voxels behind it along the beam are carved).
  ThroughSurfaces,
  /// A beam carves up to the first voxel, after the scanner's own, that a return of any scan ended in,
  /// and no further: a beam cannot pass through a surface, so one that seems to (a return mirrored
  /// by a shiny floor at a grazing angle, scans registered a few centimetres apart, a grazing beam
  /// through the voxels a floor or a wall cuts) observes nothing beyond it. Every scan's end voxels
  /// are marked first (ThreeClassCarver::compute; addSurfaces() when scans are added one at a
  /// time), so the result is the same for any order of scans and beams and any thread count. It
  /// carves less than ThroughSurfaces, never more; Walk only.
  ToFirstSurface,
};

/// What carving did, summed over the scans carved so far.
struct CarvingStats {
  std::size_t scans = 0;
  std::size_t returns = 0;          ///< beams with a return
  std::size_t returnsOutside = 0;   ///< returns whose end point lies outside the grid (carve, no hard)
  std::size_t misses = 0;           ///< beams without a return (in the scans)
  std::size_t missesCarved = 0;     ///< of them carved to the maximum range
  std::size_t beamsStopped = 0;     ///< BeamExtent::ToFirstSurface: beams (returns and carved misses) that
                                    ///< met a surface before their end
  std::size_t voxelSteps = 0;       ///< Walk: voxels visited by all walks (a voxel counts once per beam)
  std::size_t voxelsAsked = 0;      ///< Projection: unknown voxels within reach asked whether a beam meets them
  std::size_t voxelTests = 0;       ///< Projection: beam-voxel intersection tests
  double seconds = 0.0;             ///< time spent walking beams
  [[nodiscard]] std::size_t beams() const { return returns + misses; }
};

/// Counts of the three classes in a carved model.
struct ClassCounts {
  std::size_t unknown = 0, transparent = 0, hard = 0;
  std::size_t inferredTransparent = 0, inferredHard = 0;  ///< evidence completion (scan_evidence.h)
};
[[nodiscard]] ClassCounts countClasses(const VoxelModel& carved);

/// A carved model: values CarvedClass (0 unknown, 1 transparent, 2 hard), with its statistics.
struct CarvedModel {
  VoxelModel model;
  CarvingStats stats;
};

/// The operator (core/operator.h): scans in, a carved model out.
struct ProjectionWorkspace;

class ThreeClassCarver : public Operator {
 public:
  using Ptr = std::shared_ptr<ThreeClassCarver>;
  using ConstPtr = std::shared_ptr<const ThreeClassCarver>;

  /// The grid to carve into (m), e.g. that of a model the scans are compared with (`--like`).
  void setGeometry(const GridGeometry& geometry) {
    geometry_ = geometry;
    haveGeometry_ = true;
  }
  /// No geometry given: the grid that holds every scan's returns and scanner positions, aligned to
  /// multiples of `voxelSize` (m, > 0), with `padding` (>= 0) voxels around (boundingGeometry()).
  void setVoxelSize(double voxelSize, int padding = 1) {
    voxelSize_ = voxelSize;
    padding_ = padding;
  }
  /// The scan to carve (replaces the inputs), shared.
  void setInputScan(ScanCloudConstPtr scan);
  /// The scan to carve (replaces the inputs), borrowed: the caller keeps it alive until
  /// compute() or addScans() returns.
  void setInputScan(const ScanCloud& scan);
  void setInputScan(const ScanCloud&& scan) = delete;
  /// The scans to carve (replace the inputs), shared.
  void setInputScans(const std::vector<ScanCloudConstPtr>& scans);
  /// The scans to carve (replace the inputs), borrowed (every element of `scans`).
  void setInputScans(const std::vector<ScanCloud>& scans);
  void setInputScans(const std::vector<ScanCloud>&& scans) = delete;
  /// How beams without a return are carved; `maxRange` (m, >= 0) > 0 overrides each scan's own
  /// ScanCloud::maxRange (which CarveToMaxRange needs when maxRange is 0).
  void setMissPolicy(MissPolicy policy, double maxRange = 0.0) {
    missPolicy_ = policy;
    maxRange_ = maxRange;
  }
  /// 0 (default): all cores; >= 0. The result does not depend on it.
  void setThreads(int threads) { threads_ = threads; }
  /// CarvingMethod::Walk (default) or Projection.
  void setMethod(CarvingMethod method) { method_ = method; }
  [[nodiscard]] CarvingMethod method() const { return method_; }
  /// BeamExtent::ThroughSurfaces (default, the paper's) or ToFirstSurface (Walk only).
  void setBeamExtent(BeamExtent extent) { extent_ = extent; }
  [[nodiscard]] BeamExtent beamExtent() const { return extent_; }

  /// Checks the inputs and the parameters: std::logic_error naming the class without inputs or
  /// without geometry and voxel size; std::invalid_argument naming the class and the parameter
  /// ('geometry', 'voxelSize', 'padding', 'maxRange', 'missPolicy', 'threads', 'beamExtent': also
  /// ToFirstSurface with the projection), also for
  /// CarveToMaxRange on a scan with misses and no range, and for a null scan. compute() and
  /// addScans() call it.
  void validate() const;
  /// Carves the input scans into a fresh model: `out` is overwritten with a model of
  /// resolveGeometry(), every voxel unknown, and the stats of these scans only. Throws as
  /// validate(), and MemoryLimitError when the grid would exceed the memory budget.
  void compute(CarvedModel& out) const;
  /// Adds the input scans to `out` (accumulating: voxels only go up, stats add up). When
  /// out.model is empty it is made first as compute() makes it; otherwise its geometry must match
  /// the one set, if any (std::invalid_argument naming the parameter 'geometry').
  void addScans(CarvedModel& out) const;

  /// Marks the end voxel of every return of the input scans hard in `out` (made as addScans makes
  /// it when empty), nothing else. With BeamExtent::ToFirstSurface and scans added one call at a
  /// time, call it for every scan before the first addScans(), so that each beam stops at the
  /// surfaces of all scans whatever their order (compute() does both itself). Throws as validate().
  void addSurfaces(CarvedModel& out) const;

  /// Frees the projection's per-scan arrays, which the carver keeps from one addScans() call to
  /// the next (CarvingMethod::Projection: a scan reuses the memory of the one before).
  void releaseWorkspace() {
    const std::lock_guard<std::mutex> holding(projection_.busy);
    projection_.workspace.reset();
  }

  /// The geometry compute() would make for the current inputs (setGeometry or their bounds).
  [[nodiscard]] GridGeometry resolveGeometry() const;
  [[nodiscard]] const char* className() const override { return "ThreeClassCarver"; }

 private:
  std::vector<InputPtr<ScanCloud>> scans_;
  GridGeometry geometry_;
  bool haveGeometry_ = false;
  double voxelSize_ = 0.0;
  int padding_ = 1;
  MissPolicy missPolicy_ = MissPolicy::Ignore;
  double maxRange_ = 0.0;
  int threads_ = 0;
  CarvingMethod method_ = CarvingMethod::Walk;
  BeamExtent extent_ = BeamExtent::ThroughSurfaces;
  /// The projection's workspace. A copy of the carver starts without one; a call made while
  /// another call holds it carves with a workspace of its own.
  struct WorkspaceSlot {
    std::shared_ptr<ProjectionWorkspace> workspace;
    std::mutex busy;
    WorkspaceSlot() = default;
    WorkspaceSlot(const WorkspaceSlot&) {}
    WorkspaceSlot& operator=(const WorkspaceSlot&) { return *this; }
  };
  mutable WorkspaceSlot projection_;

  void carveInputs(CarvedModel& out) const;
  void prepare(CarvedModel& out) const;
};

/// Carves one scan into `carved` (values CarvedClass; the algorithm behind ThreeClassCarver).
/// \param[in]     scan     the scan (world frame, m).
/// \param[in,out] carved   the carved model; voxels only ever go up: unknown -> transparent -> hard.
/// \param[in]     policy   what beams without a return do.
/// \param[in]     maxRange the range (m) misses are carved to under CarveToMaxRange.
/// \param[in]     threads  0: all cores.
/// \param[in,out] stats    counts are added to it.
/// \param[in]     extent   ToFirstSurface: each beam stops at the first hard voxel of `carved` after
///                         the scanner's (markReturns() of every scan first).
void carveScan(const ScanCloud& scan, VoxelModel& carved, MissPolicy policy, double maxRange, int threads,
               CarvingStats& stats, BeamExtent extent = BeamExtent::ThroughSurfaces);

/// Marks hard the voxel each return of `scan` ends in (the end voxel carveScan would mark), nothing
/// else; `threads` 0: all cores.
void markReturns(const ScanCloud& scan, VoxelModel& carved, int threads);

/// carveScan's classes found voxel by voxel (CarvingMethod::Projection; projection_carving.cpp):
/// the returns' end voxels hard, then every unknown voxel within reach of the scanner tested
/// against the beams whose directions can meet it (the scan's beams binned by direction in the
/// scanner frame, at the scan's own angular steps). Same parameters and stats as carveScan (the
/// stats count voxelsAsked and voxelTests instead of voxelSteps); the grid is written by one
/// thread per voxel row, so `carved` must not be carved by another call at the same time.
/// `workspace` (makeProjectionWorkspace): the per-scan arrays (binned beams, bins, pyramid), kept
/// by a caller that carves scans one after another, so that each scan reuses the memory of the one
/// before instead of faulting in fresh pages (at terrestrial density about 0.2 GB a scan); null: made and
/// freed in the call. One workspace serves one call at a time.
void carveScanByProjection(const ScanCloud& scan, VoxelModel& carved, MissPolicy policy, double maxRange, int threads,
                           CarvingStats& stats, ProjectionWorkspace* workspace = nullptr);

/// A workspace for carveScanByProjection (opaque).
[[nodiscard]] std::shared_ptr<ProjectionWorkspace> makeProjectionWorkspace();

/// The voxels a segment from `from` to `to` (m) crosses, in walk order, the voxel holding `to` last
/// when it lies in the grid (the traversal carveScan uses; for tests and pictures).
[[nodiscard]] std::vector<Eigen::Vector3i> segmentVoxels(const GridGeometry& geometry, const Eigen::Vector3d& from,
                                                         const Eigen::Vector3d& to);

}  // namespace voxnav

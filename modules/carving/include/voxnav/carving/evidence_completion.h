#pragma once
/// \file evidence_completion.h
/// \brief The evidence a scanner leaves besides its returns, added to a carved model: where it
///        stood (the station prior) and how densely it sampled (floor inference from sparse
///        sampling).
///
/// A carved model says only what beams showed: unknown wherever no beam went. Two kinds of voxels
/// are unknown for reasons that the scan itself explains, and the navigation then treats as walls:
///
/// - **The station prior.** A terrestrial scanner does not see a cone around its nadir (the
///   tripod; ScanSampling::blindConeDeg, 30 degrees for a scanner whose lowest beam is at -60): a
///   disc of floor of radius h tan(cone) under every station (0.9 m at 1.6 m) and the air above it
///   stay unknown. But the scanner stood there: the column from the scanner down to the floor and
///   the cone down to the floor are air, and the floor under it is floor. The floor height is the
///   one observed around the cone (the most common height of observed floor whose column is seen
///   from the scanner down to it, at the cone's edge); where the ring around the cone shows an
///   opening (a beam went below the floor height: a stairwell, a step down), the disc is not
///   completed within one voxel of the openings' convex hull; a column whose first observed voxel
///   above the cone is hard (a table, a wall seen above the cone) is left alone.
/// - **Floor inference from sparse sampling.** Beams one elevation step apart meet a floor h below
///   the scanner (h^2 + d^2) / h * step apart at horizontal distance d (5 cm at 4.4 m and 24 cm at
///   10 m for 1.6 m and 0.2 degrees), and one azimuth step apart d * step apart. The floor between
///   them is unknown under carved air: a sieve, and an actor cannot cross it. An unknown voxel is
///   inferred floor when it lies at the height of observed floor, under carved air (the first
///   observed voxel above it is transparent), inside a gap — along the radial or the tangential
///   direction of a station that sees the voxel above it (the segment from the scanner crosses
///   only transparent voxels) — that is bounded by observed floor on both sides and no wider than
///   that station's predicted spacing there plus `margin` voxels. Wider holes stay unknown: a
///   beam of that station would have entered them. A voxel observed transparent at floor height
///   (a beam went through the floor plane: an opening) ends a gap without closing it. The unknown
///   voxels between the inferred floor and the carved air above it become inferred transparent.
/// - **Air inference from sparse sampling.** The same sieve exists in the air: beams one step
///   apart are d * step apart at range d (9 cm at 10 m for 0.5 degrees), and the voxels between
///   them stay unknown. A beam samples a cone of directions one step wide, not a line: an unknown
///   voxel (within two voxels of carved air) whose direction from a station falls among that
///   station's beams — every beam in the 3 x 3 cells of its BeamMap around the direction went at
///   least one voxel farther than the voxel, and each of the four quadrants around it holds one —
///   is inferred transparent. A beam that ended in front of it (an edge) keeps it unknown.
///
/// Both are computed from the observed classes only (any inferred value in the input is first
/// dropped), the priors of all stations from the same observed model and then merged (inferred
/// hard over inferred transparent), the inference once over the model with the priors, so the
/// result does not depend on the order of the stations, nor on the thread count. Observed voxels
/// are never changed: only unknown voxels become CarvedClass::InferredTransparent or
/// CarvedClass::InferredHard (core/voxel_class.h), which navigation uses as their observed
/// counterparts and routeReliability() counts.
///
/// \code
///   voxnav::EvidenceCompletion completion;
///   completion.setInputGrid(carved.model, ClassScheme::Carved);  // a carved model
///   completion.setStations(evidenceStations(scans));          // pose, sampling, range per scan
///   voxnav::CompletedModel completed;
///   completion.compute(completed);                            // completed.model, completed.stats
/// \endcode
///
/// Cost: the prior O(stations * (search radius)^2 * height); the inference O(candidates *
/// stations * gap length) plus a segment walk per accepted gap, where candidates are the unknown
/// voxels at a height that holds observed floor with carved air above them.

#include <memory>
#include <string>
#include <vector>

#include <voxnav/core/grid_operator.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scan_sampling.h>

namespace voxnav {

/// A scan's beams binned by direction (scanner frame) at its angular steps: per cell the
/// shortest range of the beams in it (m), +infinity for a beam without a return, NaN for a cell
/// no beam fell in. Air inference reads it.
struct BeamMap {
  double elevationStepDeg = 0.0, azimuthStepDeg = 0.0;
  int rows = 0, columns = 0;  ///< row 0 at elevation -90, column 0 at azimuth -180
  std::vector<float> range;
  [[nodiscard]] bool empty() const { return range.empty(); }
  [[nodiscard]] float at(int row, int column) const {
    return range[static_cast<std::size_t>(row) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(column)];
  }
};

/// Bins `scan`'s returns and misses (BeamMap) at the steps of `sampling` (known()), on `threads`
/// threads (0: every hardware thread; the map is the same for any count). With `surfaces` (a
/// model carved with BeamExtent::ToFirstSurface, every scan's returns marked), a return whose beam
/// meets a hard voxel of it before its end counts only as far as that voxel's centre: the beam
/// observed nothing beyond it, so air inference may not take its length as evidence.
[[nodiscard]] BeamMap beamMapOf(const ScanCloud& scan, const ScanSampling& sampling, int threads = 0,
                                const VoxelModel* surfaces = nullptr);

/// What evidence completion needs to know of one scan.
struct EvidenceStation {
  std::string name;
  Pose pose;              ///< scanner to world
  ScanSampling sampling;  ///< its steps and blind cone (stated or estimated)
  double maxRange = 0.0;  ///< m; 0: not known (no limit on where its sampling is used)
  std::shared_ptr<const BeamMap> beams;  ///< for air inference (null: none for this station)
};

/// A scan's station: pose, range, sampling (the scan's own, else estimated from its returns) and
/// its beam map (when `withBeams` and the sampling is known).
/// `surfaces`: as for beamMapOf.
[[nodiscard]] EvidenceStation evidenceStation(const ScanCloud& scan, bool withBeams = true, int threads = 0,
                                              const VoxelModel* surfaces = nullptr);
/// evidenceStation() of every scan.
[[nodiscard]] std::vector<EvidenceStation> evidenceStations(const std::vector<ScanCloud>& scans);

/// What the station prior did at one station.
struct StationPrior {
  std::string name;
  ScanSampling sampling;    ///< the station's sampling as used (stated or estimated)
  bool applied = false;     ///< a floor was found around the cone
  std::string why;          ///< when not applied: why not
  double floorZ = 0.0;      ///< top of the floor voxels under the station (m)
  double coneRadius = 0.0;  ///< radius (m) of the blind cone on that floor
  std::size_t openings = 0; ///< ring columns around the cone that showed an opening
  std::size_t air = 0, floor = 0;  ///< voxels this station's prior made inferred transparent / hard
};

struct EvidenceStats {
  std::vector<StationPrior> stations;
  std::size_t priorAir = 0, priorFloor = 0;  ///< voxels the priors made inferred transparent / hard (merged)
  std::size_t airCandidates = 0;             ///< unknown voxels within two voxels of carved air
  std::size_t fanAir = 0;                    ///< of them inside a station's beam fan: inferred transparent
  std::size_t candidates = 0;                ///< unknown voxels at floor height under carved air
  std::size_t inferredFloor = 0;             ///< of them inferred floor
  std::size_t inferredAir = 0;               ///< unknown voxels between inferred floor and carved air made transparent
  double seconds = 0.0;
};

struct CompletedModel {
  VoxelModel model;  ///< values CarvedClass, with inferred classes
  EvidenceStats stats;
};

/// The operator (core/operator.h): a carved model and its stations in, the completed model out.
class EvidenceCompletion : public GridOperator {
 public:
  using Ptr = std::shared_ptr<EvidenceCompletion>;
  using ConstPtr = std::shared_ptr<const EvidenceCompletion>;

  /// The stations whose scans were carved into the input.
  void setStations(const std::vector<EvidenceStation>& stations) { stations_ = stations; }
  /// The station prior (default on).
  void setStationPrior(bool on) { prior_ = on; }
  /// Floor inference from sparse sampling (default on).
  void setFloorInference(bool on) { inference_ = on; }
  /// Air inference from sparse sampling (default on): an unknown voxel inside a station's beam
  /// fan (the beams around its direction, one angular step apart, all went farther) is air.
  void setAirInference(bool on) { air_ = on; }
  /// Voxels added to the predicted spacing before a gap is too wide (default 1: a gap is measured
  /// in whole voxels, the spacing between points anywhere in them).
  void setMargin(double voxels) { margin_ = voxels; }
  /// Floor inference behind a step down away from a station (its edge hides the floor behind it
  /// from that station): steps up to this height (m, default 0.25: the pedestrian's highest step,
  /// Actor::maxStep), and at least two voxel layers, which a sloping or noisy floor needs anyway. A
  /// higher drop (a table's edge, a landing above a stairwell) leaves its shadow unknown: what lies
  /// behind it is no floor the actor would reach from there.
  void setMaxStepDown(double metres) { maxStepDown_ = metres; }
  /// 0 (default): all cores. The result does not depend on it.
  void setThreads(int threads) { threads_ = threads; }

  /// std::logic_error without an input; std::invalid_argument naming the parameter: the input
  /// must be a carved model ('input'), 'margin' finite and >= 0, 'maxStepDown' finite and >= 0,
  /// 'threads' >= 0, every station's
  /// position finite ('stations').
  void validate() const;
  /// Validates, then completes; `out` is overwritten.
  void compute(CompletedModel& out);
  [[nodiscard]] const char* className() const override { return "EvidenceCompletion"; }

 private:
  std::vector<EvidenceStation> stations_;
  bool prior_ = true, inference_ = true, air_ = true;
  double margin_ = 1.0;
  double maxStepDown_ = 0.25;
  int threads_ = 0;
};

}  // namespace voxnav

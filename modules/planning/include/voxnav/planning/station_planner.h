#pragma once
/// \file station_planner.h
/// \brief Choosing scanner stations among candidates: greedy weighted set cover with a
///        registration constraint, then reverse-delete and 2-for-1 swaps.
///
/// Requirements: every zone (each storey, the stairs, each room; visibility.h) has at least
/// `floorTarget` of its *coverable* floor cells (those some candidate sees) covered, and at least
/// `surfaceTarget` of the coverable surface targets are covered. Registration: every station after
/// the first sees at least `overlap` of its surface targets among those the stations before it see
/// (so that its scan can be registered to theirs).
///
/// Greedy: at each step, among the candidates that satisfy the overlap constraint, the one with the
/// largest gain: the weight of the targets it would newly cover that still count (floor cells
/// `floorWeight` each while one of their zones is short of its target, surfaces `surfaceWeight`
/// while the surfaces are); ties by the weight of everything new it covers, then by index. Stop
/// when every requirement holds, at `maxStations`, or when no admissible candidate gains anything
/// (the plan then says which requirements it misses).
///
/// Improvement (when `improve`): *reverse-delete* tries to drop each station, the least useful
/// first (fewest targets only it covers), keeping the drop when the requirements still hold and the
/// remaining stations still admit an order that satisfies the overlap constraint (the chosen order
/// with the station left out, or else rebuilt greedily); then *2-for-1 swaps* try every pair of
/// stations against every candidate that could replace both (found through the targets that would
/// be lost), keeping the first replacement that satisfies everything, until none is found; then the
/// final set is put in *greedy order* (the greedy step over the set alone, so that its first k
/// stations cover as much as greedy's would, from a station that sees the floor nearest
/// `startNear` when that is given; kept as the local search left it when the overlap admits no
/// such order). The stations are reported in the final order, with what each adds.
///
/// Cost: greedy O(steps * sum of |seen|); reverse-delete O(stations * sum of |seen of chosen|);
/// a swap round O(stations^2 * (lost targets * their seers + stations * |seen|)).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/core/operator.h>
#include <voxnav/planning/visibility.h>

namespace voxnav {

/// Parameters of planStations().
struct PlanOptions {
  double floorTarget = 0.98;    ///< per zone, fraction of its coverable floor cells, (0, 1]
  double surfaceTarget = 0.9;   ///< fraction of the coverable surface targets, [0, 1]
  double overlap = 0.3;         ///< registration overlap, [0, 1)
  std::size_t maxStations = 0;  ///< 0: no limit
  double floorWeight = 10.0;    ///< > 0
  double surfaceWeight = 1.0;   ///< >= 0
  bool improve = true;          ///< reverse-delete and 2-for-1 swaps after the greedy choice
  /// Where the survey starts (m, world; NaN: anywhere): with `improve`, the greedy order of the
  /// final set begins with a station that sees the floor cell nearest this point (the entrance,
  /// the exit a study measures at), so that the first stations scanned observe it.
  Eigen::Vector3d startNear = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// One chosen station, in the final order.
struct PlannedStation {
  std::size_t candidate = 0;     ///< index into the candidates
  std::size_t newFloorCells = 0;  ///< floor cells no earlier station sees
  std::size_t newSurfaces = 0;    ///< surface targets no earlier station sees
  std::size_t surfacesSeen = 0;   ///< surface targets it sees
  double overlap = 1.0;           ///< of those, the fraction an earlier station sees (1 for the first)
  double floorCoverage = 0.0;     ///< after it: covered / coverable floor cells (all zones together)
  double surfaceCoverage = 0.0;   ///< after it: covered / coverable surface targets
};

/// Coverage of one zone by the plan.
struct ZoneCoverage {
  std::size_t cells = 0, coverable = 0, covered = 0;
  bool met = false;
  [[nodiscard]] double fraction() const {
    return coverable == 0 ? 1.0 : static_cast<double>(covered) / static_cast<double>(coverable);
  }
};

struct StationPlan {
  std::vector<PlannedStation> stations;  ///< in the order chosen
  std::vector<ZoneCoverage> zones;       ///< per PlanTargets::zones
  std::size_t coverableFloor = 0, coverableSurfaces = 0;
  std::size_t coveredFloor = 0, coveredSurfaces = 0;
  bool met = false;              ///< every requirement holds
  std::vector<std::string> unmet;  ///< the requirements that do not ("room 0.3: 0.91 of 0.98")
  std::size_t greedyStations = 0;        ///< stations after the greedy choice
  std::size_t afterReverseDelete = 0;    ///< after reverse-delete
  std::size_t afterSwaps = 0;            ///< after the swaps (= stations.size())
  std::size_t swaps = 0;                 ///< 2-for-1 swaps made
  /// Per target: the position in `stations` of the first station that sees it, -1 when none does.
  std::vector<std::int32_t> firstCover;
  double seconds = 0.0;
};

/// The algorithm behind StationPlanner (see the file comment). \param[out] out overwritten.
/// Throws std::invalid_argument("planStations: ...") for bad options or visibility of other targets.
void planStations(const PlanTargets& targets, const Visibility& visibility, const PlanOptions& options,
                  StationPlan& out);

/// True when `order` (candidate indices) satisfies the overlap constraint: each station after the
/// first sees at least `overlap` of its surface targets among those the stations before it see (a
/// station that sees no surface passes only when overlap is 0).
[[nodiscard]] bool overlapHolds(const PlanTargets& targets, const Visibility& visibility,
                                const std::vector<std::size_t>& order, double overlap);

/// An order of the stations `set` (candidate indices) that satisfies the overlap constraint: `set`
/// itself when it does, else the order built by trying each station as the first and then always
/// adding the earliest (in `set`) station that is admissible; empty when no first station leads to
/// an order of all. O(n (P + n log n)) for n stations and P surface pairs (per-thread scratch of one
/// word per target, allocated once).
[[nodiscard]] std::vector<std::size_t> overlapOrder(const PlanTargets& targets, const Visibility& visibility,
                                                    const std::vector<std::size_t>& set, double overlap);

/// The operator (core/operator.h): targets and visibility in, a plan out.
class StationPlanner : public Operator {
 public:
  using Ptr = std::shared_ptr<StationPlanner>;
  using ConstPtr = std::shared_ptr<const StationPlanner>;

  void setInputTargets(std::shared_ptr<const PlanTargets> t) { targets_.share(std::move(t)); }
  void setInputTargets(const PlanTargets& t) { targets_.borrow(t); }
  void setInputTargets(const PlanTargets&& t) = delete;
  void setInputVisibility(std::shared_ptr<const Visibility> v) { visibility_.share(std::move(v)); }
  void setInputVisibility(const Visibility& v) { visibility_.borrow(v); }
  void setInputVisibility(const Visibility&& v) = delete;
  void setFloorTarget(double f) { options_.floorTarget = f; }
  void setSurfaceTarget(double f) { options_.surfaceTarget = f; }
  void setOverlap(double f) { options_.overlap = f; }
  void setMaxStations(std::size_t n) { options_.maxStations = n; }
  void setWeights(double floor, double surface) {
    options_.floorWeight = floor;
    options_.surfaceWeight = surface;
  }
  void setImprove(bool on) { options_.improve = on; }
  void setStartNear(const Eigen::Vector3d& p) { options_.startNear = p; }
  [[nodiscard]] const PlanOptions& options() const { return options_; }

  /// std::logic_error without targets or visibility; std::invalid_argument naming 'floorTarget',
  /// 'surfaceTarget', 'overlap', 'floorWeight', 'surfaceWeight', and 'visibility' when it refers
  /// to targets that do not exist.
  void validate() const;
  /// Validates, then planStations(); `out` is overwritten.
  void compute(StationPlan& out) const;
  [[nodiscard]] const char* className() const override { return "StationPlanner"; }

 private:
  InputPtr<PlanTargets> targets_;
  InputPtr<Visibility> visibility_;
  PlanOptions options_;
};

}  // namespace voxnav

#pragma once
/// \file routes.h
/// \brief Routes out: from any point, "swim downstream" through a distance field to its exit
///        (the paper's final step), plus a line-of-sight smoothed version.
///
/// Descent: from the source voxel, step to the neighbour (the field's own moves) with the smallest
/// distance, which is always strictly smaller because the field is a shortest-path distance;
/// equal distances go to the first move in MoveSet order, so routes are deterministic. The route
/// ends on an exit voxel (distance 0). The polyline is at standing height: each voxel is replaced by
/// the top surface of the navigable floor voxel of its column, at the voxel's x, y centre.
///
/// Smoothing: greedy string pulling. From the current point, the route jumps to the farthest later
/// point that is in line of sight, i.e. the segment between them, lifted by half a voxel, runs
/// through navigable voxels only (sampled every quarter voxel). A shortcut replaces a sub-path by a
/// straight segment between its ends, so the smoothed route is never longer.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/navigation/distance_field.h>

namespace voxnav {

struct Route {
  Eigen::Vector3d from{0, 0, 0};        ///< the requested start (m)
  bool reached = false;                 ///< false when the start is not on reachable navigable space
  std::string why;                      ///< when not reached: why not, in words (for files and messages)
  Eigen::Vector3i sourceVoxel{0, 0, 0};
  int exit = -1;                        ///< index of the exit reached
  float fieldDistance = 0.0f;           ///< the field's value at the source (m)
  std::vector<Eigen::Vector3i> voxels;  ///< the descent, source to exit
  std::vector<Eigen::Vector3d> points;  ///< polyline at standing height (m), source to exit
  std::vector<Eigen::Vector3d> smoothed;  ///< the line-of-sight shortened polyline
  double length = 0.0;                  ///< of points (m)
  double smoothedLength = 0.0;          ///< of smoothed (m), <= length
};

/// The algorithm behind RoutePlanner::route: the descent from `from` (m) through `field` to its
/// exit, its standing-height polyline and the smoothed polyline (see the file comment).
/// \param[in] field         the distance field.
/// \param[in] from          the start (m, world).
/// \param[in] snapTolerance how far (m, >= 0) the start may be from the nearest reachable
///                          navigable voxel; farther gives a route with reached == false.
/// Throws std::invalid_argument("planRoute: ...") for a negative or non-finite tolerance.
/// Cost: O(route voxels * moves) for the descent, O(points * segment length / 0.25 voxel) for smoothing.
[[nodiscard]] Route planRoute(const DistanceFieldResult& field, const Eigen::Vector3d& from, double snapTolerance);

/// `count` starts drawn uniformly from the reachable navigable floor voxels of `field` with a
/// std::mt19937_64 seeded with `seed` (the same seed gives the same starts everywhere), at
/// standing height (m). Empty when no floor voxel is reachable.
[[nodiscard]] std::vector<Eigen::Vector3d> randomRouteSources(const DistanceFieldResult& field, std::size_t count,
                                                              std::uint64_t seed);

/// The operator (core/operator.h) over a distance field. It answers queries rather than making one
/// result: route(), routes() and randomSources() each validate first.
class RoutePlanner : public Operator {
 public:
  using Ptr = std::shared_ptr<RoutePlanner>;
  using ConstPtr = std::shared_ptr<const RoutePlanner>;

  /// The distance field (shared).
  void setInputField(std::shared_ptr<const DistanceFieldResult> field) { field_.share(std::move(field)); }
  /// The distance field, borrowed: the caller keeps it alive while routes are asked for.
  void setInputField(const DistanceFieldResult& field) { field_.borrow(field); }
  void setInputField(const DistanceFieldResult&& field) = delete;
  /// How far (m) a start may be from the nearest reachable navigable voxel (default 1.0).
  void setSnapTolerance(double metres) { tolerance_ = metres; }

  /// Checks the input (std::logic_error without a field) and the parameter 'snapTolerance'
  /// (>= 0 m; std::invalid_argument naming the class and the parameter).
  void validate() const;
  /// The route from `from` (m) (planRoute()). A start farther than the tolerance from reachable
  /// space gives a route with reached == false (not an exception: a batch of sources may hold a
  /// few of those).
  [[nodiscard]] Route route(const Eigen::Vector3d& from) const;
  /// One route per start, in order (overwrites nothing: returns a new vector).
  [[nodiscard]] std::vector<Route> routes(const std::vector<Eigen::Vector3d>& from) const;
  /// randomRouteSources() on the input field.
  [[nodiscard]] std::vector<Eigen::Vector3d> randomSources(std::size_t count, std::uint64_t seed) const;
  [[nodiscard]] const char* className() const override { return "RoutePlanner"; }

 private:
  InputPtr<DistanceFieldResult> field_;
  double tolerance_ = 1.0;
};

/// How much a route on a carved model can be trusted: the voxels of its descent (Route::voxels) that
/// border unknown space. For each, the voxel at the actor's feet (the route voxel, or the one above
/// it when the route voxel is the hard floor) and the 17 voxels beside and above it are looked at
/// (not the floor level below the feet, which holds solid that is never seen); the route voxel
/// borders unknown space when one of them is unknown. A route through well-observed space has none;
/// a route along unobserved space may run into an obstacle nobody saw. And the route voxels whose
/// floor (the first blocking voxel below the feet) is inferred rather than observed hard
/// (carving/scan_evidence.h): there the floor is a consequence of the scanner's presence or of its
/// sampling, not of a return.
struct RouteReliability {
  std::size_t voxels = 0;           ///< descent voxels of the route
  std::size_t borderUnknown = 0;    ///< ... with an unknown voxel beside or above the actor's feet
  std::size_t inferredFloor = 0;    ///< ... standing on inferred floor (CarvedClass::InferredHard), not observed floor
  [[nodiscard]] double fraction() const {
    return voxels == 0 ? 0.0 : static_cast<double>(borderUnknown) / static_cast<double>(voxels);
  }
  /// The share of the route that stands on inferred rather than observed floor.
  [[nodiscard]] double inferredFraction() const {
    return voxels == 0 ? 0.0 : static_cast<double>(inferredFloor) / static_cast<double>(voxels);
  }
};
/// \param[in] route  a route (its descent voxels).
/// \param[in] carved the carved model the route was planned on (values CarvedClass); voxels
///                   outside the grid count as unknown.
[[nodiscard]] RouteReliability routeReliability(const Route& route, const VoxelModel& carved);

/// The standing point (m) of space voxel v: the top of the navigable floor voxel of its column
/// at or below v, at v's x, y centre.
[[nodiscard]] Eigen::Vector3d standingPoint(const DistanceFieldResult& field, const Eigen::Vector3i& v);

/// True when the segment a-b (m, at standing height) lifted by half a voxel runs through navigable
/// voxels of the field's space only.
[[nodiscard]] bool lineOfSight(const DistanceFieldResult& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace voxnav

#pragma once
/// \file distance_field.h
/// \brief DistanceField: the distance from every navigable voxel to the nearest exit, through the
///        navigable space (the paper's distance transform with obstacles, section 3).
///
/// Sources are the navigable floor and layer (NavigableSpaceResult::space); every other voxel is an
/// obstacle. Exits are world points, each snapped to the nearest navigable floor voxel within a
/// tolerance. Two metrics:
///  - Chamfer345 (default, the paper's): Borgefors' chamfer weights 3 (face), 4 (edge), 5 (corner)
///    neighbours, distance = weight sum * voxelSize / 3. The result equals, voxel for voxel, the
///    paper's two-pass chamfer transform iterated until it is stable (the tests hold that
///    reference), because that fixpoint is the shortest path in the 26-neighbour graph of the
///    sources with these integer weights, which is what is computed here directly: Dijkstra with a
///    bucket queue (Dial), O(navigable voxels), no sweeps over the grid. Against the Euclidean
///    geodesic it reads short along diagonals (4/3 voxels against sqrt 2 along (1,1,0), -5.7%)
///    and long between them (8/3 against sqrt 6 along (2,1,1), +8.9%).
///  - Accurate: the 5x5x5 neighbourhood (98 moves: every (dx,dy,dz) with |d| <= 2 and gcd 1), each
///    weighted by its Euclidean length times 0.98645, a move allowed only when every voxel its
///    segment crosses is navigable. The factor balances the in-plane error: in the floor plane the
///    distances stay within +-1.4% of the Euclidean geodesic (the worst directions lie halfway
///    between (1,0) and (2,1)); strongly oblique 3D directions, which only occur over short
///    ranges in a thin layer, can read up to +3.5%. Dijkstra with a binary heap,
///    O(n log n * 98).
/// Several exits at once: every voxel gets the distance to its nearest exit and that exit's index;
/// ties go to the lower index. Voxels no exit reaches are +inf with exit kNoExit.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/core/column_runs.h>
#include <voxnav/core/dense_grid.h>
#include <voxnav/core/operator.h>
#include <voxnav/navigation/navigable_space.h>

namespace voxnav {

enum class DistanceMetric { Chamfer345, Accurate };

/// "chamfer" / "accurate" and back (std::invalid_argument for other names).
[[nodiscard]] const char* distanceMetricName(DistanceMetric m);
[[nodiscard]] DistanceMetric parseDistanceMetric(const std::string& name);

constexpr std::uint16_t kNoExit = std::numeric_limits<std::uint16_t>::max();

struct ExitPoint {
  Eigen::Vector3d position{0, 0, 0};  ///< world (m)
  std::string name;
};

struct DistanceFieldResult {
  GridGeometry geometry;
  DistanceMetric metric = DistanceMetric::Chamfer345;
  ColumnRuns space;                   ///< the voxels the field is defined on (a copy of the navigable space)
  std::vector<std::uint8_t> kind;     ///< per space voxel: NavLabel::Floor or NavLabel::Layer
  std::vector<float> distance;        ///< per space voxel: metres to the nearest exit, +inf when unreachable
  std::vector<std::uint16_t> nearestExit;  ///< per space voxel: exit index, kNoExit when unreachable
  std::vector<std::uint32_t> chamfer;  ///< Chamfer345 only: the exact integer distances (units of voxelSize / 3)
  std::vector<ExitPoint> exits;
  std::vector<Eigen::Vector3i> exitVoxels;  ///< the floor voxel each exit snapped to
  std::size_t reachable = 0, unreachable = 0;
  float maxDistance = 0.0f;  ///< over reachable voxels (m)
  double seconds = 0.0;

  /// Distance (m) at voxel (x,y,z): +inf outside the space or when unreachable.
  [[nodiscard]] float at(int x, int y, int z) const {
    const std::uint32_t i = space.find(x, y, z);
    return i == ColumnRuns::npos ? std::numeric_limits<float>::infinity() : distance[i];
  }
  /// Dense float32 grid of distances (m), 4 bytes per grid voxel: `unreached` (default +inf)
  /// wherever no exit is reached, outside the navigable space and in the parts of it no exit
  /// reaches. Files take NaN, which VTK-based tools leave out of the range.
  [[nodiscard]] DenseGrid<float> denseDistance(float unreached = std::numeric_limits<float>::infinity()) const;
  /// Dense nearest-exit grid: 0 where undefined, exit k as k + 1.
  [[nodiscard]] DenseGrid<std::uint16_t> denseNearestExit() const;
  /// Calls f(z, slice) for z = 0 .. nz-1 with the distances of that slice (+inf where undefined),
  /// so a field can be written without holding a dense grid.
  void forEachDistanceSlice(const std::function<void(int z, const std::vector<float>& slice)>& f) const;
};

/// The algorithm behind DistanceField: the distances from every voxel of `space.space` to the
/// nearest of `exits`, through the navigable space (see the file comment).
/// \param[in]  space         the navigable space (its geometry, space and kind are used).
/// \param[in]  exits         world points (m), at least one and fewer than kNoExit; each snaps to the
///                           nearest navigable floor voxel (centre distance).
/// \param[in]  metric        Chamfer345 or Accurate.
/// \param[in]  snapTolerance how far (m, >= 0) an exit may lie from the floor voxel it snaps to.
/// \param[out] result        overwritten.
/// Throws std::invalid_argument("computeDistanceField: ...") for bad arguments and for an exit
/// farther than the tolerance from the navigable floor (naming the exit).
/// Cost: Chamfer345 O(navigable voxels * 26), Accurate O(n log n * 98); memory O(navigable voxels).
void computeDistanceField(const NavigableSpaceResult& space, const std::vector<ExitPoint>& exits, DistanceMetric metric,
                          double snapTolerance, DistanceFieldResult& result);

/// The operator (core/operator.h): a navigable space and exits in, the field out.
class DistanceField : public Operator {
 public:
  using Ptr = std::shared_ptr<DistanceField>;
  using ConstPtr = std::shared_ptr<const DistanceField>;

  /// The navigable space (shared).
  void setInputSpace(std::shared_ptr<const NavigableSpaceResult> space) { space_.share(std::move(space)); }
  /// The navigable space, borrowed: the caller keeps it alive until compute() returns.
  void setInputSpace(const NavigableSpaceResult& space) { space_.borrow(space); }
  void setInputSpace(const NavigableSpaceResult&& space) = delete;
  void addExit(const Eigen::Vector3d& position, const std::string& name = "") { exits_.push_back({position, name}); }
  /// How far (m) an exit point may lie from the navigable floor voxel it snaps to (default 1.0).
  void setSnapTolerance(double metres) { tolerance_ = metres; }
  void setMetric(DistanceMetric m) { metric_ = m; }

  /// Checks the input and the parameters: std::logic_error without input or exits,
  /// std::invalid_argument naming the parameter ('exits' not finite or too many, 'snapTolerance'
  /// < 0, 'metric'). compute() calls it.
  void validate() const;
  /// Validates, then computes (computeDistanceField()); `result` is overwritten. Throws
  /// std::invalid_argument naming the exit when an exit is farther than the tolerance from the
  /// navigable floor.
  void compute(DistanceFieldResult& result);
  [[nodiscard]] const char* className() const override { return "DistanceField"; }

 private:
  InputPtr<NavigableSpaceResult> space_;
  std::vector<ExitPoint> exits_;
  double tolerance_ = 1.0;
  DistanceMetric metric_ = DistanceMetric::Chamfer345;
};

/// The moves of a metric: offsets, weights (in voxels, Euclidean-like) and, for the accurate
/// metric, the intermediate voxels a move's segment crosses (which must be navigable too).
struct MoveSet {
  struct Move {
    Eigen::Vector3i d;
    float weight;  ///< length in voxels (chamfer: 1, 4/3, 5/3)
    std::uint32_t chamferWeight;  ///< 3, 4, 5 for Chamfer345; 0 otherwise
    std::vector<Eigen::Vector3i> crossed;
  };
  std::vector<Move> moves;
  [[nodiscard]] static const MoveSet& of(DistanceMetric metric);
};

/// The Accurate metric's scale factor applied to Euclidean move lengths.
constexpr double kAccurateScale = 0.98645;

}  // namespace voxnav

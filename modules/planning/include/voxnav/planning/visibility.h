#pragma once
/// \file visibility.h
/// \brief What a scanner standing at each candidate would see of a model: the targets (navigable
///        floor cells, hard surface voxels), their zones (storeys, stairs, rooms), and per
///        candidate the targets in its line of sight within the scanner model's limits.
///
/// Targets (buildTargets):
///  - *floor cells*: the navigable floor voxels grouped into cells of `cellSize` metres (2 x 2
///    voxels at 5 cm) per floor height; a cell's point is the top-face centre of its voxel nearest to
///    the mean of its voxels,
///    its normal +z. Each cell belongs to a storey zone (its height holds at least `storeyMinShare`
///    of the floor, NavigableSpaceResult::storeys) or to the stairs zone (floor at any other
///    height), and a storey cell to a room: the storey's floor mask is eroded by `doorHalfWidth`
///    (a 2D chamfer distance to the nearest non-floor pixel), the 4-connected pieces of what is left
///    with at least `minRoomArea` are the rooms, and every floor pixel of the storey goes to the
///    room nearest to it through the floor (a breadth-first search from all rooms at once); floor
///    that reaches no room (a narrow corridor) is a room of its own per connected piece.
///  - *surfaces*: hard voxels with an air face (6-neighbour air or outside the grid), one per block
///    of `surfaceStride`^3 voxels (the first in raster order), each with its air faces.
///
/// Visibility (computeVisibility): a candidate sees a target when, with d the unit direction from
/// the scanner to the target point and r its distance,
///  1. minRange <= r <= maxRange;
///  2. d in the scanner frame lies within the scanned elevations [elevationMin, elevationMax]
///     (half a step of tolerance; below elevationMin lies the blind cone around the nadir, the
///     tripod) and, for a scanner covering less than a full turn, within its azimuths;
///  3. the incidence angle (between -d and the face normal; for a surface voxel the air face with
///     the smallest one) is below `incidenceLimitDeg` (grazing returns are poor);
///  4. for floor cells, the beam spacing the scanner leaves on the floor there,
///     max(r * elevationStep / cos(incidence), r * cos(elevation) * azimuthStep), is at most
///     `maxFloorSpacing` (a floor sampled more sparsely is not recovered as floor by carving: the
///     gaps stay unknown);
///  5. the segment from the scanner to the target point is free: a ray cast into the scene (the
///     simulation module's RayScene: the exact voxel walk of VoxelScene, or Embree's MeshScene)
///     hits nothing nearer than r - 0.1 voxel.
/// Rays are cast per candidate in one batch (the tests that need no ray are done first), the
/// candidates spread over threads (core/parallel.h); the result does not depend on the thread count.
/// Cost: O(candidates * targets) cheap tests plus one ray per target that passes them
/// (VoxelScene: O(cells crossed), with its empty-space skipping).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/operator.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/scanner.h>
#include <voxnav/simulation/ray_scene.h>

namespace voxnav {

/// A zone whose floor must be covered: a storey's floor, the stairs, or a room of a storey.
struct PlanZone {
  enum class Kind : std::uint8_t { Storey, Stairs, Room };
  Kind kind = Kind::Storey;
  std::string name;         ///< "storey 0", "stairs", "room 0.3" (storey 0, room 3)
  int storey = -1;          ///< the storey (Storey, Room); -1 for the stairs
  double floorZ = 0.0;      ///< the storey's floor height (m; NaN for the stairs)
  std::size_t cells = 0;    ///< floor cells in the zone
  double area = 0.0;        ///< navigable floor in the zone (m^2)
  Eigen::Vector3d centre{0, 0, 0};  ///< mean of its cells' points (m)
};

/// Parameters of buildTargets() (metres).
struct TargetOptions {
  double cellSize = 0.10;        ///< floor cell edge (m), rounded to whole voxels (at least 1)
  int surfaceStride = 4;         ///< one surface target per stride^3 voxel block (>= 1)
  double doorHalfWidth = 0.45;   ///< room erosion radius (m)
  double minRoomArea = 0.5;      ///< eroded pieces smaller than this are no rooms (m^2)
  double storeyMinShare = 0.05;  ///< a height with this share of the floor is a storey
};

/// The targets of a model: floor cells first (indices [0, floorCells)), then surfaces.
struct PlanTargets {
  GridGeometry geometry;
  std::vector<Eigen::Vector3f> point;  ///< per target (m, world)
  /// Per target: for floor cells 0; for surfaces the air faces, bit f for face f of
  /// (-x, +x, -y, +y, -z, +z).
  std::vector<std::uint8_t> faces;
  std::size_t floorCells = 0;
  std::vector<PlanZone> zones;
  std::vector<std::int32_t> cellZone;   ///< per floor cell: its storey or stairs zone
  std::vector<std::int32_t> cellRoom;   ///< per floor cell: its room zone, -1 on the stairs
  std::vector<std::uint32_t> cellVoxels;  ///< per floor cell: its voxels
  /// The floor voxels of the cells: voxels of cell c are voxel[voxelStart[c] .. voxelStart[c+1]).
  std::vector<std::uint32_t> voxelStart;
  std::vector<Eigen::Vector3i> voxel;
  std::vector<double> storeyZ;          ///< storey floor heights (m), ascending

  [[nodiscard]] std::size_t size() const { return point.size(); }
  [[nodiscard]] std::size_t surfaces() const { return point.size() - floorCells; }
  [[nodiscard]] bool isFloor(std::size_t t) const { return t < floorCells; }
};

/// Builds the targets of `model` (ClassScheme::Model) and its navigable space (see the file
/// comment). Throws std::invalid_argument("buildTargets: ...") for bad options or a space of another grid.
void buildTargets(const VoxelModel& model, const NavigableSpaceResult& space, const TargetOptions& options,
                  PlanTargets& out);

/// Parameters of computeVisibility().
struct VisibilityOptions {
  double incidenceLimitDeg = 80.0;  ///< in (0, 90]
  double maxFloorSpacing = 0.0;     ///< m; 0: the model's voxel size; infinity: no limit
  int threads = 0;                  ///< 0: all cores
};

/// Per candidate, the targets it sees (ascending indices).
struct Visibility {
  std::vector<std::vector<std::uint32_t>> seen;
  std::size_t tests = 0;  ///< candidate-target pairs tested
  std::size_t rays = 0;   ///< rays cast (pairs that passed the tests before the ray)
  double maxFloorSpacing = 0.0;  ///< the limit used (m)
  double seconds = 0.0;
};

/// The first four tests of the file comment for one pair (no ray): true when a scanner `scanner`
/// at `pose` could see target `t` if nothing were in the way; `rayTarget` is the point to cast to.
[[nodiscard]] bool withinScannerLimits(const PlanTargets& targets, std::size_t t, const Pose& pose,
                                       const ScannerModel& scanner, double incidenceLimitDeg, double maxFloorSpacing,
                                       Eigen::Vector3f& rayTarget);

/// The algorithm behind VisibilityAnalysis. \param[out] out overwritten.
/// Throws std::invalid_argument("computeVisibility: ...") for an invalid scanner or options.
void computeVisibility(const RayScene& scene, const PlanTargets& targets, const std::vector<Station>& candidates,
                       const ScannerModel& scanner, const VisibilityOptions& options, Visibility& out);

/// The operator (core/operator.h): a scene, targets and candidates in, what each candidate sees out.
class VisibilityAnalysis : public Operator {
 public:
  using Ptr = std::shared_ptr<VisibilityAnalysis>;
  using ConstPtr = std::shared_ptr<const VisibilityAnalysis>;

  void setScene(RayScene::ConstPtr scene) { scene_.share(std::move(scene)); }
  void setScene(const RayScene& scene) { scene_.borrow(scene); }
  void setScene(const RayScene&& scene) = delete;
  void setInputTargets(std::shared_ptr<const PlanTargets> t) { targets_.share(std::move(t)); }
  void setInputTargets(const PlanTargets& t) { targets_.borrow(t); }
  void setInputTargets(const PlanTargets&& t) = delete;
  void setInputCandidates(std::shared_ptr<const std::vector<Station>> c) { candidates_.share(std::move(c)); }
  void setInputCandidates(const std::vector<Station>& c) { candidates_.borrow(c); }
  void setInputCandidates(const std::vector<Station>&& c) = delete;
  void setScanner(const ScannerModel& s) { scanner_ = s; }
  void setIncidenceLimit(double degrees) { options_.incidenceLimitDeg = degrees; }
  /// m; 0: the voxel size; infinity: no sampling limit.
  void setMaxFloorSpacing(double metres) { options_.maxFloorSpacing = metres; }
  void setThreads(int n) { options_.threads = n; }

  /// std::logic_error without scene, targets or candidates; std::invalid_argument naming
  /// 'scanner', 'incidenceLimit' (0, 90], 'maxFloorSpacing' (>= 0), 'threads' (>= 0).
  void validate() const;
  /// Validates, then computeVisibility(); `out` is overwritten.
  void compute(Visibility& out) const;
  [[nodiscard]] const char* className() const override { return "VisibilityAnalysis"; }

 private:
  InputPtr<RayScene> scene_;
  InputPtr<PlanTargets> targets_;
  InputPtr<std::vector<Station>> candidates_;
  ScannerModel scanner_ = ScannerModel::demo();
  VisibilityOptions options_;
};

}  // namespace voxnav

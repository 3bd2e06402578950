#pragma once
/// \file navigable_space.h
/// \brief NavigableSpace: the paper's navigable floor and the layer above it (section 3).
///
/// A hard voxel is a *floor candidate* when the actor's kernel placed on it (the origin at the
/// bottom of the stick, see actor.h) covers no other blocking voxel: the stick (`stick` voxels on
/// the axis) and the cylinder above it (`cylinderHeight` voxels over the whole disk) are free.
/// Candidates are dilated upwards by the layer thickness; the layer's connected components are
/// labelled; the kept component(s) (the largest, the one holding a seed point, or every one above
/// a size) are the *navigable layer*, and the candidates under them the *navigable floor*.
///
/// Which steps the kernel lets through: at an edge where the floor rises by h voxels, the riser
/// stands inside the disk of the lower floor voxels next to it. A riser of h <= stick voxels lies
/// entirely beside the stick (the stick is tested on the axis only), so the lower floor stays a
/// candidate up to the riser, its layer's top voxel (z + layer) sits beside the upper floor's
/// layer bottom (z + h + 1 <= z + layer when h < layer) and the two layers share faces: the step
/// is climbable. A riser of h = stick + 1 reaches into the cylinder, the lower floor within the
/// disk radius of it stops being a candidate, and the layers are `radius` voxels apart: the step
/// is not climbable. With the pedestrian at 5 cm: 25 cm steps are climbable, 30 cm steps are not.
///
/// Modes: Actor (the above) and AirLayer, the paper's office variant: every hard voxel with a
/// non-blocking voxel above it is a candidate (no headroom or clearance test) and the layer is the
/// air above it, up to `layer` voxels or the next blocking voxel.
///
/// Class schemes: in a model (air/hard) hard voxels block and are floors; in a carved model
/// (unknown/transparent/hard) hard and unknown voxels block the kernel and only hard voxels are
/// floors. Outside the grid counts as the scheme's default: air for models, unknown (blocking) for
/// carved models.
///
/// Cost: the kernel test is not a 3D convolution (2,144 taps per voxel for the pedestrian at 5 cm).
/// One top-down sweep keeps, per column, the next blocking voxel above the stick and above the
/// cylinder's bottom; per slice the columns whose cylinder is blocked are marked, row prefix sums
/// over the marks answer "any blocked column in this disk row" in O(1), so a candidate costs one
/// lookup per disk row (9 for the pedestrian). Time O(grid voxels + candidates * disk rows); memory
/// O(columns) for the sweep plus O(candidates) for the result, nothing per grid voxel.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <voxnav/core/column_runs.h>
#include <voxnav/core/grid_operator.h>
#include <voxnav/navigation/actor.h>
#include <voxnav/navigation/connected_components.h>

namespace voxnav {

/// Voxel values of NavigableSpaceResult::labels().
enum class NavLabel : std::uint8_t {
  None = 0,
  RejectedFloor = 1,  ///< a floor candidate under a layer component that was not kept (a table top, a sill)
  Floor = 2,          ///< navigable floor
  Layer = 3,          ///< navigable layer (air above the navigable floor)
  RejectedLayer = 4,  ///< layer of a component that was not kept
};

/// One connected piece of the layer.
struct LayerComponent {
  std::size_t layerVoxels = 0;
  std::size_t floorVoxels = 0;
  bool kept = false;
  Eigen::Vector3i someFloorVoxel{0, 0, 0};  ///< the first floor voxel of the component (raster order of columns)
};

/// Navigable floor area at one height.
struct StoreyArea {
  double floorZ = 0.0;     ///< top of the floor voxels (m)
  std::size_t voxels = 0;  ///< navigable floor voxels at this height
  double area = 0.0;       ///< m^2
};

struct NavigableSpaceResult {
  GridGeometry geometry;
  ActorKernel kernel;
  ColumnRuns space;                 ///< the navigable floor + layer (kept components)
  std::vector<std::uint8_t> kind;   ///< per space voxel (compact index): NavLabel::Floor or NavLabel::Layer
  ColumnRuns rejected;              ///< floor + layer of the components not kept
  std::vector<std::uint8_t> rejectedKind;  ///< per rejected voxel: NavLabel::RejectedFloor or RejectedLayer
  std::vector<LayerComponent> components;  ///< every layer component, by decreasing layer voxels
  std::size_t candidates = 0;       ///< floor candidates found (kept or not)
  std::size_t floorVoxels = 0;      ///< navigable floor voxels
  std::size_t layerVoxels = 0;      ///< navigable layer voxels
  double seconds = 0.0;             ///< time of compute()

  /// Navigable floor area (m^2): floorVoxels * s^2.
  [[nodiscard]] double floorArea() const { return static_cast<double>(floorVoxels) * geometry.voxelSize * geometry.voxelSize; }
  /// True when voxel (x,y,z) is navigable floor.
  [[nodiscard]] bool isFloor(int x, int y, int z) const {
    const std::uint32_t i = space.find(x, y, z);
    return i != ColumnRuns::npos && kind[i] == static_cast<std::uint8_t>(NavLabel::Floor);
  }
  /// The navigable floor voxels, columns in raster order, z ascending.
  [[nodiscard]] std::vector<Eigen::Vector3i> floor() const;
  /// A dense grid of NavLabel values (1 byte per voxel).
  [[nodiscard]] DenseGrid<std::uint8_t> labels() const;
  /// Floor area grouped by height: every height holding at least `minShare` of the navigable floor
  /// is a storey, and storeys within the actor's step of a larger one are merged into it (a
  /// scanned floor spreads over a few voxel heights; floorZ is then its largest level's), listed
  /// by height; the rest (stairs, ramps) is summed into one entry with floorZ = NaN, listed last
  /// when not empty.
  [[nodiscard]] std::vector<StoreyArea> storeys(double minShare = 0.05) const;
};

/// How well one navigable floor matches another on the same grid (e.g. a carved model's against
/// the hand-made truth's): common floor voxels, precision (of `found`), recall (of `truth`), IoU.
struct FloorAgreement {
  std::size_t found = 0, truth = 0, common = 0;
  [[nodiscard]] double precision() const { return found == 0 ? 0.0 : static_cast<double>(common) / static_cast<double>(found); }
  [[nodiscard]] double recall() const { return truth == 0 ? 0.0 : static_cast<double>(common) / static_cast<double>(truth); }
  [[nodiscard]] double iou() const {
    const std::size_t u = found + truth - common;
    return u == 0 ? 0.0 : static_cast<double>(common) / static_cast<double>(u);
  }
};
/// Compares the navigable floor voxels of two results. Throws std::invalid_argument when their
/// grids differ.
[[nodiscard]] FloorAgreement compareFloors(const NavigableSpaceResult& found, const NavigableSpaceResult& truth);

/// The operator (core/operator.h): a grid (or points) in, the navigable space out.
class NavigableSpace : public GridOperator {
 public:
  using Ptr = std::shared_ptr<NavigableSpace>;
  using ConstPtr = std::shared_ptr<const NavigableSpace>;
  enum class Mode { Actor, AirLayer };
  enum class Keep { Largest, ContainingSeed, AllAboveSize };

  void setActor(const Actor& actor) { actor_ = actor; }
  void setMode(Mode m) { mode_ = m; }
  void setConnectivity(Connectivity c) { conn_ = c; }
  /// Keep the largest layer component (default).
  void keepLargest() { keep_ = Keep::Largest; }
  /// Keep the component holding the layer or floor voxel at (or nearest within `tolerance` m of) `point` (m).
  void keepContaining(const Eigen::Vector3d& point, double tolerance = 0.5) { keepContaining(std::vector{point}, tolerance); }
  /// Keep the components holding any of `points` (each within `tolerance` m of a layer or floor
  /// voxel): e.g. every component with an exit, so that a building of two dwellings keeps both
  /// and not its roof, the largest flat area. `names` (one per point, optional) name a point
  /// that is too far in the error ("exit 0 'main door'").
  void keepContaining(const std::vector<Eigen::Vector3d>& points, double tolerance = 0.5,
                      std::vector<std::string> names = {}) {
    keep_ = Keep::ContainingSeed;
    seeds_ = points;
    seedNames_ = std::move(names);
    seedTolerance_ = tolerance;
  }
  /// Keep every component whose navigable floor is at least `minArea` m^2.
  void keepAllAbove(double minArea) {
    keep_ = Keep::AllAboveSize;
    minArea_ = minArea;
  }

  [[nodiscard]] const Actor& actor() const { return actor_; }

  /// Checks the input and the parameters ('actor': valid and with a kernel at the voxel size,
  /// 'mode', 'connectivity', 'seed' finite, 'seedTolerance' >= 0 m, 'minArea' >= 0 m^2); throws
  /// std::logic_error / std::invalid_argument naming the class and the parameter. compute() calls it.
  void validate() const;
  /// Validates, then computes; `result` is overwritten. Throws std::invalid_argument when a seed
  /// point is not within the tolerance of any layer component.
  void compute(NavigableSpaceResult& result);
  [[nodiscard]] const char* className() const override { return "NavigableSpace"; }

 private:
  Actor actor_ = Actor::pedestrian();
  Mode mode_ = Mode::Actor;
  Connectivity conn_ = Connectivity::Face6;
  Keep keep_ = Keep::Largest;
  std::vector<Eigen::Vector3d> seeds_;
  std::vector<std::string> seedNames_;
  double seedTolerance_ = 0.5;
  double minArea_ = 0.0;
};

/// The free function behind NavigableSpace's first step: the floor candidates, sorted by column
/// (x + nx * y) and then by z.
/// \param[in] model  the grid; \param[in] scheme its classes; \param[in] kernel the actor's kernel
///                   (not used in AirLayer mode).
[[nodiscard]] std::vector<Eigen::Vector3i> findFloorCandidates(const VoxelModel& model, ClassScheme scheme,
                                                             const ActorKernel& kernel, NavigableSpace::Mode mode);

}  // namespace voxnav

#pragma once
/// \file candidates.h
/// \brief Candidate scanner stations on the navigable floor of a model (issue 11, the paper's
///        section 4: "design and evaluate different scanning strategies and station setups").
///
/// A candidate is a tripod standing on the navigable floor (NavigableSpace with the actor): a
/// lattice of spacing S metres over the grid's footprint (lattice point (i, j) at
/// origin + ((i + 0.5) S, (j + 0.5) S)), and in the voxel column under each lattice point one
/// candidate per navigable floor voxel (so both storeys and every stair tread the lattice meets get
/// one), the scanner at `scannerHeight` metres above the floor voxel's top, at the centre of the
/// voxel layer that height falls in (within half a voxel of it; on a lattice plane the horizontal
/// beams would run along voxel faces, where rounding decides what they carve). A candidate is dropped
///  - when its scanner voxel, or any voxel of the column between the floor and the scanner, is not
///    air (the scanner would stand in or above a ceiling);
///  - when anything blocking lies within `clearance` metres horizontally of the vertical line from
///    `clearanceFrom` metres above the floor up to the scanner (the tripod's legs and the operator
///    need room; a scanner against a wall sees half the world). Lower things (the next stair tread,
///    a threshold: at most the actor's step) do not count, so that candidates stand on stairs.
/// With a target count N instead of a spacing, spacings from S0 / 2 to 2 S0, S0 = sqrt(navigable
/// floor area / N), are tried in 33 geometric steps and the one whose count comes nearest N is
/// kept (clearance and headroom drop some candidates, stairs and storeys add some, and the count
/// is not monotonic in the spacing).
///
/// Cost: O(lattice columns * (floor voxels per column) * (clearance disk * column height)) on top of
/// the navigable space the caller computed; negligible against visibility.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/operator.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/sensor/scan_result.h>

namespace voxnav {

/// Parameters of generateCandidates() (metres).
struct CandidateOptions {
  double spacing = 0.0;        ///< lattice spacing (m); 0: derived from `count`
  std::size_t count = 0;       ///< target number of candidates when spacing is 0
  double scannerHeight = 1.5;  ///< scanner above the floor voxel's top (m)
  double clearance = 0.3;      ///< free horizontal radius around the tripod's axis (m)
  double clearanceFrom = 0.25; ///< the clearance is tested from this height above the floor (m)
};

/// The candidates and what was dropped.
struct CandidateSet {
  std::vector<Station> stations;           ///< names "c0001", ...; scanner upright, yaw 0
  std::vector<Eigen::Vector3i> floorVoxel;  ///< the navigable floor voxel each stands on (voxel indices)
  double spacing = 0.0;                    ///< the lattice spacing used (m)
  std::size_t latticePoints = 0;           ///< lattice points over the footprint
  std::size_t floorSpots = 0;              ///< lattice columns x floor levels met (before the drops)
  std::size_t droppedHeadroom = 0;         ///< scanner voxel or the column up to it not air
  std::size_t droppedClearance = 0;        ///< something blocking within the clearance
};

/// The algorithm behind CandidateGenerator (see the file comment).
/// \param[in] model  the model (ClassScheme::Model: 0 air, 1 hard).
/// \param[in] space  its navigable space (every kept component's floor gives candidates).
/// \param[in] options spacing > 0, or count > 0; scannerHeight > 0; clearance >= 0.
/// \param[out] out   overwritten.
/// Throws std::invalid_argument("generateCandidates: ...") for bad options or a space of another grid.
void generateCandidates(const VoxelModel& model, const NavigableSpaceResult& space, const CandidateOptions& options,
                        CandidateSet& out);

/// The operator (core/operator.h): a model and its navigable space in, candidates out.
class CandidateGenerator : public Operator {
 public:
  using Ptr = std::shared_ptr<CandidateGenerator>;
  using ConstPtr = std::shared_ptr<const CandidateGenerator>;

  void setInputModel(std::shared_ptr<const VoxelModel> model) { model_.share(std::move(model)); }
  void setInputModel(const VoxelModel& model) { model_.borrow(model); }
  void setInputModel(const VoxelModel&& model) = delete;
  void setInputSpace(std::shared_ptr<const NavigableSpaceResult> space) { space_.share(std::move(space)); }
  void setInputSpace(const NavigableSpaceResult& space) { space_.borrow(space); }
  void setInputSpace(const NavigableSpaceResult&& space) = delete;
  /// Lattice spacing (m, > 0); clears a count.
  void setSpacing(double metres) {
    options_.spacing = metres;
    options_.count = 0;
  }
  /// Target number of candidates (> 0); clears a spacing.
  void setCount(std::size_t n) {
    options_.count = n;
    options_.spacing = 0.0;
  }
  void setScannerHeight(double metres) { options_.scannerHeight = metres; }
  void setClearance(double metres) { options_.clearance = metres; }
  /// Height above the floor (m, >= 0) from which the clearance is tested (e.g. the actor's maxStep).
  void setClearanceFrom(double metres) { options_.clearanceFrom = metres; }
  [[nodiscard]] const CandidateOptions& options() const { return options_; }

  /// std::logic_error without a model or a space; std::invalid_argument naming 'spacing' / 'count'
  /// (neither set, or not positive / finite), 'scannerHeight' (> 0), 'clearance' (>= 0),
  /// 'clearanceFrom' (>= 0), and
  /// 'space' when the space belongs to another grid.
  void validate() const;
  /// Validates, then generateCandidates(); `out` is overwritten.
  void compute(CandidateSet& out) const;
  [[nodiscard]] const char* className() const override { return "CandidateGenerator"; }

 private:
  InputPtr<VoxelModel> model_;
  InputPtr<NavigableSpaceResult> space_;
  CandidateOptions options_{0.5, 0, 1.5, 0.3, 0.25};
};

}  // namespace voxnav

#pragma once
/// \file carving_evaluation.h
/// \brief How well a carved (three-class) model recovers a truth model (air/hard) on the same grid.
///
/// The paper's question for a station setup: how much of the building did the scans see? Surface
/// voxels of the truth (hard voxels with an air voxel among their 6 face neighbours: the only hard
/// voxels a scanner can see) observed as hard; truth air recovered as transparent; and the errors:
/// transparent where the truth is hard (a beam through a wall), hard where it is air (noise, or a
/// surface point rounded into the voxel in front).

#include <algorithm>
#include <cstddef>

#include <voxnav/carving/three_class_carver.h>

namespace voxnav {

struct CarvingEvaluation {
  ClassCounts carved;                 ///< the carved model's class counts
  std::size_t truthHard = 0;          ///< hard voxels of the truth
  std::size_t truthAir = 0;           ///< air voxels of the truth
  std::size_t truthSurface = 0;       ///< truth hard voxels with a face-neighbour air voxel in the grid
  std::size_t surfaceObserved = 0;    ///< ... carved hard
  std::size_t surfaceNearHard = 0;    ///< ... with a carved hard voxel within one voxel (26-neighbourhood or itself)
  std::size_t airTransparent = 0;     ///< truth air carved transparent
  std::size_t airUnknown = 0;         ///< truth air left unknown
  std::size_t hardTransparent = 0;    ///< truth hard carved transparent (errors)
  std::size_t airHard = 0;            ///< truth air carved hard (errors)
  // Evidence completion (scan_evidence.h): what was inferred, and where the inference is wrong.
  std::size_t airInferredTransparent = 0;   ///< truth air inferred transparent
  std::size_t hardInferredTransparent = 0;  ///< truth hard inferred transparent (errors: a solid called empty)
  std::size_t hardInferredHard = 0;         ///< truth hard inferred hard
  std::size_t airInferredHard = 0;          ///< truth air inferred hard (errors: an opening called floor)

  [[nodiscard]] double surfaceObservedFraction() const { return ratio(surfaceObserved, truthSurface); }
  [[nodiscard]] double surfaceNearFraction() const { return ratio(surfaceNearHard, truthSurface); }
  [[nodiscard]] double airRecoveredFraction() const { return ratio(airTransparent, truthAir); }
  /// Truth air carved or inferred transparent.
  [[nodiscard]] double airKnownFraction() const { return ratio(airTransparent + airInferredTransparent, truthAir); }
  /// Carved hard voxels that are truth hard, of all carved hard voxels.
  [[nodiscard]] double hardPrecision() const {
    return ratio(carved.hard - std::min(carved.hard, airHard), carved.hard);
  }

 private:
  static double ratio(std::size_t a, std::size_t b) { return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b); }
};

/// Compares a carved model with a truth model on the same grid.
/// \param[in] carved values CarvedClass (0 unknown, 1 transparent, 2 hard, 3 inferred transparent, 4 inferred hard).
/// \param[in] truth  values ModelClass (0 air, 1 hard). A surface voxel needs an air face neighbour
///                   inside the grid (the outside is not seen from inside).
/// Throws std::invalid_argument when the grids differ.
[[nodiscard]] CarvingEvaluation evaluateCarving(const VoxelModel& carved, const VoxelModel& truth);

}  // namespace voxnav

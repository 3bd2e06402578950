#pragma once
/// \file label_grids.h
/// \brief Navigation results as dense label grids, for colouring pictures (render's
///        VoxelColouring::labels) and for files: which voxels are navigable, which exit is nearest.
///
/// Each grid has the result's geometry, 4 bytes per voxel, 0 where the result says nothing.

#include <cstdint>

#include <voxnav/core/dense_grid.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>

namespace voxnav {

/// Which voxels of a NavigableSpaceResult navigableLabels() marks.
enum class NavigableVoxels {
  Floor,         ///< 1: navigable floor voxels; 2: rejected floor candidates (layers are 0)
  FloorAndLayer  ///< 1: every kept voxel (floor and layer); 2: every voxel of the components not kept
};

/// The kept (1) and rejected (2) voxels of `space` as a dense label grid, the rest 0.
/// \param[in] space a computed navigable space.
/// \param[in] which Floor: only floor voxels (the navigation pictures); FloorAndLayer: the whole
///                  layer (the paper's Fig. 9).
[[nodiscard]] DenseGrid<std::uint32_t> navigableLabels(const NavigableSpaceResult& space, NavigableVoxels which);

/// The nearest exit of every voxel of `field`'s space as a dense label grid: exit k is k + 1,
/// unreachable voxels and voxels outside the space 0 (as DistanceFieldResult::denseNearestExit,
/// widened to 32 bits for colouring).
[[nodiscard]] DenseGrid<std::uint32_t> nearestExitLabels(const DistanceFieldResult& field);

}  // namespace voxnav

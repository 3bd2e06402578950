#pragma once
/// \file plan.h
/// \brief Top-down pictures of a voxel model: a horizontal cut (a floor plan) and a height map,
///        each with a scale bar in metres, a legend and a title. North (+y) is up, +x to the right.

#include <cmath>
#include <string>

#include <Eigen/Core>

#include <voxnav/core/voxel_class.h>
#include <voxnav/render/colouring.h>
#include <voxnav/core/image.h>

namespace voxnav {

/// Settings of renderPlanCut() and renderHeightMap().
struct PlanView {
  /// Scale in pixels per metre; 0 chooses it so the picture is about 1200 pixels wide.
  double pixelsPerMetre = 0.0;
  std::string title;  ///< drawn above the plan when not empty (ASCII)
  /// Plan cut: an air pixel shows, faintly, what lies below it: the colour of the first coloured
  /// voxel down the column, very light grey for an uncoloured floor, white where nothing is below.
  /// false: air is plain white.
  bool showBelow = true;
  /// Height map: voxels whose centre is above this height (m) are ignored (a cut-away from above).
  double maxZ = INFINITY;
  ColourMap heightColours = ColourMap::Viridis;  ///< height map colours
};

/// How a plan maps the world to the picture. Pixel coordinates are continuous: pixel (column i,
/// row j) covers [i, i+1) x [j, j+1).
struct PlanFrame {
  double pixelsPerMetre = 1.0;
  /// Pixel position of the world point (minCorner.x, maxCorner.y): the top-left of the footprint.
  Eigen::Vector2d topLeft{0, 0};
  Eigen::Vector2d worldTopLeft{0, 0};  ///< that world point (m)
  int width = 0;                       ///< picture width (px), margins included
  int sceneTop = 0, sceneHeight = 0;   ///< rows [sceneTop, sceneTop + sceneHeight) hold the plan;
                                       ///< the legend and scale bar lie below

  /// Pixel position (column, row) of world point p (m); z is ignored.
  [[nodiscard]] Eigen::Vector2d toPixel(const Eigen::Vector3d& p) const {
    return topLeft + pixelsPerMetre * Eigen::Vector2d(p.x() - worldTopLeft.x(), worldTopLeft.y() - p.y());
  }
};

/// The frame renderPlanCut() and renderHeightMap() use for a grid of `geometry` and `view`: the
/// footprint of the grid plus a margin. Throws std::invalid_argument for an empty grid or a
/// negative or non-finite scale.
[[nodiscard]] PlanFrame planFrame(const GridGeometry& geometry, const PlanView& view);

/// A horizontal slice through the voxels at height `zMetres` (world z, m): the layer of voxels
/// whose vertical extent [bottom, top) holds zMetres. Hard voxels near-black, unknown (Carved)
/// mid grey hatched, air white (see PlanView::showBelow), coloured voxels in their colour. A cut
/// outside the grid's height range shows only the background, scale bar and legend. Overlay
/// polylines and markers are drawn on top (their z ignored). Cost: O(nx * ny * nz) at worst
/// (showBelow looks down the columns) plus O(pixels).
[[nodiscard]] Image renderPlanCut(const VoxelModel& model, ClassScheme scheme, double zMetres, const PlanView& view = {},
                                  const VoxelColouring& colouring = {}, const Overlay& overlay = {});

/// Looking straight down: per column the highest drawn voxel (hard, unknown for Carved, or
/// coloured) with its centre at or below view.maxZ, coloured by the height of its top face (m,
/// colour bar in the legend) or by its colouring when it is coloured, with one-pixel dark edges
/// where the height steps by more than a voxel and short (0.25 m) cast shadows from the north-west,
/// so walls and stairs read. Empty columns are white. Cost: O(nx * ny * nz) plus O(pixels).
[[nodiscard]] Image renderHeightMap(const VoxelModel& model, ClassScheme scheme, const PlanView& view = {},
                                    const VoxelColouring& colouring = {}, const Overlay& overlay = {});

}  // namespace voxnav

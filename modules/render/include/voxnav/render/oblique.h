#pragma once
/// \file oblique.h
/// \brief An oblique 3D picture of a voxel model (the paper's Figs. 1-3, 5, 6, 8): every voxel
///        face that can be seen, shaded by orientation, with outlines at depth steps, optionally
///        coloured by labels or a field, cut away above a height, with routes and markers on top.

#include <cmath>
#include <string>

#include <Eigen/Core>

#include <voxnav/core/voxel_class.h>
#include <voxnav/render/colouring.h>
#include <voxnav/core/image.h>

namespace voxnav {

/// The camera and picture settings of renderOblique().
struct ObliqueView {
  /// Horizontal direction the camera looks *from*, in degrees counter-clockwise from +x
  /// (0: camera on the +x side looking towards -x; 90: on the +y side). The default, 210, looks
  /// from the -x/-y side, so the faces facing -x, -y and +z are seen.
  double azimuthDeg = 210.0;
  /// Angle of the viewing direction above the horizon, degrees in [-90, 90] (90: straight down;
  /// negative: from below).
  double elevationDeg = 40.0;
  /// Picture width in pixels, margins included; the height follows from the projected bounds.
  /// Ignored when pixelsPerVoxel > 0.
  int width = 1600;
  /// > 0: the scale (pixels per voxel edge, on the screen's horizontal axis); the width follows.
  double pixelsPerVoxel = 0.0;
  /// Cut-away height (m, world z): voxels whose centre is above it are not drawn (Fig. 8). Top
  /// faces laid open by the cut are drawn darker, like the section fill of an architect's drawing.
  /// Overlays are not cut.
  double maxZ = INFINITY;
  /// false: the picture frames what is drawn (below maxZ). true: it frames the uncut model, so
  /// pictures of one model cut at several heights have the same scale and position.
  bool frameUncut = false;
  /// Carved models: draw unknown voxels (a hatched slate tone). false leaves them out, which shows
  /// the hard voxels inside the unobserved space around a scanned building.
  bool showUnknown = true;
  /// Darker outlines where the surface jumps in depth (silhouettes, stair treads, wall tops).
  bool outlines = true;
  std::string title;  ///< drawn above the model when not empty (ASCII: the fonts have no other glyphs)
};

/// How renderOblique() maps the world to the picture (orthographic). Pixel coordinates are
/// continuous: pixel (column i, row j) covers [i, i+1) x [j, j+1), its centre is (i+0.5, j+0.5).
struct ObliqueFrame {
  Eigen::Vector3d toCamera{0, 0, 1};  ///< unit vector from the scene towards the camera
  Eigen::Vector3d right{1, 0, 0};     ///< world direction of the screen's +column axis (horizontal)
  Eigen::Vector3d up{0, 1, 0};        ///< world direction of the screen's -row axis
  double pixelsPerMetre = 1.0;
  Eigen::Vector2d offset{0, 0};  ///< pixel position of the world origin
  int width = 0, height = 0;     ///< the whole picture, margins, title and legend included
  int sceneTop = 0, sceneHeight = 0;  ///< rows [sceneTop, sceneTop + sceneHeight) hold the model

  /// Pixel position (column, row) of world point p (m).
  [[nodiscard]] Eigen::Vector2d toPixel(const Eigen::Vector3d& p) const {
    return offset + pixelsPerMetre * Eigen::Vector2d(p.dot(right), -p.dot(up));
  }
  /// Distance (m) of p along the viewing direction from the world origin's plane; nearer is smaller.
  [[nodiscard]] double depth(const Eigen::Vector3d& p) const { return -p.dot(toCamera); }
};

/// The frame renderOblique() uses for these inputs. The framing holds the bounding box of the
/// drawn voxels (solid or coloured; below maxZ unless frameUncut) and the overlay's points, with a
/// margin.
/// Throws std::invalid_argument for an empty grid, bad view parameters or colouring grids whose
/// dims differ from the model's.
[[nodiscard]] ObliqueFrame obliqueFrame(const VoxelModel& model, ClassScheme scheme, const ObliqueView& view,
                                        const VoxelColouring& colouring = {}, const Overlay& overlay = {});

/// An oblique orthographic picture of `model`.
///
/// Drawn: hard voxels (scheme Model: value 1; Carved: value 2, and unknown (0) when
/// view.showUnknown), and every coloured voxel (colouring.h). Faces towards the camera whose
/// neighbour is not drawn are rasterized exactly (pixel centres, half-open edges, z-buffer) and
/// shaded by orientation: top faces in the full colour, the two side directions darker (faces cut
/// open by maxZ darker still). Hard
/// voxels are light grey. A legend (colour bar or named label swatches, class swatches for
/// carved models) is drawn below the model, the title above it. Cost: O(voxels) to find the
/// faces plus O(pixels covered), one core: about 0.2-0.3 s for the paper's 208 x 240 x 98
/// apartment at 1600 px, about 0.6 s for an office-sized 519 x 674 x 196 grid.
[[nodiscard]] Image renderOblique(const VoxelModel& model, ClassScheme scheme, const ObliqueView& view = {},
                                  const VoxelColouring& colouring = {}, const Overlay& overlay = {});

}  // namespace voxnav

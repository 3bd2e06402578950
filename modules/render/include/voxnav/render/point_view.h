#pragma once
/// \file point_view.h
/// \brief An oblique picture of a point cloud (the paper's Fig. 4: one scan's cloud, seven scans
///        combined), with the camera of renderOblique() so it sits next to the model's views.
///
/// \code
///   voxnav::PointView view;                  // azimuth 210, elevation 40, 1600 px, as ObliqueView
///   view.maxZ = 2.2;                         // cut away the ceiling
///   view.frame = modelBounds;                // same framing for every scan of one model
///   voxnav::PointColouring byStation;
///   byStation.labels = &stationOfPoint;      // 1 + station index per point
///   byStation.labelNames = {{1, "ground_hall"}, {2, "ground_hobby"}};
///   voxnav::io::writePng("scans_all.png", voxnav::renderPoints(points, view, byStation));
/// \endcode

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <voxnav/core/point_set.h>
#include <voxnav/render/colouring.h>
#include <voxnav/core/image.h>

namespace voxnav {

/// Camera and picture settings of renderPoints(). The camera is renderOblique()'s (oblique.h):
/// orthographic, looking from azimuthDeg (counter-clockwise from +x) at elevationDeg above the
/// horizon, the screen's horizontal axis horizontal in the world.
struct PointView {
  double azimuthDeg = 210.0;
  double elevationDeg = 40.0;  ///< in [-90, 90]
  int width = 1600;            ///< picture width (px), margins included, in [64, 20000]
  /// Cut-away height (m, world z): points above it are not drawn.
  double maxZ = INFINITY;
  /// Splat radius (px); 0: about width / 1000 (1.6 px at 1600 px), at least 1.
  double pointRadiusPx = 0.0;
  /// The world box framed by the picture (m). Empty (the default): the drawn points' bounds. Give
  /// a model's bounds (GridGeometry::minCorner/maxCorner) so pictures of several clouds, or of a
  /// cloud and the model, share one scale and position.
  Eigen::AlignedBox3d frame;
  /// Eye-dome lighting: each pixel is darkened by how far its neighbours' points lie in front of
  /// it, which outlines edges and steps without normals. false: flat colours.
  bool shading = true;
  std::string title;  ///< drawn above the picture when not empty (ASCII)
};

/// How points are coloured, in this order of precedence: by a label per point when `labels` is
/// set (categorical, named labels listed in the legend); by a value per point when `values` is set
/// (e.g. the range from the scanner, on a colour map with a colour bar); otherwise by height
/// (world z). Borrowed: `labels` and `values` must outlive the render call.
struct PointColouring {
  const std::vector<std::uint32_t>* labels = nullptr;  ///< one per point; 0: drawn light grey
  std::map<std::uint32_t, Rgb> labelColours;          ///< explicit colours; others paletteColour()
  std::map<std::uint32_t, std::string> labelNames;    ///< legend entries

  const std::vector<float>* values = nullptr;  ///< one per point; non-finite: drawn light grey
  ColourMap colourMap = ColourMap::Viridis;    ///< for values or heights
  double valueMin = NAN;  ///< value (or z, m) at the low end; NaN: the smallest of the drawn points
  double valueMax = NAN;  ///< value (or z, m) at the high end; NaN: the largest of the drawn points
  std::string valueName;  ///< colour bar title with its unit; empty: "height (m)" (by height) or none
};

/// An oblique orthographic picture of `points` (world m, z up): every finite point at or below
/// view.maxZ is splatted as a small disc (a sphere in the z-buffer, so overlapping discs meet in a
/// round-looking seam), nearest wins, then shaded (eye-dome lighting). Overlay markers (e.g. the
/// scanner stations) are drawn on top with their labels; a marker with points more than 0.25 m in
/// front of it (a station on the floor below) is drawn small, white and grey-ringed, without its
/// label. Overlay polylines are drawn on top. A legend (colour
/// bar or label swatches) is drawn below, the title above.
/// Throws std::invalid_argument for bad view parameters, or a label or value count different from
/// the point count. An empty cloud gives a picture of the frame with the legend (or a small blank one).
/// Cost: O(points * radius^2) for the splats plus O(pixels) for shading; one core.
[[nodiscard]] Image renderPoints(const PointSet& points, const PointView& view = {},
                                 const PointColouring& colouring = {}, const Overlay& overlay = {});

}  // namespace voxnav

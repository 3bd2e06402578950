#pragma once
/// \file colouring.h
/// \brief What the renderers colour and draw on top: per-voxel labels or a scalar field, colour
///        maps, a categorical palette, and overlays (routes, markers) in world metres.

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/dense_grid.h>
#include <voxnav/core/image.h>

namespace voxnav {

/// Perceptual colour maps (the tables are OpenCV's, which follow matplotlib and Google's Turbo).
enum class ColourMap {
  Turbo,    ///< blue - cyan - green - yellow - red: many distinguishable steps (distances)
  Viridis,  ///< dark violet - teal - yellow: monotone lightness (heights)
  Inferno,  ///< black - purple - orange - pale yellow
  Cividis,  ///< blue - grey - yellow, readable with colour-vision deficiency
};

/// The colour of t in [0, 1] (clamped) on `map`; t = 0 is the low end. NaN gives mid grey.
[[nodiscard]] Rgb mapColour(ColourMap map, double t);

/// The categorical palette (Tableau 10, cycled): the colour of label `label` >= 1. Label 0 (none)
/// gives mid grey.
[[nodiscard]] Rgb paletteColour(std::uint32_t label);

/// How voxels are coloured. By default (nothing set) hard voxels are a neutral light grey.
/// A voxel is *coloured* when it has a label != 0 or a finite field value; it is then drawn in that
/// colour, and drawn even when its model value is air (so a field on the air layer above a floor
/// shows). Labels take precedence over the field. The grids, when set, must have the model's dims;
/// they are borrowed and must outlive the render call.
struct VoxelColouring {
  const DenseGrid<std::uint32_t>* labels = nullptr;  ///< label per voxel, 0 = none
  std::map<std::uint32_t, Rgb> labelColours;         ///< explicit colours; other labels: paletteColour()
  std::map<std::uint32_t, std::string> labelNames;   ///< legend entries (only named labels are listed)

  const DenseGrid<float>* field = nullptr;  ///< scalar per voxel (e.g. distance, m); non-finite = none
  float fieldMin = NAN;                     ///< value at the low end of the colour map (NaN: data minimum)
  float fieldMax = NAN;                     ///< value at the high end (NaN: data maximum)
  std::string fieldName;                    ///< colour bar title with its unit: "distance to exit (m)" (ASCII)
  ColourMap colourMap = ColourMap::Turbo;

  [[nodiscard]] bool empty() const { return labels == nullptr && field == nullptr; }
};

/// Things drawn on top of a picture, in world coordinates (metres, z up).
struct Overlay {
  /// Polylines, e.g. routes. Colour i is polylineColours[i % size], or red when that is empty.
  std::vector<std::vector<Eigen::Vector3d>> polylines;
  std::vector<Rgb> polylineColours;
  /// Line width in pixels; 0: about 1/400 of the image width.
  double lineWidthPx = 0.0;
  /// Oblique views: true depth-tests polylines against the drawn voxels: parts more than one voxel
  /// behind the visible surface are drawn faint, thin and dashed, so a route behind a wall stays
  /// traceable (a route through the centres of floor voxels, half a voxel under the surface, or of
  /// the air layer above them counts as visible). false draws them entirely on top. Plans always
  /// draw them on top.
  bool depthTest = true;

  /// Markers (e.g. exits, sources): circles always drawn on top, with an optional text label.
  std::vector<Eigen::Vector3d> markers;
  std::vector<std::string> markerLabels;  ///< label of marker i (when i < size)
  std::vector<Rgb> markerColours;         ///< colour i = markerColours[i % size], or blue when empty

  [[nodiscard]] bool empty() const { return polylines.empty() && markers.empty(); }
};

/// The part of `all` between two heights (m), for one storey's picture: the markers with
/// zMin < z <= zMax, and the pieces (of at least two points) of each polyline whose points lie there,
/// so that routes of other storeys do not clutter it. Colours, labels of kept markers and the line
/// width are kept.
[[nodiscard]] Overlay overlayBetweenHeights(const Overlay& all, double zMin, double zMax);

}  // namespace voxnav

#pragma once
// Internal to the render module: the furniture around a picture (title, legend, scale bar) and
// the look shared by all renderers (sizes scale with the picture width).

#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/render/colouring.h>
#include <voxnav/core/image.h>

namespace voxnav::detail {

struct Style {
  double fontPx = 16;  ///< capital height of legend text (px)
  int margin = 20;     ///< free border around the picture (px)
  Rgb background{255, 255, 255};
  Rgb text{40, 40, 44};
};
/// The style for a picture `width` pixels wide.
[[nodiscard]] Style styleForWidth(int width, Rgb background);

struct ColourBar {
  ColourMap map = ColourMap::Turbo;
  double min = 0, max = 1;
  std::string name;  ///< with its unit
};
struct Swatch {
  Rgb colour;
  std::string name;
  bool hatched = false;
};
struct Legend {
  std::vector<ColourBar> bars;
  std::vector<Swatch> swatches;
  double scaleBarPixelsPerMetre = 0;  ///< 0: no scale bar
  bool axes = false;                  ///< a small +x / +y indicator (plans)
  [[nodiscard]] bool empty() const { return bars.empty() && swatches.empty() && scaleBarPixelsPerMetre <= 0 && !axes; }
};

/// Rows taken by the title and the top margin (just the margin when `title` is empty).
[[nodiscard]] int titleHeight(const std::string& title, const Style& style);
void drawTitle(Image& image, const std::string& title, const Style& style);

/// Rows the legend takes when drawn below the scene in a picture `width` wide (0 when empty),
/// bottom margin included.
[[nodiscard]] int legendHeight(const Legend& legend, int width, const Style& style);
/// Draws the legend with its first row at `top`.
void drawLegend(Image& image, const Legend& legend, int top, const Style& style);

/// Overlay marks shared by the renderers (pixel coordinates, continuous).
constexpr Rgb kInk{34, 34, 38};
constexpr Rgb kRouteRed{214, 39, 40};
constexpr Rgb kMarkerBlue{31, 119, 180};
/// A route: a dark outline under the coloured line, so it reads on any colour.
void drawRoute(Image& image, const std::vector<Eigen::Vector2d>& points, Rgb colour, double widthPx);
/// A labelled marker: a disc ringed white and dark, the label to its right on a light halo.
void drawMarker(Image& image, const Eigen::Vector2d& at, double radiusPx, Rgb colour, const std::string& label,
                const Style& style);

/// "12.5": `value` printed with the decimals that `step` needs.
[[nodiscard]] std::string formatNumber(double value, double step);
/// "2", "2.5", "2.75": at most two decimals, trailing zeros dropped.
[[nodiscard]] std::string formatShort(double value);

}  // namespace voxnav::detail

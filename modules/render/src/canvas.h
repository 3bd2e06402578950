#pragma once
// Internal to the render module: 2D drawing on an Image (text, anti-aliased lines, discs) and the
// colour-map tables. Implemented in opencv_backend.cpp, the module's only translation unit that
// includes OpenCV; everything else (rasterizing voxels, layout) is plain C++ over Image.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/render/colouring.h>
#include <voxnav/core/image.h>

namespace voxnav::detail {

/// 256 entries, index 0 = low end.
[[nodiscard]] const std::array<Rgb, 256>& colourMapTable(ColourMap map);

struct TextBox {
  int width = 0;    ///< advance width (px)
  int ascent = 0;   ///< pixels above the baseline
  int descent = 0;  ///< pixels below the baseline
};
/// Size of `text` drawn with capital height about `heightPx` pixels.
[[nodiscard]] TextBox measureText(const std::string& text, double heightPx, bool bold = false);
/// Draws `text` with its baseline starting at (x, baseline), anti-aliased. With `halo`, a
/// light outline is drawn first so the text reads on any background.
void drawText(Image& image, const std::string& text, int x, int baseline, double heightPx, Rgb colour,
              bool bold = false, bool halo = false);

/// Pixels with x0 <= x < x1, y0 <= y < y1 (clipped).
void fillRect(Image& image, int x0, int y0, int x1, int y1, Rgb colour);
/// A one-pixel frame just inside [x0, x1) x [y0, y1).
void strokeRect(Image& image, int x0, int y0, int x1, int y1, Rgb colour);

/// An anti-aliased polyline through `points` (pixel coordinates, continuous), `widthPx` wide,
/// blended with `opacity` in [0, 1].
void drawPolyline(Image& image, const std::vector<Eigen::Vector2d>& points, Rgb colour, double widthPx,
                  double opacity = 1.0);
/// A filled anti-aliased disc with an outline ring of `outlineWidthPx` (0: none).
void drawDisc(Image& image, const Eigen::Vector2d& centre, double radiusPx, Rgb fill, Rgb outline,
              double outlineWidthPx);
/// A filled triangle (anti-aliased), for arrow heads.
void fillTriangle(Image& image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  Rgb colour);

/// Colour arithmetic.
[[nodiscard]] inline Rgb scaled(Rgb c, double f) {
  auto ch = [f](std::uint8_t v) {
    const double s = v * f + 0.5;
    return static_cast<std::uint8_t>(s < 0.0 ? 0.0 : (s > 255.0 ? 255.0 : s));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}
/// (1 - t) * a + t * b.
[[nodiscard]] inline Rgb mix(Rgb a, Rgb b, double t) {
  auto ch = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(x + (static_cast<double>(y) - x) * t + 0.5);
  };
  return {ch(a.r, b.r), ch(a.g, b.g), ch(a.b, b.b)};
}

}  // namespace voxnav::detail

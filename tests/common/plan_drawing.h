#pragma once
/// \file plan_drawing.h
/// \brief CAD-like floor plan drawings made in the tests, in several styles, with their walls
///        known: a 12 x 8 m flat of four rooms, a corridor and doorways, drawn with annotation
///        (text, dimension lines), furniture, a stair and hatching as CAD exports draw them.
///
/// Everything is drawn as polygons with 4 x 4 supersampled coverage onto white paper (so edges
/// are anti-aliased as a PDF or PNG export's are). World metres, x east, y north; pixel (c, r)
/// is world (c / S - margin, H - r / S) with H the drawing's height in metres.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/image.h>

namespace voxnav::test {

/// How a drawing draws its parts.
struct PlanStyle {
  std::string name;
  Rgb wall{0, 0, 0};
  bool wallOutlines = false;      ///< two outlines a wall's thickness apart (else filled)
  double outlineWidth = 0.02;     ///< m, of each outline
  Rgb text{0, 0, 0};
  Rgb furniture{0, 0, 0};
  Rgb dimensions{0, 0, 0};
  Rgb stair{0, 0, 0};
  double rotation = 0.0;          ///< radians, the whole plan about its centre
  double pixelsPerMetre = 50.0;
};

struct PlanDrawing {
  Image image;
  double pixelsPerMetre = 0.0;
  std::vector<std::vector<Eigen::Vector2d>> walls;  ///< the truth: wall rectangles in the image's world frame
  Eigen::Vector2d topLeft{0, 0};                     ///< world (x, y) of the image's top-left corner
};

namespace plan_drawing_detail {

using Polygon = std::vector<Eigen::Vector2d>;

inline bool inside(const Polygon& p, const Eigen::Vector2d& q) {
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i].y() > q.y()) != (p[j].y() > q.y()) &&
        q.x() < (p[j].x() - p[i].x()) * (q.y() - p[i].y()) / (p[j].y() - p[i].y()) + p[i].x())
      in = !in;
  }
  return in;
}

/// A rectangle from (x0, y0) to (x1, y1), as four corners.
inline Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// A segment of width w from a to b, as a rectangle.
inline Polygon segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double w) {
  const Eigen::Vector2d d = (b - a).normalized(), n(-d.y() * w / 2, d.x() * w / 2);
  return {a + n, b + n, b - n, a - n};
}

class Canvas {
 public:
  Canvas(double widthM, double heightM, double ppm, double rotation, const Eigen::Vector2d& centre)
      : ppm_(ppm), heightM_(heightM), cos_(std::cos(rotation)), sin_(std::sin(rotation)), centre_(centre),
        image_(static_cast<int>(std::lround(widthM * ppm)), static_cast<int>(std::lround(heightM * ppm)), Rgb{255, 255, 255}) {}

  /// The polygon turned about the centre (the plan's rotation).
  [[nodiscard]] Polygon turned(const Polygon& p) const {
    Polygon out;
    for (const auto& v : p) {
      const Eigen::Vector2d d = v - centre_;
      out.emplace_back(centre_.x() + cos_ * d.x() - sin_ * d.y(), centre_.y() + sin_ * d.x() + cos_ * d.y());
    }
    return out;
  }

  void fill(const Polygon& plan, const Rgb& colour) {
    const Polygon p = turned(plan);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const auto& v : p) x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x()), y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
    const int c0 = std::max(0, static_cast<int>(std::floor(x0 * ppm_))), c1 = std::min(image_.width - 1, static_cast<int>(std::ceil(x1 * ppm_)));
    const int r0 = std::max(0, static_cast<int>(std::floor((heightM_ - y1) * ppm_))),
              r1 = std::min(image_.height - 1, static_cast<int>(std::ceil((heightM_ - y0) * ppm_)));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        int hits = 0;
        for (int sy = 0; sy < 4; ++sy)
          for (int sx = 0; sx < 4; ++sx)
            hits += inside(p, {(c + (sx + 0.5) / 4) / ppm_, heightM_ - (r + (sy + 0.5) / 4) / ppm_});
        if (hits == 0) continue;
        const double a = hits / 16.0;
        Rgb& px = image_.pixels[static_cast<std::size_t>(c) + static_cast<std::size_t>(image_.width) * static_cast<std::size_t>(r)];
        px.r = static_cast<std::uint8_t>(std::lround(px.r * (1 - a) + colour.r * a));
        px.g = static_cast<std::uint8_t>(std::lround(px.g * (1 - a) + colour.g * a));
        px.b = static_cast<std::uint8_t>(std::lround(px.b * (1 - a) + colour.b * a));
      }
    }
  }
  /// The outline of a polygon, `w` wide, inside it.
  void outline(const Polygon& p, double w, const Rgb& colour) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d a = p[i], b = p[(i + 1) % p.size()];
      const Eigen::Vector2d d = (b - a).normalized(), n(-d.y(), d.x());
      // the polygons here are counter-clockwise: the inside is to the left (n)
      fill({a, b, b + n * w, a + n * w}, colour);
    }
  }
  [[nodiscard]] Image& image() { return image_; }

 private:
  double ppm_, heightM_, cos_, sin_;
  Eigen::Vector2d centre_;
  Image image_;
};

}  // namespace plan_drawing_detail

/// The flat in `style` (see the file comment).
inline PlanDrawing drawPlan(const PlanStyle& style) {
  using namespace plan_drawing_detail;
  const double margin = 2.0, W = 12.0, H = 8.0, te = 0.25, ti = 0.12;
  // The sheet holds the turned flat with the margin all round.
  const double c = std::abs(std::cos(style.rotation)), sn = std::abs(std::sin(style.rotation));
  const double widthM = W * c + H * sn + 2 * margin, heightM = W * sn + H * c + 2 * margin;
  const Eigen::Vector2d centre(widthM / 2, heightM / 2);
  Canvas canvas(widthM, heightM, style.pixelsPerMetre, style.rotation, centre);
  const double x0 = centre.x() - W / 2, y0 = centre.y() - H / 2, x1 = x0 + W, y1 = y0 + H;
  // Walls (rectangles, counter-clockwise): exterior with an entrance gap, interior with doorways.
  std::vector<Polygon> walls = {
      rect(x0, y0, x0 + 5.0, y0 + te), rect(x0 + 5.9, y0, x1, y0 + te),  // south, entrance 0.9 m
      rect(x0, y1 - te, x1, y1),                                          // north
      rect(x0, y0 + te, x0 + te, y1 - te), rect(x1 - te, y0 + te, x1, y1 - te),  // west, east
      // corridor wall along y = 4.5 with two doorways, and cross walls
      rect(x0 + te, y0 + 4.5, x0 + 2.0, y0 + 4.5 + ti), rect(x0 + 2.9, y0 + 4.5, x0 + 8.0, y0 + 4.5 + ti),
      rect(x0 + 8.9, y0 + 4.5, x1 - te, y0 + 4.5 + ti),
      rect(x0 + 6.0, y0 + 4.5 + ti, x0 + 6.0 + ti, y1 - te),                       // between the two north rooms
      rect(x0 + 7.0, y0 + te, x0 + 7.0 + ti, y0 + 2.0), rect(x0 + 7.0, y0 + 2.9, x0 + 7.0 + ti, y0 + 4.5)};  // south rooms
  for (const Polygon& w : walls) {
    if (style.wallOutlines) canvas.outline(w, style.outlineWidth, style.wall);
    else canvas.fill(w, style.wall);
  }
  // Annotation: room names (strokes 2 cm wide in 0.25 m letters), dimension lines (1 cm) with ticks.
  for (const Eigen::Vector2d& at : {Eigen::Vector2d(x0 + 1.5, y0 + 6.5), Eigen::Vector2d(x0 + 8.5, y0 + 6.5),
                                    Eigen::Vector2d(x0 + 2.0, y0 + 2.0), Eigen::Vector2d(x0 + 9.0, y0 + 2.0)}) {
    for (int letter = 0; letter < 5; ++letter) {
      const double lx = at.x() + letter * 0.3;
      canvas.fill(segment({lx, at.y()}, {lx, at.y() + 0.25}, 0.02), style.text);
      canvas.fill(segment({lx, at.y() + 0.25}, {lx + 0.18, at.y() + 0.25}, 0.02), style.text);
      canvas.fill(segment({lx + 0.18, at.y()}, {lx + 0.18, at.y() + 0.25}, 0.02), style.text);
      canvas.fill(segment({lx, at.y() + 0.12}, {lx + 0.18, at.y() + 0.12}, 0.02), style.text);
    }
  }
  canvas.fill(segment({x0, y0 - 0.8}, {x1, y0 - 0.8}, 0.01), style.dimensions);
  canvas.fill(segment({x0, y0 - 1.0}, {x0, y0 - 0.6}, 0.01), style.dimensions);
  canvas.fill(segment({x1, y0 - 1.0}, {x1, y0 - 0.6}, 0.01), style.dimensions);
  canvas.fill(segment({x0 - 0.8, y0}, {x0 - 0.8, y1}, 0.01), style.dimensions);
  // Furniture: a bed, a table, a bath (outlines 1.5 cm), a wardrobe drawn as a double outline.
  canvas.outline(rect(x0 + 0.6, y0 + 5.2, x0 + 2.2, y0 + 7.2), 0.015, style.furniture);
  canvas.outline(rect(x0 + 9.0, y0 + 5.5, x0 + 10.2, y0 + 6.5), 0.015, style.furniture);
  canvas.outline(rect(x0 + 8.0, y0 + 0.5, x0 + 9.7, y0 + 1.2), 0.015, style.furniture);
  canvas.outline(rect(x0 + 8.04, y0 + 0.54, x0 + 9.66, y0 + 1.16), 0.015, style.furniture);
  canvas.outline(rect(x0 + 3.2, y0 + 7.0, x0 + 5.0, y0 + 7.6), 0.015, style.furniture);
  // A stair: treads every 0.25 m (1 cm lines) in a 1 x 2.5 m frame, and a hatched landing.
  canvas.outline(rect(x0 + 4.0, y0 + 0.6, x0 + 5.0, y0 + 3.1), 0.01, style.stair);
  for (int t = 1; t < 10; ++t) canvas.fill(segment({x0 + 4.0, y0 + 0.6 + 0.25 * t}, {x0 + 5.0, y0 + 0.6 + 0.25 * t}, 0.01), style.stair);
  for (int h = 0; h < 8; ++h) canvas.fill(segment({x0 + 5.2 + 0.15 * h, y0 + 0.6}, {x0 + 5.2 + 0.15 * h + 0.6, y0 + 1.2}, 0.008), style.stair);
  PlanDrawing d;
  d.image = std::move(canvas.image());
  d.pixelsPerMetre = style.pixelsPerMetre;
  for (const Polygon& w : walls) d.walls.push_back(canvas.turned(w));
  d.topLeft = {0.0, heightM};
  return d;
}

/// The styles of the tests: colours, line weights, outlines or fills, symbols in the wall colour, a rotation.
inline std::vector<PlanStyle> planStyles() {
  std::vector<PlanStyle> s(6);
  s[0] = {"black filled walls", {0, 0, 0}, false, 0.02, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.0, 50.0};
  s[1] = {"thin cyan double outlines", {0, 255, 255}, true, 0.02, {0, 0, 0}, {255, 0, 255}, {0, 0, 255}, {255, 0, 0}, 0.0, 50.0};
  s[2] = {"green outlines turned 30 degrees", {0, 200, 0}, true, 0.03, {0, 255, 255}, {255, 0, 255}, {255, 200, 0}, {255, 0, 0},
          0.5235987755982988, 60.0};
  s[3] = {"dark grey filled, annotation in light grey", {64, 64, 64}, false, 0.02, {150, 150, 150}, {150, 150, 150},
          {150, 150, 150}, {150, 150, 150}, 0.0, 80.0};
  s[4] = {"blue outlines, text and furniture in the wall colour", {0, 0, 255}, true, 0.02, {0, 0, 255}, {0, 0, 255},
          {0, 0, 255}, {0, 0, 255}, 0.0, 50.0};
  s[5] = {"red filled walls at a coarse scale", {220, 0, 0}, false, 0.02, {0, 0, 0}, {0, 128, 0}, {0, 0, 0}, {0, 0, 0},
          0.2, 30.0};
  return s;
}

}  // namespace voxnav::test

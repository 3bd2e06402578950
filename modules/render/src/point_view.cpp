// Oblique pictures of point clouds: orthographic splatting with a z-buffer and eye-dome lighting.
//
// The camera (ViewCamera) is the one of renderOblique() (oblique.cpp): toCamera = (cos e cos a, cos e sin a, sin e),
// right = (-sin a, cos a, 0), up = right x forward; a world point p lands at pixel
// offset + ppm * (p . right, -p . up) with depth -p . toCamera (metres, nearer is smaller). The
// framing is the projected extent of view.frame (or of the drawn points) plus the margins, so a
// cloud and the model it was scanned from, framed by the same box, line up.
//
// Splats. Each point covers the pixels whose centres lie within r pixels of its projection. The
// splat is a sphere of radius r / ppm metres facing the camera: the depth written at distance q
// from its centre is depth - sqrt(r^2 - q^2) / ppm, so two overlapping splats meet along a curve
// instead of one covering the other by draw order, and the picture does not depend on the order
// of the points. A pixel keeps the nearest depth and that point's colour.
//
// Shading: eye-dome lighting (Boucheny 2009, "Interactive scientific visualization of large
// datasets", as in CloudCompare and Potree), on the depth of the winning points' centres (not the
// sphere's, whose bulges would speckle flat surfaces). For each covered pixel, its neighbours at
// one and two pixels in eight directions vote how much nearer than it they are: obscurance = mean of
// max(0, depth - depth_neighbour) over the 16 samples, a neighbour with no point counting as 0
// (a sparse cloud's gaps do not darken it). The colour is multiplied by exp(-obscurance / scale),
// scale about 3 pixels expressed in metres, which darkens the far side of every depth step (a
// wall behind a door frame, the floor at the foot of a wall) whatever the cloud's density, with no
// normals needed; surfaces seen at a grazing angle come out a little darker than those facing the
// camera, which helps to read them. Orthographic depth is linear, so no log-depth is needed.
//
// Cost: O(points * r^2) for the splats (about 10 pixel tests per point at r = 1.6), O(pixels * 16)
// for the shading; memory 8 + 6 bytes per pixel. One core: about 0.15 s for 1.5 M points at
// 1600 px.

#include <voxnav/render/point_view.h>

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

#include <voxnav/core/memory.h>

#include "canvas.h"
#include "layout.h"

namespace voxnav {
namespace {

constexpr Rgb kViewBackground{248, 248, 245};
constexpr Rgb kUnlabelled{200, 200, 196};
/// A marker this far (m) behind the drawn points at its pixel counts as hidden.
constexpr double kMarkerTolerance = 0.25;

struct ViewCamera {
  Eigen::Vector3d toCamera, right, up;
};

ViewCamera makeCamera(double azimuthDeg, double elevationDeg) {
  const double kPi = 3.14159265358979323846;
  const double a = azimuthDeg * kPi / 180.0, e = elevationDeg * kPi / 180.0;
  ViewCamera c;
  c.toCamera = Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  c.right = Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0);
  c.up = c.right.cross(-c.toCamera).normalized();
  return c;
}

void validate(const PointSet& points, const PointView& v, const PointColouring& c) {
  auto fail = [](const std::string& m) { throw std::invalid_argument("renderPoints: " + m); };
  if (!std::isfinite(v.azimuthDeg)) fail("azimuthDeg must be finite");
  if (!(v.elevationDeg >= -90.0 && v.elevationDeg <= 90.0)) fail("elevationDeg must lie in [-90, 90]");
  if (v.width < 64 || v.width > 20000) fail("width must lie in [64, 20000] pixels, got " + std::to_string(v.width));
  if (std::isnan(v.maxZ)) fail("maxZ must not be NaN");
  if (!(v.pointRadiusPx >= 0.0 && v.pointRadiusPx <= 64.0)) fail("pointRadiusPx must lie in [0, 64]");
  if (c.labels != nullptr && c.labels->size() != points.size()) {
    fail(std::to_string(c.labels->size()) + " labels for " + std::to_string(points.size()) + " points");
  }
  if (c.values != nullptr && c.values->size() != points.size()) {
    fail(std::to_string(c.values->size()) + " values for " + std::to_string(points.size()) + " points");
  }
  if (!std::isnan(c.valueMin) && !std::isnan(c.valueMax) && !(c.valueMin <= c.valueMax)) {
    fail("valueMin must not exceed valueMax");
  }
}

}  // namespace

Image renderPoints(const PointSet& points, const PointView& view, const PointColouring& colouring,
                   const Overlay& overlay) {
  validate(points, view, colouring);
  const ViewCamera cam = makeCamera(view.azimuthDeg, view.elevationDeg);
  auto drawn = [&](const Eigen::Vector3f& p) { return p.allFinite() && static_cast<double>(p.z()) <= view.maxZ; };

  // Framing: screen extent (metres along right and up) of the frame box or the drawn points.
  double minR = INFINITY, maxR = -INFINITY, minU = INFINITY, maxU = -INFINITY;
  double zLo = INFINITY, zHi = -INFINITY;  // range of the colouring value (z or values) over drawn points
  auto include = [&](const Eigen::Vector3d& p) {
    const double r = p.dot(cam.right), u = p.dot(cam.up);
    minR = std::min(minR, r), maxR = std::max(maxR, r), minU = std::min(minU, u), maxU = std::max(maxU, u);
  };
  const bool byLabel = colouring.labels != nullptr;
  const bool byValue = !byLabel && colouring.values != nullptr;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3f& p = points[k];
    if (!drawn(p)) continue;
    const double v = byValue ? static_cast<double>((*colouring.values)[k]) : static_cast<double>(p.z());
    if (std::isfinite(v)) zLo = std::min(zLo, v), zHi = std::max(zHi, v);
    if (view.frame.isEmpty()) include(p.cast<double>());
  }
  if (!view.frame.isEmpty()) {
    Eigen::AlignedBox3d box = view.frame;
    if (std::isfinite(view.maxZ) && view.maxZ < box.max().z() && view.maxZ > box.min().z()) box.max().z() = view.maxZ;
    for (int c = 0; c < 8; ++c) include(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  } else {
    for (const auto& p : overlay.markers) {
      if (p.allFinite()) include(p);
    }
  }
  if (!(minR <= maxR)) minR = maxR = minU = maxU = 0.0;  // nothing to frame
  const double spanR = std::max(maxR - minR, 1e-3), spanU = std::max(maxU - minU, 1e-3);

  const detail::Style style = detail::styleForWidth(view.width, kViewBackground);
  const double ppm = (view.width - 2.0 * style.margin) / spanR;
  const double sceneH = std::ceil(spanU * ppm);
  if (sceneH > 20000.0) throw std::invalid_argument("renderPoints: the picture would be taller than 20000 pixels");
  const int sceneTop = detail::titleHeight(view.title, style);
  const int sceneHeight = static_cast<int>(sceneH);
  const double offX = style.margin - ppm * minR, offY = sceneTop + ppm * maxU;

  // Colours and legend.
  detail::Legend legend;
  const double hLo = std::isnan(colouring.valueMin) ? (std::isfinite(zLo) ? zLo : 0.0) : colouring.valueMin;
  const double hHi = std::isnan(colouring.valueMax) ? (std::isfinite(zHi) ? zHi : 1.0) : colouring.valueMax;
  const std::array<Rgb, 256>& table = detail::colourMapTable(colouring.colourMap);
  std::vector<Rgb> lut;
  auto labelColour = [&](std::uint32_t l) {
    if (l == 0) return kUnlabelled;
    const auto it = colouring.labelColours.find(l);
    return it != colouring.labelColours.end() ? it->second : paletteColour(l);
  };
  if (byLabel) {
    lut.resize(1024);
    for (std::uint32_t l = 0; l < lut.size(); ++l) lut[l] = labelColour(l);
    for (const auto& [label, name] : colouring.labelNames) legend.swatches.push_back({labelColour(label), name});
  } else {
    const std::string name = colouring.valueName.empty() && !byValue ? "height (m)" : colouring.valueName;
    legend.bars.push_back({colouring.colourMap, hLo, std::max(hHi, hLo), name});
  }
  const int legendTop = sceneTop + sceneHeight + style.margin;
  const int legendH = detail::legendHeight(legend, view.width, style);
  const int W = view.width, H = legendTop + std::max(legendH, 0);

  const std::size_t npx = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  requireMemory(checkedBytes(npx, 2 * sizeof(float) + 2 * sizeof(Rgb), "renderPoints"), "renderPoints: the z-buffer");
  std::vector<float> depth(npx, std::numeric_limits<float>::infinity());  // with the sphere: visibility
  std::vector<float> centre(npx, std::numeric_limits<float>::infinity());  // the winner's centre: shading
  std::vector<Rgb> colour(npx, kViewBackground);
  const int sceneBottom = std::min(H, sceneTop + sceneHeight + style.margin);

  // Splats.
  const double r = view.pointRadiusPx > 0.0 ? view.pointRadiusPx : std::max(1.0, W / 1000.0);
  const int reach = static_cast<int>(std::ceil(r));
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3f& pf = points[k];
    if (!drawn(pf)) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    const double sx = offX + ppm * p.dot(cam.right), sy = offY - ppm * p.dot(cam.up);
    const double d = -p.dot(cam.toCamera);
    Rgb c;
    if (byLabel) {
      const std::uint32_t l = (*colouring.labels)[k];
      c = l < lut.size() ? lut[l] : labelColour(l);
    } else {
      const double v = byValue ? static_cast<double>((*colouring.values)[k]) : p.z();
      if (std::isfinite(v)) {
        const double t = hHi > hLo ? (v - hLo) / (hHi - hLo) : 0.5;
        c = table[static_cast<std::size_t>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0))];
      } else {
        c = kUnlabelled;
      }
    }
    const int cx = static_cast<int>(std::floor(sx)), cy = static_cast<int>(std::floor(sy));
    for (int y = std::max(sceneTop, cy - reach); y <= std::min(sceneBottom - 1, cy + reach); ++y) {
      const double dy = y + 0.5 - sy;
      for (int x = std::max(0, cx - reach); x <= std::min(W - 1, cx + reach); ++x) {
        const double dx = x + 0.5 - sx;
        const double q2 = dx * dx + dy * dy;
        if (q2 > r * r) continue;
        const float dd = static_cast<float>(d - std::sqrt(r * r - q2) / ppm);
        const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
        if (dd < depth[idx]) {
          depth[idx] = dd;
          centre[idx] = static_cast<float>(d);
          colour[idx] = c;
        }
      }
    }
  }

  Image image(W, H, kViewBackground);
  const double scale = 3.0 / ppm;  // metres: a depth step of ~3 pixels' worth darkens by 1/e
  static const int kDir[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  for (int y = sceneTop; y < sceneBottom; ++y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
      const float d = centre[idx];
      if (!std::isfinite(d)) continue;
      if (!view.shading) {
        image.pixels[idx] = colour[idx];
        continue;
      }
      double obscurance = 0.0;
      for (int s = 1; s <= 2; ++s) {
        for (const auto& dir : kDir) {
          const int nx = x + dir[0] * s, ny = y + dir[1] * s;
          float nd = std::numeric_limits<float>::infinity();
          if (nx >= 0 && ny >= 0 && nx < W && ny < H) {
            nd = centre[static_cast<std::size_t>(ny) * static_cast<std::size_t>(W) + static_cast<std::size_t>(nx)];
          }
          if (std::isfinite(nd)) obscurance += std::max(0.0, static_cast<double>(d - nd));
        }
      }
      obscurance /= 16.0;
      image.pixels[idx] = detail::scaled(colour[idx], std::exp(-obscurance / scale));
    }
  }

  // Overlay: polylines and markers on top.
  const double lineW = overlay.lineWidthPx > 0 ? overlay.lineWidthPx : std::max(2.0, W / 400.0);
  auto project = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector2d(offX + ppm * p.dot(cam.right), offY - ppm * p.dot(cam.up));
  };
  for (std::size_t n = 0; n < overlay.polylines.size(); ++n) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : overlay.polylines[n]) {
      if (p.allFinite()) pts.push_back(project(p));
    }
    const Rgb c = overlay.polylineColours.empty() ? detail::kRouteRed
                                                  : overlay.polylineColours[n % overlay.polylineColours.size()];
    if (!pts.empty()) detail::drawRoute(image, pts, c, lineW);
  }
  const double radius = std::max(4.0, W / 220.0);
  for (std::size_t n = 0; n < overlay.markers.size(); ++n) {
    const Eigen::Vector3d& p = overlay.markers[n];
    if (!p.allFinite()) continue;
    const Eigen::Vector2d at = project(p);
    // Hidden: points more than kMarkerTolerance nearer than the marker at its pixel.
    const int mx = static_cast<int>(std::floor(at.x())), my = static_cast<int>(std::floor(at.y()));
    bool hidden = false;
    if (mx >= 0 && my >= 0 && mx < W && my < H) {
      const float zb = depth[static_cast<std::size_t>(my) * static_cast<std::size_t>(W) + static_cast<std::size_t>(mx)];
      hidden = -p.dot(cam.toCamera) > static_cast<double>(zb) + kMarkerTolerance;
    }
    if (hidden) {
      detail::drawDisc(image, at, radius * 0.6, Rgb{255, 255, 255}, Rgb{110, 110, 110}, 1.5);
      continue;
    }
    const Rgb c = overlay.markerColours.empty() ? detail::kMarkerBlue : overlay.markerColours[n % overlay.markerColours.size()];
    const std::string label = n < overlay.markerLabels.size() ? overlay.markerLabels[n] : std::string();
    detail::drawMarker(image, at, radius, c, label, style);
  }
  detail::drawTitle(image, view.title, style);
  detail::drawLegend(image, legend, legendTop, style);
  return image;
}

}  // namespace voxnav

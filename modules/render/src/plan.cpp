// Top-down pictures: plan cuts and height maps.
//
// Both work in two stages. First a per-column pass over the grid computes, for every (x, y)
// column, a colour, a priority and a "surface depth" (in voxels): for a plan cut, the class of the
// voxel in the cut layer, or (PlanView::showBelow) what the column shows below the cut plane;
// for a height map, the highest drawn voxel. Second, each pixel of the plan maps to the columns it
// covers (its centre's column when a voxel spans at least a pixel; otherwise the covered range,
// keeping the highest-priority column so that one-voxel walls survive reduction) and takes that
// column's colour. Edges are then drawn at pixel resolution (one pixel wide at any scale) where the
// surface depth of neighbouring pixels steps by more than one voxel: stair treads, floor edges,
// wall footprints. The height map adds short cast shadows from the north-west so that relief reads
// without consulting the colour bar and has a direction (walls stand up, pits sink in).
//
// Cost: O(nx * ny * nz) for the column pass (each column is scanned from the cut or the top down to
// its first drawn voxel) plus O(pixels). Reference: the plan views follow the paper's Figs. 7
// (floor plans) and 8 (the building cut at the heights of its floors).

#include <voxnav/render/plan.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "canvas.h"
#include "colour_resolver.h"
#include "layout.h"

namespace voxnav {
namespace {

using detail::ColourResolver;

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kHardInk{40, 40, 44};
constexpr Rgb kUnknownGrey{152, 158, 172};
constexpr Rgb kFloorBelow{224, 224, 220};
constexpr int kNoDepth = std::numeric_limits<int>::min();

// Per-column result of the first stage.
struct Columns {
  int nx = 0, ny = 0;
  std::vector<Rgb> colour;
  std::vector<std::uint8_t> priority;  // 0 empty (background)
  std::vector<std::uint8_t> hatch;     // unknown: hatched
  std::vector<int> surface;            // surface height (voxels) for the edge pass, kNoDepth when none
};

struct PlanSetup {
  PlanFrame frame;
  detail::Style style;
  int legendTop = 0;
};

PlanSetup setup(const GridGeometry& g, const PlanView& view) {
  PlanSetup s;
  s.frame = planFrame(g, view);
  s.style = detail::styleForWidth(s.frame.width, kWhite);
  s.legendTop = s.frame.sceneTop + s.frame.sceneHeight + s.style.margin;
  return s;
}

// Second stage: columns to pixels, then the edge lines.
void paint(const Columns& c, const GridGeometry& g, const PlanSetup& s, double edgeStrength, Image& image) {
  const PlanFrame& f = s.frame;
  const double vpp = 1.0 / (f.pixelsPerMetre * g.voxelSize);  // voxels per pixel
  const int x0 = static_cast<int>(std::floor(f.topLeft.x()));
  const int W = image.width;
  auto ranges = [&](int count, double startPx, int n, bool flip) {
    // For pixel k: the voxel range [first, last) along this axis (empty when outside the grid).
    std::vector<std::pair<int, int>> r(static_cast<std::size_t>(count), {0, 0});
    for (int k = 0; k < count; ++k) {
      const double a = (k - startPx) * vpp, b = (k + 1 - startPx) * vpp;  // in voxels from the footprint edge
      double lo, hi;
      if (vpp <= 1.0) {
        lo = std::floor((a + b) * 0.5);
        hi = lo + 1;
      } else {
        lo = std::floor(a);
        hi = std::max(lo + 1, std::ceil(b));
      }
      int l = static_cast<int>(std::clamp(lo, 0.0, static_cast<double>(n)));
      int h = static_cast<int>(std::clamp(hi, 0.0, static_cast<double>(n)));
      if (flip) {  // rows go south as the voxel y index goes north
        const int l2 = n - h, h2 = n - l;
        l = l2, h = h2;
      }
      r[static_cast<std::size_t>(k)] = {l, h};
    }
    return r;
  };
  const auto xr = ranges(W, f.topLeft.x(), c.nx, false);
  const auto yr = ranges(image.height, f.topLeft.y(), c.ny, true);
  std::vector<int> surfacePx(image.pixels.size(), kNoDepth);
  for (int py = f.sceneTop; py < f.sceneTop + f.sceneHeight && py < image.height; ++py) {
    const auto [ylo, yhi] = yr[static_cast<std::size_t>(py)];
    if (ylo >= yhi) continue;
    for (int px = std::max(0, x0); px < W; ++px) {
      const auto [xlo, xhi] = xr[static_cast<std::size_t>(px)];
      if (xlo >= xhi) continue;
      std::size_t best = static_cast<std::size_t>(xlo) + static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(ylo);
      for (int y = ylo; y < yhi; ++y) {
        for (int x = xlo; x < xhi; ++x) {
          const std::size_t i = static_cast<std::size_t>(x) + static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(y);
          if (c.priority[i] > c.priority[best]) best = i;
        }
      }
      if (c.priority[best] == 0) continue;
      Rgb col = c.colour[best];
      if (c.hatch[best] && ((px + py) % 6) < 2) col = detail::scaled(col, 0.8);
      image.at(px, py) = col;
      surfacePx[static_cast<std::size_t>(px) + static_cast<std::size_t>(W) * static_cast<std::size_t>(py)] = c.surface[best];
    }
  }
  if (edgeStrength <= 0) return;
  // One-pixel lines on the lower side of every step of more than one voxel.
  std::vector<std::uint8_t> dark(image.pixels.size(), 0);
  for (int py = f.sceneTop; py < f.sceneTop + f.sceneHeight && py + 1 < image.height; ++py) {
    for (int px = 0; px + 1 < W; ++px) {
      const std::size_t p = static_cast<std::size_t>(px) + static_cast<std::size_t>(W) * static_cast<std::size_t>(py);
      for (const std::size_t q : {p + 1, p + static_cast<std::size_t>(W)}) {
        const int a = surfacePx[p], b = surfacePx[q];
        if (a == kNoDepth && b == kNoDepth) continue;
        if (a == kNoDepth) dark[q] = 1;
        else if (b == kNoDepth) dark[p] = 1;
        else if (a - b > 1) dark[q] = 1;
        else if (b - a > 1) dark[p] = 1;
      }
    }
  }
  for (std::size_t p = 0; p < dark.size(); ++p) {
    if (dark[p]) image.pixels[p] = detail::scaled(image.pixels[p], 1.0 - edgeStrength);
  }
}

void drawOverlay(const PlanSetup& s, const Overlay& overlay, Image& image) {
  const double lineW = overlay.lineWidthPx > 0 ? overlay.lineWidthPx : std::max(2.0, image.width / 400.0);
  for (std::size_t n = 0; n < overlay.polylines.size(); ++n) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : overlay.polylines[n]) {
      if (p.allFinite()) pts.push_back(s.frame.toPixel(p));
    }
    const Rgb colour = overlay.polylineColours.empty() ? detail::kRouteRed
                                                       : overlay.polylineColours[n % overlay.polylineColours.size()];
    detail::drawRoute(image, pts, colour, lineW);
  }
  const double radius = std::max(4.0, image.width / 220.0);
  for (std::size_t n = 0; n < overlay.markers.size(); ++n) {
    if (!overlay.markers[n].allFinite()) continue;
    const Rgb colour =
        overlay.markerColours.empty() ? detail::kMarkerBlue : overlay.markerColours[n % overlay.markerColours.size()];
    const std::string label = n < overlay.markerLabels.size() ? overlay.markerLabels[n] : std::string();
    detail::drawMarker(image, s.frame.toPixel(overlay.markers[n]), radius, colour, label, s.style);
  }
}

// The blank picture: plan, then legend rows below it.
Image blank(const PlanSetup& s, const detail::Legend& legend) {
  const int lh = detail::legendHeight(legend, s.frame.width, s.style);
  return Image(s.frame.width, s.legendTop + lh, kWhite);
}

bool isDrawn(std::uint8_t v, ClassScheme scheme, bool coloured) {
  if (coloured) return true;
  return isBlocking(v, scheme);
}

}  // namespace

PlanFrame planFrame(const GridGeometry& g, const PlanView& view) {
  g.validate("planFrame");
  if (g.empty()) throw std::invalid_argument("planFrame: the grid is empty");
  if (!(view.pixelsPerMetre >= 0.0) || !std::isfinite(view.pixelsPerMetre)) {
    throw std::invalid_argument("planFrame: pixelsPerMetre must be finite and >= 0");
  }
  const Eigen::Vector3d ext = g.extent();
  PlanFrame f;
  detail::Style st;
  double sceneW;
  if (view.pixelsPerMetre > 0) {
    f.pixelsPerMetre = view.pixelsPerMetre;
    sceneW = ext.x() * f.pixelsPerMetre;
    st = detail::styleForWidth(static_cast<int>(std::min(sceneW, 1e6)), kWhite);
  } else {
    st = detail::styleForWidth(1200, kWhite);
    f.pixelsPerMetre = (1200.0 - 2.0 * st.margin) / ext.x();
    sceneW = 1200.0 - 2.0 * st.margin;
  }
  const double w = std::max(std::ceil(sceneW) + 2.0 * st.margin, 400.0);  // room for the legend
  const double h = std::ceil(ext.y() * f.pixelsPerMetre);
  if (w > 20000.0 || h > 20000.0) {
    throw std::invalid_argument("planFrame: " + std::to_string(f.pixelsPerMetre) +
                                " pixels per metre make the picture larger than 20000 pixels");
  }
  f.width = static_cast<int>(w);
  st = detail::styleForWidth(f.width, kWhite);
  f.sceneTop = detail::titleHeight(view.title, st);
  f.sceneHeight = static_cast<int>(h);
  // Whole pixels at the left and top keep voxel edges on pixel edges at integer scales.
  f.topLeft = Eigen::Vector2d(std::floor((w - sceneW) * 0.5), f.sceneTop);
  f.worldTopLeft = Eigen::Vector2d(g.origin.x(), g.origin.y() + ext.y());
  return f;
}

Image renderPlanCut(const VoxelModel& model, ClassScheme scheme, double zMetres, const PlanView& view,
                    const VoxelColouring& colouring, const Overlay& overlay) {
  if (!std::isfinite(zMetres)) throw std::invalid_argument("renderPlanCut: the cut height must be finite");
  const GridGeometry& g = model.geometry();
  const ColourResolver res(colouring, g, "renderPlanCut");
  const PlanSetup s = setup(g, view);
  detail::Legend legend;
  legend.axes = true;
  legend.scaleBarPixelsPerMetre = s.frame.pixelsPerMetre;
  res.addLegend(legend);
  if (scheme == ClassScheme::Carved) legend.swatches.push_back({kUnknownGrey, "unknown", true});
  Image image = blank(s, legend);

  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  const double kz = std::floor((zMetres - g.origin.z()) / g.voxelSize);
  if (kz >= 0 && kz < nz) {
    const int k = static_cast<int>(kz);
    Columns c;
    c.nx = nx, c.ny = ny;
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    c.colour.assign(n, kWhite);
    c.priority.assign(n, 0);
    c.hatch.assign(n, 0);
    c.surface.assign(n, kNoDepth);
    const std::uint8_t* v = model.data();
    const std::size_t layer = n;
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const std::size_t col = static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y);
        const std::size_t i = col + layer * static_cast<std::size_t>(k);
        const bool coloured = res.active() && res.coloured(i);
        c.surface[col] = k + 1;  // cut material: the cut plane itself
        if (coloured) {
          c.colour[col] = res.colour(i), c.priority[col] = 3;
        } else if (isHard(v[i], scheme)) {
          c.colour[col] = kHardInk, c.priority[col] = 4;
        } else if (scheme == ClassScheme::Carved && v[i] == kUnknown) {
          c.colour[col] = kUnknownGrey, c.priority[col] = 2, c.hatch[col] = 1;
        } else {
          c.surface[col] = kNoDepth;
          if (!view.showBelow) continue;
          for (int z = k - 1; z >= 0; --z) {
            const std::size_t j = col + layer * static_cast<std::size_t>(z);
            const bool cj = res.active() && res.coloured(j);
            if (!isDrawn(v[j], scheme, cj)) continue;
            // Farther below is lighter, as architects draw what lies under the cut.
            const double fade = std::clamp((k - z) * g.voxelSize / 6.0, 0.0, 0.6);
            const Rgb below = cj ? detail::mix(res.colour(j), kWhite, 0.35)
                                 : (v[j] == kUnknown && scheme == ClassScheme::Carved ? detail::mix(kUnknownGrey, kWhite, 0.5)
                                                                                      : kFloorBelow);
            c.colour[col] = detail::mix(below, kWhite, fade);
            c.priority[col] = 1;
            c.surface[col] = z + 1;
            break;
          }
        }
      }
    }
    paint(c, g, s, 0.35, image);
  }
  drawOverlay(s, overlay, image);
  detail::drawTitle(image, view.title, s.style);
  detail::drawLegend(image, legend, s.legendTop, s.style);
  return image;
}

Image renderHeightMap(const VoxelModel& model, ClassScheme scheme, const PlanView& view,
                      const VoxelColouring& colouring, const Overlay& overlay) {
  if (std::isnan(view.maxZ)) throw std::invalid_argument("renderHeightMap: maxZ must not be NaN");
  const GridGeometry& g = model.geometry();
  const ColourResolver res(colouring, g, "renderHeightMap");
  const PlanSetup s = setup(g, view);
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  int kEnd = nz;
  if (view.maxZ != INFINITY) {
    const double k = std::floor((view.maxZ - g.origin.z()) / g.voxelSize - 0.5) + 1.0;
    kEnd = static_cast<int>(std::clamp(k, 0.0, static_cast<double>(nz)));
  }
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<int> top(n, -1);
  std::vector<std::uint8_t> topColoured(n, 0);
  const std::uint8_t* v = model.data();
  int lo = std::numeric_limits<int>::max(), hi = -1;
  for (std::size_t col = 0; col < n; ++col) {
    for (int z = kEnd - 1; z >= 0; --z) {
      const std::size_t i = col + n * static_cast<std::size_t>(z);
      const bool coloured = res.active() && res.coloured(i);
      if (isDrawn(v[i], scheme, coloured)) {
        top[col] = z;
        topColoured[col] = coloured ? 1 : 0;
        lo = std::min(lo, z), hi = std::max(hi, z);
        break;
      }
    }
  }
  // Heights of the top faces in metres.
  auto heightOf = [&g](int z) { return g.origin.z() + (z + 1) * g.voxelSize; };
  const double hLo = hi >= 0 ? heightOf(lo) : g.origin.z(), hHi = hi >= 0 ? heightOf(hi) : g.maxCorner().z();

  detail::Legend legend;
  legend.axes = true;
  legend.scaleBarPixelsPerMetre = s.frame.pixelsPerMetre;
  legend.bars.push_back({view.heightColours, hLo, hHi, "height (m)"});
  res.addLegend(legend);
  Image image = blank(s, legend);

  Columns c;
  c.nx = nx, c.ny = ny;
  c.colour.assign(n, kWhite);
  c.priority.assign(n, 0);
  c.hatch.assign(n, 0);
  c.surface.assign(n, kNoDepth);
  // Short cast shadows, light from the north-west (-x, +y) 45 degrees up: a column is shaded when a
  // column up to kShadowMetres towards the light rises above the light ray through its top. The
  // length limit keeps rooms readable (a full-length shadow of a wall would cover the floor).
  constexpr double kShadowMetres = 0.25;
  const int reach = std::max(1, static_cast<int>(std::lround(kShadowMetres / g.voxelSize)));
  const double risePerStep = std::sqrt(2.0);  // voxels of height per diagonal step at 45 degrees
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const std::size_t col = static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y);
      const int z = top[col];
      if (z < 0) continue;
      bool shadow = false;
      for (int d = 1; d <= reach && !shadow; ++d) {
        const int xx = x - d, yy = y + d;
        if (xx < 0 || yy >= ny) break;
        const int t = top[static_cast<std::size_t>(xx) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(yy)];
        shadow = t - z > d * risePerStep;
      }
      const double shade = shadow ? 0.84 : 1.0;
      const std::size_t i = col + n * static_cast<std::size_t>(z);
      Rgb base;
      if (topColoured[col]) {
        base = res.colour(i);
      } else {
        const double t = hi > lo ? (heightOf(z) - hLo) / (hHi - hLo) : 0.5;
        base = mapColour(view.heightColours, t);
        if (scheme == ClassScheme::Carved && v[i] == kUnknown) c.hatch[col] = 1;
      }
      c.colour[col] = shadow ? detail::scaled(base, shade) : base;
      c.priority[col] = static_cast<std::uint8_t>(1 + std::min(z, 250));  // reduction keeps the highest
      c.surface[col] = z + 1;
    }
  }
  paint(c, g, s, 0.45, image);
  drawOverlay(s, overlay, image);
  detail::drawTitle(image, view.title, s.style);
  detail::drawLegend(image, legend, s.legendTop, s.style);
  return image;
}

}  // namespace voxnav

// Oblique pictures of voxel models: an orthographic projection of every visible voxel face.
//
// Method. The camera looks along `forward` = -toCamera, with toCamera = (cos e cos a, cos e sin a,
// sin e) for azimuth a and elevation e; the screen axes are right = (-sin a, cos a, 0) (always
// horizontal) and up = right x forward. A voxel face can be seen only when its outward normal points
// towards the camera, so of the six face directions at most three (one per axis, the side of
// sign(toCamera[axis])) are candidates. A candidate face is drawn when the voxel is drawn (hard,
// unknown, or coloured) and its neighbour on that side is not (or lies outside the grid, or above the
// cut-away height). Each drawn face projects to a parallelogram that is a translate of one of three
// fixed shapes, so the per-face set-up is a handful of additions.
//
// Exactness. Screen positions are fixed point (1/256 pixel). The projected unit steps along x, y
// and z are rounded once, and every corner is base + X*Ex + Y*Ey + Z*Ez in integers, so the corners
// shared by neighbouring faces are bit-identical. Pixels are sampled at their centres with integer
// edge functions and a half-open (top-left style) ownership rule for pixels exactly on an edge:
// two faces that share an edge on the screen never both claim, or both miss, a pixel on it. Hence
// no cracks and no double-drawn pixels. Visibility is a z-buffer holding the depth of the face plane
// at the pixel centre (linear in the edge functions); each pixel also records which face won
// (voxel index and axis).
//
// Shading is deferred: after rasterization one pass colours each pixel from its face: the voxel's
// colour (light grey for hard, hatched slate for unknown, its label or field colour when coloured)
// times an orientation factor (top faces 1.0, the side faces 0.80 and 0.64, bottom faces 0.55).
// Outlines come from the face buffer: two adjacent pixels whose faces do not touch in 3D (checked
// on the voxel coordinates, so creases such as floor-meets-wall stay unlined while occlusion
// edges, silhouettes and stair treads seen over their edge are lined) darken the farther pixel.
// This needs no depth threshold; only when voxels are smaller than pixels is "touch" widened by
// the voxels a one-pixel step can skip.
//
// Overlays: polylines are projected with the same camera and sampled about once per pixel against
// the z-buffer; samples more than one voxel behind the visible surface are "hidden" and drawn thin,
// faint and dashed, the rest with a dark outline. Markers and the legend are drawn last, on top.
//
// Cost. One pass over the grid builds a 1-byte mask of drawn voxels and the exact projected extent
// for framing; one pass in memory order (x fastest, so the three neighbour reads are sequential
// streams) emits the faces; each face costs its parallelogram's bounding box in pixel tests (about
// twice its area); shading and outlines are one pass over the pixels. Measured on one core of the
// project's machines at 1600 px: 0.17 s for a 208 x 240 x 98 building-like grid, 0.25 s for the
// apartment box script (furniture included), 0.55-0.8 s for a 519 x 674 x 196 office-like grid.
// Memory: the mask (1 byte per voxel) plus 12 bytes per pixel (float depth, 64-bit face code).

#include <voxnav/render/oblique.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include <voxnav/core/memory.h>

#include "canvas.h"
#include "colour_resolver.h"
#include "layout.h"

namespace voxnav {
namespace {

using detail::ColourResolver;
using detail::kInk;
using detail::kMarkerBlue;
using detail::kRouteRed;

constexpr std::int64_t kSub = 256;  // fixed-point steps per pixel
constexpr std::int64_t kHalf = kSub / 2;
constexpr std::uint64_t kNoFace = std::numeric_limits<std::uint64_t>::max();

enum : std::uint8_t { kNone = 0, kDrawHard = 1, kDrawUnknown = 2, kDrawColoured = 3 };

constexpr Rgb kBackground{248, 248, 245};
constexpr Rgb kHardGrey{214, 214, 209};
constexpr Rgb kUnknownTone{138, 150, 174};
/// Brightness of top faces laid open by the cut-away, relative to uncut top faces.
constexpr double kCutFactor = 0.42;
/// Face codes: voxel index * 4 + axis (0, 1, 2), or + kCutTop for a top face laid open by the cut.
constexpr std::uint64_t kCutTop = 3;
/// Depth tolerance (voxels) of the polyline test: a route through the centres of the floor voxels
/// (half a voxel under the surface) or of the air layer above stays visible.
constexpr double kLineDepthTolerance = 1.0;

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return -floorDiv(-a, b); }

struct Camera {
  Eigen::Vector3d toCamera, right, up, forward;
  int sign[3] = {0, 0, 0};  // visible side per axis (+1, -1) or 0 when those faces are edge-on
};

Camera makeCamera(const ObliqueView& v) {
  const double kPi = 3.14159265358979323846;
  const double a = v.azimuthDeg * kPi / 180.0, e = v.elevationDeg * kPi / 180.0;
  Camera c;
  c.toCamera = Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  c.forward = -c.toCamera;
  c.right = Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0);
  c.up = c.right.cross(c.forward).normalized();
  for (int k = 0; k < 3; ++k) {
    c.sign[k] = c.toCamera[k] > 1e-9 ? 1 : (c.toCamera[k] < -1e-9 ? -1 : 0);
  }
  return c;
}

void validate(const VoxelModel& model, const ObliqueView& v, const char* who) {
  auto fail = [who](const std::string& m) { throw std::invalid_argument(std::string(who) + ": " + m); };
  if (model.empty()) fail("the model is empty");
  if (!std::isfinite(v.azimuthDeg)) fail("azimuthDeg must be finite");
  if (!(v.elevationDeg >= -90.0 && v.elevationDeg <= 90.0)) fail("elevationDeg must lie in [-90, 90]");
  if (std::isnan(v.maxZ)) fail("maxZ must not be NaN");
  if (!(v.pixelsPerVoxel >= 0.0) || !std::isfinite(v.pixelsPerVoxel)) fail("pixelsPerVoxel must be finite and >= 0");
  if (v.pixelsPerVoxel == 0.0 && (v.width < 64 || v.width > 20000)) {
    fail("width must lie in [64, 20000] pixels, got " + std::to_string(v.width));
  }
}

// Everything the raster and overlay passes need, derived from the inputs.
struct Prepared {
  Camera cam;
  std::vector<std::uint8_t> mask;  // kNone / kDrawHard / kDrawUnknown / kDrawColoured per voxel
  int kEnd = 0;                    // layers z < kEnd are drawn (cut-away)
  double ppv = 1;                  // pixels per voxel edge
  double offX = 0, offY = 0;       // pixel position of the grid corner (voxel coordinates 0,0,0)
  int width = 0, height = 0, sceneTop = 0, sceneHeight = 0, legendTop = 0;
  detail::Style style;
  detail::Legend legend;

  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& q) const {  // q in voxel units
    return {offX + ppv * q.dot(cam.right), offY - ppv * q.dot(cam.up)};
  }
};

int layersBelow(const GridGeometry& g, double maxZ) {
  if (maxZ == INFINITY) return g.dims.z();
  // Layer k is kept when its centre origin.z + (k + 0.5) * size <= maxZ.
  const double k = std::floor((maxZ - g.origin.z()) / g.voxelSize - 0.5) + 1.0;
  return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(g.dims.z())));
}

Prepared prepare(const VoxelModel& model, ClassScheme scheme, const ObliqueView& view, const ColourResolver& res,
                 const Overlay& overlay, const char* who) {
  validate(model, view, who);
  const GridGeometry& g = model.geometry();
  Prepared P;
  P.cam = makeCamera(view);
  P.kEnd = layersBelow(g, view.maxZ);

  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  requireMemory(g.voxelCount(), std::string(who) + ": the mask of drawn voxels");
  P.mask.assign(g.voxelCount(), kNone);
  const std::uint8_t* v = model.data();
  const bool carved = scheme == ClassScheme::Carved;
  // Framing: the exact projected extent of the drawn voxels. The screen coordinates of a voxel's
  // minimum corner are linear in (x, y, z), so their extremes over the drawn voxels plus the
  // extremes of one voxel's own 8 corners bound every face.
  const Eigen::Vector3d R = P.cam.right, U = P.cam.up;
  double minR = INFINITY, maxR = -INFINITY, minU = INFINITY, maxU = -INFINITY;
  bool any = false;
  std::size_t i = 0;
  for (int z = 0; z < nz; ++z) {
    const bool framed = z < P.kEnd || view.frameUncut;
    for (int y = 0; y < ny; ++y) {
      const double ry = y * R.y(), uyz = y * U.y() + z * U.z();
      for (int x = 0; x < nx; ++x, ++i) {
        std::uint8_t m = kNone;
        if (res.active() && res.coloured(i)) {
          m = kDrawColoured;
        } else if (carved) {
          if (v[i] == kCarvedHard || v[i] == kInferredHard) m = kDrawHard;
          else if (v[i] == kUnknown && view.showUnknown) m = kDrawUnknown;
        } else if (v[i] == kHard) {
          m = kDrawHard;
        }
        if (m == kNone) continue;
        P.mask[i] = m;
        if (!framed) continue;
        const double r = x * R.x() + ry, u = x * U.x() + uyz;
        minR = std::min(minR, r), maxR = std::max(maxR, r), minU = std::min(minU, u), maxU = std::max(maxU, u);
        any = true;
      }
    }
  }
  auto include = [&](const Eigen::Vector3d& q) {
    const double r = q.dot(R), u = q.dot(U);
    minR = std::min(minR, r), maxR = std::max(maxR, r), minU = std::min(minU, u), maxU = std::max(maxU, u);
  };
  if (any) {  // widen by one voxel's own extent
    for (int a = 0; a < 3; ++a) {
      minR += std::min(0.0, R[a]), maxR += std::max(0.0, R[a]);
      minU += std::min(0.0, U[a]), maxU += std::max(0.0, U[a]);
    }
  } else {  // nothing drawn: frame the grid (below the cut)
    const double top = view.frameUncut ? nz : std::max(1, P.kEnd);
    for (int c = 0; c < 8; ++c) {
      include(Eigen::Vector3d((c & 1) ? nx : 0, (c & 2) ? ny : 0, (c & 4) ? top : 0));
    }
  }
  auto toVoxels = [&g](const Eigen::Vector3d& p) { return Eigen::Vector3d((p - g.origin) / g.voxelSize); };
  for (const auto& line : overlay.polylines) {
    for (const auto& p : line) {
      if (p.allFinite()) include(toVoxels(p));
    }
  }
  for (const auto& p : overlay.markers) {
    if (p.allFinite()) include(toVoxels(p));
  }
  const double spanR = std::max(maxR - minR, 1e-6), spanU = std::max(maxU - minU, 1e-6);

  if (view.pixelsPerVoxel > 0.0) {
    P.ppv = view.pixelsPerVoxel;
    const double sceneW = spanR * P.ppv;
    P.style = detail::styleForWidth(static_cast<int>(std::min(sceneW * 1.05, 1e6)), kBackground);
    const double w = std::ceil(sceneW) + 2.0 * P.style.margin;
    if (w > 20000.0) {
      throw std::invalid_argument(std::string(who) + ": pixelsPerVoxel " + std::to_string(P.ppv) +
                                  " makes the picture wider than 20000 pixels");
    }
    P.width = static_cast<int>(w);
  } else {
    P.width = view.width;
    P.style = detail::styleForWidth(P.width, kBackground);
    P.ppv = (P.width - 2.0 * P.style.margin) / spanR;
  }
  const double sceneH = std::ceil(spanU * P.ppv);
  if (sceneH > 20000.0) throw std::invalid_argument(std::string(who) + ": the picture would be taller than 20000 pixels");
  P.sceneTop = detail::titleHeight(view.title, P.style);
  P.sceneHeight = static_cast<int>(sceneH);
  P.offX = P.style.margin - P.ppv * minR;
  P.offY = P.sceneTop + P.ppv * maxU;

  res.addLegend(P.legend);
  if (carved) {
    P.legend.swatches.push_back({kHardGrey, "hard"});
    if (view.showUnknown) P.legend.swatches.push_back({kUnknownTone, "unknown", true});
  }
  if (P.kEnd < nz && P.kEnd > 0) {
    P.legend.swatches.push_back({detail::scaled(kHardGrey, kCutFactor),
                                 "cut at " + detail::formatShort(view.maxZ) + " m"});
  }
  P.legendTop = P.sceneTop + P.sceneHeight + P.style.margin;
  const int lh = detail::legendHeight(P.legend, P.width, P.style);
  P.height = P.legendTop + (lh > 0 ? lh : 0);
  return P;
}

// One of the (up to) three visible face orientations, with its fixed screen shape.
struct FaceKind {
  int axis = 0;
  int sign = 0;
  std::int64_t cornerX = 0, cornerY = 0;  // face corner relative to the voxel corner (fixed point)
  double cornerDepth = 0;
  std::int64_t ux = 0, uy = 0, wx = 0, wy = 0;  // the two edge vectors (fixed point), area > 0
  double du = 0, dw = 0;                        // depth change along them (voxels)
  double invArea = 0;
  std::int64_t ex[4], ey[4], dx[4], dy[4], bias[4];  // edges: start (relative to corner), direction
  std::int64_t minX = 0, maxX = 0, minY = 0, maxY = 0;  // bounding box relative to the corner
};

struct Raster {
  int width = 0, height = 0;
  std::vector<float> depth;          // voxels along forward, relative to the grid corner
  std::vector<std::uint64_t> face;   // voxel index * 4 + axis, or kNoFace
};

void rasterize(const VoxelModel& model, const Prepared& P, Raster& R) {
  const GridGeometry& g = model.geometry();
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  const Camera& cam = P.cam;
  // Fixed-point screen steps of one voxel along each axis, and the grid corner.
  std::int64_t EX[3], EY[3];
  double F[3];
  for (int a = 0; a < 3; ++a) {
    EX[a] = std::llround(static_cast<double>(kSub) * P.ppv * cam.right[a]);
    EY[a] = std::llround(-static_cast<double>(kSub) * P.ppv * cam.up[a]);
    F[a] = cam.forward[a];
  }
  const std::int64_t BX = std::llround(static_cast<double>(kSub) * P.offX);
  const std::int64_t BY = std::llround(static_cast<double>(kSub) * P.offY);

  std::vector<FaceKind> kinds;
  for (int a = 0; a < 3; ++a) {
    if (cam.sign[a] == 0) continue;
    FaceKind k;
    k.axis = a;
    k.sign = cam.sign[a];
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    k.cornerX = k.sign > 0 ? EX[a] : 0;
    k.cornerY = k.sign > 0 ? EY[a] : 0;
    k.cornerDepth = k.sign > 0 ? F[a] : 0.0;
    k.ux = EX[b], k.uy = EY[b], k.du = F[b];
    k.wx = EX[c], k.wy = EY[c], k.dw = F[c];
    std::int64_t area = k.ux * k.wy - k.uy * k.wx;
    if (area == 0) continue;  // edge-on after rounding
    if (area < 0) {
      std::swap(k.ux, k.wx), std::swap(k.uy, k.wy), std::swap(k.du, k.dw);
      area = -area;
    }
    k.invArea = 1.0 / static_cast<double>(area);
    const std::int64_t sx[4] = {0, k.ux, k.ux + k.wx, k.wx}, sy[4] = {0, k.uy, k.uy + k.wy, k.wy};
    const std::int64_t ddx[4] = {k.ux, k.wx, -k.ux, -k.wx}, ddy[4] = {k.uy, k.wy, -k.uy, -k.wy};
    for (int e = 0; e < 4; ++e) {
      k.ex[e] = sx[e], k.ey[e] = sy[e], k.dx[e] = ddx[e], k.dy[e] = ddy[e];
      // Ownership of pixels exactly on an edge: an edge and its reverse never agree.
      const bool owned = ddy[e] > 0 || (ddy[e] == 0 && ddx[e] < 0);
      k.bias[e] = owned ? 0 : 1;
    }
    k.minX = *std::min_element(sx, sx + 4), k.maxX = *std::max_element(sx, sx + 4);
    k.minY = *std::min_element(sy, sy + 4), k.maxY = *std::max_element(sy, sy + 4);
    kinds.push_back(k);
  }

  R.width = P.width;
  R.height = P.height;
  const std::size_t npx = static_cast<std::size_t>(R.width) * static_cast<std::size_t>(R.height);
  requireMemory(checkedBytes(npx, sizeof(float) + sizeof(std::uint64_t), "renderOblique"), "renderOblique: the z-buffer");
  R.depth.assign(npx, std::numeric_limits<float>::infinity());
  R.face.assign(npx, kNoFace);
  const std::int64_t W = R.width, H = std::min<std::int64_t>(R.height, P.sceneTop + P.sceneHeight + P.style.margin);
  float* zb = R.depth.data();
  std::uint64_t* fb = R.face.data();

  auto drawFace = [&](const FaceKind& k, std::int64_t cx, std::int64_t cy, double cd, std::uint64_t id) {
    const std::int64_t px0 = std::max<std::int64_t>(0, ceilDiv(cx + k.minX - kHalf, kSub));
    const std::int64_t px1 = std::min<std::int64_t>(W - 1, floorDiv(cx + k.maxX - kHalf, kSub));
    const std::int64_t py0 = std::max<std::int64_t>(0, ceilDiv(cy + k.minY - kHalf, kSub));
    const std::int64_t py1 = std::min<std::int64_t>(H - 1, floorDiv(cy + k.maxY - kHalf, kSub));
    if (px0 > px1 || py0 > py1) return;
    const std::int64_t qx0 = px0 * kSub + kHalf;
    for (std::int64_t py = py0; py <= py1; ++py) {
      const std::int64_t qy = py * kSub + kHalf;
      std::int64_t e[4];
      for (int j = 0; j < 4; ++j) {
        e[j] = k.dx[j] * (qy - (cy + k.ey[j])) - k.dy[j] * (qx0 - (cx + k.ex[j])) - k.bias[j];
      }
      std::size_t idx = static_cast<std::size_t>(py * W + px0);
      for (std::int64_t px = px0; px <= px1; ++px, ++idx) {
        if ((e[0] | e[1] | e[2] | e[3]) >= 0) {
          // Inside: face coordinates s = e3/area, t = e0/area (bias is at most one fixed-point unit).
          const float d =
              static_cast<float>(cd + (static_cast<double>(e[3]) * k.du + static_cast<double>(e[0]) * k.dw) * k.invArea);
          if (d < zb[idx]) {
            zb[idx] = d;
            fb[idx] = id;
          }
        }
        for (int j = 0; j < 4; ++j) e[j] -= k.dy[j] * kSub;
      }
    }
  };

  const std::uint8_t* mask = P.mask.data();
  const std::ptrdiff_t stride[3] = {1, nx, static_cast<std::ptrdiff_t>(nx) * ny};
  const int dimsArr[3] = {nx, ny, P.kEnd};
  for (int z = 0; z < P.kEnd; ++z) {
    for (int y = 0; y < ny; ++y) {
      std::size_t i = g.index(0, y, z);
      for (int x = 0; x < nx; ++x, ++i) {
        if (mask[i] == kNone) continue;
        const int coord[3] = {x, y, z};
        const std::int64_t cx = BX + x * EX[0] + y * EX[1] + z * EX[2];
        const std::int64_t cy = BY + x * EY[0] + y * EY[1] + z * EY[2];
        const double cd = x * F[0] + y * F[1] + z * F[2];
        for (const FaceKind& k : kinds) {
          const int n = coord[k.axis] + k.sign;
          std::uint64_t code = static_cast<std::uint64_t>(k.axis);
          if (n >= 0 && n < dimsArr[k.axis]) {
            if (mask[static_cast<std::ptrdiff_t>(i) + k.sign * stride[k.axis]] != kNone) continue;  // hidden
          } else if (k.axis == 2 && n == P.kEnd && n < nz &&
                     mask[static_cast<std::ptrdiff_t>(i) + stride[2]] != kNone) {
            code = kCutTop;  // only the cut-away exposes this face
          }
          drawFace(k, cx + k.cornerX, cy + k.cornerY, cd + k.cornerDepth, (static_cast<std::uint64_t>(i) << 2) | code);
        }
      }
    }
  }
}

// Whether two faces (voxel index * 4 + code) are connected in 3D, so that neighbouring pixels
// showing them have no depth jump between them: coplanar faces always are (depth is continuous on a
// plane); other faces when their closed squares touch, after growing each by slack[axis] voxels.
// The slack is 0 when a voxel step along the axis spans a pixel or more; when voxels are smaller
// than pixels, adjacent pixels can skip voxels, and touching faces would otherwise look apart.
struct FaceGeometry {
  int nx, ny;
  int sign[3];
  int slack[3];
  [[nodiscard]] bool touching(std::uint64_t a, std::uint64_t b) const {
    int lo[2][3], hi[2][3], axis[2];
    const std::uint64_t f[2] = {a, b};
    for (int k = 0; k < 2; ++k) {
      const std::uint64_t i = f[k] >> 2;
      axis[k] = std::min(2, static_cast<int>(f[k] & 3u));  // a cut top is a top face
      const int v[3] = {static_cast<int>(i % static_cast<std::uint64_t>(nx)),
                        static_cast<int>((i / static_cast<std::uint64_t>(nx)) % static_cast<std::uint64_t>(ny)),
                        static_cast<int>(i / (static_cast<std::uint64_t>(nx) * static_cast<std::uint64_t>(ny)))};
      for (int d = 0; d < 3; ++d) {
        if (d == axis[k]) {
          lo[k][d] = hi[k][d] = v[d] + (sign[d] > 0 ? 1 : 0);
        } else {
          lo[k][d] = v[d];
          hi[k][d] = v[d] + 1;
        }
      }
    }
    if (axis[0] == axis[1] && lo[0][axis[0]] == lo[1][axis[0]]) return true;  // coplanar
    for (int d = 0; d < 3; ++d) {
      if (std::max(lo[0][d], lo[1][d]) > std::min(hi[0][d], hi[1][d]) + 2 * slack[d]) return false;
    }
    return true;
  }
};

void shade(const VoxelModel& model, const Prepared& P, const ColourResolver& res, const Raster& R, bool outlines,
           Image& image) {
  const Camera& cam = P.cam;
  // Orientation factors: top 1.0; of the two side directions the one facing the viewer's left
  // (where the light is imagined) is brighter.
  double factor[4] = {0.8, 0.64, cam.sign[2] > 0 ? 1.0 : 0.55, kCutFactor};
  {
    const double lx = -cam.right.x() * cam.sign[0], ly = -cam.right.y() * cam.sign[1];
    if (ly > lx) std::swap(factor[0], factor[1]);
  }
  const int W = R.width;
  const int H = std::min(R.height, P.sceneTop + P.sceneHeight + P.style.margin);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
      const std::uint64_t f = R.face[idx];
      if (f == kNoFace) continue;
      const std::size_t i = static_cast<std::size_t>(f >> 2);
      const int axis = static_cast<int>(f & 3u);
      Rgb base;
      switch (P.mask[i]) {
        case kDrawColoured: base = res.colour(i); break;
        case kDrawUnknown: base = ((x + y) % 6) < 2 ? detail::scaled(kUnknownTone, 0.82) : kUnknownTone; break;
        default: base = kHardGrey; break;
      }
      image.at(x, y) = factor[axis] == 1.0 ? base : detail::scaled(base, factor[axis]);
    }
  }
  if (!outlines) return;
  // Darken the farther pixel of each adjacent pair whose faces do not touch; strength eases off
  // when voxels are only a pixel or two wide so the lines do not swamp the surfaces.
  FaceGeometry fg{model.dims().x(), model.dims().y(), {cam.sign[0], cam.sign[1], cam.sign[2]}, {0, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    const double stepPx = P.ppv * std::hypot(cam.right[a], cam.up[a]);  // screen length of one voxel
    fg.slack[a] = stepPx >= 1.0 ? 0 : static_cast<int>(std::ceil(std::min(1.0 / std::max(stepPx, 1e-3), 64.0)));
  }
  const double strength = 0.5 * std::clamp((P.ppv - 0.8) / 2.5, 0.3, 1.0);
  std::vector<std::uint8_t> dark(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0);
  auto consider = [&](std::size_t p, std::size_t q) {
    const std::uint64_t a = R.face[p], b = R.face[q];
    if (a == b) return;
    if (a == kNoFace) dark[q] = 1;
    else if (b == kNoFace) dark[p] = 1;
    else if (!fg.touching(a, b)) dark[R.depth[p] > R.depth[q] ? p : q] = 1;
  };
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
      if (x + 1 < W) consider(p, p + 1);
      if (y + 1 < H) consider(p, p + static_cast<std::size_t>(W));
    }
  }
  for (std::size_t p = 0; p < dark.size(); ++p) {
    if (dark[p]) image.pixels[p] = detail::scaled(image.pixels[p], 1.0 - strength);
  }
}

// A faint dashed line (hidden parts of routes): dashes of `on` pixels with gaps of `off` pixels.
void drawDashed(Image& image, const std::vector<Eigen::Vector2d>& pts, Rgb colour, double width, double on, double off) {
  std::vector<Eigen::Vector2d> dash;
  double phase = 0.0;  // position within the current on+off period
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const Eigen::Vector2d a = pts[k], b = pts[k + 1];
    const double len = (b - a).norm();
    double t = 0.0;
    while (t < len) {
      const bool drawing = phase < on;
      const double step = std::min(len - t, drawing ? on - phase : on + off - phase);
      const Eigen::Vector2d p0 = a + (b - a) * (t / std::max(len, 1e-12));
      const Eigen::Vector2d p1 = a + (b - a) * ((t + step) / std::max(len, 1e-12));
      if (drawing) {
        if (dash.empty()) dash.push_back(p0);
        dash.push_back(p1);
      } else if (!dash.empty()) {
        detail::drawPolyline(image, dash, colour, width, 0.6);
        dash.clear();
      }
      t += step;
      phase += step;
      if (phase >= on + off - 1e-9) phase = 0.0;
    }
  }
  if (dash.size() > 1) detail::drawPolyline(image, dash, colour, width, 0.6);
}

void drawOverlay(const GridGeometry& g, const Prepared& P, const Raster& R, const Overlay& overlay, Image& image) {
  const double lineW = overlay.lineWidthPx > 0 ? overlay.lineWidthPx : std::max(2.0, P.width / 400.0);
  auto toVoxels = [&g](const Eigen::Vector3d& p) { return Eigen::Vector3d((p - g.origin) / g.voxelSize); };
  for (std::size_t n = 0; n < overlay.polylines.size(); ++n) {
    const auto& line = overlay.polylines[n];
    const Rgb colour = overlay.polylineColours.empty() ? kRouteRed
                                                       : overlay.polylineColours[n % overlay.polylineColours.size()];
    // Split the projected line into runs of visible and hidden samples.
    struct Run {
      bool visible;
      std::vector<Eigen::Vector2d> pts;
    };
    std::vector<Run> runs;
    auto visibleAt = [&](const Eigen::Vector2d& s, double d) {
      if (!overlay.depthTest) return true;
      const int x = static_cast<int>(std::floor(s.x())), y = static_cast<int>(std::floor(s.y()));
      if (x < 0 || y < 0 || x >= R.width || y >= R.height) return true;
      const float zb = R.depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(R.width) + static_cast<std::size_t>(x)];
      return d <= static_cast<double>(zb) + kLineDepthTolerance;
    };
    auto add = [&](const Eigen::Vector2d& s, bool vis) {
      if (runs.empty() || runs.back().visible != vis) {
        Run r{vis, {}};
        if (!runs.empty()) r.pts.push_back(runs.back().pts.back());  // keep the line continuous
        runs.push_back(std::move(r));
      }
      runs.back().pts.push_back(s);
    };
    bool havePrev = false;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (const auto& p : line) {
      if (!p.allFinite()) continue;
      const Eigen::Vector3d q = toVoxels(p);
      if (!havePrev) {
        add(P.project(q), visibleAt(P.project(q), q.dot(P.cam.forward)));
        prev = q, havePrev = true;
        continue;
      }
      const Eigen::Vector2d s0 = P.project(prev), s1 = P.project(q);
      const int steps = std::max(1, static_cast<int>(std::ceil((s1 - s0).norm())));
      bool state = runs.back().visible;
      for (int j = 1; j <= steps; ++j) {
        const double t = j / static_cast<double>(steps);
        const Eigen::Vector3d qt = prev + t * (q - prev);
        const Eigen::Vector2d st = P.project(qt);
        const bool vis = visibleAt(st, qt.dot(P.cam.forward));
        if (vis != state || j == steps) add(st, vis);
        state = vis;
      }
      prev = q;
    }
    for (const Run& r : runs) {
      if (!r.visible) drawDashed(image, r.pts, colour, std::max(1.0, lineW * 0.6), 3.0 * lineW, 2.5 * lineW);
    }
    for (const Run& r : runs) {
      if (r.visible) detail::drawRoute(image, r.pts, colour, lineW);
    }
  }
  const double radius = std::max(4.0, P.width / 220.0);
  for (std::size_t n = 0; n < overlay.markers.size(); ++n) {
    const Eigen::Vector3d& p = overlay.markers[n];
    if (!p.allFinite()) continue;
    const Eigen::Vector2d s = P.project(toVoxels(p));
    const Rgb colour = overlay.markerColours.empty() ? kMarkerBlue : overlay.markerColours[n % overlay.markerColours.size()];
    const std::string label = n < overlay.markerLabels.size() ? overlay.markerLabels[n] : std::string();
    detail::drawMarker(image, s, radius, colour, label, P.style);
  }
}

}  // namespace

ObliqueFrame obliqueFrame(const VoxelModel& model, ClassScheme scheme, const ObliqueView& view,
                          const VoxelColouring& colouring, const Overlay& overlay) {
  const ColourResolver res(colouring, model.geometry(), "obliqueFrame");
  const Prepared P = prepare(model, scheme, view, res, overlay, "obliqueFrame");
  const GridGeometry& g = model.geometry();
  ObliqueFrame f;
  f.toCamera = P.cam.toCamera;
  f.right = P.cam.right;
  f.up = P.cam.up;
  f.pixelsPerMetre = P.ppv / g.voxelSize;
  f.offset = Eigen::Vector2d(P.offX, P.offY) - f.pixelsPerMetre * Eigen::Vector2d(g.origin.dot(f.right), -g.origin.dot(f.up));
  f.width = P.width;
  f.height = P.height;
  f.sceneTop = P.sceneTop;
  f.sceneHeight = P.sceneHeight;
  return f;
}

Image renderOblique(const VoxelModel& model, ClassScheme scheme, const ObliqueView& view,
                    const VoxelColouring& colouring, const Overlay& overlay) {
  const ColourResolver res(colouring, model.geometry(), "renderOblique");
  const Prepared P = prepare(model, scheme, view, res, overlay, "renderOblique");
  Raster R;
  rasterize(model, P, R);
  Image image(P.width, P.height, kBackground);
  shade(model, P, res, R, view.outlines, image);
  drawOverlay(model.geometry(), P, R, overlay, image);
  detail::drawTitle(image, view.title, P.style);
  detail::drawLegend(image, P.legend, P.legendTop, P.style);
  return image;
}

}  // namespace voxnav

// VoxelScene: the first blocking voxel along a beam, exactly, with empty-space skipping.
//
// What: for each ray, the first cell of its Amanatides-Woo walk through the grid that is blocking
// (hard; in carved models hard or unknown), and the distance at which the ray enters it. This is
// the measurement of the paper's section 4: "the nearest one of those [voxels the beam traverses]
// with value 1 defines the distance measurement at that direction". The semantics are pinned
// down to the bit in voxel_scene.h: crossing times t_a(k) = (float(k) - o'_a) * m_a, cells
// walked in the order of these times (x before y before z at ties).
//
// How: a plain walk costs one step per cell, and a beam across a 5 m room crosses about 170
// cells of 5 cm. Most of them are far from any wall, so the scene keeps, per voxel, its
// chessboard (L-infinity) distance r to the nearest blocking voxel (0 for blocking, saturated at
// 255, outside the grid empty). Every cell within chessboard distance r - 1 of a cell is empty,
// i.e. the cube of cells [c - (r-1), c + (r-1)]. The walk can only leave that cube through the
// first plane beyond it on each axis in its direction of travel, so the exit event is the
// earliest of three crossing times; every cell the exact walk visits before that event lies in
// the cube and is empty. After the jump, each other axis is brought to the exact state of the
// walk: its cell is the number of its crossings that come before the exit event in walk order
// (times compared with the same formula, ties broken x < y < z), found from a floating-point
// estimate and corrected by comparing crossing times, which are monotone in k. The result is
// therefore identical to the cell-by-cell walk, not an approximation of it (the tests compare
// against such a walk on random worlds). Cells with r = 1 (next to a surface) take an ordinary
// single step.
//
// The distance transform is the two-pass chamfer of Rosenfeld and Pfaltz (1966) with the
// 26-neighbourhood and unit weights, which is exact for the chessboard metric: a shortest
// chessboard path can be reordered into moves of the forward half-mask followed by moves of the
// backward one, and every coordinate along it is monotone, so it stays in the grid. Each pass
// takes rows at a time: an element-wise minimum over the four neighbouring rows, a minimum over
// x-1..x+1, then the sequential sweep along the row.
//
// Cost: the transform is two passes of about 10 byte operations per voxel (about 30 ms for the
// 4.9 M voxels of the apartment), one byte per voxel of memory. A ray costs O(jumps + steps near
// surfaces): a beam in free space needs a few jumps whose size is its distance from the nearest
// wall, so a beam that ends perpendicular on a wall takes one or two jumps, one grazing a floor
// O(log(height) / slope) jumps, and never more work than the plain walk.
//
// References: J. Amanatides and A. Woo, "A fast voxel traversal algorithm for ray tracing",
// Eurographics 1987. A. Rosenfeld and J. L. Pfaltz, "Sequential operations in digital picture
// processing", J. ACM 13(4), 1966. Empty-space skipping with distance fields: D. Cohen and
// Z. Sheffer, "Proximity clouds - an acceleration technique for 3D grid traversal", The Visual
// Computer 11, 1994.

#include <voxnav/scan/voxel_scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "parallel.h"

namespace voxnav {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::uint8_t kFar = 255;

inline std::uint8_t satInc(std::uint8_t a) { return static_cast<std::uint8_t>(a + (a != kFar)); }

/// Crossing time of lattice plane k on an axis (voxel_scene.h); the one formula everything uses.
inline float crossing(int k, float ol, float m) { return (static_cast<float>(k) - ol) * m; }

}  // namespace

/// The ray origin in grid units, shared by a batch: o' = (o - g) / s, and whether it lies strictly
/// inside the grid (0 < o'_a < n_a), where the walk can start at the origin itself.
struct GridOrigin {
  float ol[3] = {0, 0, 0};
  bool inside = false;
};

struct VoxelScene::Impl {
  std::shared_ptr<const VoxelModel> model;
  ClassScheme scheme = ClassScheme::Model;
  bool unknownBlocks = true;
  int n[3] = {0, 0, 0};
  std::ptrdiff_t stride[3] = {1, 0, 0};
  Eigen::Vector3d origin{0, 0, 0};
  double size = 1.0;
  std::vector<std::uint8_t> radius;  ///< chessboard distance to the nearest blocking voxel, x fastest

  void buildDistance();
  [[nodiscard]] GridOrigin gridOrigin(const Eigen::Vector3f& o) const;
  /// The traversal of one ray: the hit distance, or +inf. With kDetail, also the hit voxel and
  /// normal into *detail.
  template <bool kDetail>
  float cast(const GridOrigin& org, const Eigen::Vector3f& d, float tNear, float tFar, VoxelHit* detail) const;
  /// The same traversal for up to kLanes rays at once (an origin inside the grid only): the
  /// lanes step in lockstep, each by its own exact rules, so the result equals cast() ray by ray.
  template <bool kNormals>
  void castPacket(const GridOrigin& org, const Eigen::Vector3f* dirs, int count, float tNear, float tFar, float* dist,
                  Eigen::Vector3f* normals) const;
};

// ---------------------------------------------------------------------------------------------
// Chessboard distance transform (two passes, rows at a time).
// ---------------------------------------------------------------------------------------------
void VoxelScene::Impl::buildDistance() {
  const int nx = n[0], ny = n[1], nz = n[2];
  const std::vector<std::uint8_t>& v = model->values();
  radius.resize(v.size());
  if (scheme == ClassScheme::Model) {
    for (std::size_t i = 0; i < v.size(); ++i) radius[i] = v[i] == kHard ? 0 : kFar;
  } else {
    for (std::size_t i = 0; i < v.size(); ++i) {
      radius[i] = (v[i] == kCarvedHard || (unknownBlocks && v[i] == kUnknown)) ? 0 : kFar;
    }
  }
  std::vector<std::uint8_t> acc(static_cast<std::size_t>(nx));
  auto row = [&](int y, int z) { return radius.data() + static_cast<std::size_t>(y) * stride[1] + static_cast<std::size_t>(z) * stride[2]; };
  auto minInto = [&](const std::uint8_t* src) {
    for (int x = 0; x < nx; ++x) acc[x] = std::min(acc[x], src[x]);
  };
  // Folds the neighbour rows' minimum (acc) over x-1..x+1, plus one, into the row.
  auto fold = [&](std::uint8_t* r) {
    if (nx == 1) {
      r[0] = std::min(r[0], satInc(acc[0]));
      return;
    }
    std::uint8_t prev = acc[0];
    for (int x = 0; x < nx; ++x) {
      const std::uint8_t next = x + 1 < nx ? acc[x + 1] : kFar;
      const std::uint8_t m = std::min(prev, std::min(acc[x], next));
      prev = acc[x];
      r[x] = std::min(r[x], satInc(m));
    }
  };
  // Forward: the 9 neighbours in plane z-1, 3 in row (y-1, z), then x-1 by the sweep.
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      std::uint8_t* r = row(y, z);
      std::fill(acc.begin(), acc.end(), kFar);
      bool any = false;
      if (z > 0) {
        for (int dy = -1; dy <= 1; ++dy) {
          if (y + dy >= 0 && y + dy < ny) {
            minInto(row(y + dy, z - 1));
            any = true;
          }
        }
      }
      if (y > 0) {
        minInto(row(y - 1, z));
        any = true;
      }
      if (any) fold(r);
      for (int x = 1; x < nx; ++x) r[x] = std::min(r[x], satInc(r[x - 1]));
    }
  }
  // Backward: the mirror image.
  for (int z = nz - 1; z >= 0; --z) {
    for (int y = ny - 1; y >= 0; --y) {
      std::uint8_t* r = row(y, z);
      std::fill(acc.begin(), acc.end(), kFar);
      bool any = false;
      if (z + 1 < nz) {
        for (int dy = -1; dy <= 1; ++dy) {
          if (y + dy >= 0 && y + dy < ny) {
            minInto(row(y + dy, z + 1));
            any = true;
          }
        }
      }
      if (y + 1 < ny) {
        minInto(row(y + 1, z));
        any = true;
      }
      if (any) fold(r);
      for (int x = nx - 2; x >= 0; --x) r[x] = std::min(r[x], satInc(r[x + 1]));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The traversal.
// ---------------------------------------------------------------------------------------------
GridOrigin VoxelScene::Impl::gridOrigin(const Eigen::Vector3f& o) const {
  GridOrigin g;
  g.inside = true;
  for (int a = 0; a < 3; ++a) {
    g.ol[a] = static_cast<float>((static_cast<double>(o[a]) - origin[a]) / size);
    g.inside = g.inside && g.ol[a] > 0.0f && g.ol[a] < static_cast<float>(n[a]);
  }
  return g;
}

template <bool kDetail>
float VoxelScene::Impl::cast(const GridOrigin& org, const Eigen::Vector3f& d, float tNear, float tFar,
                             VoxelHit* detail) const {
  const float* ol = org.ol;
  if (!(tNear <= tFar)) return kInf;
  float m[3], inv[3], tn[3];
  int step[3], c[3], np[3];
  bool moving = false;
  for (int a = 0; a < 3; ++a) {
    const float da = d[a];
    if (!(std::abs(da) <= std::numeric_limits<float>::max())) return kInf;  // NaN or infinite
    m[a] = da == 0.0f ? kInf : static_cast<float>(size / static_cast<double>(da));
    if (!(std::abs(m[a]) < kInf)) {  // never crosses a plane of this axis
      step[a] = 0;
      inv[a] = 0.0f;
      tn[a] = kInf;
      np[a] = 0;
      const float f = std::floor(ol[a]);
      if (!(f >= 0.0f && f < static_cast<float>(n[a]))) return kInf;  // beside the grid, parallel to it
      c[a] = static_cast<int>(f);
      continue;
    }
    step[a] = da > 0.0f ? 1 : -1;
    inv[a] = 1.0f / m[a];
    moving = true;
  }
  if (!moving) return kInf;  // a zero direction

  float tEntry;       // when the walk entered the current cell
  int lastAxis = -1;  // the axis of that crossing; -1 when the cell holds the origin
  if (org.inside) {
    // Start at the origin, before every crossing at t >= 0 (those at t = 0, of an origin on a
    // lattice plane, are walked in order). Cells left before tNear are skipped in the loop.
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      np[a] = step[a] > 0 ? static_cast<int>(std::ceil(ol[a])) : static_cast<int>(std::floor(ol[a]));
      c[a] = step[a] > 0 ? np[a] - 1 : np[a];
      tn[a] = crossing(np[a], ol[a], m[a]);
    }
    tEntry = 0.0f;
  } else {
    // From outside (or the boundary of) the grid: the ray is in the grid for t in [tIn, tOut).
    float tIn = -kInf, tOut = kInf;
    int eIn = -1;  // the axis whose grid entry is the last crossing before the ray is in the grid
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      const float tLow = crossing(0, ol[a], m[a]), tHigh = crossing(n[a], ol[a], m[a]);
      const float in = step[a] > 0 ? tLow : tHigh;
      if (in >= tIn) tIn = in, eIn = a;  // at a tie the later axis enters last
      tOut = std::min(tOut, step[a] > 0 ? tHigh : tLow);
    }
    // The walk starts in the first cell that is in the grid and left after tNear. When the ray
    // enters the grid after tNear, that is the cell the entry crossing (tIn, eIn) leads into, and
    // crossings at the same time on later axes are still to come; otherwise it is the cell after
    // every crossing up to tNear. Both: every crossing (t, a) with t < t0, or t == t0 and a <= e0.
    const float t0 = std::max(tNear, tIn);
    const int e0 = tIn > tNear ? eIn : 2;
    if (!(t0 < tOut) || t0 > tFar) return kInf;
    float lastT = -kInf;
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      const int s = step[a];
      auto done = [&](int k) {
        const float t = crossing(k, ol[a], m[a]);
        return t < t0 || (t == t0 && a <= e0);
      };
      const float pos = std::min(std::max(ol[a] + t0 * inv[a], -1.0f), static_cast<float>(n[a]) + 1.0f);
      int k = static_cast<int>(std::floor(pos)) + (s > 0 ? 1 : 0);  // an estimate, corrected next
      while (done(k)) k += s;
      while (!done(k - s)) k -= s;
      np[a] = k;
      c[a] = s > 0 ? k - 1 : k;
      tn[a] = crossing(k, ol[a], m[a]);
      const float tl = crossing(k - s, ol[a], m[a]);
      if (tl >= lastT) lastT = tl, lastAxis = a;  // at a tie the later axis was crossed last
    }
    for (int a = 0; a < 3; ++a) {
      if (static_cast<unsigned>(c[a]) >= static_cast<unsigned>(n[a])) return kInf;
    }
    if (lastT < 0.0f) lastAxis = -1;  // the origin lies in the start cell
    tEntry = t0;
  }

  const std::uint8_t* rad = radius.data();
  std::ptrdiff_t idx = c[0] + stride[1] * c[1] + stride[2] * c[2];
  for (;;) {
    const unsigned r = rad[idx];
    if (r <= 1) {
      // The earliest crossing, x before y before z at ties (Amanatides and Woo).
      const int e = tn[0] <= tn[1] ? (tn[0] <= tn[2] ? 0 : 2) : (tn[1] <= tn[2] ? 1 : 2);
      if (r == 0 && tn[e] > tNear) break;  // a blocking cell that the ray is in after tNear
      // One step.
      tEntry = tn[e];
      if (tEntry > tFar) return kInf;
      c[e] += step[e];
      if (static_cast<unsigned>(c[e]) >= static_cast<unsigned>(n[e])) return kInf;
      idx += step[e] * stride[e];
      np[e] += step[e];
      tn[e] = crossing(np[e], ol[e], m[e]);
      lastAxis = e;
      continue;
    }
    // Jump out of the empty cube of cells [c - (r-1), c + (r-1)]: through plane P on each axis.
    const int ri = static_cast<int>(r);
    int P[3];
    float T[3];
    for (int a = 0; a < 3; ++a) {
      P[a] = step[a] > 0 ? c[a] + ri : c[a] - ri + 1;
      T[a] = step[a] == 0 ? kInf : crossing(P[a], ol[a], m[a]);
    }
    const int e = T[0] <= T[1] ? (T[0] <= T[2] ? 0 : 2) : (T[1] <= T[2] ? 1 : 2);
    tEntry = T[e];
    if (tEntry > tFar) return kInf;
    c[e] = step[e] > 0 ? P[e] : P[e] - 1;
    if (static_cast<unsigned>(c[e]) >= static_cast<unsigned>(n[e])) return kInf;
    np[e] = P[e] + step[e];
    tn[e] = crossing(np[e], ol[e], m[e]);
    // The other axes: every crossing that comes before (tEntry, e) in walk order is done.
    for (int a = 0; a < 3; ++a) {
      if (a == e || step[a] == 0) continue;
      const int s = step[a];
      const bool before = a < e;  // at a tie with tEntry, axis a's crossing comes first
      auto done = [&](int k) {
        const float t = crossing(k, ol[a], m[a]);
        return before ? t <= tEntry : t < tEntry;
      };
      // An estimate (truncation of a non-negative number is floor), then the exact correction.
      const float pos = std::min(std::max(ol[a] + tEntry * inv[a], -2.0f), static_cast<float>(n[a]) + 2.0f);
      int k = static_cast<int>(pos + 2.0f) - 2 + (s > 0 ? 1 : 0);
      // Every plane before np[a] is done; P[a] is not (e leaves the cube first, or ties and
      // comes first): the answer lies between them.
      if (s > 0) k = std::min(std::max(k, np[a]), P[a]);
      else k = std::max(std::min(k, np[a]), P[a]);
      while (done(k)) k += s;
      while (k != np[a] && !done(k - s)) k -= s;
      np[a] = k;
      c[a] = s > 0 ? k - 1 : k;
      tn[a] = crossing(k, ol[a], m[a]);
      if (static_cast<unsigned>(c[a]) >= static_cast<unsigned>(n[a])) return kInf;
    }
    idx = c[0] + stride[1] * c[1] + stride[2] * c[2];
    lastAxis = e;
  }
  const float distance = std::max(tEntry, tNear);
  if constexpr (kDetail) {
    detail->hit = true;
    detail->distance = distance;
    detail->voxel = Eigen::Vector3i(c[0], c[1], c[2]);
    if (lastAxis >= 0) {
      detail->normal.setZero();
      detail->normal[lastAxis] = step[lastAxis] > 0 ? -1.0f : 1.0f;
    } else {
      detail->normal = -d;
    }
  }
  return distance;
}

// ---------------------------------------------------------------------------------------------
// The packet traversal: kLanes neighbouring rays in lockstep (GCC/Clang vector extensions, which
// compile to SSE2 on any x86-64 and to NEON on ARM). A single ray's walk is one long chain of
// dependent operations (load the radius, compute the exit, compare, update the cell, load
// again), so one ray at a time leaves most of the core idle; eight rays in vector registers run
// eight chains side by side. Steps and jumps are the same code (a step is a jump out of a cube of
// radius 1, whose planes are the next planes of the walk), and all choices are masks, so a lane
// never waits for a mispredicted branch of another. Every lane does exactly the float operations
// of cast() (IEEE single precision, lane by lane), so the results are identical.
// ---------------------------------------------------------------------------------------------
namespace {

constexpr int kLanes = 8;
typedef float VF __attribute__((vector_size(kLanes * sizeof(float))));
typedef int VI __attribute__((vector_size(kLanes * sizeof(int))));

inline VF splat(float x) { return VF{} + x; }
inline VI splat(int x) { return VI{} + x; }
inline VF toFloat(VI v) { return __builtin_convertvector(v, VF); }
inline VI truncate(VF v) { return __builtin_convertvector(v, VI); }
inline VF select(VI mask, VF a, VF b) { return (VF)(((VI)a & mask) | ((VI)b & ~mask)); }
inline VI select(VI mask, VI a, VI b) { return (a & mask) | (b & ~mask); }
inline VF vmin(VF a, VF b) { return select(a < b, a, b); }
inline VF vmax(VF a, VF b) { return select(a > b, a, b); }
inline bool any(VI mask) {
  int r = 0;
  for (int l = 0; l < kLanes; ++l) r |= mask[l];
  return r != 0;
}
/// crossing() lane by lane.
inline VF crossingV(VI k, VF ol, VF m) { return (toFloat(k) - ol) * m; }

}  // namespace

template <bool kNormals>
void VoxelScene::Impl::castPacket(const GridOrigin& org, const Eigen::Vector3f* dirs, int count, float tNear, float tFar,
                                  float* dist, Eigen::Vector3f* normals) const {
  // Per-lane set-up, exactly as in cast() for an origin inside the grid.
  alignas(32) float mA[3][kLanes], invA[3][kLanes], tnA[3][kLanes];
  alignas(32) int stepA[3][kLanes], cA[3][kLanes], npA[3][kLanes], liveA[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    bool live = l < count && tNear <= tFar;
    bool moving = false;
    for (int a = 0; a < 3; ++a) {
      mA[a][l] = kInf;
      invA[a][l] = 0.0f;
      tnA[a][l] = kInf;
      stepA[a][l] = 0;
      npA[a][l] = 0;
      cA[a][l] = 0;
      if (!live) continue;
      const float da = dirs[l][a];
      if (!(std::abs(da) <= std::numeric_limits<float>::max())) {
        live = false;
        continue;
      }
      const float m = da == 0.0f ? kInf : static_cast<float>(size / static_cast<double>(da));
      if (!(std::abs(m) < kInf)) {
        cA[a][l] = static_cast<int>(std::floor(org.ol[a]));  // inside the grid: 0 < ol < n
        continue;
      }
      const int s = da > 0.0f ? 1 : -1;
      mA[a][l] = m;
      invA[a][l] = 1.0f / m;
      stepA[a][l] = s;
      npA[a][l] = s > 0 ? static_cast<int>(std::ceil(org.ol[a])) : static_cast<int>(std::floor(org.ol[a]));
      cA[a][l] = s > 0 ? npA[a][l] - 1 : npA[a][l];
      tnA[a][l] = crossing(npA[a][l], org.ol[a], m);
      moving = true;
    }
    liveA[l] = live && moving ? -1 : 0;
  }
  VF m[3], inv[3], tn[3], ol[3], lo[3], hi[3];
  VI step[3], c[3], np[3], nV[3], movingA[3], up[3];
  for (int a = 0; a < 3; ++a) {
    std::memcpy(&m[a], mA[a], sizeof(VF));
    std::memcpy(&inv[a], invA[a], sizeof(VF));
    std::memcpy(&tn[a], tnA[a], sizeof(VF));
    std::memcpy(&step[a], stepA[a], sizeof(VI));
    std::memcpy(&c[a], cA[a], sizeof(VI));
    std::memcpy(&np[a], npA[a], sizeof(VI));
    ol[a] = splat(org.ol[a]);
    nV[a] = splat(n[a]);
    lo[a] = splat(-2.0f);
    hi[a] = splat(static_cast<float>(n[a]) + 2.0f);
    movingA[a] = step[a] != 0;
    up[a] = step[a] > 0;
  }
  VI active;
  std::memcpy(&active, liveA, sizeof(VI));
  const VF tNearV = splat(tNear), tFarV = splat(tFar), inf = splat(kInf);
  const VI zero = splat(0), one = splat(1);
  const VI sy = splat(static_cast<int>(stride[1])), sz = splat(static_cast<int>(stride[2]));
  VF tEntry = splat(0.0f), result = inf;
  VI lastAxis = splat(-1);
  const std::uint8_t* rad = radius.data();

  while (any(active)) {
    const VI idx = c[0] + c[1] * sy + c[2] * sz;
    VI r;
    for (int l = 0; l < kLanes; ++l) r[l] = active[l] ? rad[idx[l]] : 1;
    // A blocking cell that the ray is in after tNear: the hit.
    const VI hit = active & (r == zero) & (vmin(vmin(tn[0], tn[1]), tn[2]) > tNearV);
    if (any(hit)) {
      result = select(hit, vmax(tEntry, tNearV), result);
      if constexpr (kNormals) {
        for (int l = 0; l < kLanes; ++l) {
          if (!hit[l]) continue;
          const int e = lastAxis[l];
          Eigen::Vector3f nrm = -dirs[l];
          if (e >= 0) {
            nrm.setZero();
            nrm[e] = step[e][l] > 0 ? -1.0f : 1.0f;
          }
          normals[l] = nrm;
        }
      }
      active &= ~hit;
    }
    // Jump out of the cube of radius R (1: a single step; also for blocking cells left before tNear).
    const VI R = select(r == zero, one, r);
    VI P[3];
    VF T[3];
    for (int a = 0; a < 3; ++a) {
      P[a] = select(up[a], c[a] + R, c[a] - R + one);
      T[a] = select(movingA[a], crossingV(P[a], ol[a], m[a]), inf);
    }
    const VI ex = (T[0] <= T[1]) & (T[0] <= T[2]);
    const VI ey = ~ex & (T[1] <= T[2]);
    const VI ez = ~(ex | ey);
    const VI eAxis[3] = {ex, ey, ez};
    const VF tE = select(ex, T[0], select(ey, T[1], T[2]));
    active &= ~(tE > tFarV);
    for (int a = 0; a < 3; ++a) {
      const VI isExit = active & eAxis[a];
      const VI mv = active & movingA[a] & ~eAxis[a];
      VI k = np[a];
      if (any(mv)) {
        // Every crossing before (tE, e) in walk order is done; x before y before z at ties.
        const VI before = a == 0 ? ~ex : (a == 1 ? ez : zero);
        const VF pos = vmin(vmax(ol[a] + tE * inv[a], lo[a]), hi[a]);
        VI est = truncate(pos + splat(2.0f)) - splat(2) - up[a];  // - (-1) = + 1 when moving up
        est = select(up[a], select(est > P[a], P[a], est), select(est < P[a], P[a], est));
        est = select(up[a], select(est < np[a], np[a], est), select(est > np[a], np[a], est));
        k = select(mv, est, np[a]);
        for (;;) {  // forward while done
          const VF t = crossingV(k, ol[a], m[a]);
          const VI adv = mv & ((t < tE) | (before & (t == tE)));
          if (!any(adv)) break;
          k += adv & step[a];
        }
        for (;;) {  // backward while the previous plane is not done
          const VF t = crossingV(k - step[a], ol[a], m[a]);
          const VI back = mv & (k != np[a]) & ~((t < tE) | (before & (t == tE)));
          if (!any(back)) break;
          k -= back & step[a];
        }
      }
      const VI cExit = select(up[a], P[a], P[a] - one), npExit = P[a] + step[a];
      c[a] = select(isExit, cExit, select(mv, select(up[a], k - one, k), c[a]));
      np[a] = select(isExit, npExit, select(mv, k, np[a]));
      tn[a] = select(movingA[a], crossingV(np[a], ol[a], m[a]), inf);
      active &= ~((c[a] < zero) | (c[a] >= nV[a]));
    }
    tEntry = select(active, tE, tEntry);
    lastAxis = select(active, select(ex, zero, select(ey, one, splat(2))), lastAxis);
  }
  for (int l = 0; l < count; ++l) {
    dist[l] = result[l];
    if constexpr (kNormals) {
      if (!(result[l] < kInf)) normals[l] = Eigen::Vector3f::Zero();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The class.
// ---------------------------------------------------------------------------------------------
VoxelScene::VoxelScene(std::shared_ptr<const VoxelModel> model, ClassScheme scheme, bool unknownBlocks)
    : impl_(std::make_unique<Impl>()) {
  if (!model) throw std::invalid_argument("VoxelScene: the model is null");
  if (model->empty()) throw std::invalid_argument("VoxelScene: the model is empty");
  const GridGeometry& g = model->geometry();
  g.validate("VoxelScene");
  impl_->model = std::move(model);
  impl_->scheme = scheme;
  impl_->unknownBlocks = unknownBlocks;
  for (int a = 0; a < 3; ++a) impl_->n[a] = g.dims[a];
  impl_->stride[0] = 1;
  impl_->stride[1] = g.dims.x();
  impl_->stride[2] = static_cast<std::ptrdiff_t>(g.dims.x()) * g.dims.y();
  impl_->origin = g.origin;
  impl_->size = g.voxelSize;
  impl_->buildDistance();
}

VoxelScene::~VoxelScene() = default;

const VoxelModel& VoxelScene::model() const { return *impl_->model; }

std::uint8_t VoxelScene::emptyRadius(int x, int y, int z) const {
  if (!impl_->model->geometry().contains(x, y, z)) {
    throw std::out_of_range("VoxelScene::emptyRadius: voxel outside the grid");
  }
  return impl_->radius[impl_->model->geometry().index(x, y, z)];
}

Eigen::AlignedBox3f VoxelScene::bounds() const {
  const GridGeometry& g = impl_->model->geometry();
  return {g.minCorner().cast<float>(), g.maxCorner().cast<float>()};
}

VoxelHit VoxelScene::castRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tNear,
                             float tFar) const {
  if (!(tNear >= 0.0f)) throw std::invalid_argument("VoxelScene: tNear must be >= 0");
  if (!origin.allFinite()) throw std::invalid_argument("VoxelScene: the ray origin is not finite");
  VoxelHit hit;
  (void)impl_->cast<true>(impl_->gridOrigin(origin), direction, tNear, tFar, &hit);
  return hit;
}

void VoxelScene::intersect(const RayBatch& rays, RayHits& hits, bool wantNormals, int threads) const {
  if (rays.count > 0 && rays.directions == nullptr) throw std::invalid_argument("VoxelScene: the batch has no directions");
  if (!(rays.tNear >= 0.0f)) throw std::invalid_argument("VoxelScene: tNear must be >= 0");
  if (std::isnan(rays.tFar)) throw std::invalid_argument("VoxelScene: tFar is NaN");
  if (!rays.origin.allFinite()) throw std::invalid_argument("VoxelScene: the ray origin is not finite");
  hits.distance.resize(rays.count);
  if (wantNormals) hits.normal.resize(rays.count);
  else hits.normal.clear();
  const Impl& s = *impl_;
  const GridOrigin org = s.gridOrigin(rays.origin);
  detail::parallelChunks(rays.count, 1024, threads, [&](std::size_t begin, std::size_t end) {
    if (org.inside) {  // packets of neighbouring rays; chunks are multiples of kLanes
      for (std::size_t i = begin; i < end; i += kLanes) {
        const int lanes = static_cast<int>(std::min<std::size_t>(kLanes, end - i));
        if (wantNormals) {
          s.castPacket<true>(org, rays.directions + i, lanes, rays.tNear, rays.tFar, hits.distance.data() + i, hits.normal.data() + i);
        } else {
          s.castPacket<false>(org, rays.directions + i, lanes, rays.tNear, rays.tFar, hits.distance.data() + i, nullptr);
        }
      }
    } else if (wantNormals) {
      for (std::size_t i = begin; i < end; ++i) {
        VoxelHit h;
        hits.distance[i] = s.cast<true>(org, rays.directions[i], rays.tNear, rays.tFar, &h);
        hits.normal[i] = h.normal;
      }
    } else {
      for (std::size_t i = begin; i < end; ++i) {
        hits.distance[i] = s.cast<false>(org, rays.directions[i], rays.tNear, rays.tFar, nullptr);
      }
    }
  });
}

}  // namespace voxnav

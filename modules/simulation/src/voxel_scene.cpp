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
// estimate of the position and corrected by comparing crossing times, which are monotone in k
// (the corrections almost never run, so their branches are predicted). The result is therefore
// identical to the cell-by-cell walk, not an approximation of it (the tests compare against such
// a walk on random worlds, bit for bit). Cells with r = 1 (next to a surface) take an ordinary
// single step. A ray whose origin is inside the grid starts at the origin; cells it leaves before
// tNear are walked (or jumped) through but cannot be hit.
//
// From a hall of the apartment, a beam takes on average about 3 jumps and 1.7 single steps
// (counted once with an instrumented build). What limits the rate then is the latency of the chain from one radius load to
// the next (crossing times, the earliest, the position estimate, the cell, its index), some
// 50 cycles per jump by a count of its dependent instructions, so the code keeps that chain short: the per-axis state stays in registers
// (AxisWalk, constant indices after inlining), the exit axis is chosen with selects rather than
// a three-way branch. Tried and measured no faster on this machine: eight-lane SIMD packets of
// neighbouring rays (lanes wait for the longest walk, gathers are scalar without AVX2), several
// rays interleaved on one thread (the bookkeeping costs more than the overlap gains), and
// per-octant "corner cube" radii (8 bytes per voxel for 13 % fewer iterations, lost to cache
// misses).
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

#include <voxnav/simulation/voxel_scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <voxnav/core/parallel.h>

namespace voxnav {

namespace {

constexpr float kNoHit = std::numeric_limits<float>::infinity();
constexpr std::uint8_t kFar = 255;

inline std::uint8_t satInc(std::uint8_t a) { return static_cast<std::uint8_t>(a + (a != kFar)); }

/// Crossing time of lattice plane k on an axis (voxel_scene.h); the one formula everything uses.
inline float crossing(int k, float ol, float m) { return (static_cast<float>(k) - ol) * m; }

/// The earliest of three crossing times, x before y before z at ties.
inline int argmin3(float tx, float ty, float tz) {
  const int xy = ty < tx ? 1 : 0;
  return tz < std::min(tx, ty) ? 2 : xy;
}

/// The walk's state on one axis.
struct AxisWalk {
  int c = 0;        ///< the cell index
  int np = 0;       ///< the next plane to cross
  int step = 0;     ///< +1, -1, or 0 for an axis that is never crossed
  float tn = kNoHit;  ///< crossing time of np
  float ol = 0, m = kNoHit, inv = 0;
  int n = 0;
};

/// One step on axis E; false when it leaves the grid.
template <int E>
inline bool stepAxis(AxisWalk (&w)[3], std::ptrdiff_t& idx, std::ptrdiff_t stride) {
  AxisWalk& x = w[E];
  x.c += x.step;
  idx += x.step * stride;
  x.np += x.step;
  x.tn = crossing(x.np, x.ol, x.m);
  return static_cast<unsigned>(x.c) < static_cast<unsigned>(x.n);
}

/// Axis a after the jump's exit event (t, e) through plane P[e]: the exit axis crosses P, the
/// others catch up with every crossing that comes before (t, e). Branch-free but for the rare
/// corrections.
inline void jumpAxis(AxisWalk& w, int a, int e, int P, float t) {
  if (w.step == 0) return;
  const int s = w.step;
  const bool before = a < e;
  auto done = [&](float tk) { return tk < t || (before && tk == t); };
  // t lies within the jump's cube, so the position is within 256 voxels of the grid.
  int k = static_cast<int>(w.ol + t * w.inv) + (s > 0 ? 1 : 0);
  k = s > 0 ? std::min(std::max(k, w.np), P) : std::max(std::min(k, w.np), P);
  while (k != w.np && !done(crossing(k - s, w.ol, w.m))) k -= s;
  float tk = crossing(k, w.ol, w.m);
  while (done(tk)) {
    k += s;
    tk = crossing(k, w.ol, w.m);
  }
  const bool exit = a == e;
  const int ke = P + s;
  const float te = crossing(ke, w.ol, w.m);
  k = exit ? ke : k;
  tk = exit ? te : tk;
  w.np = k;
  w.c = s > 0 ? k - 1 : k;
  w.tn = tk;
}

}  // namespace

/// The ray origin in grid units, shared by a batch: o' = (o - g) / s, and whether it lies strictly
/// inside the grid (0 < o'_a < n_a), where the walk can start at the origin itself.
struct GridOrigin {
  float ol[3] = {0, 0, 0};
  int below[3] = {0, 0, 0};  ///< floor(o'): the first plane a ray moving down crosses (at t >= 0)
  int above[3] = {0, 0, 0};  ///< ceil(o'): the first plane a ray moving up crosses (at t >= 0)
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
  /// The traversal of one ray: the hit distance, or +inf. With kDetail, also the normal into
  /// *normal and, when voxel is not null, the hit voxel into *voxel (both untouched without a hit).
  template <bool kDetail>
  float cast(const GridOrigin& org, const Eigen::Vector3f& d, float tNear, float tFar, Eigen::Vector3f* normal,
             Eigen::Vector3i* voxel) const;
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
      radius[i] = (v[i] == kCarvedHard || v[i] == kInferredHard || (unknownBlocks && v[i] == kUnknown)) ? 0 : kFar;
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
    if (g.inside) {
      g.below[a] = static_cast<int>(std::floor(g.ol[a]));
      g.above[a] = static_cast<int>(std::ceil(g.ol[a]));
    }
  }
  return g;
}

template <bool kDetail>
float VoxelScene::Impl::cast(const GridOrigin& org, const Eigen::Vector3f& d, float tNear, float tFar,
                             Eigen::Vector3f* normal, Eigen::Vector3i* voxel) const {
  const float* ol = org.ol;
  if (!(tNear <= tFar)) return kNoHit;
  float m[3], inv[3], tn[3];
  int step[3], c[3], np[3];
  bool moving = false;
  for (int a = 0; a < 3; ++a) {
    const float da = d[a];
    if (!(std::abs(da) <= std::numeric_limits<float>::max())) return kNoHit;  // NaN or infinite
    m[a] = da == 0.0f ? kNoHit : static_cast<float>(size / static_cast<double>(da));
    if (!(std::abs(m[a]) < kNoHit)) {  // never crosses a plane of this axis
      step[a] = 0;
      inv[a] = 0.0f;
      tn[a] = kNoHit;
      np[a] = 0;
      const float f = std::floor(ol[a]);
      if (!(f >= 0.0f && f < static_cast<float>(n[a]))) return kNoHit;  // beside the grid, parallel to it
      c[a] = static_cast<int>(f);
      continue;
    }
    step[a] = da > 0.0f ? 1 : -1;
    inv[a] = 1.0f / m[a];
    moving = true;
  }
  if (!moving) return kNoHit;  // a zero direction

  float tEntry;       // when the walk entered the current cell
  int lastAxis = -1;  // the axis of that crossing; -1 when the cell holds the origin
  if (org.inside) {
    // Start at the origin, before every crossing at t >= 0 (those at t = 0, of an origin on a
    // lattice plane, are walked in order). Cells left before tNear are skipped in the loop.
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      np[a] = step[a] > 0 ? org.above[a] : org.below[a];
      c[a] = step[a] > 0 ? np[a] - 1 : np[a];
      tn[a] = crossing(np[a], ol[a], m[a]);
    }
    tEntry = 0.0f;
  } else {
    // From outside (or the boundary of) the grid: the ray is in the grid for t in [tIn, tOut).
    float tIn = -kNoHit, tOut = kNoHit;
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
    if (!(t0 < tOut) || t0 > tFar) return kNoHit;
    float lastT = -kNoHit;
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
      if (static_cast<unsigned>(c[a]) >= static_cast<unsigned>(n[a])) return kNoHit;
    }
    if (lastT < 0.0f) lastAxis = -1;  // the origin lies in the start cell
    tEntry = t0;
  }

  AxisWalk w[3];
  for (int a = 0; a < 3; ++a) {
    w[a].c = c[a];
    w[a].np = np[a];
    w[a].step = step[a];
    w[a].tn = tn[a];
    w[a].ol = ol[a];
    w[a].m = m[a];
    w[a].inv = inv[a];
    w[a].n = n[a];
  }
  const std::uint8_t* rad = radius.data();
  const std::ptrdiff_t sy = stride[1], sz = stride[2];
  std::ptrdiff_t idx = w[0].c + sy * w[1].c + sz * w[2].c;
  for (;;) {
    const int r = rad[idx];
    if (r <= 1) {
      // One Amanatides-Woo step: the earliest crossing, x before y before z at ties.
      const int e = argmin3(w[0].tn, w[1].tn, w[2].tn);
      const float te = std::min(std::min(w[0].tn, w[1].tn), w[2].tn);
      if (r == 0 && te > tNear) break;  // a blocking cell that the ray is in after tNear
      tEntry = te;
      if (te > tFar) return kNoHit;
      const bool inside = e == 0 ? stepAxis<0>(w, idx, 1) : (e == 1 ? stepAxis<1>(w, idx, sy) : stepAxis<2>(w, idx, sz));
      if (!inside) return kNoHit;
      lastAxis = e;
      continue;
    }
    // Jump out of the empty cube of cells [c - (r-1), c + (r-1)]: through plane P on each axis.
    int P[3];
    float T[3];
    for (int a = 0; a < 3; ++a) {
      P[a] = w[a].step > 0 ? w[a].c + r : w[a].c - r + 1;
      T[a] = w[a].step == 0 ? kNoHit : crossing(P[a], w[a].ol, w[a].m);
    }
    const int e = argmin3(T[0], T[1], T[2]);
    tEntry = std::min(std::min(T[0], T[1]), T[2]);
    if (tEntry > tFar) return kNoHit;
    jumpAxis(w[0], 0, e, P[0], tEntry);
    jumpAxis(w[1], 1, e, P[1], tEntry);
    jumpAxis(w[2], 2, e, P[2], tEntry);
    const bool inside = (static_cast<unsigned>(w[0].c) < static_cast<unsigned>(w[0].n)) &
                        (static_cast<unsigned>(w[1].c) < static_cast<unsigned>(w[1].n)) &
                        (static_cast<unsigned>(w[2].c) < static_cast<unsigned>(w[2].n));
    if (!inside) return kNoHit;
    idx = w[0].c + sy * w[1].c + sz * w[2].c;
    lastAxis = e;
  }
  const float distance = std::max(tEntry, tNear);
  if constexpr (kDetail) {
    if (voxel) *voxel = Eigen::Vector3i(w[0].c, w[1].c, w[2].c);
    if (lastAxis >= 0) {
      // step[], not w[]: a variable index into w would keep the walk's state out of registers.
      Eigen::Vector3f nrm = Eigen::Vector3f::Zero();
      nrm[lastAxis] = step[lastAxis] > 0 ? -1.0f : 1.0f;
      *normal = nrm;
    } else {
      *normal = -d;
    }
  }
  return distance;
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
  hit.distance = impl_->cast<true>(impl_->gridOrigin(origin), direction, tNear, tFar, &hit.normal, &hit.voxel);
  hit.hit = hit.distance < kNoHit;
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
  const Eigen::Vector3f* dirs = rays.directions;
  float* distance = hits.distance.data();
  Eigen::Vector3f* normal = wantNormals ? hits.normal.data() : nullptr;
  const float tNear = rays.tNear, tFar = rays.tFar;
  detail::parallelChunks(rays.count, 1024, threads, [=, &s, &org](std::size_t begin, std::size_t end) {
    if (normal) {
      for (std::size_t i = begin; i < end; ++i) {
        Eigen::Vector3f n = Eigen::Vector3f::Zero();
        distance[i] = s.cast<true>(org, dirs[i], tNear, tFar, &n, nullptr);
        normal[i] = n;
      }
    } else {
      for (std::size_t i = begin; i < end; ++i) distance[i] = s.cast<false>(org, dirs[i], tNear, tFar, nullptr, nullptr);
    }
  });
}

}  // namespace voxnav

#pragma once
// The beam walk shared by the carving paths (internal to the carving module): Amanatides and
// Woo's traversal of a segment through the grid, bounded by construction (three_class_carver.cpp
// explains it), the segment's clipping to the grid, the return's nudge into its surface, and the
// voxel updates that commute (hard wins over transparent, in any order and on any thread).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav::detail {

constexpr double kAxisDone = std::numeric_limits<double>::infinity();  ///< t of an axis that steps no more

/// Raises a voxel to transparent unless it is already transparent or hard.
inline void markTransparent(std::uint8_t* cell) {
  if (__atomic_load_n(cell, __ATOMIC_RELAXED) != kUnknown) return;
  std::uint8_t expected = kUnknown;
  __atomic_compare_exchange_n(cell, &expected, kTransparent, false, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
}

/// Hard is the largest value: a plain store can never lower a voxel.
inline void markHard(std::uint8_t* cell) { __atomic_store_n(cell, kCarvedHard, __ATOMIC_RELAXED); }

/// The grid as seen by a walk: dims and strides.
struct WalkGrid {
  int n[3];
  std::ptrdiff_t stride[3];
  explicit WalkGrid(const GridGeometry& g)
      : n{g.dims.x(), g.dims.y(), g.dims.z()},
        stride{1, static_cast<std::ptrdiff_t>(g.dims.x()),
               static_cast<std::ptrdiff_t>(g.dims.x()) * static_cast<std::ptrdiff_t>(g.dims.y())} {}
};

/// The state of one walk: the current cell (linear index), the parameters of the next boundary
/// crossing per axis, the steps left per axis and in all.
struct Walk {
  std::ptrdiff_t idx = 0;
  double tx = 0, ty = 0, tz = 0;     // t of the next crossing per axis (infinity: axis done)
  double dtx = 0, dty = 0, dtz = 0;  // t between crossings
  std::ptrdiff_t mx = 0, my = 0, mz = 0;  // index change of a step per axis
  int rx = 0, ry = 0, rz = 0;        // steps left per axis
  std::size_t steps = 0;             // steps left in all
  std::ptrdiff_t endIdx = 0;         // the last cell (linear index)
  bool endInside = false;            // the segment's end lies in the last cell
};

/// Sets up the walk of segment a -> b (voxel units) through the grid; false when it misses the grid.
inline bool startWalk(const WalkGrid& g, const double a[3], const double b[3], Walk& w) {
  double d[3];
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    d[k] = b[k] - a[k];
    if (d[k] == 0.0) {
      if (!(a[k] >= 0.0 && a[k] < static_cast<double>(g.n[k]))) return false;
      continue;
    }
    double ta = (0.0 - a[k]) / d[k], tb = (static_cast<double>(g.n[k]) - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return false;  // also false for NaN input
  // The end cell: the one holding b when b lies in the grid (a return), else the exit cell.
  bool endInside = t1 == 1.0;
  for (int k = 0; k < 3 && endInside; ++k) endInside = b[k] >= 0.0 && std::floor(b[k]) < static_cast<double>(g.n[k]);
  double tMax[3], tDelta[3];
  int rem[3];
  std::ptrdiff_t move[3];
  w.idx = 0;
  w.endIdx = 0;
  w.steps = 0;
  for (int k = 0; k < 3; ++k) {
    const int c = std::clamp(static_cast<int>(std::floor(a[k] + t0 * d[k])), 0, g.n[k] - 1);
    const int e = endInside ? static_cast<int>(std::floor(b[k]))
                            : std::clamp(static_cast<int>(std::floor(a[k] + t1 * d[k])), 0, g.n[k] - 1);
    w.idx += static_cast<std::ptrdiff_t>(c) * g.stride[k];
    w.endIdx += static_cast<std::ptrdiff_t>(e) * g.stride[k];
    const int diff = e - c;
    const int step = (diff > 0) - (diff < 0);
    rem[k] = std::abs(diff);
    move[k] = step * g.stride[k];
    w.steps += static_cast<std::size_t>(rem[k]);
    if (step == 0) {
      tMax[k] = kAxisDone;
      tDelta[k] = 0.0;
    } else if ((step > 0) == (d[k] > 0.0) && d[k] != 0.0) {
      const double boundary = static_cast<double>(step > 0 ? c + 1 : c);
      tMax[k] = (boundary - a[k]) / d[k];
      tDelta[k] = static_cast<double>(step) / d[k];
    } else {
      // Rounding put the end cell on the other side of a face the segment runs along: step at once.
      tMax[k] = t0;
      tDelta[k] = 0.0;
    }
  }
  w.tx = tMax[0]; w.ty = tMax[1]; w.tz = tMax[2];
  w.dtx = tDelta[0]; w.dty = tDelta[1]; w.dtz = tDelta[2];
  w.mx = move[0]; w.my = move[1]; w.mz = move[2];
  w.rx = rem[0]; w.ry = rem[1]; w.rz = rem[2];
  w.endInside = endInside;
  return true;
}

/// One step of a walk (precondition: w.steps > 0). Branch-free: which axis steps depends on the
/// data and would be mispredicted about every other step, costing more than the rest of the step.
/// Each axis's update is selected arithmetically; an axis whose end is reached gets t = infinity.
inline void stepWalk(Walk& w) {
  const bool sx = w.tx <= w.ty && w.tx <= w.tz;
  const bool sy = !sx && w.ty <= w.tz;
  const bool sz = !sx && !sy;
  w.idx += (sx ? w.mx : 0) + (sy ? w.my : 0) + (sz ? w.mz : 0);
  w.rx -= sx;
  w.ry -= sy;
  w.rz -= sz;
  w.tx = w.rx == 0 ? kAxisDone : w.tx + (sx ? w.dtx : 0.0);
  w.ty = w.ry == 0 ? kAxisDone : w.ty + (sy ? w.dty : 0.0);
  w.tz = w.rz == 0 ? kAxisDone : w.tz + (sz ? w.dtz : 0.0);
  --w.steps;
}

/// Walks the segment a -> b (voxel units) through the grid, calling cross(index) for every cell
/// before the last one and last(index, endInside) for the last; returns the number of cells
/// visited (0 when the segment misses the grid). endInside: b itself lies in the last cell.
template <class Cross, class Last>
std::size_t walkSegment(const WalkGrid& g, const double a[3], const double b[3], Cross&& cross, Last&& last) {
  Walk w;
  if (!startWalk(g, a, b, w)) return 0;
  const std::size_t visited = w.steps + 1;
  while (w.steps > 0) {
    cross(static_cast<std::size_t>(w.idx));
    stepWalk(w);
  }
  last(static_cast<std::size_t>(w.idx), w.endInside);
  return visited;
}

/// BeamExtent::ToFirstSurface: does the walk's cell `idx` end the beam? A hard voxel (every scan's
/// returns are marked before any beam is walked) does, except the walk's first cell (the scanner's
/// own voxel, which a mount or an operator may fill). The one rule of carveScan and of the beam
/// maps built from a model so carved.
inline bool endsBeam(const std::uint8_t* cells, std::size_t idx, bool first) {
  return !first && __atomic_load_n(cells + idx, __ATOMIC_RELAXED) == kCarvedHard;
}

/// walkSegment for beams that may stop early (BeamExtent::ToFirstSurface): cross(index, first)
/// returns false to end the walk there (first: the walk's first cell), and then last() is not called.
/// Returns the number of cells visited; `stopped` tells whether cross ended it, `endInside` whether
/// b lies in the grid (as last() would have been told).
template <class Cross, class Last>
std::size_t walkSegmentUntil(const WalkGrid& g, const double a[3], const double b[3], Cross&& cross, Last&& last,
                             bool& stopped, bool& endInside) {
  stopped = false;
  endInside = false;
  Walk w;
  if (!startWalk(g, a, b, w)) return 0;
  endInside = w.endInside;
  std::size_t visited = 0;
  while (w.steps > 0) {
    ++visited;
    if (!cross(static_cast<std::size_t>(w.idx), visited == 1)) {
      stopped = true;
      return visited;
    }
    stepWalk(w);
  }
  last(static_cast<std::size_t>(w.idx), w.endInside);
  return visited + 1;
}

inline void toVoxelUnits(const GridGeometry& g, const Eigen::Vector3d& p, double out[3]) {
  const double inv = 1.0 / g.voxelSize;
  for (int k = 0; k < 3; ++k) out[k] = (p[k] - g.origin[k]) * inv;
}

/// A return lies on the surface that reflected it, often exactly on a voxel face (a floor at a
/// multiple of the voxel size). The solid is behind the surface along the beam, so the end point is
/// moved 1/1000 of a voxel further along the beam: a return on a face then lands in the voxel behind
/// the face, not in the empty one in front of it. Returns the nudged segment's length (voxels,
/// up to rounding: the length before plus the nudge; 0 for a return at the scanner).
inline double nudgeIntoSurface(const double a[3], double b[3]) {
  constexpr double kNudge = 1e-3;  // voxels
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(len > 0.0)) return 0.0;
  for (int k = 0; k < 3; ++k) b[k] += d[k] / len * kNudge;
  return len + kNudge;
}

}  // namespace voxnav::detail

// ThreeClassCarver: scans into unknown / transparent / hard voxels (the paper's section 4).
//
// What: "the voxels [a beam] traverses are transparent, the voxel where it ends is hard, and all
// voxels never reached stay unknown". A model starts all unknown (0); each beam raises the voxels
// it crosses to transparent (1) and its end voxel to hard (2). A voxel's value is the maximum of
// what every beam says of it, so the result is independent of the order of beams and scans.
//
// How: each beam is a segment from the scanner to its end point, brought into voxel units
// u = (p - origin) / size and clipped to the grid box [0, dims] (slab test), so scanners outside
// the grid and end points beyond it are handled the same way. The walk is Amanatides and Woo's:
// per axis the parameter t at which the segment crosses the next cell boundary, stepping the axis
// with the smallest one (x before y before z at ties). It is bounded by construction: the start
// cell (where the clipped segment enters) and the end cell (floor of the end point, or of the exit
// point) are computed first, the walk takes exactly |dx| + |dy| + |dz| steps between them, and an
// axis that has reached its end coordinate is not stepped again. Floating-point rounding can
// therefore never make a walk miss its end voxel or run past it, which a walk that tests "has t
// passed 1?" can (a beam ending exactly on a cell face). The cells before the end cell become
// transparent; the end cell becomes hard when the end point lies inside the grid (a return), and
// transparent when the segment was cut at the grid's boundary or is a miss carved to the maximum
// range.
//
// Threads take chunks of beams (core/parallel.h). Writes are relaxed atomic byte operations:
// "transparent" is a compare-and-swap from unknown (a plain load first, so the common case of an
// already carved voxel is one read), "hard" is a store of the maximum value. Both commute with
// each other, so any interleaving gives the same grid: the result is identical for every thread
// count (the tests check bit equality).
//
// The step itself is written without data-dependent branches on which axis steps (the choice
// flips unpredictably; writing it as selects halved the time per step on this machine, even
// though GCC keeps a few well-predicted branches). Tried and measured slower here: t as 64-bit
// fixed point (integer compares instead of floating-point ones: 18 % slower), and four walks
// interleaved per thread to overlap their dependency chains (3x slower: the lanes' state spills to
// the stack and the per-lane "done?" tests mispredict), and two passes per scan (all walks marking
// transparent with plain stores, then all end voxels hard) instead of the compare-and-swap (12 %
// slower: every return is converted twice). Also tried, exact and measured slower: known-space
// skipping (2026-12-18). A chessboard distance to the nearest unknown voxel, built before each
// scan and again after a sparse pass over every 16th beam, let a walk jump out of cubes of known
// cells and restore the step-by-step walk's state exactly. It passed the brute-force reference
// bit for bit. At 0.1 degrees it skipped 72 % of the cells with 5.7 jumps per beam, yet took
// 8.6 s against 6.9 s for the seven terrestrial scans on 2 threads (its walk took each crossing
// time from t = (plane - a) / d, the next one computed ahead; alone, that walk ran as fast as the
// running sum kept here: 6.92 against 6.75 s in alternating runs). A jump costs about five
// steps, and most of the cells left to visit lie near surfaces, where the unknown inside a wall
// keeps the cubes small. At 0.5 degrees the two distance fields per scan alone cost more than
// the whole walk.
//
// Cost: O(sum over beams of the voxels they cross), about range / voxel size * 1.5 steps per beam,
// a few nanoseconds each; no memory beyond the grid (1 byte per voxel). OctoMap instead collects
// each scan's free and occupied keys in hash sets and updates an octree with log-odds, which costs
// a hash insertion per crossed cell (bench/bench_carving.cpp measures the two side by side).
//
// References: J. Amanatides and A. Woo, "A fast voxel traversal algorithm for ray tracing",
// Eurographics 1987. B. Gorte, S. Zlatanova, F. Fadli, "Navigation in indoor voxel models", ISPRS
// Annals IV-2/W5, 2019 (section 4). A. Hornung et al., "OctoMap: an efficient probabilistic 3D
// mapping framework based on octrees", Autonomous Robots 34, 2013.

#include <voxnav/carving/three_class_carver.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <voxnav/core/parallel.h>

#include "beam_walk.h"

namespace voxnav {

using namespace detail;

ClassCounts countClasses(const VoxelModel& carved) {
  ClassCounts c;
  std::size_t n[5] = {0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < carved.size(); ++i) {
    const std::uint8_t v = carved[i];
    if (v <= kInferredHard) ++n[v];
  }
  c.unknown = n[kUnknown];
  c.transparent = n[kTransparent];
  c.hard = n[kCarvedHard];
  c.inferredTransparent = n[kInferredTransparent];
  c.inferredHard = n[kInferredHard];
  return c;
}

void markReturns(const ScanCloud& scan, VoxelModel& carved, int threads) {
  if (carved.empty()) throw std::invalid_argument("markReturns: the carved model is empty");
  const GridGeometry& geom = carved.geometry();
  const WalkGrid g(geom);
  std::uint8_t* data = carved.data();
  double origin[3];
  toVoxelUnits(geom, scan.pose.position, origin);
  detail::parallelChunks(scan.points.size(), 4096, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      double b[3];
      toVoxelUnits(geom, scan.points[i].cast<double>(), b);
      nudgeIntoSurface(origin, b);
      Walk w;  // the walk's own end cell, so that the two can never disagree
      if (startWalk(g, origin, b, w) && w.endInside) markHard(data + w.endIdx);
    }
  });
}

void carveScan(const ScanCloud& scan, VoxelModel& carved, MissPolicy policy, double maxRange, int threads,
               CarvingStats& stats, BeamExtent extent) {
  if (carved.empty()) throw std::invalid_argument("carveScan: the carved model is empty");
  if (policy == MissPolicy::CarveToMaxRange && !scan.misses.empty() && !(maxRange > 0.0)) {
    throw std::invalid_argument("carveScan: scan '" + scan.name +
                                "' has beams without a return to carve but no maximum range");
  }
  const auto start = std::chrono::steady_clock::now();
  const GridGeometry& geom = carved.geometry();
  const WalkGrid g(geom);
  std::uint8_t* data = carved.data();
  double origin[3];
  toVoxelUnits(geom, scan.pose.position, origin);
  std::atomic<std::size_t> outside{0}, visited{0}, stopped{0};
  constexpr std::size_t kChunk = 4096;
  const bool toSurface = extent == BeamExtent::ToFirstSurface;
  auto crossUntilHard = [data](std::size_t idx, bool first) {  // ToFirstSurface (endsBeam)
    if (endsBeam(data, idx, first)) return false;
    markTransparent(data + idx);
    return true;
  };

  detail::parallelChunks(scan.points.size(), kChunk, threads, [&](std::size_t begin, std::size_t end) {
    std::size_t localOutside = 0, localVisited = 0, localStopped = 0;
    for (std::size_t i = begin; i < end; ++i) {
      double b[3];
      toVoxelUnits(geom, scan.points[i].cast<double>(), b);
      nudgeIntoSurface(origin, b);
      bool hit = false;
      auto last = [&](std::size_t idx, bool endInside) {
        if (endInside) {
          markHard(data + idx);
          hit = true;
        } else {
          markTransparent(data + idx);
        }
      };
      if (toSurface) {
        bool wasStopped = false, endInside = false;
        localVisited += walkSegmentUntil(g, origin, b, crossUntilHard, last, wasStopped, endInside);
        localStopped += wasStopped ? 1 : 0;
        hit = endInside;  // a stopped return's end voxel is hard already (markReturns)
      } else {
        localVisited += walkSegment(g, origin, b, [&](std::size_t idx) { markTransparent(data + idx); }, last);
      }
      localOutside += hit ? 0 : 1;
    }
    outside.fetch_add(localOutside, std::memory_order_relaxed);
    visited.fetch_add(localVisited, std::memory_order_relaxed);
    stopped.fetch_add(localStopped, std::memory_order_relaxed);
  });

  std::size_t carvedMisses = 0;
  if (policy == MissPolicy::CarveToMaxRange) {
    const double reach = maxRange / geom.voxelSize;
    detail::parallelChunks(scan.misses.size(), kChunk, threads, [&](std::size_t begin, std::size_t end) {
      std::size_t localVisited = 0, localStopped = 0;
      for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3f& dir = scan.misses[i];
        const double b[3] = {origin[0] + reach * dir.x(), origin[1] + reach * dir.y(), origin[2] + reach * dir.z()};
        if (toSurface) {
          // A miss's last cell too may be a surface another scan saw: it is not carved then.
          bool wasStopped = false, endInside = false;
          localVisited += walkSegmentUntil(
              g, origin, b, crossUntilHard, [&](std::size_t idx, bool) { crossUntilHard(idx, false); }, wasStopped,
              endInside);
          localStopped += wasStopped ? 1 : 0;
        } else {
          localVisited += walkSegment(
              g, origin, b, [&](std::size_t idx) { markTransparent(data + idx); },
              [&](std::size_t idx, bool) { markTransparent(data + idx); });
        }
      }
      visited.fetch_add(localVisited, std::memory_order_relaxed);
      stopped.fetch_add(localStopped, std::memory_order_relaxed);
    });
    carvedMisses = scan.misses.size();
  }

  stats.scans += 1;
  stats.returns += scan.points.size();
  stats.returnsOutside += outside.load();
  stats.misses += scan.misses.size();
  stats.missesCarved += carvedMisses;
  stats.voxelSteps += visited.load();
  stats.beamsStopped += stopped.load();
  stats.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<Eigen::Vector3i> segmentVoxels(const GridGeometry& geometry, const Eigen::Vector3d& from,
                                           const Eigen::Vector3d& to) {
  std::vector<Eigen::Vector3i> out;
  if (geometry.empty()) return out;
  const WalkGrid g(geometry);
  double a[3], b[3];
  toVoxelUnits(geometry, from, a);
  toVoxelUnits(geometry, to, b);
  auto push = [&](std::size_t idx) { out.push_back(geometry.coords(idx)); };
  walkSegment(g, a, b, push, [&](std::size_t idx, bool) { push(idx); });
  return out;
}

void ThreeClassCarver::setInputScan(ScanCloudConstPtr scan) {
  scans_.assign(1, InputPtr<ScanCloud>());
  scans_[0].share(std::move(scan));
}

void ThreeClassCarver::setInputScan(const ScanCloud& scan) {
  scans_.assign(1, InputPtr<ScanCloud>());
  scans_[0].borrow(scan);
}

void ThreeClassCarver::setInputScans(const std::vector<ScanCloudConstPtr>& scans) {
  scans_.assign(scans.size(), InputPtr<ScanCloud>());
  for (std::size_t i = 0; i < scans.size(); ++i) scans_[i].share(scans[i]);
}

void ThreeClassCarver::setInputScans(const std::vector<ScanCloud>& scans) {
  scans_.assign(scans.size(), InputPtr<ScanCloud>());
  for (std::size_t i = 0; i < scans.size(); ++i) scans_[i].borrow(scans[i]);
}

void ThreeClassCarver::validate() const {
  if (scans_.empty()) fail("no input; call setInputScan() or setInputScans() first");
  for (std::size_t i = 0; i < scans_.size(); ++i) {
    if (!scans_[i]) badInput("input scan " + std::to_string(i) + " is null");
  }
  if (haveGeometry_) {
    if (!geometry_.valid()) badParameter("geometry", "is not a valid grid: " + geometry_.describe());
    if (geometry_.empty()) badParameter("geometry", "has no voxels: " + geometry_.describe());
  } else {
    if (voxelSize_ == 0.0) fail("no geometry; call setGeometry() or setVoxelSize() first");
    if (!(voxelSize_ > 0.0) || !std::isfinite(voxelSize_)) {
      badParameter("voxelSize", "must be > 0 m and finite, got " + number(voxelSize_));
    }
    if (padding_ < 0) badParameter("padding", "must be >= 0 voxels, got " + std::to_string(padding_));
  }
  if (method_ != CarvingMethod::Walk && method_ != CarvingMethod::Projection) badParameter("method", "is not Walk or Projection");
  if (extent_ != BeamExtent::ThroughSurfaces && extent_ != BeamExtent::ToFirstSurface) {
    badParameter("beamExtent", "is not ThroughSurfaces or ToFirstSurface");
  }
  if (extent_ == BeamExtent::ToFirstSurface && method_ != CarvingMethod::Walk) {
    badParameter("beamExtent", "ToFirstSurface needs CarvingMethod::Walk (the projection does not stop beams)");
  }
  if (missPolicy_ != MissPolicy::Ignore && missPolicy_ != MissPolicy::CarveToMaxRange) {
    badParameter("missPolicy", "is not Ignore or CarveToMaxRange");
  }
  if (!(maxRange_ >= 0.0) || !std::isfinite(maxRange_)) badParameter("maxRange", "must be >= 0 m and finite, got " + number(maxRange_));
  if (threads_ < 0) badParameter("threads", "must be >= 0 (0: all cores), got " + std::to_string(threads_));
  for (const auto& s : scans_) {
    const double range = maxRange_ > 0.0 ? maxRange_ : s->maxRange;
    if (missPolicy_ == MissPolicy::CarveToMaxRange && !s->misses.empty() && !(range > 0.0)) {
      badParameter("maxRange", "is needed: scan '" + s->name +
                                   "' has beams without a return and no maximum range; give one with setMissPolicy()");
    }
  }
}

GridGeometry ThreeClassCarver::resolveGeometry() const {
  if (haveGeometry_) return geometry_;
  if (!(voxelSize_ > 0.0)) fail("no geometry; call setGeometry() or setVoxelSize() first");
  PointSet all;
  std::size_t n = 0;
  for (const auto& s : scans_) n += s ? s->points.size() + 1 : 0;
  all.reserve(n);
  for (const auto& s : scans_) {
    if (!s) continue;
    all.insert(all.end(), s->points.begin(), s->points.end());
    all.push_back(s->origin());
  }
  if (all.empty()) fail("no scans to take the grid's bounds from");
  return boundingGeometry(all, voxelSize_, padding_);
}

void ThreeClassCarver::carveInputs(CarvedModel& out) const {
  std::unique_lock<std::mutex> holding(projection_.busy, std::try_to_lock);
  ProjectionWorkspace* workspace = nullptr;
  if (method_ == CarvingMethod::Projection && holding.owns_lock()) {
    if (!projection_.workspace) projection_.workspace = makeProjectionWorkspace();
    workspace = projection_.workspace.get();
  }
  for (const auto& s : scans_) {
    const double range = maxRange_ > 0.0 ? maxRange_ : s->maxRange;
    if (method_ == CarvingMethod::Projection) {
      carveScanByProjection(*s, out.model, missPolicy_, range, threads_, out.stats, workspace);
    } else {
      carveScan(*s, out.model, missPolicy_, range, threads_, out.stats, extent_);
    }
  }
}

void ThreeClassCarver::compute(CarvedModel& out) const {
  validate();
  const GridGeometry geometry = resolveGeometry();
  out = CarvedModel{};  // the old model's memory goes before the new one is made
  out.model = VoxelModel(geometry, kUnknown);
  if (extent_ == BeamExtent::ToFirstSurface) {
    for (const auto& s : scans_) markReturns(*s, out.model, threads_);
  }
  carveInputs(out);
}

void ThreeClassCarver::addSurfaces(CarvedModel& out) const {
  validate();
  prepare(out);
  for (const auto& s : scans_) markReturns(*s, out.model, threads_);
}

void ThreeClassCarver::addScans(CarvedModel& out) const {
  validate();
  prepare(out);
  carveInputs(out);
}

void ThreeClassCarver::prepare(CarvedModel& out) const {
  if (out.model.empty()) {
    out.model = VoxelModel(resolveGeometry(), kUnknown);
  } else if (haveGeometry_ && !(out.model.geometry() == geometry_)) {
    badParameter("geometry", "is " + geometry_.describe() + ", but the model to add to has the grid " +
                                 out.model.geometry().describe());
  }
}

}  // namespace voxnav

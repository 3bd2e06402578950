// carveScanByProjection (three_class_carver.h): carving voxel by voxel instead of beam by beam.
//
// What: the same three classes as the walk. A voxel is hard when a return ends in it, transparent
// when a beam's segment (scanner to nudged end point, or to the maximum range for a carved miss)
// meets it, unknown otherwise; hard wins. Only the way of finding the transparent voxels differs.
//
// Why: the walk costs one step per voxel per beam. Near the scanner every voxel is crossed by
// thousands of beams (at 0.1 degrees, a voxel 1 m away by about 800), so at terrestrial density
// most of a walk's steps change nothing: 49 visits per beam on the apartment, 2.2 G in all. Asking
// once per voxel "does some beam meet you?" costs in proportion to the voxels a station sees (a few
// million), and the answer is found with the first beam tested for almost every transparent voxel.
// This is the voxel-centric pass of volumetric integration (KinectFusion's TSDF update projects
// each voxel into the depth image), made exact for the paper's rule by a conservative footprint.
//
// How, per scan:
//  1. Hard: every return's end voxel, computed exactly as the walk computes it (beam_walk.h:
//     the same voxel units, nudge and clipping), in the same pass over the beams as
//  2. the beam index: every beam binned by its direction in the scanner frame (elevation rows and
//     azimuth columns of the scan's own angular steps, ScanSampling), as a compressed list per bin,
//     with a pyramid of the longest beam per bin and per 2^k x 2^k bins.
//  3. The voxel holding the scanner: transparent (every segment starts there).
//  4. Blocks of 4 x 4 x 4 voxels within reach of the scanner: a block without an unknown voxel,
//     or whose footprint (below) holds no beam long enough to reach its nearest point, is passed
//     over whole (behind walls, under floors, outside the building: most of a grid).
//  5. Every unknown voxel of the other blocks: its footprint, the bins of every direction from the
//     scanner that meets the voxel, from the sphere around it (a cap of directions around the
//     centre's, footprintOf). A beam's bin is found by sign tests against the bins' boundaries
//     from the bins of the beams before it (DirectionBins: exact, away from a boundary), else by
//     an arctangent whose error is below kAngleError; the bins are centred on the lattice's angles,
//     so a lattice's beams lie mid-bin. The footprint is widened by that error and one bin, so no beam that
//     meets the voxel can lie outside it. Bins and pyramid cells whose longest beam ends before the
//     voxel's nearest point are skipped. The beams of the remaining bins, the ones towards the
//     voxel's centre first, are tested with the exact predicate: does the segment meet the
//     half-open cell [c, c + 1)^3 (slab intersection with open and closed ends kept apart)? The
//     first that does makes the voxel transparent.
//
// Exactness: the predicate is the geometric meaning of "the beam crosses the voxel", with the
// walk's convention that a point on a face belongs to the cell above it. The walk agrees with it
// except where a segment passes exactly through a voxel edge or corner: there the walk, stepping one
// axis at a time, also visits one of the cells beside the edge, which the segment only touches, and
// floating-point rounding of either may decide a near-tie the other way. Both are measure-zero
// events for real scans; the tests count the voxels in which the two methods differ on random
// worlds and on the apartment's simulated scans (docs/carving.md gives the figures), which is why
// this is an option (CarvingMethod::Projection) and not a silent replacement of the walk.
//
// Cost: O(beams) for binning and hard voxels, plus O(blocks within reach) and O(voxels of the blocks
// a beam reaches x beams tested each). Measured on the apartment's seven stations (docs/carving.md,
// docs/benchmarks.md): at a terrestrial scanner's 0.1 degrees (45 M beams) about 4.5 times faster
// than the walk, about half of it O(beams) work; at the demo's 0.5 degrees (1.5 M beams for 4.9 M
// voxels) slower than the walk. Memory: 12 bytes per beam and 4 (P + 2) per bin for P parts (about
// 0.2 GB for a 3600 x 1800 scan), in a ProjectionWorkspace that a caller carving scan after scan
// keeps, so that only the first scan's pages are faulted in (on huge pages where the kernel allows).

#include <voxnav/carving/three_class_carver.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include <voxnav/core/fast_math.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/parallel.h>
#include <voxnav/sensor/scan_sampling.h>

#include "beam_walk.h"
#include "direction_bins.h"

namespace voxnav {

namespace detail {

/// One level of the longest-segment pyramid.
struct PyramidLevel {
  int rows, cols;
  std::vector<float> longest;  ///< voxels, rounded up
};

/// An array of a beam or a bin each, written whole before it is read: left uninitialised (zeroing
/// was a tenth of the index's time at terrestrial density), and kept from scan to scan (growing by
/// an eighth when a scan needs more), so that the next scan writes pages already mapped.
template <class T>
class ScanBuffer {
 public:
  T* get(std::size_t n) {
    if (n > capacity_) {
      data_.reset();
      capacity_ = n + n / 8;
      data_.reset(new T[capacity_]);  // default-initialised: no zeroing
      adviseHugePages(data_.get(), capacity_ * sizeof(T));  // a fault per 2 MiB, fewer TLB misses
    }
    return data_.get();
  }

 private:
  std::unique_ptr<T[]> data_;
  std::size_t capacity_ = 0;
};

}  // namespace detail

struct ProjectionWorkspace {
  detail::ScanBuffer<std::uint32_t> binOf, start, offset;
  detail::ScanBuffer<float> length;
  detail::ScanBuffer<std::uint32_t> beams;
  std::vector<detail::PyramidLevel> levels;
};

std::shared_ptr<ProjectionWorkspace> makeProjectionWorkspace() { return std::make_shared<ProjectionWorkspace>(); }

namespace {

using namespace detail;

constexpr double kAngleError = kFastAtan2Error;
constexpr double kHalfDiagonal = 0.8660254037844386;  ///< of a voxel (sqrt(3) / 2 voxels)

/// Distance (voxels) from `a` to the nearest point of the box [lo, hi) of cells: no shorter beam
/// can meet any of them.
inline double nearestDistance(const double a[3], const int lo[3], const int hi[3]) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double dk = std::max({static_cast<double>(lo[k]) - a[k], a[k] - static_cast<double>(hi[k]), 0.0});
    d2 += dk * dk;
  }
  return std::sqrt(d2);
}

/// Whether the segment a -> a + d (t in [0, 1], voxel units) meets the half-open cell
/// [c, c + 1)^3: per axis the t interval inside the slab, closed at the slab's lower face and open
/// at its upper one (a point on a face belongs to the cell above it, as floor() says), intersected.
inline bool segmentMeetsCell(const double a[3], const double d[3], const int c[3]) {
  double lo = 0.0, hi = 1.0;
  bool loOpen = false, hiOpen = false;
  for (int k = 0; k < 3; ++k) {
    const double c0 = static_cast<double>(c[k]), c1 = c0 + 1.0;
    if (d[k] == 0.0) {
      if (!(a[k] >= c0 && a[k] < c1)) return false;
      continue;
    }
    // Entering at the face the segment reaches first, leaving at the other.
    double tIn, tOut;
    bool inOpen, outOpen;
    if (d[k] > 0.0) {
      tIn = (c0 - a[k]) / d[k];  // closed: the lower face belongs to the cell
      tOut = (c1 - a[k]) / d[k];  // open
      inOpen = false;
      outOpen = true;
    } else {
      tIn = (c1 - a[k]) / d[k];  // open: coming down, the upper face is not in the cell
      tOut = (c0 - a[k]) / d[k];  // closed
      inOpen = true;
      outOpen = false;
    }
    if (tIn > lo) {
      lo = tIn;
      loOpen = inOpen;
    } else if (tIn == lo) {
      loOpen = loOpen || inOpen;
    }
    if (tOut < hi) {
      hi = tOut;
      hiOpen = outOpen;
    } else if (tOut == hi) {
      hiOpen = hiOpen || outOpen;
    }
  }
  return lo < hi || (lo == hi && !loOpen && !hiOpen);
}

/// Marks the end voxel of a return whose nudged end point is `b` (voxel units) hard, as the walk
/// finds it; false when the end lies outside the grid. An end point well inside the grid is the
/// walk's end cell (no clipping can touch it); near the grid's faces the walk's own set-up decides.
inline bool markEnd(const WalkGrid& g, std::uint8_t* data, const double b[3], const double a[3]) {
  bool clear = true;
  for (int k = 0; k < 3; ++k) clear = clear && b[k] >= 1e-6 && b[k] <= static_cast<double>(g.n[k]) - 1e-6;
  if (clear) {
    std::ptrdiff_t idx = 0;  // b is positive here: truncation is floor (and no libm call)
    for (int k = 0; k < 3; ++k) idx += static_cast<std::ptrdiff_t>(b[k]) * g.stride[k];
    markHard(data + idx);
    return true;
  }
  Walk w;
  if (startWalk(g, a, b, w) && w.endInside) {
    markHard(data + w.endIdx);
    return true;
  }
  return false;
}

/// The beams of one scan binned by direction in the scanner frame, with a pyramid of the longest
/// segment per bin (level 0) and per 2^k x 2^k bins (level k), so that a footprint whose beams all
/// end before a voxel is dismissed with a few look-ups.
class BeamIndex {
 public:
  /// Bins the beams of `scan`; in the same pass over the returns their end voxels are made hard in
  /// `carved` (one read of the scan), and the returns ending outside the grid counted.
  /// The index's arrays live in `workspace` (reused from the scan before).
  BeamIndex(const ScanCloud& scan, VoxelModel& carved, bool carveMisses, double reach, int threads, ProjectionWorkspace& workspace)
      : scan_(scan), geom_(carved.geometry()), carveMisses_(carveMisses), reach_(reach), ws_(workspace), levels_(workspace.levels) {
    const GridGeometry& geom = geom_;
    toVoxelUnits(geom, scan.pose.position, a_);
    rot_ = scan.pose.orientation.normalized().toRotationMatrix();
    // Bins of the scan's own angular steps (or 0.5 degrees when they cannot be told), at most
    // 2^24 of them.
    const ScanSampling s = samplingOrEstimate(scan);
    double el = s.known() ? s.elevationStepDeg : 0.5, az = s.known() ? s.azimuthStepDeg : 0.5;
    el = std::clamp(el, 0.01, 10.0) * kPi / 180.0;
    az = std::clamp(az, 0.01, 10.0) * kPi / 180.0;
    while ((kPi / el + 1.0) * (2.0 * kPi / az) > 16.0 * 1024 * 1024) {
      el *= 1.5;
      az *= 1.5;
    }
    elStep_ = el;
    azStep_ = az;
    nEl_ = static_cast<int>(std::floor(kPi / el)) + 1;
    nAz_ = static_cast<int>(std::ceil(2.0 * kPi / az));
    build(threads, carved);
  }

  [[nodiscard]] const double* origin() const { return a_; }
  [[nodiscard]] const Eigen::Matrix3d& rotation() const { return rot_; }
  [[nodiscard]] double longest() const { return longest_; }
  [[nodiscard]] std::size_t beams() const { return nBeams_; }
  [[nodiscard]] std::size_t returnsOutside() const { return outside_; }
  [[nodiscard]] int rows() const { return nEl_; }
  [[nodiscard]] int columns() const { return nAz_; }

  /// Bins are centred on the scan's lattice angles (DirectionBins), so that a lattice's beams lie
  /// in the middle of their bins, where the sign tests decide them, rather than on the boundaries.
  [[nodiscard]] int elBin(double el) const {
    return std::clamp(static_cast<int>(std::floor((el + kPi / 2) / elStep_ + 0.5)), 0, nEl_ - 1);
  }
  /// The column before wrapping: floor((az + pi) / azStep + 1/2).
  [[nodiscard]] int azColumn(double az) const { return static_cast<int>(std::floor((az + kPi) / azStep_ + 0.5)); }
  [[nodiscard]] int azBin(double az) const {
    const int b = azColumn(az) % nAz_;
    return b < 0 ? b + nAz_ : b;
  }

  /// Whether some bin of rows [r0, r1] x columns [c0, c1] (wrapping as in anyMeets) holds a segment
  /// at least `nearest` voxels long: false means no beam of the window reaches that far.
  [[nodiscard]] bool reaches(int r0, int r1, int c0, int c1, double nearest) const {
    if (c1 >= nAz_) return reachesIn(r0, r1, c0, nAz_ - 1, nearest) || reachesIn(r0, r1, 0, c1 - nAz_, nearest);
    return reachesIn(r0, r1, c0, c1, nearest);
  }

  /// Whether some beam of the bins rows [r0, r1] x columns [c0, c1] meets cell `c`, its segment
  /// reaching at least `nearest` voxels; the columns may run past the last one (c1 < c0 + nAz) and
  /// wrap. The pyramid is descended towards the bin (rc, cc) first (the beam through the voxel's
  /// centre); `tests` counts predicate evaluations.
  bool anyMeets(int r0, int r1, int c0, int c1, int rc, int cc, const int c[3], double nearest, std::size_t& tests) const {
    const Query q{r0, r1, c0, c1, rc, cc, c, nearest};
    if (c1 >= nAz_) {
      Query left = q, right = q;
      left.c1 = nAz_ - 1;
      right.c0 = 0;
      right.c1 = c1 - nAz_;
      // The part holding the centre's bin first: its beams are the likeliest to meet the voxel
      // (searching the other part first cost voxels near azimuth 180 degrees hundreds of tests).
      if (cc <= right.c1) return anyMeetsIn(right, tests) || anyMeetsIn(left, tests);
      return anyMeetsIn(left, tests) || anyMeetsIn(right, tests);
    }
    return anyMeetsIn(q, tests);
  }

 private:
  using Level = PyramidLevel;
  struct Query {
    int r0, r1, c0, c1, rc, cc;
    const int* cell;
    double nearest;
  };

  const ScanCloud& scan_;
  const GridGeometry& geom_;
  bool carveMisses_;
  double reach_;
  double a_[3];
  Eigen::Matrix3d rot_;
  double elStep_ = 0, azStep_ = 0;
  int nEl_ = 0, nAz_ = 0;
  ProjectionWorkspace& ws_;
  const std::uint32_t* start_ = nullptr;  ///< CSR: bin b holds beams_[start_[b] .. start_[b + 1])
  /// Bin by bin, each beam as its index in the scan: a return i < points.size(), else the miss
  /// i - points.size() (4 bytes a beam rather than a 16-byte copy of its point; the scan is in
  /// memory anyway, and a bin's beams are near each other in it).
  const std::uint32_t* beams_ = nullptr;
  std::size_t nBeams_ = 0;
  std::vector<Level>& levels_;            ///< the longest-segment pyramid, level 0 the bins
  double longest_ = 0.0;
  std::size_t outside_ = 0;

  /// The segment of `beam` in voxel units, a + d, as the walk computes it.
  void segment(std::uint32_t beam, double d[3]) const {
    if (beam < scan_.points.size()) {
      double b[3];
      toVoxelUnits(geom_, scan_.points[beam].cast<double>(), b);
      nudgeIntoSurface(a_, b);
      for (int k = 0; k < 3; ++k) d[k] = b[k] - a_[k];
    } else {
      const Eigen::Vector3f& dir = scan_.misses[beam - scan_.points.size()];
      const double b[3] = {a_[0] + reach_ * dir.x(), a_[1] + reach_ * dir.y(), a_[2] + reach_ * dir.z()};
      for (int k = 0; k < 3; ++k) d[k] = b[k] - a_[k];
    }
  }

  /// anyMeets over a window without wrapping: from the pyramid level at which it spans at most two
  /// cells each way down to the bins, where the longest segment reaches the voxel.
  bool anyMeetsIn(const Query& q, std::size_t& tests) const {
    int level = 0;
    while (level + 1 < static_cast<int>(levels_.size()) &&
           std::max(q.r1 - q.r0, q.c1 - q.c0) >= (2 << level)) {
      ++level;
    }
    const int rc = q.rc >> level, cc = q.cc >> level;
    const bool centreInside = rc >= (q.r0 >> level) && rc <= (q.r1 >> level) && cc >= (q.c0 >> level) && cc <= (q.c1 >> level);
    if (centreInside && visit(q, level, rc, cc, tests)) return true;
    for (int r = q.r0 >> level; r <= q.r1 >> level; ++r) {
      for (int col = q.c0 >> level; col <= q.c1 >> level; ++col) {
        if (centreInside && r == rc && col == cc) continue;
        if (visit(q, level, r, col, tests)) return true;
      }
    }
    return false;
  }

  bool reachesIn(int r0, int r1, int c0, int c1, double nearest) const {
    int level = 0;
    while (level + 1 < static_cast<int>(levels_.size()) && std::max(r1 - r0, c1 - c0) >= (2 << level)) ++level;
    for (int r = r0 >> level; r <= r1 >> level; ++r) {
      for (int col = c0 >> level; col <= c1 >> level; ++col) {
        if (reachesFrom(level, r, col, r0, r1, c0, c1, nearest)) return true;
      }
    }
    return false;
  }

  bool reachesFrom(int level, int r, int col, int r0, int r1, int c0, int c1, double nearest) const {
    const Level& l = levels_[static_cast<std::size_t>(level)];
    if (l.longest[static_cast<std::size_t>(r) * l.cols + col] < nearest) return false;
    if (level == 0) return true;
    const int down = level - 1;
    const Level& d = levels_[static_cast<std::size_t>(down)];
    for (int cr = std::max(2 * r, r0 >> down); cr <= std::min({2 * r + 1, r1 >> down, d.rows - 1}); ++cr) {
      for (int cc = std::max(2 * col, c0 >> down); cc <= std::min({2 * col + 1, c1 >> down, d.cols - 1}); ++cc) {
        if (reachesFrom(down, cr, cc, r0, r1, c0, c1, nearest)) return true;
      }
    }
    return false;
  }

  bool visit(const Query& q, int level, int r, int col, std::size_t& tests) const {
    const Level& l = levels_[static_cast<std::size_t>(level)];
    if (l.longest[static_cast<std::size_t>(r) * l.cols + col] < q.nearest) return false;
    if (level == 0) return binMeets(r, col, q.cell, q.nearest, tests);
    const int down = level - 1;
    // The child towards the centre's bin first, then the others inside the window.
    const int pr = (q.rc >> down) - 2 * r, pc = (q.cc >> down) - 2 * col;
    const int firstR = pr == 1 ? 1 : 0, firstC = pc == 1 ? 1 : 0;
    for (int i = 0; i < 4; ++i) {
      const int cr = 2 * r + (firstR ^ (i >> 1)), cc = 2 * col + (firstC ^ (i & 1));
      if (cr < (q.r0 >> down) || cr > (q.r1 >> down) || cc < (q.c0 >> down) || cc > (q.c1 >> down)) continue;
      if (cr >= levels_[static_cast<std::size_t>(down)].rows || cc >= levels_[static_cast<std::size_t>(down)].cols) continue;
      if (visit(q, down, cr, cc, tests)) return true;
    }
    return false;
  }

  bool binMeets(int r, int col, const int c[3], double nearest, std::size_t& tests) const {
    const std::size_t b = static_cast<std::size_t>(r) * nAz_ + col;
    if (levels_[0].longest[b] < nearest) return false;
    for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
      double d[3];
      segment(beams_[k], d);
      ++tests;
      if (segmentMeetsCell(a_, d, c)) return true;
    }
    return false;
  }

  void build(int threads, VoxelModel& carved) {
    const std::size_t np = scan_.points.size();
    const std::size_t n = np + (carveMisses_ ? scan_.misses.size() : 0);
    if (n > 0xFFFFFFF0u) throw std::invalid_argument("carveScanByProjection: more than 4 G beams in one scan");
    const std::size_t bins = static_cast<std::size_t>(nEl_) * nAz_;
    std::uint32_t* const binOf = ws_.binOf.get(n);
    float* const length = ws_.length.get(n);
    const Eigen::Matrix3d toScanner = rot_.transpose();
    const WalkGrid g(geom_);
    std::uint8_t* data = carved.data();
    std::atomic<std::size_t> outside{0};
    const DirectionBins directions(elStep_, nEl_, azStep_, nAz_);
    detail::parallelChunks(n, 1 << 14, threads, [&](std::size_t begin, std::size_t end) {
      std::size_t localOutside = 0;
      BinGuess guess;
      for (std::size_t i = begin; i < end; ++i) {
        double d[3], len;
        if (i < np) {
          // The end point as the walk computes it: voxel units, then the nudge into the surface.
          double b[3];
          toVoxelUnits(geom_, scan_.points[i].cast<double>(), b);
          len = nudgeIntoSurface(a_, b);
          localOutside += markEnd(g, data, b, a_) ? 0 : 1;
          for (int k = 0; k < 3; ++k) d[k] = b[k] - a_[k];
        } else {
          const Eigen::Vector3f& dir = scan_.misses[i - np];
          for (int k = 0; k < 3; ++k) d[k] = a_[k] + reach_ * dir[k] - a_[k];
          len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        }
        const Eigen::Vector3d s = toScanner * Eigen::Vector3d(d[0], d[1], d[2]);
        const double h = std::sqrt(s.x() * s.x() + s.y() * s.y());
        // The bin from the last beams' by sign tests; else (a new line of the lattice, a beam near
        // a bin boundary) from fastAtan2, whose error the footprints allow for.
        int row, col;
        guess.next(nAz_, row, col);
        if (!directions.find(s.data(), h, len, row, col)) {
          row = elBin(fastAtan2(s.z(), h));
          col = azBin(fastAtan2(s.y(), s.x()));
        }
        guess.took(row, col, nAz_);
        binOf[i] = static_cast<std::uint32_t>(static_cast<std::size_t>(row) * nAz_ + col);
        // Rounded up (float's rounding is within 2^-24), so a float comparison never rejects a beam
        // that reaches.
        length[i] = static_cast<float>(len) * (1.0f + 0x1p-20f) + 1e-6f;
      }
      outside.fetch_add(localOutside, std::memory_order_relaxed);
    });
    outside_ = outside.load();
    // The beams bin by bin (a counting sort), in parallel and still in the order of the scan within
    // each bin whatever the thread count: the beams are cut into P contiguous parts, each counts
    // its bins, and part p's beams of bin b go after those of parts 0 .. p - 1. (Done in one thread
    // this was half of the index's time at terrestrial density.)
    const std::size_t P = static_cast<std::size_t>(std::clamp(detail::resolveThreads(threads), 1, 8));
    const std::size_t part = std::max<std::size_t>(1, (n + P - 1) / P);  // beams per part
    std::uint32_t* const offset = ws_.offset.get(P * bins);  // per part and bin: the count, then where its beams go
    std::fill(offset, offset + P * bins, 0u);
    detail::parallelChunks(n, part, threads, [&](std::size_t begin, std::size_t end) {
      std::uint32_t* count = &offset[begin / part * bins];
      for (std::size_t i = begin; i < end; ++i) ++count[binOf[i]];
    });
    std::uint32_t* const start = ws_.start.get(bins + 1);
    start_ = start;
    {
      // The prefix sums over (bin, part) in two parallel passes over runs of bins: each run's
      // total, then each run's sums from the totals of the runs before it.
      constexpr std::size_t kRun = 1 << 16;
      const std::size_t runs = (bins + kRun - 1) / kRun;
      std::vector<std::uint32_t> runStart(runs + 1, 0);
      detail::parallelChunks(bins, kRun, threads, [&](std::size_t begin, std::size_t end) {
        std::uint32_t total = 0;
        for (std::size_t q = 0; q < P; ++q)
          for (std::size_t b = begin; b < end; ++b) total += offset[q * bins + b];
        runStart[begin / kRun + 1] = total;
      });
      for (std::size_t r = 0; r < runs; ++r) runStart[r + 1] += runStart[r];
      detail::parallelChunks(bins, kRun, threads, [&](std::size_t begin, std::size_t end) {
        std::uint32_t running = runStart[begin / kRun];
        for (std::size_t b = begin; b < end; ++b) {
          start[b] = running;
          for (std::size_t q = 0; q < P; ++q) {
            const std::uint32_t c = offset[q * bins + b];
            offset[q * bins + b] = running;
            running += c;
          }
        }
      });
      start[bins] = runStart[runs];
    }
    std::uint32_t* const beams = ws_.beams.get(n);
    beams_ = beams;
    nBeams_ = n;
    // The pyramid's levels keep their vectors' memory from the scan before.
    if (levels_.empty()) levels_.emplace_back();
    levels_[0].rows = nEl_;
    levels_[0].cols = nAz_;
    levels_[0].longest.resize(bins);  // every bin written below
    std::vector<float>& binLongest = levels_[0].longest;
    detail::parallelChunks(n, part, threads, [&](std::size_t begin, std::size_t end) {
      std::uint32_t* slot = &offset[begin / part * bins];
      for (std::size_t i = begin; i < end; ++i) {
        const std::uint32_t k = slot[binOf[i]]++;
        beams[k] = static_cast<std::uint32_t>(i);
      }
    });
    std::vector<float> chunkLongest((bins + (1 << 16) - 1) >> 16, -1.0f);
    detail::parallelChunks(bins, 1 << 16, threads, [&](std::size_t begin, std::size_t end) {
      float most = -1.0f;
      for (std::size_t b = begin; b < end; ++b) {
        float m = -1.0f;
        for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) m = std::max(m, length[beams[k]]);
        binLongest[b] = m;
        most = std::max(most, m);
      }
      chunkLongest[begin >> 16] = most;
    });
    for (const float m : chunkLongest) longest_ = std::max(longest_, static_cast<double>(m));
    std::size_t count = 1;  // levels made for this scan; the ones past them are the last scan's
    for (; levels_[count - 1].rows > 1 || levels_[count - 1].cols > 1; ++count) {
      if (levels_.size() == count) levels_.emplace_back();
      const Level& f = levels_[count - 1];
      Level& c = levels_[count];
      c.rows = (f.rows + 1) / 2;
      c.cols = (f.cols + 1) / 2;
      c.longest.assign(static_cast<std::size_t>(c.rows) * c.cols, -1.0f);
      detail::parallelChunks(static_cast<std::size_t>(c.rows), 64, threads, [&](std::size_t begin, std::size_t end) {
        for (auto r = static_cast<int>(2 * begin); r < std::min(f.rows, static_cast<int>(2 * end)); ++r) {
          for (int col = 0; col < f.cols; ++col) {
            float& m = c.longest[static_cast<std::size_t>(r / 2) * c.cols + col / 2];
            m = std::max(m, f.longest[static_cast<std::size_t>(r) * f.cols + col]);
          }
        }
      });
    }
    levels_.resize(count);
  }
};

/// The bins a cell's directions can fall in, seen from the scanner: rows [r0, r1], columns [c0, c1]
/// (c1 < c0 + nAz; c0 may be negative before wrapping, so the columns are given as c0 + nAz ..),
/// and the bin of the cell's centre.
struct Footprint {
  int r0, r1, c0, c1, rc, cc;
};

/// The footprint of a voxel whose centre lies at `centre` (scanner frame, voxel units): the bins of
/// the directions of its circumscribed sphere (radius sqrt(3) / 2, or `kRho` for a block), a cap of angular radius alpha
/// with sin(alpha) = rho / D around the centre's direction; its azimuths lie within beta of the
/// centre's, sin(beta) = rho / r (r the centre's distance from the scanner's vertical axis; every
/// azimuth when the sphere holds a point of the axis). The angles are bounded from above by their
/// tangents (x / sqrt(1 - x^2) >= asin(x)), widened by twice fastAtan2's error and one bin.
Footprint footprintOf(const BeamIndex& index, const Eigen::Vector3d& centre, double kRho = kHalfDiagonal) {
  const double r2 = centre.x() * centre.x() + centre.y() * centre.y();
  const double d2 = r2 + centre.z() * centre.z();
  const double r = std::sqrt(r2);
  const double margin = 2.0 * kAngleError;
  Footprint f{};
  const double elc = fastAtan2(centre.z(), r), azc = fastAtan2(centre.y(), centre.x());
  f.rc = index.elBin(elc);
  f.cc = index.azBin(azc);
  const int n = index.columns();
  if (d2 <= kRho * kRho * (1.0 + 1e-9)) {  // the sphere holds the scanner: every direction
    f.r0 = 0;
    f.r1 = index.rows() - 1;
    f.c0 = 0;
    f.c1 = n - 1;
    return f;
  }
  const double sinAlpha2 = kRho * kRho / d2;
  const double alpha = std::sqrt(sinAlpha2 / (1.0 - sinAlpha2)) + margin;
  f.r0 = std::max(index.elBin(elc - alpha) - 1, 0);
  f.r1 = std::min(index.elBin(elc + alpha) + 1, index.rows() - 1);
  if (r2 <= kRho * kRho * (1.0 + 1e-9)) {  // the sphere reaches the vertical axis: every azimuth
    f.c0 = 0;
    f.c1 = n - 1;
    return f;
  }
  const double sinBeta2 = kRho * kRho / r2;
  const double beta = std::sqrt(sinBeta2 / (1.0 - sinBeta2)) + margin;
  const int cLo = index.azColumn(azc - beta) - 1;
  const int cHi = index.azColumn(azc + beta) + 1;
  if (cHi - cLo + 1 >= n) {
    f.c0 = 0;
    f.c1 = n - 1;
    return f;
  }
  f.c0 = ((cLo % n) + n) % n;
  f.c1 = f.c0 + (cHi - cLo);
  return f;
}

}  // namespace

void carveScanByProjection(const ScanCloud& scan, VoxelModel& carved, MissPolicy policy, double maxRange, int threads,
                           CarvingStats& stats, ProjectionWorkspace* workspace) {
  if (carved.empty()) throw std::invalid_argument("carveScanByProjection: the carved model is empty");
  const bool carveMisses = policy == MissPolicy::CarveToMaxRange && !scan.misses.empty();
  if (carveMisses && !(maxRange > 0.0)) {
    throw std::invalid_argument("carveScanByProjection: scan '" + scan.name +
                                "' has beams without a return to carve but no maximum range");
  }
  const auto start = std::chrono::steady_clock::now();
  const GridGeometry& geom = carved.geometry();
  const WalkGrid g(geom);
  std::uint8_t* data = carved.data();
  // 1. and 2.: the beams binned, the returns' end voxels hard.
  std::optional<ProjectionWorkspace> ownWorkspace;
  if (workspace == nullptr) workspace = &ownWorkspace.emplace();
  const BeamIndex index(scan, carved, carveMisses, maxRange / geom.voxelSize, threads, *workspace);
  const double* a = index.origin();

  // 3. The scanner's own voxel: every segment starts in it, whatever its direction (a direction
  //    footprint cannot see a meeting at t = 0 alone, when the scanner sits on the voxel's face).
  bool inside = index.beams() > 0;
  std::ptrdiff_t own = 0;
  for (int k = 0; k < 3 && inside; ++k) {
    const double f = std::floor(a[k]);
    inside = f >= 0.0 && f < static_cast<double>(g.n[k]);
    own += static_cast<std::ptrdiff_t>(f) * g.stride[k];
  }
  if (inside) markTransparent(data + own);

  // 4. and 5.: transparent, every unknown voxel within reach asked whether a beam meets it.
  const double reach = index.longest() + 1.0;
  int lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::max(0, static_cast<int>(std::floor(a[k] - reach)));
    hi[k] = std::min(g.n[k] - 1, static_cast<int>(std::floor(a[k] + reach)));
  }
  const Eigen::Matrix3d toScanner = index.rotation().transpose();
  std::atomic<std::size_t> tests{0}, asked{0};
  // Blocks of kBlock^3 voxels first: a block with no unknown voxel, or whose footprint holds no beam
  // reaching its nearest point (behind a wall, under a floor, outside the building), is passed over
  // whole; the voxels of the others are asked one by one.
  constexpr int kBlock = 4;
  constexpr double kBlockRho = kBlock * kHalfDiagonal;
  if (index.beams() > 0 && lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2]) {
    int nb[3];
    for (int k = 0; k < 3; ++k) nb[k] = (hi[k] - lo[k]) / kBlock + 1;
    const std::size_t rowsOfBlocks = static_cast<std::size_t>(nb[1]) * static_cast<std::size_t>(nb[2]);
    detail::parallelChunks(rowsOfBlocks, 2, threads, [&](std::size_t begin, std::size_t end) {
      std::size_t localTests = 0, localAsked = 0;
      for (std::size_t row = begin; row < end; ++row) {
        const int by = lo[1] + kBlock * static_cast<int>(row % static_cast<std::size_t>(nb[1]));
        const int bz = lo[2] + kBlock * static_cast<int>(row / static_cast<std::size_t>(nb[1]));
        for (int bx = lo[0]; bx <= hi[0]; bx += kBlock) {
          const int b0[3] = {bx, by, bz};
          int b1[3];
          for (int k = 0; k < 3; ++k) b1[k] = std::min(b0[k] + kBlock, hi[k] + 1);  // exclusive
          bool anyUnknown = false;
          for (int z = b0[2]; z < b1[2] && !anyUnknown; ++z)
            for (int y = b0[1]; y < b1[1] && !anyUnknown; ++y) {
              const std::uint8_t* line = data + static_cast<std::ptrdiff_t>(y) * g.stride[1] + static_cast<std::ptrdiff_t>(z) * g.stride[2];
              for (int x = b0[0]; x < b1[0]; ++x) anyUnknown = anyUnknown || line[x] == kUnknown;
            }
          if (!anyUnknown) continue;
          const double blockNearest = nearestDistance(a, b0, b1);
          if (blockNearest > index.longest()) continue;
          const Eigen::Vector3d blockCentre = toScanner * Eigen::Vector3d(0.5 * (b0[0] + b1[0]) - a[0], 0.5 * (b0[1] + b1[1]) - a[1],
                                                                          0.5 * (b0[2] + b1[2]) - a[2]);
          const Footprint bf = footprintOf(index, blockCentre, kBlockRho);
          if (!index.reaches(bf.r0, bf.r1, bf.c0, bf.c1, blockNearest)) continue;
          for (int z = b0[2]; z < b1[2]; ++z) {
            for (int y = b0[1]; y < b1[1]; ++y) {
              std::uint8_t* line = data + static_cast<std::ptrdiff_t>(y) * g.stride[1] + static_cast<std::ptrdiff_t>(z) * g.stride[2];
              for (int x = b0[0]; x < b1[0]; ++x) {
                if (line[x] != kUnknown) continue;
                const int c[3] = {x, y, z}, c1[3] = {x + 1, y + 1, z + 1};
                const double nearest = nearestDistance(a, c, c1);
                if (nearest > index.longest()) continue;
                ++localAsked;
                const Eigen::Vector3d centre = toScanner * Eigen::Vector3d(x + 0.5 - a[0], y + 0.5 - a[1], z + 0.5 - a[2]);
                const Footprint f = footprintOf(index, centre);
                if (index.anyMeets(f.r0, f.r1, f.c0, f.c1, f.rc, f.cc, c, nearest, localTests)) line[x] = kTransparent;
              }
            }
          }
        }
      }
      tests.fetch_add(localTests, std::memory_order_relaxed);
      asked.fetch_add(localAsked, std::memory_order_relaxed);
    });
  }

  stats.scans += 1;
  stats.returns += scan.points.size();
  stats.returnsOutside += index.returnsOutside();
  stats.misses += scan.misses.size();
  stats.missesCarved += carveMisses ? scan.misses.size() : 0;
  stats.voxelTests += tests.load();
  stats.voxelsAsked += asked.load();
  stats.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace voxnav

// ScanSampling: a scanner model's angular sampling, or the one measured from a scan's returns.
//
// The measurement (estimateSampling): every return becomes a unit direction in the scanner frame,
// put in a hash of cubic cells on the unit sphere (only the cells around the sampled returns are
// kept, found with a bit mask). For up to 4,000 returns spread evenly through
// the scan, the nearest other direction is searched in the 27 cells around it, twice: among the
// neighbours whose offset is mostly in elevation (|d elevation| >= |d azimuth| * cos(elevation))
// and among those mostly in azimuth. The medians of the two nearest angles are the steps. On a
// lattice of steps (a, e) the nearest neighbour in elevation is e away and the nearest in azimuth
// a * cos(elevation); medians ignore the returns at edges and holes. The cell size is three
// times the mean spacing the returns would have over the sphere they cover (from the elevation
// range), so the true neighbours lie in the 27 cells; a lattice much coarser along one axis than
// the other (a tilting 2D scanner) is found by doubling the cell until the median is stable.

#include <voxnav/sensor/scan_sampling.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include <voxnav/core/memory.h>
#include <voxnav/core/parallel.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scanner_angles.h>

namespace voxnav {
namespace {

constexpr double kDeg = 180.0 / detail::kPi;

/// The q-quantile of `v` (which it reorders; asking again for another q gives the exact one too).
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct CellKey {
  std::int64_t operator()(int x, int y, int z) const {
    return (static_cast<std::int64_t>(x) + (1 << 20)) | ((static_cast<std::int64_t>(y) + (1 << 20)) << 21) |
           ((static_cast<std::int64_t>(z) + (1 << 20)) << 42);
  }
};

/// The returns' unit directions in the scanner frame, made from the points when asked (the same
/// arithmetic each time) rather than held: 24 bytes a return. Returns at the scanner or not finite
/// have none and are left out (then an index of the others is kept).
class Directions {
 public:
  explicit Directions(const ScanCloud& scan)
      : points_(scan.points), toScanner_(scan.pose.orientation.normalized().conjugate()), position_(scan.pose.position) {
    const auto valid = [this](std::size_t i) {
      const double n = (toScanner_ * (points_[i].cast<double>() - position_)).norm();
      return n > 0.0 && std::isfinite(n);
    };
    std::size_t i = 0;
    while (i < points_.size() && valid(i)) ++i;
    if (i == points_.size()) return;
    index_.reserve(points_.size());
    for (std::size_t k = 0; k < points_.size(); ++k) {
      if (valid(k)) index_.push_back(k);
    }
    indexed_ = true;
  }
  [[nodiscard]] std::size_t size() const { return indexed_ ? index_.size() : points_.size(); }
  [[nodiscard]] Eigen::Vector3d operator[](std::size_t k) const {
    const Eigen::Vector3d d = toScanner_ * (points_[indexed_ ? index_[k] : k].cast<double>() - position_);
    return d / d.norm();
  }

 private:
  const PointSet& points_;
  Eigen::Quaterniond toScanner_;
  Eigen::Vector3d position_;
  bool indexed_ = false;
  std::vector<std::size_t> index_;
};

/// The cells of size `cell` on [-1, 1]^3 as bits: which cells hold a sampled direction or touch one.
class CellMask {
 public:
  explicit CellMask(double cell) : cell_(cell), n_(static_cast<int>(std::ceil(2.0 / cell)) + 2) {
    bits_.assign((static_cast<std::size_t>(n_) * n_ * n_ + 63) / 64, 0);
  }
  void cellOf(const Eigen::Vector3d& d, int& x, int& y, int& z) const {
    x = static_cast<int>(std::floor(d.x() / cell_));
    y = static_cast<int>(std::floor(d.y() / cell_));
    z = static_cast<int>(std::floor(d.z() / cell_));
  }
  void set(int x, int y, int z) {
    const std::size_t i = index(x, y, z);
    bits_[i / 64] |= std::uint64_t{1} << (i % 64);
  }
  [[nodiscard]] bool test(int x, int y, int z) const {
    const std::size_t i = index(x, y, z);
    return (bits_[i / 64] >> (i % 64)) & 1u;
  }

 private:
  double cell_;
  int n_;
  std::vector<std::uint64_t> bits_;
  [[nodiscard]] std::size_t index(int x, int y, int z) const {
    const int h = n_ / 2;
    auto c = [&](int v) { return static_cast<std::size_t>(std::clamp(v + h, 0, n_ - 1)); };
    return (c(z) * static_cast<std::size_t>(n_) + c(y)) * static_cast<std::size_t>(n_) + c(x);
  }
};

/// The median nearest-neighbour angles (elevation-wise, azimuth-wise; radians) of `sample` among
/// `dirs`, with cells of size `cell`; NaN where fewer than a quarter of the samples found one.
/// Only the directions in the 27 cells around a sampled one are hashed (a bit mask finds them).
std::pair<double, double> nearestSteps(const Directions& dirs, const std::vector<std::size_t>& sample, double cell,
                                       int threads) {
  CellMask mask(cell);
  int x, y, z;
  for (const std::size_t i : sample) {
    mask.cellOf(dirs[i], x, y, z);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) mask.set(x + dx, y + dy, z + dz);
  }
  // The directions in masked cells, found chunk by chunk on `threads` threads and gathered in
  // chunk order: every cell's list is in increasing index order, as one thread would make it.
  const CellKey key;
  constexpr std::size_t kChunk = 1 << 16;
  std::vector<std::vector<std::pair<std::int64_t, std::uint32_t>>> found((dirs.size() + kChunk - 1) / kChunk);
  detail::parallelChunks(dirs.size(), kChunk, threads, [&](std::size_t begin, std::size_t end) {
    auto& mine = found[begin / kChunk];
    int cx, cy, cz;
    for (std::size_t i = begin; i < end; ++i) {
      mask.cellOf(dirs[i], cx, cy, cz);
      if (mask.test(cx, cy, cz)) mine.emplace_back(key(cx, cy, cz), static_cast<std::uint32_t>(i));
    }
  });
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  cells.reserve(sample.size() * 27);
  for (const auto& chunk : found) {
    for (const auto& [k, i] : chunk) cells[k].push_back(i);
  }
  std::vector<double> el, az;
  for (const std::size_t i : sample) {
    const Eigen::Vector3d d = dirs[i];
    const double phi = std::asin(std::clamp(d.z(), -1.0, 1.0)), theta = std::atan2(d.y(), d.x());
    const double cphi = std::cos(phi);
    double bestEl = std::numeric_limits<double>::infinity(), bestAz = bestEl;
    int cx, cy, cz;
    mask.cellOf(d, cx, cy, cz);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (const std::uint32_t j : it->second) {
            const Eigen::Vector3d e = dirs[j];
            const double angle = std::acos(std::clamp(d.dot(e), -1.0, 1.0));
            if (!(angle > 1e-6) || (angle >= bestEl && angle >= bestAz)) continue;
            const double dPhi = std::asin(std::clamp(e.z(), -1.0, 1.0)) - phi;
            double dTheta = std::atan2(e.y(), e.x()) - theta;
            if (dTheta > detail::kPi) dTheta -= 2 * detail::kPi;
            if (dTheta < -detail::kPi) dTheta += 2 * detail::kPi;
            if (std::abs(dPhi) >= std::abs(dTheta) * cphi) bestEl = std::min(bestEl, angle);
            else bestAz = std::min(bestAz, angle);
          }
        }
    if (std::isfinite(bestEl)) el.push_back(bestEl);
    if (std::isfinite(bestAz) && cphi > 1e-3) az.push_back(bestAz / cphi);  // as an azimuth step
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t enough = sample.size() / 4;
  return {el.size() >= std::max<std::size_t>(enough, 1) ? quantile(el, 0.5) : nan,
          az.size() >= std::max<std::size_t>(enough, 1) ? quantile(az, 0.5) : nan};
}

}  // namespace

ScanSampling samplingOf(const ScannerModel& scanner) {
  ScanSampling s;
  s.elevationStepDeg = scanner.elevationStepDeg;
  s.azimuthStepDeg = scanner.azimuthStepDeg;
  s.highestElevationDeg = scanner.elevationMaxDeg;
  s.lowestElevationDeg = scanner.elevationMaxDeg - static_cast<double>(scanner.rows - 1) * scanner.elevationStepDeg;
  s.estimated = false;
  return s;
}

ScanSampling estimateSampling(const ScanCloud& scan, int threads) {
  ScanSampling s;
  s.estimated = true;
  const Directions dirs(scan);
  if (dirs.size() < 16) return s;
  // Quantiles of the elevations as quantiles of z (asin is increasing).
  std::vector<double> heights;
  resizeOnHugePages(heights, dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) heights[i] = dirs[i].z();
  s.lowestElevationDeg = std::asin(std::clamp(quantile(heights, 0.001), -1.0, 1.0)) * kDeg;
  s.highestElevationDeg = std::asin(std::clamp(quantile(heights, 0.999), -1.0, 1.0)) * kDeg;

  const std::size_t want = std::min<std::size_t>(4000, dirs.size());
  std::vector<std::size_t> sample(want);
  for (std::size_t k = 0; k < want; ++k) sample[k] = k * dirs.size() / want;
  // Solid angle of the elevation band the returns cover, and the mean spacing over it.
  const double band = 2.0 * detail::kPi * (std::sin(s.highestElevationDeg / kDeg) - std::sin(s.lowestElevationDeg / kDeg));
  // (At least 1/320 of the sphere's diameter, so that the cell mask stays within 33 MB.)
  double cell = std::max(3.0 * std::sqrt(std::max(band, 1e-6) / static_cast<double>(dirs.size())), 2.0 / 638.0);
  std::pair<double, double> steps = nearestSteps(dirs, sample, cell, threads);
  // A lattice much coarser along one axis: grow the cells until both steps are found and stable.
  for (int round = 0; round < 6; ++round) {
    const bool found = std::isfinite(steps.first) && std::isfinite(steps.second);
    if (found && std::max(steps.first, steps.second) < 0.5 * cell) break;
    cell *= 2.0;
    steps = nearestSteps(dirs, sample, cell, threads);
  }
  if (std::isfinite(steps.first) && std::isfinite(steps.second)) {
    s.elevationStepDeg = steps.first * kDeg;
    s.azimuthStepDeg = steps.second * kDeg;
  }
  return s;
}

ScanSampling samplingOrEstimate(const ScanCloud& scan) {
  return scan.sampling.known() ? scan.sampling : estimateSampling(scan);
}

}  // namespace voxnav

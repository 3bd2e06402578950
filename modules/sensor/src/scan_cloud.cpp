// ScanCloud: the carver's and the registration's view of a scan, from every kind of source.
//
// What: a scan is a pose, the world end points of the beams that returned, and the world
// directions of the beams that did not (scan_cloud.h). Simulated scans and range images know
// every beam's direction from the scanner model. An organised cloud read from a file knows only
// its grid layout and its returns, so the directions of its holes are inferred.
//
// How (organised clouds): a spherical scanner samples a lattice of (azimuth, elevation) pairs
// whose rows share one angle and whose columns share the other. Each return is brought into the
// scanner frame, d = R^T (p - t) / |p - t|, and its azimuth and elevation taken as sines and
// cosines (d.y / r, d.x / r, d.z, r with r = |d.xy|: no trigonometric call per return). Two layouts are tried: rows of constant elevation and columns of constant
// azimuth (our PCDs, most row-major organised clouds), and the transpose (PTX, whose lines are
// vertical profiles). For each line the angle is the circular mean of its returns, and the
// layout whose lines scatter less about their means (mean absolute angular deviation) wins. A hole
// at (r, c) then gets the direction of (azimuth of its azimuth line, elevation of its elevation
// line); a hole on a line without any return gets none and is dropped. Azimuths are averaged
// weighted by the cosine of the elevation (as horizontal directions): near the zenith a float
// point's azimuth is noise, and unweighted, the zenith row moved a column's mean azimuth by up to
// 1.5 degrees on a 2 degree lattice.
//
// The lattice also gives the scan's angular sampling (ScanCloud::sampling), which the carving's
// evidence and the projection carver need: the median angle between neighbouring lines with
// returns, and the elevations of the extreme elevation lines. It is stated only when the returns
// lie on their lines (mean deviation under a quarter of a step): a pinhole camera's organised
// cloud has rows of equal image height, not of equal elevation, and is left to estimateSampling.
// For a terrestrial scan this replaces estimateSampling's nearest-neighbour search, a tenth of
// `voxnav carve`'s time, and it is exact where that search is a median of nearest angles.
//
// Cost: O(width * height) time in two passes over every point, the first on every core (each
// return's sines and cosines are made again in each rather than held), the layouts' scatter from
// about 131,000 points (four fast arctangents each), two atan2 per line; no memory per point beyond
// the misses: the lattice, moved in, is compacted in place into the returns.

#include <voxnav/sensor/scan_cloud.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <voxnav/core/fast_math.h>
#include <voxnav/core/parallel.h>

namespace voxnav {

namespace {

bool finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

Eigen::Vector3f worldDirection(const Pose& pose, const Eigen::Vector3d& scannerDir) {
  return (pose.orientation * scannerDir).normalized().cast<float>();
}

/// Circular means of angles gathered per line, from each angle's sine and cosine.
struct LineAngles {
  std::vector<double> sinSum, cosSum;
  std::vector<std::size_t> count;
  explicit LineAngles(std::size_t lines) : sinSum(lines, 0.0), cosSum(lines, 0.0), count(lines, 0) {}
  void add(std::size_t line, double sinA, double cosA) {
    sinSum[line] += sinA;
    cosSum[line] += cosA;
    ++count[line];
  }
  void add(const LineAngles& o) {
    for (std::size_t i = 0; i < count.size(); ++i) {
      sinSum[i] += o.sinSum[i];
      cosSum[i] += o.cosSum[i];
      count[i] += o.count[i];
    }
  }
  /// The mean of every line, once: (sine, cosine) of the mean and the mean itself.
  struct Mean {
    double sin = 0.0, cos = 1.0, angle = 0.0;
  };
  [[nodiscard]] std::vector<Mean> means() const {
    std::vector<Mean> out(count.size());
    for (std::size_t i = 0; i < count.size(); ++i) {
      const double n = std::hypot(sinSum[i], cosSum[i]);
      if (count[i] == 0 || !(n > 0.0)) continue;
      out[i] = {sinSum[i] / n, cosSum[i] / n, std::atan2(sinSum[i], cosSum[i])};
    }
    return out;
  }
};

/// |a - b| of two angles given by sine and cosine, wrapped to [0, pi] (within fastAtan2's error:
/// it only compares how much two layouts scatter).
double angularGap(double sinA, double cosA, const LineAngles::Mean& b) {
  return std::abs(fastAtan2(sinA * b.cos - cosA * b.sin, cosA * b.cos + sinA * b.sin));
}

/// The median of the angles between neighbouring lines that both hold returns (wrapped to
/// [0, pi]); NaN with fewer than 3 such pairs.
double medianLineStep(const std::vector<LineAngles::Mean>& mean, const std::vector<std::size_t>& count) {
  std::vector<double> steps;
  for (std::size_t i = 0; i + 1 < mean.size(); ++i) {
    if (count[i] == 0 || count[i + 1] == 0) continue;
    const LineAngles::Mean &a = mean[i], &b = mean[i + 1];
    steps.push_back(std::abs(std::atan2(b.sin * a.cos - b.cos * a.sin, b.cos * a.cos + b.sin * a.sin)));
  }
  if (steps.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  return *mid;
}

}  // namespace

ScanCloud scanCloudFrom(const ScanResult& scan) {
  ScanCloud out;
  out.name = scan.station.name;
  out.pose = scan.station.pose;
  out.maxRange = scan.scanner.maxRange;
  out.sampling = samplingOf(scan.scanner);
  const int rows = scan.image.rows, columns = scan.image.columns;
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns);
  if (scan.points.size() != n) {
    throw std::invalid_argument("scanCloudFrom: scan '" + scan.station.name + "' holds " +
                                std::to_string(scan.points.size()) + " points for a " + std::to_string(rows) + " x " +
                                std::to_string(columns) + " range image");
  }
  out.points.reserve(scan.hits);
  out.misses.reserve(n - std::min(n, scan.hits));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const Eigen::Vector3f& p = scan.points[static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) +
                                             static_cast<std::size_t>(c)];
      if (finite(p)) {
        out.points.push_back(p);
      } else {
        out.misses.push_back(worldDirection(out.pose, scan.scanner.direction(r, c)));
      }
    }
  }
  return out;
}

ScanCloud scanCloudFromRangeImage(const RangeImage& image, const ScannerModel& scanner, const Pose& pose,
                                  const std::string& name) {
  if (image.rows != scanner.rows || image.columns != scanner.columns ||
      image.range.size() != static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.columns)) {
    throw std::invalid_argument("range image '" + name + "' is " + std::to_string(image.rows) + " x " +
                                std::to_string(image.columns) + " but scanner '" + scanner.name + "' has " +
                                std::to_string(scanner.rows) + " x " + std::to_string(scanner.columns) + " beams");
  }
  ScanCloud out;
  out.name = name;
  out.pose = pose;
  out.maxRange = scanner.maxRange;
  out.sampling = samplingOf(scanner);
  const Eigen::Vector3d t = pose.position;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.columns; ++c) {
      const float range = image.at(r, c);
      const Eigen::Vector3d d = pose.orientation * scanner.direction(r, c);
      if (std::isfinite(range) && range > 0.0f) {
        out.points.push_back((t + static_cast<double>(range) * d).cast<float>());
      } else {
        out.misses.push_back(d.normalized().cast<float>());
      }
    }
  }
  return out;
}

ScanCloud scanCloudFromOrganised(PointSet organised, int width, int height, const Pose& pose, const std::string& name,
                                 std::size_t* dropped) {
  if (width < 0 || height < 0 ||
      organised.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("scanCloudFromOrganised: '" + name + "' holds " + std::to_string(organised.size()) +
                                " points, not " + std::to_string(width) + " x " + std::to_string(height));
  }
  ScanCloud out;
  out.name = name;
  out.pose = pose;
  // The returns are the lattice's finite points in their order: the lattice itself, compacted in
  // place once the misses are known (no copy).
  const auto keepReturns = [&out, &organised] {
    organised.erase(std::remove_if(organised.begin(), organised.end(), [](const Eigen::Vector3f& p) { return !finite(p); }),
                    organised.end());
    out.points = std::move(organised);
  };
  const auto holes = static_cast<std::size_t>(std::count_if(organised.begin(), organised.end(),
                                                            [](const Eigen::Vector3f& p) { return !finite(p); }));
  if (dropped != nullptr) *dropped = 0;
  if (height <= 1 || width <= 1 || holes == organised.size()) {
    if (dropped != nullptr && holes > 0) *dropped = holes;
    keepReturns();
    return out;
  }
  const auto W = static_cast<std::size_t>(width), H = static_cast<std::size_t>(height);
  const Eigen::Matrix3d toScanner = pose.orientation.conjugate().toRotationMatrix();
  const Eigen::Vector3d t = pose.position;
  // A return's azimuth and elevation as sines and cosines in the scanner frame (no trigonometric
  // call: sin az = y / r, cos el = r / |d|, ...), made again in each pass rather than held (32
  // bytes a point); false for a miss and for a return on the scanner's axis (no azimuth).
  struct Angles {
    double sinAz, cosAz, sinEl, cosEl;
  };
  const auto anglesOf = [&](std::size_t i, Angles& a) {
    const Eigen::Vector3f& p = organised[i];
    if (!finite(p)) return false;
    const Eigen::Vector3d d = toScanner * (p.cast<double>() - t);
    const double r = std::sqrt(d.x() * d.x() + d.y() * d.y()), len = d.norm();
    if (!(r > 0.0) || !(len > 0.0)) return false;
    a = {d.y() / r, d.x() / r, std::clamp(d.z() / len, -1.0, 1.0), r / len};
    return true;
  };
  // Per row and per column: azimuth and elevation means (both layouts at once). In parallel over
  // a fixed number of blocks of rows, each with its own column sums, added in block order: the
  // same sums for any thread count. (One thread: a tenth of a terrestrial `voxnav carve`.)
  LineAngles rowAz(H), rowEl(H), colAz(W), colEl(W);
  constexpr std::size_t kBlocks = 8;
  const std::size_t blockRows = (H + kBlocks - 1) / kBlocks;
  std::vector<LineAngles> blockAz(kBlocks, LineAngles(W)), blockEl(kBlocks, LineAngles(W));
  detail::parallelChunks(H, blockRows, 0, [&](std::size_t begin, std::size_t end) {
    LineAngles &cAz = blockAz[begin / blockRows], &cEl = blockEl[begin / blockRows];
    Angles a{};
    for (std::size_t r = begin; r < end; ++r) {
      // The row's sums in registers, added in the same order as one at a time.
      double azSin = 0.0, azCos = 0.0, elSin = 0.0, elCos = 0.0;
      std::size_t n = 0;
      for (std::size_t c = 0; c < W; ++c) {
        if (!anglesOf(r * W + c, a)) continue;
        // Azimuths weighted by the cosine of the elevation (the return's horizontal direction):
        // near the zenith and the nadir a float point's azimuth is noise, and one such return in
        // a column of 1,800 moved its mean by a third of a 0.1 degree step.
        const double hs = a.sinAz * a.cosEl, hc = a.cosAz * a.cosEl;
        azSin += hs;
        azCos += hc;
        elSin += a.sinEl;
        elCos += a.cosEl;
        ++n;
        cAz.add(c, hs, hc);
        cEl.add(c, a.sinEl, a.cosEl);
      }
      rowAz.sinSum[r] = azSin;
      rowAz.cosSum[r] = azCos;
      rowAz.count[r] = n;
      rowEl.sinSum[r] = elSin;
      rowEl.cosSum[r] = elCos;
      rowEl.count[r] = n;
    }
  });
  for (std::size_t b = 0; b < kBlocks; ++b) {
    colAz.add(blockAz[b]);
    colEl.add(blockEl[b]);
  }
  Angles a{};
  const auto rowAzMean = rowAz.means(), rowElMean = rowEl.means(), colAzMean = colAz.means(), colElMean = colEl.means();
  // Which layout: rows of one elevation (A) or rows of one azimuth (B)?
  // (On about 131,000 lattice points evenly spread, an odd stride so that they meet every column
  // of an even width: the layouts' scatter differs by orders of magnitude, and these four fast
  // arctangents per point were a tenth of a terrestrial scan's carving.)
  double spreadA = 0.0, spreadB = 0.0;
  std::size_t spreadCount = 0;
  const std::size_t stride = std::max<std::size_t>(1, W * H / 131072) | 1;
  for (std::size_t i = 0; i < W * H; i += stride) {
    if (!anglesOf(i, a)) continue;
    const std::size_t r = i / W, c = i % W;
    spreadA += angularGap(a.sinEl, a.cosEl, rowElMean[r]) + a.cosEl * angularGap(a.sinAz, a.cosAz, colAzMean[c]);
    spreadB += a.cosEl * angularGap(a.sinAz, a.cosAz, rowAzMean[r]) + angularGap(a.sinEl, a.cosEl, colElMean[c]);
    ++spreadCount;
  }
  const bool rowsAreElevation = spreadA <= spreadB;
  // The angular sampling, from the lattice itself: the median angle between neighbouring lines and
  // the extreme elevation lines. Only for a spherical lattice: when the returns scatter about
  // their lines by more than a quarter of a step (a pinhole camera's organised cloud, a scan whose
  // rows wander), it is left to estimateSampling.
  {
    const LineAngles& elLines = rowsAreElevation ? rowEl : colEl;
    const LineAngles& azLines = rowsAreElevation ? colAz : rowAz;
    const auto& elMean = rowsAreElevation ? rowElMean : colElMean;
    const auto& azMean = rowsAreElevation ? colAzMean : rowAzMean;
    const double elStep = medianLineStep(elMean, elLines.count), azStep = medianLineStep(azMean, azLines.count);
    // Mean deviation of a return from its elevation line and from its azimuth line (radians).
    const double scatter = spreadCount == 0 ? 0.0 : 0.5 * std::min(spreadA, spreadB) / static_cast<double>(spreadCount);
    if (std::isfinite(elStep) && std::isfinite(azStep) && elStep > 0.0 && azStep > 0.0 && scatter < 0.25 * std::min(elStep, azStep)) {
      double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
      for (std::size_t i = 0; i < elMean.size(); ++i) {
        if (elLines.count[i] == 0) continue;
        lowest = std::min(lowest, elMean[i].angle);
        highest = std::max(highest, elMean[i].angle);
      }
      constexpr double kDeg = 180.0 / kPi;
      out.sampling.elevationStepDeg = elStep * kDeg;
      out.sampling.azimuthStepDeg = azStep * kDeg;
      out.sampling.lowestElevationDeg = lowest * kDeg;
      out.sampling.highestElevationDeg = highest * kDeg;
      out.sampling.estimated = true;
    }
  }
  if (holes == 0) {
    keepReturns();
    return out;
  }
  std::size_t lost = 0;
  out.misses.reserve(holes);
  for (std::size_t r = 0; r < H; ++r) {
    for (std::size_t c = 0; c < W; ++c) {
      if (finite(organised[r * W + c])) continue;
      const LineAngles& azLine = rowsAreElevation ? colAz : rowAz;
      const LineAngles& elLine = rowsAreElevation ? rowEl : colEl;
      const std::size_t ai = rowsAreElevation ? c : r, ei = rowsAreElevation ? r : c;
      if (azLine.count[ai] == 0 || elLine.count[ei] == 0) {
        ++lost;
        continue;
      }
      const double az = (rowsAreElevation ? colAzMean : rowAzMean)[ai].angle;
      const double el = (rowsAreElevation ? rowElMean : colElMean)[ei].angle;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      out.misses.push_back(worldDirection(pose, d));
    }
  }
  if (dropped != nullptr) *dropped = lost;
  keepReturns();
  return out;
}

}  // namespace voxnav

// ScanCloud: the carver's and the registration's view of a scan, from every kind of source.
//
// What: a scan is a pose, the world end points of the beams that returned, and the world
// directions of the beams that did not (scan_cloud.h). Simulated scans and range images know
// every beam's direction from the scanner model. An organised cloud read from a file knows only
// its grid layout and its returns, so the directions of its holes are inferred.
//
// How (organised clouds): a spherical scanner samples a lattice of (azimuth, elevation) pairs
// whose rows share one angle and whose columns share the other. Each return is brought into the
// scanner frame, d = R^T (p - t) / |p - t|, and its azimuth atan2(d.y, d.x) and elevation
// asin(d.z) are taken. Two layouts are tried: rows of constant elevation and columns of constant
// azimuth (our PCDs, most row-major organised clouds), and the transpose (PTX, whose lines are
// vertical profiles). For each line the angle is the circular mean of its returns, and the
// layout whose lines scatter less about their means (mean absolute angular deviation) wins. A hole
// at (r, c) then gets the direction of (azimuth of its azimuth line, elevation of its elevation
// line); a hole on a line without any return gets none and is dropped.
//
// Cost: O(width * height) time; O(width + height) extra memory beyond the output.

#include <voxnav/sensor/scan_cloud.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace voxnav {

namespace {

bool finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

Eigen::Vector3f worldDirection(const Pose& pose, const Eigen::Vector3d& scannerDir) {
  return (pose.orientation * scannerDir).normalized().cast<float>();
}

/// Circular means of angles gathered per line, and the mean absolute deviation about them.
struct LineAngles {
  std::vector<double> sinSum, cosSum;
  std::vector<std::size_t> count;
  explicit LineAngles(std::size_t lines) : sinSum(lines, 0.0), cosSum(lines, 0.0), count(lines, 0) {}
  void add(std::size_t line, double a) {
    sinSum[line] += std::sin(a);
    cosSum[line] += std::cos(a);
    ++count[line];
  }
  [[nodiscard]] double mean(std::size_t line) const { return std::atan2(sinSum[line], cosSum[line]); }
};

double angularGap(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * 3.14159265358979323846);
  return std::abs(d);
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

ScanCloud scanCloudFromOrganised(const PointSet& organised, int width, int height, const Pose& pose,
                                 const std::string& name, std::size_t* dropped) {
  if (width < 0 || height < 0 ||
      organised.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("scanCloudFromOrganised: '" + name + "' holds " + std::to_string(organised.size()) +
                                " points, not " + std::to_string(width) + " x " + std::to_string(height));
  }
  ScanCloud out;
  out.name = name;
  out.pose = pose;
  std::size_t holes = 0;
  for (const Eigen::Vector3f& p : organised) {
    if (finite(p)) out.points.push_back(p); else ++holes;
  }
  if (dropped != nullptr) *dropped = 0;
  if (holes == 0) return out;
  if (height <= 1 || width <= 1) {
    if (dropped != nullptr) *dropped = holes;
    return out;
  }
  const auto W = static_cast<std::size_t>(width), H = static_cast<std::size_t>(height);
  const Eigen::Matrix3d toScanner = pose.orientation.conjugate().toRotationMatrix();
  const Eigen::Vector3d t = pose.position;
  // Per row and per column: azimuth and elevation means (both layouts at once).
  LineAngles rowAz(H), rowEl(H), colAz(W), colEl(W);
  auto anglesOf = [&](const Eigen::Vector3f& p, double& az, double& el) {
    const Eigen::Vector3d d = (toScanner * (p.cast<double>() - t));
    const double len = d.norm();
    if (!(len > 0.0)) return false;
    az = std::atan2(d.y(), d.x());
    el = std::asin(std::clamp(d.z() / len, -1.0, 1.0));
    return true;
  };
  for (std::size_t r = 0; r < H; ++r) {
    for (std::size_t c = 0; c < W; ++c) {
      const Eigen::Vector3f& p = organised[r * W + c];
      double az = 0, el = 0;
      if (!finite(p) || !anglesOf(p, az, el)) continue;
      rowAz.add(r, az); rowEl.add(r, el); colAz.add(c, az); colEl.add(c, el);
    }
  }
  // Which layout: rows of one elevation (A) or rows of one azimuth (B)?
  double spreadA = 0.0, spreadB = 0.0;
  for (std::size_t r = 0; r < H; ++r) {
    for (std::size_t c = 0; c < W; ++c) {
      const Eigen::Vector3f& p = organised[r * W + c];
      double az = 0, el = 0;
      if (!finite(p) || !anglesOf(p, az, el)) continue;
      spreadA += angularGap(el, rowEl.mean(r)) + angularGap(az, colAz.mean(c));
      spreadB += angularGap(az, rowAz.mean(r)) + angularGap(el, colEl.mean(c));
    }
  }
  const bool rowsAreElevation = spreadA <= spreadB;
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
      const double az = azLine.mean(ai), el = elLine.mean(ei);
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      out.misses.push_back(worldDirection(pose, d));
    }
  }
  if (dropped != nullptr) *dropped = lost;
  return out;
}

}  // namespace voxnav

// 3DTK scans (scanNNN.3d + scanNNN.pose) read into our frame, and written back.
//
// What: 3DTK keeps a scan as ASCII points in centimetres in the scanner's frame of a left-handed,
// y-up coordinate system, and the scan's pose as a position and three Euler angles. We return
// world points in metres in our right-handed z-up frame with the pose converted (threedtk.h gives
// the matrices: p = 0.01 * P * p3 for points, R = P * M3 * P^T for the rotation).
//
// How: the .pose file is read first (a missing one is an error: a scan without its pose cannot
// be placed). The .3d file is read in one piece and parsed line by line with std::from_chars
// (locale-independent, no allocation per number); each point is range-filtered in the scanner
// frame (3DTK's PointFilter does the same, before the pose), converted with P, and mapped into
// the world with the pose. config.ini's `min=` / `max=` (cm) give the default range limits; a
// point at the maximum range is the scanner's "no echo" and becomes a miss (its direction).
//
// Cost: O(file size) time; the file's bytes plus the points in memory.
//
// Reference: 3DTK, src/scanio/scan_io_uos.cc and helper.cc (readASCII, uosHeaderTest,
// readPoseHelper) and include/slam6d/globals.icc (EulerToMatrix4, transform3, Matrix4ToEuler).

#include <voxnav/io/threedtk.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <Eigen/Geometry>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>

#include "coordinates.h"
#include "text_numbers.h"

namespace voxnav::io {

namespace {

using detail::isBlank;
using detail::parseNumbers;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string readWholeFile(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, std::string("no such file (") + what + ")");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, std::string("is a directory, not ") + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open ") + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// 3DTK's optional first line "W x H".
bool isUosHeader(const char* begin, const char* end) {
  while (end > begin && isBlank(end[-1])) --end;
  const char* p = begin;
  const char* d = p;
  while (p < end && *p >= '0' && *p <= '9') ++p;
  if (p == d || end - p < 4 || p[0] != ' ' || p[1] != 'x' || p[2] != ' ') return false;
  p += 3;
  d = p;
  while (p < end && *p >= '0' && *p <= '9') ++p;
  return p != d && p == end;
}

struct Ranges {
  double minCm = 0.0, maxCm = 0.0;  // 0 = none
  bool haveMin = false, haveMax = false;
};

/// config.ini: `key=value` lines, `#` comments; only min and max are used.
Ranges readConfigIni(const std::string& path) {
  Ranges r;
  const std::string text = readWholeFile(path, "a 3DTK config.ini");
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      const auto a = s.find_first_not_of(" \t\r");
      const auto b = s.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key != "min" && key != "max") continue;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (ec != std::errc() || ptr != value.data() + value.size() || !(v >= 0.0) || !std::isfinite(v)) {
      throw InputError(path, "'" + key + "' is not a distance in cm: '" + value + "'", n);
    }
    if (key == "min")
      r.minCm = v, r.haveMin = true;
    else
      r.maxCm = v, r.haveMax = true;
  }
  return r;
}

std::string poseFileOf(const std::string& path3d) {
  std::filesystem::path p(path3d);
  p.replace_extension(".pose");
  return p.string();
}

std::string formatNumber(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// The two lines of a .pose file: position (cm), Euler angles (degrees).
void readPoseFile(const std::string& path, Eigen::Vector3d& positionCm, Eigen::Vector3d& eulerDeg) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path, "missing pose file: a 3DTK scan needs its .pose beside the .3d file");
  }
  const std::string text = readWholeFile(path, "a 3DTK pose file");
  std::vector<double> values, numbers;
  std::string bad;
  int line = 0, dataLines = 0, positionLine = 0, angleLine = 0;
  std::size_t start = 0;
  while (start <= text.size() && dataLines < 2) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    if (!parseNumbers(text.data() + start, text.data() + end, numbers, bad)) {
      throw InputError(path, "not a number: '" + bad + "'", line);
    }
    if (!numbers.empty()) {
      if (numbers.size() != 3) {
        throw InputError(path,
                         std::string("expected 3 numbers (") +
                             (dataLines == 0 ? "position, cm" : "Euler angles, degrees") + "), got " +
                             std::to_string(numbers.size()),
                         line);
      }
      values.insert(values.end(), numbers.begin(), numbers.end());
      (dataLines == 0 ? positionLine : angleLine) = line;
      ++dataLines;
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  if (dataLines < 2) {
    throw InputError(path, dataLines == 0 ? "empty pose file (expected a position line and an angle line)"
                                          : "the pose file has no second line (Euler angles, degrees)");
  }
  positionCm = Eigen::Vector3d(values[0], values[1], values[2]);
  eulerDeg = Eigen::Vector3d(values[3], values[4], values[5]);
  // The position in metres within the bound of every reader (coordinates.h); angles finite (a
  // turn of 1e308 degrees is no orientation: its sine and cosine have lost every digit).
  detail::requirePlausible(Eigen::Vector3d(0.01 * positionCm), path, "the position (m)", positionLine);
  if (!eulerDeg.allFinite() || eulerDeg.cwiseAbs().maxCoeff() > 1e6) {
    std::ostringstream angles;
    angles << '(' << eulerDeg.x() << ", " << eulerDeg.y() << ", " << eulerDeg.z() << ')';
    throw InputError(path, "the Euler angles " + angles.str() + " are not finite angles in degrees", angleLine);
  }
}

}  // namespace

Eigen::Matrix3d threeDtkAxes() {
  Eigen::Matrix3d p;
  p << 0, 0, 1,  //
      -1, 0, 0,  //
      0, 1, 0;
  return p;
}

Eigen::Matrix3d threeDtkRotation(const Eigen::Vector3d& eulerDeg) {
  const Eigen::Vector3d a = eulerDeg * kDeg;
  return (Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Vector3d fromThreeDtk(const Eigen::Vector3d& pointCm) { return 0.01 * (threeDtkAxes() * pointCm); }

Pose poseFromThreeDtk(const Eigen::Vector3d& positionCm, const Eigen::Vector3d& eulerDeg) {
  const Eigen::Matrix3d P = threeDtkAxes();
  Pose pose;
  pose.position = fromThreeDtk(positionCm);
  pose.orientation = Eigen::Quaterniond(P * threeDtkRotation(eulerDeg) * P.transpose()).normalized();
  return pose;
}

void poseToThreeDtk(const Pose& pose, Eigen::Vector3d& positionCm, Eigen::Vector3d& eulerDeg) {
  const Eigen::Matrix3d P = threeDtkAxes();
  positionCm = 100.0 * (P.transpose() * pose.position);
  const Eigen::Matrix3d M = P.transpose() * pose.orientation.normalized().toRotationMatrix() * P;
  // 3DTK's Matrix4ToEuler, in row/column terms: M(0,2) = sin ry.
  const double s = std::clamp(M(0, 2), -1.0, 1.0);
  const double ry = M(0, 0) > 0.0 ? std::asin(s) : kPi - std::asin(s);
  const double c = std::cos(ry);
  double rx = 0.0, rz = 0.0;
  if (std::abs(c) > 0.005) {
    rx = std::atan2(-M(1, 2) / c, M(2, 2) / c);
    rz = std::atan2(-M(0, 1) / c, M(0, 0) / c);
  } else {
    rz = std::atan2(M(1, 0), M(1, 1));
  }
  eulerDeg = Eigen::Vector3d(rx, ry, rz) / kDeg;
}

ScanCloud readThreeDtkScan(const std::string& path, const ThreeDtkOptions& options) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) throw InputError(path, "no such file (a 3DTK scan)");
  Eigen::Vector3d positionCm, eulerDeg;
  readPoseFile(poseFileOf(path), positionCm, eulerDeg);

  Ranges ranges;
  if (options.useConfigIni) {
    const std::filesystem::path ini = p.parent_path() / "config.ini";
    if (std::filesystem::is_regular_file(ini, ec)) ranges = readConfigIni(ini.string());
  }
  const double minCm = options.minRange ? *options.minRange * 100.0 : (ranges.haveMin ? ranges.minCm : 0.0);
  const double maxCm = options.maxRange ? *options.maxRange * 100.0 : (ranges.haveMax ? ranges.maxCm : 0.0);
  if (!(minCm >= 0.0) || !(maxCm >= 0.0)) throw std::invalid_argument("readThreeDtkScan: negative range limit");

  ScanCloud out;
  out.name = p.stem().string();
  out.pose = poseFromThreeDtk(positionCm, eulerDeg);
  out.maxRange = maxCm / 100.0;
  const Eigen::Matrix3d P = threeDtkAxes();
  // World point from scanner point s3 (cm): R * (0.01 P s3) + t = (0.01 R P) s3 + t.
  const Eigen::Matrix3d A = 0.01 * (out.pose.orientation.toRotationMatrix() * P);
  const Eigen::Vector3d t = out.pose.position;
  const double min2 = minCm * minCm;
  const double atMaxCm = maxCm > 0.0 ? std::max(0.0, maxCm - options.maxRangeTolerance * 100.0) : 0.0;
  const double atMax2 = atMaxCm * atMaxCm;
  const bool checkMax = maxCm > 0.0 && options.atMaxRange != MaxRangePoints::Keep;
  const Eigen::Matrix3d toWorldDirection = out.pose.orientation.toRotationMatrix() * P;

  const std::string text = readWholeFile(path, "a 3DTK scan");
  out.points.reserve(text.size() / 24);
  std::vector<double> numbers;
  std::string bad;
  int line = 0;
  bool first = true;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    const char* b = text.data() + start;
    const char* e = text.data() + end;
    start = end + 1;
    if (first) {
      first = false;
      if (isUosHeader(b, e)) continue;
    }
    if (!parseNumbers(b, e, numbers, bad)) throw InputError(path, "not a number: '" + bad + "'", line);
    if (numbers.empty()) continue;
    if (numbers.size() < 3) {
      throw InputError(path,
                       "expected x y z (cm) and optional further columns, got " + std::to_string(numbers.size()) +
                           " number" + (numbers.size() == 1 ? "" : "s"),
                       line);
    }
    const Eigen::Vector3d s(numbers[0], numbers[1], numbers[2]);
    // Checked before the range tests: a point 1e200 cm away is no beam at the maximum range.
    const Eigen::Vector3d world = A * s + t;
    detail::requirePlausible(world, path, "the point in the world frame (m)", line);
    const double r2 = s.squaredNorm();
    if (r2 < min2) continue;
    if (checkMax && r2 >= atMax2) {
      if (options.atMaxRange == MaxRangePoints::Miss)
        out.misses.push_back((toWorldDirection * s).normalized().cast<float>());
      continue;
    }
    out.points.push_back(world.cast<float>());
  }
  return out;
}

std::vector<ScanCloud> readThreeDtkDirectory(const std::string& directory, const ThreeDtkOptions& options) {
  std::vector<ScanCloud> scans;
  for (int i = 0; i < 1000; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "scan%03d.3d", i);
    const std::filesystem::path file = std::filesystem::path(directory) / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) break;
    scans.push_back(readThreeDtkScan(file.string(), options));
  }
  if (scans.empty()) throw InputError(directory, "no 3DTK scan (scan000.3d) in this directory");
  return scans;
}

void writeThreeDtkScan(const std::string& path, const ScanCloud& scan) {
  const std::filesystem::path p(path);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".3d") throw std::invalid_argument("writeThreeDtkScan: " + path + " does not end in .3d");
  Eigen::Vector3d positionCm, eulerDeg;
  poseToThreeDtk(scan.pose, positionCm, eulerDeg);
  const Eigen::Matrix3d P = threeDtkAxes();
  // s3 = 100 P^T R^T (w - t)
  const Eigen::Matrix3d B = 100.0 * (P.transpose() * scan.pose.orientation.normalized().toRotationMatrix().transpose());
  std::string text;
  text.reserve(scan.points.size() * 32);
  for (const Eigen::Vector3f& w : scan.points) {
    const Eigen::Vector3d s = B * (w.cast<double>() - scan.pose.position);
    text += formatNumber(s.x(), 4) + ' ' + formatNumber(s.y(), 4) + ' ' + formatNumber(s.z(), 4) + '\n';
  }
  writeAtomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + path);
  });
  const std::string pose = formatNumber(positionCm.x(), 6) + ' ' + formatNumber(positionCm.y(), 6) + ' ' +
                           formatNumber(positionCm.z(), 6) + '\n' + formatNumber(eulerDeg.x(), 9) + ' ' +
                           formatNumber(eulerDeg.y(), 9) + ' ' + formatNumber(eulerDeg.z(), 9) + '\n';
  const std::string posePath = poseFileOf(path);
  writeAtomically(posePath, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << pose;
    if (!out.flush()) throw std::runtime_error("cannot write " + posePath);
  });
}

}  // namespace voxnav::io

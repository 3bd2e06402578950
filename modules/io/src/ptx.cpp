// Leica PTX scans: reader (several organised scans per file) and writer.
//
// What: each scan of a PTX file is a 10-line header (grid size, registered position and axes,
// the 4x4 scanner-to-world matrix in row-vector form) and columns x rows point lines in the
// scanner's frame, column after column, with `0 0 0` for beams without a return (ptx.h).
//
// How: the file is mapped (file_bytes.h) and its lines parsed in place with std::from_chars. A scan's header gives the
// pose (R(i, j) = M(j, i), t = the fourth row), checked to be a rotation; each point goes to
// the world as R p + t, a zero point becomes a NaN placeholder. The grid, in file order, is an
// organised cloud whose lines are PTX's columns (vertical profiles), so scanCloudFromOrganised
// (width = rows, height = columns) finds the returns' constant-azimuth and constant-elevation
// lines and gives each hole its direction.
//
// Cost: O(points) time; one scan's grid (12 bytes per beam) in memory at a time, besides the
// output. The writer formats with std::to_chars (fixed, 6 decimals) into 4 MB chunks.
//
// Reference: Leica Cyclone's PTX description (as collected by P. Bourke, "PTX plain text data
// format", 2015); CloudCompare's and LAStools' PTX importers apply the matrix the same way.

#include <voxnav/io/ptx.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <charconv>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>

#include "coordinates.h"
#include "file_bytes.h"
#include "text_numbers.h"

namespace voxnav::io {

namespace {

/// The lines of the mapped file, parsed in place.
class LineSource {
 public:
  explicit LineSource(const std::string& path) : path_(path), file_(path), lines_{file_.data(), file_.data() + file_.size()} {}
  /// The next line with at least one number (blank lines are skipped); false at the end.
  bool next(std::vector<double>& numbers) {
    const char* b;
    const char* e;
    while (lines_.next(b, e)) {
      if (!detail::parseNumbers(b, e, numbers, bad_)) {
        throw InputError(path_, "not a number: '" + bad_ + "'", lines_.line);
      }
      if (!numbers.empty()) return true;
    }
    return false;
  }
  [[nodiscard]] int line() const { return lines_.line; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// Bytes after the current line.
  [[nodiscard]] std::size_t remaining() const { return static_cast<std::size_t>(lines_.end - lines_.pos); }

 private:
  std::string path_;
  detail::MappedFile file_;
  detail::LineCursor lines_;
  std::string bad_;
};

[[noreturn]] void truncatedHeader(const LineSource& src, int scan, const char* what) {
  throw InputError(src.path(),
                   "scan " + std::to_string(scan + 1) + ": the header ends before " + what + " (truncated file?)",
                   src.line());
}

int gridCount(const LineSource& src, const std::vector<double>& v, const char* what) {
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < 1 || v[0] > 1.0e8) {
    throw InputError(src.path(), std::string("expected the number of ") + what + " (one positive integer)", src.line());
  }
  return static_cast<int>(v[0]);
}

/// Appends `v` with 6 decimals (micrometres), as "%.6f" would, without printf's cost.
void appendFixed(std::string& out, double v) {
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  out.append(buf, r.ptr);
}

void appendFixed(std::string& out, const Eigen::Vector3d& v, const char* end) {
  for (int a = 0; a < 3; ++a) {
    appendFixed(out, v[a]);
    out += a < 2 ? " " : end;
  }
}

}  // namespace

std::vector<ScanCloud> readPtx(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a PTX file");
  LineSource src(path);
  const std::string stem = std::filesystem::path(path).stem().string();
  std::vector<ScanCloud> scans;
  std::vector<double> v;
  for (int scan = 0; src.next(v); ++scan) {
    const int columns = gridCount(src, v, "columns");
    if (!src.next(v)) truncatedHeader(src, scan, "the number of rows");
    const int rows = gridCount(src, v, "rows");
    const std::size_t count = static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
    static const char* const kThree[] = {"the scanner position", "the scanner's X axis", "the scanner's Y axis",
                                         "the scanner's Z axis"};
    for (const char* what : kThree) {
      if (!src.next(v)) truncatedHeader(src, scan, what);
      if (v.size() != 3) {
        throw InputError(path, std::string("expected 3 numbers (") + what + "), got " + std::to_string(v.size()),
                         src.line());
      }
    }
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      if (!src.next(v)) truncatedHeader(src, scan, "the end of the 4x4 matrix");
      if (v.size() != 4) {
        throw InputError(
            path,
            "expected 4 numbers (row " + std::to_string(r + 1) + " of the 4x4 matrix), got " + std::to_string(v.size()),
            src.line());
      }
      for (int c = 0; c < 4; ++c) M(r, c) = v[static_cast<std::size_t>(c)];
    }
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>().transpose();
    const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orth > 1e-3 || R.determinant() < 0.0 || std::abs(M(0, 3)) > 1e-6 || std::abs(M(1, 3)) > 1e-6 ||
        std::abs(M(2, 3)) > 1e-6 || std::abs(M(3, 3) - 1.0) > 1e-6) {
      throw InputError(path,
                       "scan " + std::to_string(scan + 1) +
                           ": the 4x4 matrix is not a rotation and translation (rows r11 r12 r13 0 ... tx ty tz 1)",
                       src.line());
    }
    Pose pose;
    pose.position = M.block<1, 3>(3, 0).transpose();
    pose.orientation = Eigen::Quaterniond(R).normalized();
    detail::requirePlausible(pose.position, path, "scan " + std::to_string(scan + 1) + ": the scanner position",
                             src.line());
    const Eigen::Matrix3d Rn = pose.orientation.toRotationMatrix();

    // A point line is at least "0 0 0\n": a header that declares more points than the rest of the
    // file can hold is refused before the points are allocated (a fuzzed header asked for 2.2 GB).
    if (count > (src.remaining() + 1) / 6) {
      throw InputError(path,
                       "scan " + std::to_string(scan + 1) + ": the header declares " + std::to_string(count) +
                           " points (" + std::to_string(columns) + " columns x " + std::to_string(rows) +
                           " rows), more than the " + std::to_string(src.remaining()) +
                           " bytes after it can hold (truncated file?)",
                       src.line());
    }
    requireMemory(count * sizeof(Eigen::Vector3f), "the points of " + path);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    PointSet grid;
    grid.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
      if (!src.next(v)) {
        throw InputError(path,
                         "scan " + std::to_string(scan + 1) + ": the file ends after " + std::to_string(i) + " of " +
                             std::to_string(count) + " points (" + std::to_string(columns) + " columns x " +
                             std::to_string(rows) + " rows)",
                         src.line());
      }
      if (v.size() != 3 && v.size() != 4 && v.size() != 6 && v.size() != 7) {
        throw InputError(path,
                         "expected a point: x y z [intensity] [r g b], got " + std::to_string(v.size()) + " numbers",
                         src.line());
      }
      const Eigen::Vector3d p(v[0], v[1], v[2]);
      if (p.x() == 0.0 && p.y() == 0.0 && p.z() == 0.0) {
        grid.emplace_back(nan, nan, nan);
      } else {
        const Eigen::Vector3d world = Rn * p + pose.position;
        if (!detail::coordinateProblem(p).empty() || !detail::coordinateProblem(world).empty()) {
          detail::requirePlausible(p, path, "the point", src.line());
          detail::requirePlausible(world, path, "the point in the world frame", src.line());
        }
        grid.push_back(world.cast<float>());
      }
    }
    // Lines of the organised cloud = PTX columns (rows points each).
    scans.push_back(scanCloudFromOrganised(std::move(grid), rows, columns, pose, stem));
  }
  if (scans.empty()) throw InputError(path, "no scan in the PTX file (empty file?)");
  if (scans.size() > 1) {
    for (std::size_t i = 0; i < scans.size(); ++i) scans[i].name = stem + "_" + std::to_string(i);
  }
  return scans;
}

void writePtx(const std::string& path, const std::vector<ScanResult>& scans) {
  if (scans.empty()) throw std::invalid_argument("writePtx: " + path + ": no scans");
  for (const ScanResult& s : scans) {
    const std::size_t n = static_cast<std::size_t>(s.image.rows) * static_cast<std::size_t>(s.image.columns);
    if (s.image.rows <= 0 || s.image.columns <= 0 || s.points.size() != n) {
      throw std::invalid_argument("writePtx: " + path + ": scan '" + s.station.name + "' holds " +
                                  std::to_string(s.points.size()) + " points for a " + std::to_string(s.image.rows) +
                                  " x " + std::to_string(s.image.columns) + " range image");
    }
  }
  writeAtomically(path, [&](const std::string& temp) {
    detail::FileSink out(temp, path);
    std::string text;
    constexpr std::size_t kChunk = std::size_t{4} << 20;
    for (const ScanResult& s : scans) {
      const Eigen::Matrix3d R = s.station.pose.orientation.normalized().toRotationMatrix();
      const Eigen::Vector3d t = s.station.pose.position;
      text += std::to_string(s.image.columns) + '\n' + std::to_string(s.image.rows) + '\n';
      appendFixed(text, t, "\n");
      for (int a = 0; a < 3; ++a) appendFixed(text, R.col(a), "\n");
      for (int a = 0; a < 3; ++a) appendFixed(text, R.col(a), " 0\n");
      appendFixed(text, t, " 1\n");
      const Eigen::Matrix3d Rt = R.transpose();
      const auto C = static_cast<std::size_t>(s.image.columns), Rows = static_cast<std::size_t>(s.image.rows);
      for (std::size_t c = 0; c < C; ++c) {
        for (std::size_t r = 0; r < Rows; ++r) {
          const Eigen::Vector3f& p = s.points[r * C + c];
          if (!p.allFinite()) {
            text += "0 0 0 0\n";
          } else {
            appendFixed(text, Rt * (p.cast<double>() - t), " 0.5\n");
          }
          if (text.size() >= kChunk) out.write(text), text.clear();
        }
      }
    }
    out.write(text);
    out.close();
  });
}

}  // namespace voxnav::io

#pragma once
// The PCD and PLY codecs behind organised_cloud.h and cloud_export.h (pcd_file.cpp,
// ply_file.cpp), and the text helpers they share besides text_numbers.h's: words of a line,
// numbers written shortest-exact (std::to_chars) and read back with std::from_chars.
// Internal to the io module.

#include <charconv>
#include <cmath>
#include <cstring>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <voxnav/io/cloud_export.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/sensor/scanner.h>

#include "text_numbers.h"

namespace voxnav::io::detail {

/// What a writer stores: width x height points (row-major), optional normals (one per point,
/// written as PCL's PointNormal fields with curvature 0), the scanner pose.
struct CloudSource {
  std::size_t width = 0, height = 1;
  const Eigen::Vector3f* points = nullptr;
  const Eigen::Vector3f* normals = nullptr;  ///< null: none
  Pose pose;
  bool finiteOnly = false;  ///< PLY: write only the points with finite coordinates
  [[nodiscard]] std::size_t size() const { return width * height; }
};

/// Writes a PCD file (atomically) in `encoding`.
void writePcd(const std::string& path, const CloudSource& cloud, PcdEncoding encoding);
/// Writes a PLY file (atomically) in `encoding`; with `camera`, PCL's camera element holds the pose.
void writePly(const std::string& path, const CloudSource& cloud, PlyEncoding encoding, bool camera);
/// Reads a PCD file of any field layout and encoding (ascii, binary, binary_compressed).
[[nodiscard]] OrganisedCloud readPcd(const std::string& path);
/// Reads the vertices (x, y, z) and PCL's camera element of a PLY file of any encoding.
[[nodiscard]] OrganisedCloud readPly(const std::string& path);

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// The blank-separated words of [b, e).
inline void splitWords(const char* b, const char* e, std::vector<std::string_view>& words) {
  words.clear();
  while (b < e) {
    while (b < e && isSpace(*b)) ++b;
    const char* w = b;
    while (b < e && !isSpace(*b)) ++b;
    if (b > w) words.emplace_back(w, static_cast<std::size_t>(b - w));
  }
}

/// Parses a whole word as a number of type T (from_chars: "nan" and "inf" accepted for floating
/// point, a leading '+' too). False when the word is not entirely one number.
template <typename T>
bool parseWord(std::string_view w, T& v) {
  const char* b = w.data();
  const char* e = b + w.size();
  if (b < e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e && b < e;
}

/// Appends `v` in the shortest form that reads back to the same value ("nan" for any NaN).
template <typename T>
void appendNumber(std::string& out, T v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Output chunks: the writers flush their text or byte buffer when it passes this size.
constexpr std::size_t kWriteChunk = std::size_t{4} << 20;

}  // namespace voxnav::io::detail

// Scanner stations from CSV text (format in stations.h).
//
// A line-by-line parser: comments are cut at '#', fields split at ',', trimmed, and numbers read
// with strtod (the C locale's decimal point; voxnav never calls setlocale), refusing trailing
// characters, empty fields and non-finite values. Every error carries the 1-based line number.
// Cost: O(characters), plus O(stations log stations) for the duplicate-name check.

#include <voxnav/io/stations.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <voxnav/core/errors.h>

#include "coordinates.h"
#include "text_numbers.h"

namespace voxnav::io {

namespace {

using detail::trim;

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

double parseNumber(const std::string& field, const std::string& column, const std::string& file, int line) {
  if (field.empty()) throw InputError(file, "empty " + column + " field", line);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size()) throw InputError(file, "not a number: '" + field + "'", line);
  if (!std::isfinite(v) || errno == ERANGE) {
    throw InputError(file, column + " must be a finite number, got '" + field + "'", line);
  }
  return v;
}

bool validName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

const char* const kColumns[7] = {"name", "x", "y", "z", "yaw_deg", "pitch_deg", "roll_deg"};
const char* const kHeaderForm = "name,x,y,z[,yaw_deg,pitch_deg,roll_deg]";

}  // namespace

std::vector<Station> parseStations(const std::string& text, const std::string& name) {
  std::vector<Station> stations;
  std::map<std::string, int> firstLine;
  std::size_t headerColumns = 0;
  std::istringstream in(text);
  std::string raw;
  int lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    if (lineNo == 1 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0) raw.erase(0, 3);  // UTF-8 byte-order mark
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::size_t hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const std::vector<std::string> f = splitFields(line);

    if (headerColumns == 0) {
      bool ok = f.size() == 4 || f.size() == 7;
      for (std::size_t k = 0; ok && k < f.size(); ++k) ok = f[k] == kColumns[k];
      if (!ok) {
        throw InputError(name, std::string("expected the header '") + kHeaderForm + "', got '" + line + "'", lineNo);
      }
      headerColumns = f.size();
      continue;
    }

    if (f.size() != 4 && f.size() != 7) {
      throw InputError(name, "expected 4 or 7 fields, got " + std::to_string(f.size()), lineNo);
    }
    if (f.size() > headerColumns) {
      throw InputError(name, "expected 4 fields (the header names 4 columns), got " + std::to_string(f.size()), lineNo);
    }
    if (!validName(f[0])) {
      throw InputError(name,
                       "bad station name '" + f[0] +
                           "': use 1 to 64 letters, digits, '_', '-' or '.', not starting with '.'",
                       lineNo);
    }
    const auto [it, inserted] = firstLine.emplace(f[0], lineNo);
    if (!inserted) {
      throw InputError(name, "duplicate station name '" + f[0] + "' (first on line " + std::to_string(it->second) + ")",
                       lineNo);
    }
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t k = 1; k < f.size(); ++k) v[k - 1] = parseNumber(f[k], kColumns[k], name, lineNo);
    // A station 1e308 m away would reach the ray caster as a non-finite origin (coordinates.h).
    detail::requirePlausible(Eigen::Vector3d(v[0], v[1], v[2]), name, "station '" + f[0] + "' at", lineNo);
    stations.push_back({f[0], Pose::fromYawPitchRoll(Eigen::Vector3d(v[0], v[1], v[2]), v[3], v[4], v[5])});
  }
  if (headerColumns == 0) {
    throw InputError(name, std::string("no header line '") + kHeaderForm + "' (the file is empty)");
  }
  return stations;
}

std::vector<Station> readStations(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the stations file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "cannot read the stations file");
  return parseStations(text.str(), path);
}

std::string formatStations(const std::vector<Station>& stations) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  std::string out = "name,x,y,z,yaw_deg,pitch_deg,roll_deg\n";
  for (const Station& s : stations) {
    // R = Rz(yaw) Ry(pitch) Rx(roll): R20 = -sin(pitch), R10 / R00 = tan(yaw), R21 / R22 = tan(roll).
    const Eigen::Matrix3d R = s.pose.orientation.normalized().toRotationMatrix();
    const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
    double yaw = 0, pitch = std::asin(sp), roll = 0;
    if (std::abs(sp) < 1.0 - 1e-12) {
      yaw = std::atan2(R(1, 0), R(0, 0));
      roll = std::atan2(R(2, 1), R(2, 2));
    } else {  // pitch +-90: only yaw -+ roll is defined; put it all in yaw
      yaw = std::atan2(-R(0, 1), R(1, 1));
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.pose.position.x(), s.pose.position.y(),
                  s.pose.position.z(), yaw * kDeg, pitch * kDeg, roll * kDeg);
    out += s.name + buf;
  }
  return out;
}

}  // namespace voxnav::io

#include <voxnav/sensor/scan_result.h>
#include <voxnav/sensor/range_image_check.h>

#include <stdexcept>
#include <string>

namespace voxnav {

void requireConsistentRangeImage(const RangeImage& image, const char* who) {
  if (image.rows <= 0 || image.columns <= 0) {
    throw std::invalid_argument(std::string(who) + ": empty range image (" + std::to_string(image.rows) + " x " +
                                std::to_string(image.columns) + ")");
  }
  if (image.range.size() != static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.columns)) {
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(image.range.size()) + " ranges for " +
                                std::to_string(image.rows) + " x " + std::to_string(image.columns) + " beams");
  }
}

PointSet mergeScans(const std::vector<ScanResult>& scans) {
  std::size_t total = 0;
  for (const ScanResult& s : scans) total += s.hits;
  PointSet merged;
  merged.reserve(total);
  for (const ScanResult& s : scans) {
    for (const Eigen::Vector3f& p : s.points) {
      if (p.allFinite()) merged.push_back(p);
    }
  }
  return merged;
}

}  // namespace voxnav

#include <voxnav/sensor/scan_result.h>

namespace voxnav {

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

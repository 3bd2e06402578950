// findLevelling (levelling.h): PCL's RANSAC plane segmentation with the normal constrained near z.

#include <voxnav/registration/levelling.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace voxnav {

LevellingResult findLevelling(const std::vector<ScanCloud>& scans, const LevellingSettings& settings) {
  LevellingResult r;
  if (scans.empty()) {
    r.reason = "no scans";
    return r;
  }
  const std::size_t ref = std::min(settings.reference, scans.size() - 1);
  double lowest = scans[0].pose.position.z();
  for (const ScanCloud& s : scans) lowest = std::min(lowest, s.pose.position.z());
  // One point per 5 cm voxel below the scanners.
  constexpr double kCell = 0.05;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::unordered_set<long long> seen;
  for (const ScanCloud& s : scans) {
    for (const Eigen::Vector3f& p : s.points) {
      if (!(p.z() < lowest - 0.1)) continue;
      const long long kx = static_cast<long long>(std::floor(p.x() / kCell)), ky = static_cast<long long>(std::floor(p.y() / kCell)),
                      kz = static_cast<long long>(std::floor(p.z() / kCell));
      if (!seen.insert((kx & 0x1FFFFF) | ((ky & 0x1FFFFF) << 21) | ((kz & 0x1FFFFF) << 42)).second) continue;
      cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    }
  }
  r.points = cloud->size();
  if (cloud->size() < 50) {
    r.reason = "too few returns below the scanners (" + std::to_string(cloud->size()) + " after downsampling)";
    return r;
  }
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(Eigen::Vector3f::UnitZ());
  seg.setEpsAngle(settings.maxTiltDeg * M_PI / 180.0);
  seg.setDistanceThreshold(settings.distance);
  seg.setMaxIterations(2000);
  seg.setProbability(0.999);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  r.inliers = inliers.indices.size();
  if (coefficients.values.size() != 4 || inliers.indices.empty()) {
    r.reason = "no plane within " + std::to_string(settings.maxTiltDeg) + " degrees of horizontal below the scanners";
    return r;
  }
  if (static_cast<double>(r.inliers) < settings.minShare * static_cast<double>(r.points)) {
    r.reason = "the best floor plane holds " + std::to_string(r.inliers) + " of " + std::to_string(r.points) +
               " points below the scanners (less than " + std::to_string(settings.minShare) + ")";
    return r;
  }
  Eigen::Vector3d n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double d = coefficients.values[3];
  const double len = n.norm();
  n /= len;
  d /= len;
  if (n.z() < 0) {
    n = -n;
    d = -d;
  }
  r.normal = n;
  r.tiltDeg = std::acos(std::clamp(n.z(), -1.0, 1.0)) * 180.0 / M_PI;
  const Eigen::Vector3d pivot = scans[ref].pose.position;
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ());
  r.correction = Eigen::Translation3d(pivot) * q * Eigen::Translation3d(-pivot);
  // The floor under the pivot: the plane n.p + d = 0 at the pivot's x, y, then rotated.
  const double zAtPivot = -(d + n.x() * pivot.x() + n.y() * pivot.y()) / n.z();
  r.floorZ = (r.correction * Eigen::Vector3d(pivot.x(), pivot.y(), zAtPivot)).z();
  r.found = true;
  return r;
}

}  // namespace voxnav

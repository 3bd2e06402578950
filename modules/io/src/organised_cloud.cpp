// Organised scans to and from PCD (and PLY) through io's own codecs (pcd_file.cpp, ply_file.cpp).
//
// Writing hands the scan's row-major points (width = columns, height = rows, NaN for beams
// without a return) and its station pose to the PCD writer, with the normals as PCL's
// PointNormal fields when the scan has them; PLY output holds the returns only (finite points),
// with the pose in PCL's camera element. Reading dispatches by extension and keeps the layout,
// the NaN points and the viewpoint, and refuses non-finite or implausible points (coordinates.h).
// Cost: O(points); no copy of the points for binary PCD.

#include <voxnav/io/organised_cloud.h>

#include <stdexcept>

#include "cloud_codec.h"
#include "coordinates.h"

namespace voxnav::io {

void writeOrganisedCloud(const std::string& path, const ScanResult& scan) { writeOrganisedCloud(path, scan, CloudWriteOptions{}); }

void writeOrganisedCloud(const std::string& path, const ScanResult& scan, const CloudWriteOptions& options) {
  const CloudFormat format = cloudFormatFromPath(path);
  const std::size_t n = static_cast<std::size_t>(scan.image.rows) * static_cast<std::size_t>(scan.image.columns);
  if (scan.image.rows < 0 || scan.image.columns < 0 || scan.points.size() != n) {
    throw std::invalid_argument("writeOrganisedCloud: " + path + ": the scan has " + std::to_string(scan.points.size()) +
                                " points for a " + std::to_string(scan.image.rows) + " x " +
                                std::to_string(scan.image.columns) + " range image");
  }
  const bool normals = !scan.normals.empty();
  if (normals && scan.normals.size() != n) {
    throw std::invalid_argument("writeOrganisedCloud: " + path + ": " + std::to_string(scan.normals.size()) +
                                " normals for " + std::to_string(n) + " points");
  }
  detail::CloudSource c;
  c.width = static_cast<std::size_t>(scan.image.columns);
  c.height = static_cast<std::size_t>(scan.image.rows);
  c.points = scan.points.data();
  c.pose = scan.station.pose;
  if (format == CloudFormat::Ply) {
    c.finiteOnly = true;
    detail::writePly(path, c, options.ply, /*camera=*/true);
    return;
  }
  if (n == 0) {
    // An empty scan (0 x 0) has nothing to keep (PCL, too, refuses to write a cloud without points).
    throw std::invalid_argument("writeOrganisedCloud: " + path + ": the scan has no beams");
  }
  c.normals = normals ? scan.normals.data() : nullptr;
  detail::writePcd(path, c, options.pcd);
}

std::size_t OrganisedCloud::finiteCount() const {
  std::size_t k = 0;
  for (const auto& p : points) k += p.allFinite() ? 1 : 0;
  return k;
}

OrganisedCloud readOrganisedCloud(const std::string& path) {
  const bool pcd = cloudFormatFromPath(path) == CloudFormat::Pcd;
  OrganisedCloud cloud = pcd ? detail::readPcd(path) : detail::readPly(path);
  // NaN is a hole (a beam without a return); inf, 1e308 or a PLY read in the wrong byte order is
  // no point: refused here, for readPointCloud and readScans alike (coordinates.h).
  detail::requirePlausiblePoints(cloud.points.data(), cloud.points.size(), path, /*nanIsHole=*/true);
  detail::requirePlausiblePose(cloud.viewpoint, path, pcd ? "the VIEWPOINT" : "the camera element's");
  return cloud;
}

}  // namespace voxnav::io

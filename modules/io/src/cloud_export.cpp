// Point clouds to and from PCD / PLY: the entry points of cloud_export.h over io's own codecs
// (pcd_file.cpp, ply_file.cpp).
//
// Writing passes the points (no copy) and the pose to the codec of the extension; a PLY gets
// PCL's camera element only when the pose is not the identity (voxel clouds have none). Reading
// goes through readOrganisedCloud and drops the non-finite points. Cost: O(points).

#include <voxnav/io/cloud_export.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include <voxnav/io/organised_cloud.h>

#include "cloud_codec.h"

namespace voxnav::io {

CloudFormat cloudFormatFromPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pcd") return CloudFormat::Pcd;
  if (ext == ".ply") return CloudFormat::Ply;
  throw std::invalid_argument("point cloud file " + path + ": unsupported extension '" + ext +
                              "' (expected .pcd or .ply)");
}

void writePointCloud(const std::string& path, const PointSet& points, const Eigen::Vector3f& viewpoint,
                     const Eigen::Quaternionf& orientation) {
  Pose pose;
  pose.position = viewpoint.cast<double>();
  pose.orientation = orientation.cast<double>();
  writePointCloud(path, points, pose, CloudWriteOptions{});
}

void writePointCloud(const std::string& path, const PointSet& points, const Pose& pose, const CloudWriteOptions& options) {
  const CloudFormat format = cloudFormatFromPath(path);
  detail::CloudSource c;
  c.width = points.size();
  c.points = points.data();
  c.pose = pose;
  if (format == CloudFormat::Pcd) {
    detail::writePcd(path, c, options.pcd);
  } else {
    const bool identity = pose.position.isZero() && pose.orientation.isApprox(Eigen::Quaterniond::Identity());
    detail::writePly(path, c, options.ply, /*camera=*/!identity);
  }
}

void writeVoxelCloud(const std::string& path, const VoxelModel& grid, std::uint8_t value) {
  (void)cloudFormatFromPath(path);  // refuse a bad extension before the work
  writePointCloud(path, voxelCenters(grid, value));
}

PointSet readPointCloud(const std::string& path, Eigen::Vector3f* viewpoint, Eigen::Quaternionf* orientation) {
  const OrganisedCloud cloud = readOrganisedCloud(path);
  PointSet points;
  points.reserve(cloud.finiteCount());
  for (const auto& p : cloud.points) {
    if (p.allFinite()) points.push_back(p);
  }
  if (viewpoint) *viewpoint = cloud.viewpoint.position.cast<float>();
  if (orientation) *orientation = cloud.viewpoint.orientation.cast<float>();
  return points;
}

}  // namespace voxnav::io

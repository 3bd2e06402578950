// Point clouds to and from PCD / PLY through PCL.
//
// This is the io module's only translation unit that includes PCL (about 4 s and 400 MB to
// compile): every conversion between voxnav's PointSet (std::vector<Eigen::Vector3f>) and PCL's
// types happens here. Writing fills a pcl::PointCloud<pcl::PointXYZ> with the points and the
// scanner pose (sensor_origin_ / sensor_orientation_, which PCD keeps as VIEWPOINT) and hands a
// temporary file name to PCL's binary writers, then renames it into place (atomic_file.h); an
// empty PLY is written by hand because PCL's PLY writer refuses empty clouds. Reading goes through
// pcl::PCLPointCloud2, so the x, y, z fields can be checked (present, float32 or float64) before
// they are copied out, point by point, skipping non-finite ones. Cost: O(points) time and one
// copy of the cloud in PCL's layout.

#include <voxnav/io/cloud_export.h>

#include <voxnav/io/organised_cloud.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>

namespace voxnav::io {

CloudFormat cloudFormatFromPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pcd") return CloudFormat::Pcd;
  if (ext == ".ply") return CloudFormat::Ply;
  throw std::invalid_argument("point cloud file " + path + ": unsupported extension '" + ext +
                              "' (expected .pcd or .ply)");
}

namespace {
// The header PCL writes for an xyz cloud, with no vertices; PCL reads it back as an empty cloud.
void writeEmptyPly(const std::string& temp, const std::string& path) {
  std::ofstream out(temp, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment voxnav empty point cloud\nelement vertex 0\n"
         "property float x\nproperty float y\nproperty float z\nelement face 0\nend_header\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}
}  // namespace

void writePointCloud(const std::string& path, const PointSet& points, const Eigen::Vector3f& viewpoint,
                     const Eigen::Quaternionf& orientation) {
  const CloudFormat format = cloudFormatFromPath(path);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud[i].x = points[i].x();
    cloud[i].y = points[i].y();
    cloud[i].z = points[i].z();
  }
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.height = 1;
  cloud.is_dense = true;
  cloud.sensor_origin_ = Eigen::Vector4f(viewpoint.x(), viewpoint.y(), viewpoint.z(), 0.0f);
  cloud.sensor_orientation_ = orientation;

  writeAtomically(path, [&](const std::string& temp) {
    if (points.empty() && format == CloudFormat::Ply) {  // PCL's PLY writer refuses empty clouds
      writeEmptyPly(temp, path);
      return;
    }
    int status = -1;
    try {
      // PLY without PCL's `camera` element: PCL's own reader cannot return its pose and prints
      // a warning per unknown camera property on every read; the pose lives in PCD instead.
      status = format == CloudFormat::Pcd ? pcl::io::savePCDFileBinary(temp, cloud)
                                          : pcl::PLYWriter().write(temp, cloud, /*binary=*/true, /*use_camera=*/false);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot write " + path + ": " + e.what());
    }
    if (status < 0) throw std::runtime_error("cannot write " + path + " (PCL reported an error)");
  });
}

void writeVoxelCloud(const std::string& path, const VoxelModel& grid, std::uint8_t value) {
  (void)cloudFormatFromPath(path);  // refuse a bad extension before the work
  writePointCloud(path, voxelCenters(grid, value));
}

namespace {

}  // namespace

PointSet readPointCloud(const std::string& path, Eigen::Vector3f* viewpoint, Eigen::Quaternionf* orientation) {
  // One reader for both forms: readOrganisedCloud checks a PCD header before PCL sees it (PCL
  // 1.13 crashes on some malformed headers) and validates the x, y, z fields.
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

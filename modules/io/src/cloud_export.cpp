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
const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& blob, const char* name) {
  for (const auto& f : blob.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

double readCoordinate(const std::uint8_t* p, std::uint8_t datatype) {
  if (datatype == pcl::PCLPointField::FLOAT32) {
    float v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  double v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
}  // namespace

PointSet readPointCloud(const std::string& path, Eigen::Vector3f* viewpoint, Eigen::Quaternionf* orientation) {
  const CloudFormat format = cloudFormatFromPath(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a point cloud");

  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  int status = -1;
  try {
    status = format == CloudFormat::Pcd ? pcl::io::loadPCDFile(path, blob, origin, rotation)
                                        : pcl::io::loadPLYFile(path, blob, origin, rotation);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot read the point cloud: ") + e.what());
  }
  if (status < 0) {
    throw InputError(path, std::string("cannot read the point cloud (PCL could not parse this ") +
                               (format == CloudFormat::Pcd ? "PCD" : "PLY") + " file)");
  }

  const pcl::PCLPointField* fields[3] = {findField(blob, "x"), findField(blob, "y"), findField(blob, "z")};
  for (int a = 0; a < 3; ++a) {
    const char* name = a == 0 ? "x" : a == 1 ? "y" : "z";
    const auto* f = fields[a];
    if (!f) throw InputError(path, std::string("the point cloud has no '") + name + "' field");
    const bool isFloat = f->datatype == pcl::PCLPointField::FLOAT32 || f->datatype == pcl::PCLPointField::FLOAT64;
    const std::size_t width = f->datatype == pcl::PCLPointField::FLOAT32 ? 4 : 8;
    if (!isFloat) throw InputError(path, std::string("the '") + name + "' field is not float or double");
    if (f->offset + width > blob.point_step) throw InputError(path, std::string("the '") + name + "' field lies outside the point");
  }
  const std::size_t count = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < count * blob.point_step) throw InputError(path, "the point data is shorter than the header says");

  PointSet points;
  points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* base = blob.data.data() + i * blob.point_step;
    const double x = readCoordinate(base + fields[0]->offset, fields[0]->datatype);
    const double y = readCoordinate(base + fields[1]->offset, fields[1]->datatype);
    const double z = readCoordinate(base + fields[2]->offset, fields[2]->datatype);
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  }
  if (viewpoint) *viewpoint = origin.head<3>();
  if (orientation) *orientation = rotation;
  return points;
}

}  // namespace voxnav::io

// Organised scans to and from PCD (and PLY), through PCL.
//
// One of io's two PCL translation units (with cloud_export.cpp; each costs about 4 s to compile).
// Writing copies the scan's row-major points into a pcl::PointCloud<PointXYZ> (or <PointNormal>
// when the scan has normals) with width = columns and height = rows, keeps NaN points for beams
// without a return (is_dense = false), stores the station pose as sensor_origin_ /
// sensor_orientation_ (PCD's VIEWPOINT, printed by PCL with 6 significant digits), and hands a
// temporary name to PCL's binary writer before renaming it into place (atomic_file.h). PLY output
// holds the returns only and goes through writePointCloud (cloud_export.h). Reading loads a
// pcl::PCLPointCloud2, checks the x, y, z fields and copies them out point by point, NaNs included,
// so the layout survives. Cost: O(points) time, one copy of the cloud in PCL's layout.

#include <voxnav/io/organised_cloud.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>

namespace voxnav::io {

namespace {

template <typename PointT>
void fillCloud(pcl::PointCloud<PointT>& cloud, const ScanResult& scan) {
  const Eigen::Vector3d& t = scan.station.pose.position;
  cloud.width = static_cast<std::uint32_t>(scan.image.columns);
  cloud.height = static_cast<std::uint32_t>(scan.image.rows);
  cloud.is_dense = false;
  cloud.sensor_origin_ = Eigen::Vector4f(static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z()), 0.0f);
  cloud.sensor_orientation_ = scan.station.pose.orientation.normalized().cast<float>();
}

void savePcd(const std::string& path, const std::function<int(const std::string&)>& save) {
  writeAtomically(path, [&](const std::string& temp) {
    int status = -1;
    try {
      status = save(temp);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot write " + path + ": " + e.what());
    }
    if (status < 0) throw std::runtime_error("cannot write " + path + " (PCL reported an error)");
  });
}

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& blob, const char* name) {
  for (const auto& f : blob.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

float readCoordinate(const std::uint8_t* p, std::uint8_t datatype) {
  if (datatype == pcl::PCLPointField::FLOAT32) {
    float v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  double v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<float>(v);
}

// PCL 1.13's PCDReader crashes (reads through a bad pointer) on some files that are not PCD at
// all, e.g. one line of text, instead of failing. So the header is checked here first: up to the
// DATA line, every line must be a comment or one of PCD's header fields, and FIELDS, POINTS and
// DATA must be there.
void checkPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the point cloud");
  static const char* const kKeys[] = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS"};
  bool fields = false, points = false;
  std::string line;
  for (int n = 1; n <= 64 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string key = line.substr(0, line.find_first_of(" \t"));
    if (key == "DATA") {
      if (!fields || !points) throw InputError(path, "not a PCD file: the header lacks FIELDS or POINTS", n);
      return;
    }
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known) throw InputError(path, "not a PCD file: unexpected header line '" + line.substr(0, 40) + "'", n);
    fields = fields || key == "FIELDS";
    points = points || key == "POINTS";
  }
  throw InputError(path, "not a PCD file: no DATA line in the header");
}

}  // namespace

void writeOrganisedCloud(const std::string& path, const ScanResult& scan) {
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
  if (format == CloudFormat::Ply) {
    PointSet hits;
    hits.reserve(scan.hits);
    for (const auto& p : scan.points) {
      if (p.allFinite()) hits.push_back(p);
    }
    const Eigen::Vector3d& t = scan.station.pose.position;
    writePointCloud(path, hits, t.cast<float>(), scan.station.pose.orientation.normalized().cast<float>());
    return;
  }
  if (n == 0) {
    // PCL refuses to write a cloud without points; an empty scan (0 x 0) has nothing to keep.
    throw std::invalid_argument("writeOrganisedCloud: " + path + ": the scan has no beams");
  }
  if (normals) {
    pcl::PointCloud<pcl::PointNormal> cloud;
    cloud.resize(n);
    fillCloud(cloud, scan);
    for (std::size_t i = 0; i < n; ++i) {
      pcl::PointNormal& q = cloud[i];
      q.x = scan.points[i].x(), q.y = scan.points[i].y(), q.z = scan.points[i].z();
      q.normal_x = scan.normals[i].x(), q.normal_y = scan.normals[i].y(), q.normal_z = scan.normals[i].z();
      q.curvature = 0.0f;
    }
    savePcd(path, [&](const std::string& temp) { return pcl::io::savePCDFileBinary(temp, cloud); });
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    cloud.resize(n);
    fillCloud(cloud, scan);
    for (std::size_t i = 0; i < n; ++i) {
      cloud[i].x = scan.points[i].x(), cloud[i].y = scan.points[i].y(), cloud[i].z = scan.points[i].z();
    }
    savePcd(path, [&](const std::string& temp) { return pcl::io::savePCDFileBinary(temp, cloud); });
  }
}

std::size_t OrganisedCloud::finiteCount() const {
  std::size_t k = 0;
  for (const auto& p : points) k += p.allFinite() ? 1 : 0;
  return k;
}

OrganisedCloud readOrganisedCloud(const std::string& path) {
  const CloudFormat format = cloudFormatFromPath(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a point cloud");

  if (format == CloudFormat::Pcd) checkPcdHeader(path);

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
    if (!isFloat) throw InputError(path, std::string("the '") + name + "' field is not float or double");
    const std::size_t width = f->datatype == pcl::PCLPointField::FLOAT32 ? 4 : 8;
    if (f->offset + width > blob.point_step) {
      throw InputError(path, std::string("the '") + name + "' field lies outside the point");
    }
  }
  if (blob.width > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
      blob.height > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) {
    throw InputError(path, "the cloud's WIDTH or HEIGHT is too large");
  }
  const std::size_t count = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < count * blob.point_step) throw InputError(path, "the point data is shorter than the header says");

  OrganisedCloud out;
  out.width = static_cast<int>(blob.width);
  out.height = static_cast<int>(blob.height);
  out.points.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* base = blob.data.data() + i * blob.point_step;
    out.points[i] = Eigen::Vector3f(readCoordinate(base + fields[0]->offset, fields[0]->datatype),
                                    readCoordinate(base + fields[1]->offset, fields[1]->datatype),
                                    readCoordinate(base + fields[2]->offset, fields[2]->datatype));
  }
  out.viewpoint.position = origin.head<3>().cast<double>();
  out.viewpoint.orientation = rotation.cast<double>();
  return out;
}

}  // namespace voxnav::io

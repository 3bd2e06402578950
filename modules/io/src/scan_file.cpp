// Scan files of every format as ScanClouds: the dispatcher (scan_file.h).
//
// What: picks the reader by extension and turns its result into ScanClouds: PCD and PLY through
// readOrganisedCloud (world points, the VIEWPOINT as the pose; an organised PCD's NaN points
// become misses by scanCloudFromOrganised), 3DTK, PTX and E57 through their own readers, which
// return ScanClouds already.
//
// Cost: that of the reader; a PCD's or PLY's points become the ScanCloud's returns in place.

#include <voxnav/io/scan_file.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include <voxnav/core/memory.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/ptx.h>

namespace voxnav::io {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

ScanCloud fromOrganised(const std::string& path, const ScanReadOptions& options, bool ply) {
  OrganisedCloud cloud = readOrganisedCloud(path);
  const std::string name = std::filesystem::path(path).stem().string();
  Pose pose = cloud.viewpoint;
  const bool identity = pose.position.isZero() && pose.orientation.isApprox(Eigen::Quaterniond::Identity());
  if (ply && identity && options.plyPose) pose = *options.plyPose;
  // PCD's VIEWPOINT defaults to the identity and a PLY states none: an identity pose there most
  // likely means "not stated", which the caller is told so it can warn.
  const bool stated = !identity || (ply && options.plyPose);
  if (cloud.organised()) {
    // scanCloudFromOrganised keeps the lattice as the returns and adds a direction per miss (12 bytes).
    requireMemory(checkedBytes(cloud.points.size(), sizeof(Eigen::Vector3f), "scan"), "the scan of " + path + " (its beams)");
    ScanCloud out = scanCloudFromOrganised(std::move(cloud.points), cloud.width, cloud.height, pose, name);
    out.poseStated = stated;
    return out;
  }
  ScanCloud out;
  out.name = name;
  out.pose = pose;
  out.poseStated = stated;
  out.points = std::move(cloud.points);
  out.points.erase(std::remove_if(out.points.begin(), out.points.end(), [](const Eigen::Vector3f& p) { return !p.allFinite(); }),
                   out.points.end());
  return out;
}

/// A vector of one scan, moved in (a braced list would copy it: its elements are const).
std::vector<ScanCloud> one(ScanCloud&& scan) {
  std::vector<ScanCloud> v;
  v.push_back(std::move(scan));
  return v;
}

}  // namespace

ScanFormat scanFormatFromPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".pcd") return ScanFormat::Pcd;
  if (ext == ".ply") return ScanFormat::Ply;
  if (ext == ".3d") return ScanFormat::ThreeDtk;
  if (ext == ".ptx") return ScanFormat::Ptx;
  if (ext == ".e57") return ScanFormat::E57;
  throw std::invalid_argument("scan file '" + path + "': unknown extension '" + ext +
                              "' (expected .pcd, .ply, .3d, .ptx or .e57)");
}

const char* scanFormatName(ScanFormat format) {
  switch (format) {
    case ScanFormat::Pcd: return "PCD";
    case ScanFormat::Ply: return "PLY";
    case ScanFormat::ThreeDtk: return "3DTK";
    case ScanFormat::Ptx: return "PTX";
    case ScanFormat::E57: return "E57";
  }
  return "?";
}

std::vector<ScanCloud> readScans(const std::string& path, const ScanReadOptions& options) {
  switch (scanFormatFromPath(path)) {
    case ScanFormat::Pcd: return one(fromOrganised(path, options, false));
    case ScanFormat::Ply: return one(fromOrganised(path, options, true));
    case ScanFormat::ThreeDtk: return one(readThreeDtkScan(path, options.threeDtk));
    case ScanFormat::Ptx: return readPtx(path);
    case ScanFormat::E57: return readE57(path);
  }
  throw std::logic_error("readScans: unhandled format");
}

std::string describeScanFormats() {
  return "Scan files, by extension: .pcd (PCL point cloud; world coordinates in metres, the scanner "
         "pose in VIEWPOINT; an organised PCD's NaN points are beams without a return), .ply "
         "(world points in metres, no pose), .3d (3DTK: centimetres in 3DTK's left-handed y-up "
         "scanner frame, with scanNNN.pose beside it and config.ini's min/max range; converted to "
         "metres, z up), .ptx (Leica PTX: one or more organised scans in the scanner frame, each "
         "with its 4x4 scanner-to-world matrix; 0 0 0 points are no-returns) and .e57 (ASTM E57: "
         "every /data3D scan with its pose; cartesian or spherical coordinates, invalid state 1 = "
         "a beam without a return). Beams without a return keep their direction where the format "
         "tells it (organised PCD, PTX, E57).";
}

}  // namespace voxnav::io

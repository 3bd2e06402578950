// fuzz_make_corpus OUTDIR: writes the seed corpora of the fuzz harnesses (tests/fuzz/corpus/) with
// voxnav's own writers, so every seed is a valid file as voxnav makes it: small grids in NRRD
// (each scalar type, raw and gzip), point clouds and organised scans in PCD (ascii, binary,
// binary_compressed) and PLY (ascii, both byte orders), E57 (each coordinate encoding), PTX, a 3DTK
// scan with its pose and config.ini (joined by the harness's separator), stations CSV and routes
// GeoJSON. The text inputs that are not voxnav output (box scripts, floor plan configs, an
// MLStructFP excerpt) are committed by hand beside them. Run by hand after a writer changes
// (docs/fuzzing.md); the output is committed.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <voxnav/io/cloud_export.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/ptx.h>
#include <voxnav/io/routes_file.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/io/threedtk.h>
#include <voxnav/sensor/scan_cloud.h>

#include "harnesses.h"

namespace fs = std::filesystem;
using namespace voxnav;

namespace {

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <typename T>
DenseGrid<T> smallGrid(T scale) {
  DenseGrid<T> grid(GridGeometry({4, 3, 2}, {-0.5, 1.0, 0.25}, 0.25));
  for (std::size_t i = 0; i < grid.size(); ++i) grid.data()[i] = static_cast<T>(static_cast<double>(i % 3) * static_cast<double>(scale));
  return grid;
}

PointSet smallPoints() {
  PointSet points;
  for (int i = 0; i < 12; ++i) points.emplace_back(0.5f * static_cast<float>(i % 4), 0.25f * static_cast<float>(i / 4), 1.5f);
  return points;
}

/// A 6 x 4 beam scan from (1, 2, 1.5) of a box room, two beams without a return.
ScanResult smallScan(const std::string& name) {
  ScanResult scan;
  scan.station.name = name;
  scan.station.pose = Pose::fromYawPitchRoll({1.0, 2.0, 1.5}, 30.0, 0.0, 0.0);
  scan.scanner.columns = 6;
  scan.scanner.rows = 4;
  scan.scanner.azimuthStepDeg = 60.0;
  scan.scanner.elevationMaxDeg = 45.0;
  scan.scanner.elevationStepDeg = 30.0;
  scan.image.rows = 4;
  scan.image.columns = 6;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 6; ++c) {
      const float range = (r == 0 && c < 2) ? NAN : 2.0f + 0.25f * static_cast<float>(c);
      scan.image.range.push_back(range);
      const Eigen::Vector3d d = scan.station.pose.orientation * scan.scanner.direction(r, c);
      const Eigen::Vector3f point = (scan.station.pose.position + d * static_cast<double>(range)).cast<float>();
      scan.points.push_back(std::isnan(range) ? Eigen::Vector3f::Constant(NAN) : point);
    }
  }
  scan.beams = 24;
  scan.hits = 22;
  return scan;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_corpus OUTDIR (e.g. tests/fuzz/corpus)\n";
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* dir : {"nrrd", "pcd", "ply", "e57", "ptx", "threedtk", "stations", "routes"}) {
    fs::create_directories(out / dir);
  }
  const fs::path scratch = fs::temp_directory_path() / "voxnav_fuzz_make_corpus";
  fs::create_directories(scratch);

  // NRRD: a model (air/hard) and a carved model, each scalar type raw and gzip.
  VoxelModel model = smallGrid<std::uint8_t>(1);
  for (std::size_t i = 0; i < model.size(); ++i) model.data()[i] = model.data()[i] > 0 ? 1 : 0;
  io::writeModel((out / "nrrd/model_gzip.nrrd").string(), model, ClassScheme::Model);
  io::writeNrrd((out / "nrrd/model_raw.nrrd").string(), model, {{"voxnav_classes", "model"}}, io::NrrdEncoding::Raw);
  io::writeModel((out / "nrrd/carved.nrrd").string(), smallGrid<std::uint8_t>(1), ClassScheme::Carved);
  io::writeNrrd((out / "nrrd/uint16_raw.nrrd").string(), smallGrid<std::uint16_t>(1000), {}, io::NrrdEncoding::Raw);
  io::writeNrrd((out / "nrrd/uint32_gzip.nrrd").string(), smallGrid<std::uint32_t>(70000), {{"note", "a\nb"}});
  io::writeNrrd((out / "nrrd/float_raw.nrrd").string(), smallGrid<float>(0.5f), {}, io::NrrdEncoding::Raw);

  // PCD and PLY: an unorganised cloud with a pose in every encoding, an organised scan, a voxel cloud.
  const Pose pose = Pose::fromYawPitchRoll({1.0, 2.0, 1.5}, 30.0, 0.0, 0.0);
  for (const auto encoding : {io::PcdEncoding::Ascii, io::PcdEncoding::Binary, io::PcdEncoding::BinaryCompressed}) {
    io::CloudWriteOptions options;
    options.pcd = encoding;
    io::writePointCloud((out / "pcd" / (std::string("cloud_") + io::pcdEncodingName(encoding) + ".pcd")).string(),
                        smallPoints(), pose, options);
    io::writeOrganisedCloud((out / "pcd" / (std::string("scan_") + io::pcdEncodingName(encoding) + ".pcd")).string(),
                            smallScan("s0"), options);
  }
  io::writeVoxelCloud((out / "pcd/voxels.pcd").string(), model, 1);
  for (const auto encoding : {io::PlyEncoding::Ascii, io::PlyEncoding::BinaryLittleEndian, io::PlyEncoding::BinaryBigEndian}) {
    io::CloudWriteOptions options;
    options.ply = encoding;
    io::writePointCloud((out / "ply" / (std::string("cloud_") + io::plyEncodingName(encoding) + ".ply")).string(),
                        smallPoints(), pose, options);
  }
  io::writePointCloud((out / "ply/cloud_no_pose.ply").string(), smallPoints());

  // E57: two scans, each coordinate encoding.
  const std::vector<ScanCloud> scans = {scanCloudFrom(smallScan("s0")), scanCloudFrom(smallScan("s1"))};
  for (const auto coordinates : {io::E57Coordinates::CartesianFloat, io::E57Coordinates::CartesianScaled,
                                 io::E57Coordinates::Spherical}) {
    io::E57WriteOptions options;
    options.coordinates = coordinates;
    const std::string name = coordinates == io::E57Coordinates::CartesianFloat    ? "cartesian_float"
                             : coordinates == io::E57Coordinates::CartesianScaled ? "cartesian_scaled"
                                                                                  : "spherical";
    io::writeE57((out / "e57" / (name + ".e57")).string(), scans, options);
  }
  io::writeE57((out / "e57/empty.e57").string(), {});

  // PTX: one scan and two scans.
  io::writePtx((out / "ptx/one.ptx").string(), {smallScan("s0")});
  io::writePtx((out / "ptx/two.ptx").string(), {smallScan("s0"), smallScan("s1")});

  // 3DTK: scan000.3d, its .pose and a config.ini, joined as the harness splits them.
  io::writeThreeDtkScan((scratch / "scan000.3d").string(), scans[0]);
  const std::string separator = fuzz::kFuzzSeparator;
  const std::string scan3d = slurp(scratch / "scan000.3d"), pose3d = slurp(scratch / "scan000.pose");
  io::writeTextFile((out / "threedtk/scan_pose.txt").string(), scan3d + separator + pose3d);
  io::writeTextFile((out / "threedtk/scan_pose_config.txt").string(),
                    scan3d + separator + pose3d + separator + "# 3DTK config\nmin=10\nmax=300\n");

  // Stations and routes.
  io::writeTextFile((out / "stations/two.csv").string(),
                    io::formatStations({smallScan("hall").station, smallScan("kitchen").station}));
  io::RoutesData routes;
  routes.exits.push_back({"front door", {0.25, 0.5, 0.0}, {0.2, 0.5, 0.0}});
  io::RouteRecord route;
  route.exitName = "front door";
  route.descent = {{3.0, 2.0, 0.0}, {2.0, 1.5, 0.0}, {0.25, 0.5, 0.0}};
  route.smoothed = {{3.0, 2.0, 0.0}, {0.25, 0.5, 0.0}};
  route.descentLength = 2.98;
  route.smoothedLength = 3.13;
  route.fieldDistance = 3.1;
  route.from = {3.0, 2.0, 0.0};
  routes.routes.push_back(route);
  route.index = 1;
  route.borderUnknown = io::RouteBorderUnknown{2, 0.5, 1, 0.25};
  routes.routes.push_back(route);
  io::writeRoutesGeoJson((out / "routes/two.geojson").string(), routes);

  fs::remove_all(scratch);
  std::cout << "fuzz_make_corpus: wrote the seeds under " << out.string() << "\n";
  return 0;
}

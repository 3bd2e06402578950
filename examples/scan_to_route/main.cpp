// scan_to_route: a consumer of the installed voxnav library.
//
//   scan_to_route SCAN [SCAN...] [--voxel METRES]
//
// Reads the scans (any format voxnav::io reads: PCD and PLY with the scanner pose, PTX, E57,
// 3DTK), carves them into a three-class model (unknown / transparent / hard) with
// ThreeClassCarver, finds the navigable floor of the carved model for the paper's pedestrian
// (NavigableSpace, unknown voxels blocking), and the walking distance from the first scanner's
// station over it (DistanceField). Prints a few figures; exit code 0 when a floor was found.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/carving/three_class_carver.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>

int main(int argc, char** argv) {
  std::vector<std::string> files;
  double voxel = 0.05;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--voxel" && i + 1 < argc) {
      voxel = std::atof(argv[++i]);
    } else {
      files.push_back(a);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: scan_to_route SCAN [SCAN...] [--voxel METRES]\n");
    return 2;
  }
  try {
    std::vector<voxnav::ScanCloudConstPtr> scans;
    std::size_t points = 0;
    for (const std::string& f : files) {
      for (voxnav::ScanCloud& s : voxnav::io::readScans(f)) {
        points += s.points.size();
        scans.push_back(std::make_shared<const voxnav::ScanCloud>(std::move(s)));
      }
    }
    std::printf("scans: %zu, returns: %zu\n", scans.size(), points);

    // Carve: every beam makes the voxels it crosses transparent and its end voxel hard.
    voxnav::ThreeClassCarver carver;
    carver.setVoxelSize(voxel);
    carver.setInputScans(scans);
    voxnav::CarvedModel carved;
    carver.compute(carved);
    const voxnav::ClassCounts n = voxnav::countClasses(carved.model);
    std::printf("carved grid: %s\n", carved.model.geometry().describe().c_str());
    std::printf("voxels: %zu transparent, %zu hard, %zu unknown\n", n.transparent, n.hard, n.unknown);

    // Navigate: the pedestrian's floor in the carved model (unknown blocks, like hard).
    auto model = std::make_shared<const voxnav::VoxelModel>(std::move(carved.model));
    voxnav::NavigableSpace nav;
    nav.setInputGrid(model, voxnav::ClassScheme::Carved);
    auto space = std::make_shared<voxnav::NavigableSpaceResult>();
    nav.compute(*space);
    std::printf("navigable floor: %.2f m2 (%zu voxels)\n", space->floorArea(), space->floorVoxels);
    if (space->floorVoxels == 0) {
      std::printf("no navigable floor\n");
      return 1;
    }
    for (const voxnav::StoreyArea& s : space->storeys()) {
      std::printf("  storey at z = %.2f m: %.2f m2\n", s.floorZ, s.area);
    }

    // Distances: walking metres from the floor under the first scanner.
    const Eigen::Vector3d station = scans.front()->pose.position;
    const Eigen::Vector3d exit(station.x(), station.y(), space->storeys().front().floorZ);
    voxnav::DistanceField field;
    field.setInputSpace(space);
    field.addExit(exit, "station");
    voxnav::DistanceFieldResult d;
    field.compute(d);
    std::printf("from the first station: %zu voxels reachable, %zu not; farthest %.2f m\n", d.reachable,
                d.unreachable, static_cast<double>(d.maxDistance));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scan_to_route: %s\n", e.what());
    return 1;
  }
}

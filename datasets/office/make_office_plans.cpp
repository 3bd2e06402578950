/// \file make_office_plans.cpp
/// \brief `make_office_plans OUTDIR`: writes the office's floor plan images and office.json
///        (datasets/office/README.md); `make_office_plans --facts` prints the building's facts.

#include <cstdio>
#include <exception>
#include <string>

#include "office_plans.h"

namespace {

void printBox(const char* what, const voxnav::office::Box2& b) {
  std::printf("%-22s x %.3f-%.3f  y %.3f-%.3f m\n", what, b.x0, b.x1, b.y0, b.y1);
}

void printFacts() {
  const voxnav::office::OfficeFacts& f = voxnav::office::officeFacts();
  std::printf("voxel %.5f m, images %d x %d px, grid %d x %d voxels\n", voxnav::office::kVoxelSize,
              voxnav::office::kWidthPx, voxnav::office::kHeightPx, voxnav::office::kWidthPx / voxnav::office::kDownscale,
              voxnav::office::kHeightPx / voxnav::office::kDownscale);
  for (const auto& s : f.storeys) std::printf("%-22s floor %.4f m, ceiling %.4f m\n", s.name.c_str(), s.floorZ, s.ceilingZ);
  std::printf("%-22s %.4f m (slabs %.4f m thick)\n", "roof top", f.roofTop, f.slabThickness);
  printBox("footprint", f.footprint);
  printBox("elevator hole", f.elevatorHole);
  for (const auto& st : f.stairs) {
    printBox(st.name.c_str(), st.run);
    std::printf("%-22s from storey %d, climbs %s, %d risers of %.2f m, treads %.4f m, width %.4f m\n", "",
                st.fromStorey, st.climbsNorth ? "north" : "south", st.risers, st.riser, st.tread, st.width);
  }
  for (const auto* e : {&f.mainEntrance, &f.emergencyExit}) {
    std::printf("%-22s point (%.4f, %.4f, %.4f)\n", e->name.c_str(), e->point[0], e->point[1], e->point[2]);
    printBox("  door", e->door);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
    std::fprintf(stderr, "usage: make_office_plans OUTDIR   (writes the PNGs and office.json)\n"
                         "       make_office_plans --facts  (prints heights, stairs, exits)\n");
    return 2;
  }
  try {
    if (std::string(argv[1]) == "--facts") {
      printFacts();
      return 0;
    }
    for (const auto& f : voxnav::office::writeOfficePlans(argv[1])) std::printf("%s/%s\n", argv[1], f.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_office_plans: %s\n", e.what());
    return 1;
  }
  return 0;
}

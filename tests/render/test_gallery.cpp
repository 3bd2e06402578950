// Pictures for people to look at: with VOXNAV_RENDER_GALLERY=DIR set, writes the render module's
// views of the test house into DIR (they are not checked here; the other tests check numbers).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include <voxnav/io/image_file.h>
#include <voxnav/render/render.h>

#include "test_worlds.h"

namespace voxnav {
namespace {

// "Navigable floor" for the pictures (a stand-in for the navigation module): hard voxels with at
// least `clear` air voxels above and air in the 5 x 5 voxels around the one just above (so wall
// tops, 3 voxels thick, are not floor).
DenseGrid<std::uint32_t> floorLabels(const VoxelModel& m, int clear) {
  DenseGrid<std::uint32_t> labels(m.geometry(), 0);
  const Eigen::Vector3i d = m.dims();
  for (int z = 0; z + 1 < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        if (m.at(x, y, z) != kHard) continue;
        int air = 0;
        while (z + 1 + air < d.z() && air < clear && m.at(x, y, z + 1 + air) == kAir) ++air;
        if (air < clear) continue;
        bool open = true;
        for (int dy = -2; dy <= 2 && open; ++dy) {
          for (int dx = -2; dx <= 2 && open; ++dx) open = m.get(x + dx, y + dy, z + 1, kAir) == kAir;
        }
        if (open) labels.at(x, y, z) = 1;
      }
    }
  }
  return labels;
}

// A piece of `image` enlarged `zoom` times (nearest neighbour), to look at pixels.
Image crop(const Image& image, int x0, int y0, int w, int h, int zoom) {
  Image out(w * zoom, h * zoom, Rgb{255, 0, 255});
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const int sx = x0 + x / zoom, sy = y0 + y / zoom;
      if (image.contains(sx, sy)) out.at(x, y) = image.at(sx, sy);
    }
  }
  return out;
}

// A stand-in distance field on the floor voxels: straight-line distance (m) to `exit`.
DenseGrid<float> distanceField(const VoxelModel& m, const DenseGrid<std::uint32_t>& floor, const Eigen::Vector3d& exit) {
  DenseGrid<float> f(m.geometry(), NAN);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (floor[i]) f[i] = static_cast<float>((m.geometry().center(m.geometry().coords(i)) - exit).norm());
  }
  return f;
}

std::string galleryDir() {
  const char* d = std::getenv("VOXNAV_RENDER_GALLERY");
  return d ? std::string(d) : std::string();
}

TEST(RenderGallery, WritesPicturesOfTheTestHouse) {
  const std::string dir = galleryDir();
  if (dir.empty()) GTEST_SKIP() << "set VOXNAV_RENDER_GALLERY=DIR to write the pictures";
  std::filesystem::create_directories(dir);
  const VoxelModel house = test::twoStoreyHouse();
  const auto floor = floorLabels(house, 36);
  const Eigen::Vector3d exit(0.05, 0.95, 0.15);
  const auto dist = distanceField(house, floor, exit);

  ObliqueView v;
  v.title = "Test house: voxel model (5 cm voxels)";
  io::writePng(dir + "/oblique.png", renderOblique(house, ClassScheme::Model, v));

  VoxelColouring nav;
  nav.labels = &floor;
  nav.labelColours[1] = Rgb{90, 180, 70};
  nav.labelNames[1] = "navigable floor";
  v.title = "Navigable floor";
  io::writePng(dir + "/oblique_labels.png", renderOblique(house, ClassScheme::Model, v, nav));

  VoxelColouring field;
  field.field = &dist;
  field.fieldName = "distance to exit (m)";
  Overlay routes;
  routes.polylines.push_back({{4.5, 3.5, 0.15}, {3.05, 2.45, 0.15}, {1.5, 1.0, 0.15}, {0.05, 0.95, 0.15}});
  routes.polylines.push_back({{5.2, 3.9, 2.75}, {5.2, 3.6, 2.75}, {5.25, 3.55, 2.2}, {5.25, 0.6, 0.15},
                              {3.05, 2.45, 0.15}, {1.5, 1.0, 0.15}, {0.05, 0.95, 0.15}});
  routes.markers.push_back(exit);
  routes.markerLabels.push_back("exit");
  v.title = "Distance to the exit, with routes";
  io::writePng(dir + "/oblique_field.png", renderOblique(house, ClassScheme::Model, v, field, routes));

  v.title = "Cut away above 2.0 m";
  v.maxZ = 2.0;
  const Image cut = renderOblique(house, ClassScheme::Model, v, nav);
  io::writePng(dir + "/oblique_cut.png", cut);
  io::writePng(dir + "/oblique_cut_zoom.png", crop(cut, 1000, 380, 300, 250, 3));
  io::writePng(dir + "/oblique_cut_zoom2.png", crop(cut, 550, 820, 300, 250, 3));
  v.title = "Distance to the exit, cut away above 2.0 m";
  const Image cutField = renderOblique(house, ClassScheme::Model, v, field, routes);
  io::writePng(dir + "/oblique_cut_field.png", cutField);
  v.maxZ = INFINITY;

  ObliqueView other;
  other.azimuthDeg = 35;
  other.elevationDeg = 30;
  other.width = 1200;
  other.title = "From the other side (azimuth 35, elevation 30)";
  io::writePng(dir + "/oblique_other.png", renderOblique(house, ClassScheme::Model, other, nav));

  // A carved version: the house as scanned from inside room A: hard surfaces seen, the room air
  // transparent, everything else unknown.
  VoxelModel carved(house.geometry(), kUnknown);
  for (std::size_t i = 0; i < carved.size(); ++i) {
    const Eigen::Vector3i c = house.geometry().coords(i);
    const bool inRoomA = c.x() >= 3 && c.x() < 60 && c.y() >= 3 && c.y() < 87 && c.z() >= 2 && c.z() < 52;
    if (house[i] == kHard) {
      const bool seen = (c.x() < 64 && c.y() < 90 && c.z() < 54);
      carved[i] = seen ? kCarvedHard : kUnknown;
    } else if (inRoomA && !(c.x() >= 15 && c.x() < 37 && c.y() >= 50 && c.y() < 70 && c.z() < 16)) {
      carved[i] = kTransparent;
    }
  }
  ObliqueView cv;
  cv.title = "Carved model, cut at 2.0 m";
  cv.maxZ = 2.0;
  io::writePng(dir + "/oblique_carved.png", renderOblique(carved, ClassScheme::Carved, cv));
  cv.showUnknown = false;
  cv.title = "Carved model, hard voxels only";
  io::writePng(dir + "/oblique_carved_hard.png", renderOblique(carved, ClassScheme::Carved, cv));

  PlanView p;
  p.title = "Plan cut at 1.0 m";
  io::writePng(dir + "/plan_cut.png", renderPlanCut(house, ClassScheme::Model, 1.0, p, field, routes));
  p.title = "Plan cut at 3.6 m (upper storey)";
  io::writePng(dir + "/plan_cut_upper.png", renderPlanCut(house, ClassScheme::Model, 3.6, p, nav));
  p.title = "Height map";
  io::writePng(dir + "/height_map.png", renderHeightMap(house, ClassScheme::Model, p));
  p.title = "Height map below 2.0 m";
  p.maxZ = 2.0;
  io::writePng(dir + "/height_map_cut.png", renderHeightMap(house, ClassScheme::Model, p, nav));

  const VoxelModel apt = test::apartmentSizedBuilding();
  const auto aptFloor = floorLabels(apt, 36);
  VoxelColouring aptNav;
  aptNav.labels = &aptFloor;
  aptNav.labelColours[1] = Rgb{90, 180, 70};
  aptNav.labelNames[1] = "navigable floor";
  ObliqueView av;
  av.title = "Apartment-sized building, 208 x 240 x 98 voxels";
  const auto t0 = std::chrono::steady_clock::now();
  const Image a = renderOblique(apt, ClassScheme::Model, av, aptNav);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("renderOblique 208x240x98 at %d px: %.3f s\n", a.width, s);
  io::writePng(dir + "/apartment.png", a);
}

}  // namespace
}  // namespace voxnav

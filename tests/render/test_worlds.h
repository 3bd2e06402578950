#pragma once
// Small worlds for the render tests, built from boxes (voxel index ranges, half-open).

#include <cmath>
#include <cstdint>

#include <voxnav/core/voxel_class.h>

namespace voxnav::test {

/// Sets voxels [x0, x1) x [y0, y1) x [z0, z1) (clipped to the grid) to `value`.
inline void box(VoxelModel& m, int x0, int x1, int y0, int y1, int z0, int z1, std::uint8_t value = kHard) {
  const Eigen::Vector3i d = m.dims();
  for (int z = std::max(0, z0); z < std::min(d.z(), z1); ++z) {
    for (int y = std::max(0, y0); y < std::min(d.y(), y1); ++y) {
      for (int x = std::max(0, x0); x < std::min(d.x(), x1); ++x) m.at(x, y, z) = value;
    }
  }
}

/// A two-storey house of 5 cm voxels, 6 m x 4.5 m x 5.5 m (120 x 90 x 110), no roof:
///  - ground slab z [0, 2) (top at 0.10 m); upper slab z [52, 54) (top at 2.70 m) with a stair hole;
///  - outer walls 3 voxels thick, a front door at x = 0, a window in the y = 0 wall;
///  - an inner wall at x [60, 63) with a door, splitting room A (x < 60) and room B;
///  - a table in room A (top z [16, 18)); a straight stair in room B along +y, 13 steps of
///    4 voxels (0.20 m) rise and 5 voxels (0.25 m) going, x [95, 115), y [10, 75);
///  - the upper storey has outer walls up to z 106, an inner wall at y [45, 48) and a window.
inline VoxelModel twoStoreyHouse() {
  VoxelModel m(GridGeometry({120, 90, 110}, {0.0, 0.0, 0.0}, 0.05), kAir);
  box(m, 0, 120, 0, 90, 0, 2);
  // Ground storey walls.
  box(m, 0, 120, 0, 3, 2, 54);
  box(m, 0, 120, 87, 90, 2, 54);
  box(m, 0, 3, 0, 90, 2, 54);
  box(m, 117, 120, 0, 90, 2, 54);
  box(m, 0, 3, 10, 28, 2, 44, kAir);    // front door, 0.9 m x 2.1 m
  box(m, 18, 45, 0, 3, 20, 42, kAir);   // window, sill at 0.9 m
  box(m, 60, 63, 0, 90, 2, 54);         // inner wall
  box(m, 60, 63, 40, 58, 2, 44, kAir);  // inner door
  // Table: top and four legs.
  box(m, 15, 37, 50, 70, 16, 18);
  for (int lx : {15, 35}) {
    for (int ly : {50, 68}) box(m, lx, lx + 2, ly, ly + 2, 2, 16);
  }
  // Stair: step j occupies y [10 + 5j, 15 + 5j), solid from the slab up to its tread.
  for (int j = 0; j < 13; ++j) box(m, 95, 115, 10 + 5 * j, 15 + 5 * j, 2, 2 + 4 * (j + 1));
  // Upper slab with the stair hole (the top step's tread is flush with the upper floor).
  box(m, 0, 120, 0, 90, 52, 54);
  box(m, 95, 115, 10, 70, 52, 54, kAir);
  // Upper storey.
  box(m, 0, 120, 0, 3, 54, 106);
  box(m, 0, 120, 87, 90, 54, 106);
  box(m, 0, 3, 0, 90, 54, 106);
  box(m, 117, 120, 0, 90, 54, 106);
  box(m, 50, 80, 87, 90, 70, 96, kAir);  // window in the back wall
  box(m, 3, 90, 45, 48, 54, 106);        // inner wall, open towards the stair
  box(m, 30, 48, 45, 48, 54, 96, kAir);  // its door
  return m;
}

/// A building-like grid of the paper's apartment size, 208 x 240 x 98 voxels of 5 cm: two storeys
/// of rooms (walls every ~2.6 m with doors and windows), slabs, and a stair.
inline VoxelModel apartmentSizedBuilding() {
  VoxelModel m(GridGeometry({208, 240, 98}, {0.0, 0.0, 0.0}, 0.05), kAir);
  for (int storey = 0; storey < 2; ++storey) {
    const int z0 = storey * 48;
    box(m, 0, 208, 0, 240, z0, z0 + 2);  // slab
    for (int x = 0; x < 208; x += 52) box(m, x, x + 3, 0, 240, z0 + 2, z0 + 48);
    box(m, 205, 208, 0, 240, z0 + 2, z0 + 48);
    for (int y = 0; y < 240; y += 60) box(m, 0, 208, y, y + 3, z0 + 2, z0 + 48);
    box(m, 0, 208, 237, 240, z0 + 2, z0 + 48);
    for (int x = 0; x < 208; x += 52) {
      for (int y = 0; y < 240; y += 60) {
        box(m, x, x + 3, y + 20, y + 38, z0 + 2, z0 + 44, kAir);      // doors in x walls
        box(m, x + 15, x + 35, y, y + 3, z0 + 20, z0 + 40, kAir);     // windows in y walls
      }
    }
    box(m, 20, 40, 80, 100, z0 + 16, z0 + 18);  // a table
  }
  for (int j = 0; j < 12; ++j) box(m, 160, 180, 70 + 5 * j, 75 + 5 * j, 2, 2 + 4 * (j + 1));
  box(m, 160, 180, 70, 130, 48, 50, kAir);
  return m;
}

}  // namespace voxnav::test

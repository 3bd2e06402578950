#pragma once
// Worlds for the scan tests, built from a few boxes: a closed box room (as voxels and as the
// exact triangle mesh of its inner faces) and a small building-like model.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>

#include <Eigen/Core>

#include <voxnav/core/voxel_surface.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav::test {

/// The room's air: [0, 6] x [0, 4] x [0, 3] m.
inline const Eigen::Vector3d kRoomMin(0.0, 0.0, 0.0);
inline const Eigen::Vector3d kRoomMax(6.0, 4.0, 3.0);

/// Hard voxels of 5 cm around the room, two voxels thick: the grid starts at (-0.1, -0.1, -0.1),
/// so the room's faces lie on voxel boundaries (124 x 84 x 64 voxels).
inline std::shared_ptr<VoxelModel> boxRoomModel() {
  const GridGeometry g(Eigen::Vector3i(124, 84, 64), Eigen::Vector3d(-0.1, -0.1, -0.1), 0.05);
  auto m = std::make_shared<VoxelModel>(g, kHard);
  for (int z = 2; z < 62; ++z)
    for (int y = 2; y < 82; ++y)
      for (int x = 2; x < 122; ++x) m->at(x, y, z) = kAir;
  return m;
}

/// Adds the axis-aligned box [lo, hi] as two triangles per face, wound to face `inward` (towards
/// the box's inside) or outward.
inline void addBoxFaces(TriangleMesh& mesh, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, bool inward) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  // Quads counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    if (!inward) {
      mesh.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
      mesh.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
    } else {
      mesh.triangles.emplace_back(base + q[0], base + q[2], base + q[1]);
      mesh.triangles.emplace_back(base + q[0], base + q[3], base + q[2]);
    }
  }
}

/// The room's six inner faces: 12 triangles, normals into the room.
inline TriangleMesh boxRoomMesh() {
  TriangleMesh mesh;
  addBoxFaces(mesh, kRoomMin.cast<float>(), kRoomMax.cast<float>(), true);
  return mesh;
}

/// Distance (m) from p inside the room along unit d to the first wall, in double.
inline double roomDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t = std::min(t, (kRoomMax[a] - p[a]) / d[a]);
    if (d[a] < 0) t = std::min(t, (kRoomMin[a] - p[a]) / d[a]);
  }
  return t;
}

/// Sets the voxels whose centres lie in [lo, hi) (m) to v.
inline void fillBox(VoxelModel& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint8_t v) {
  const GridGeometry& g = m.geometry();
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const Eigen::Vector3d c = g.center(Eigen::Vector3i(x, y, z));
        if ((c.array() >= lo.array()).all() && (c.array() < hi.array()).all()) m.at(x, y, z) = v;
      }
}

/// A small building at 5 cm (8 x 6 x 3.3 m, 160 x 120 x 66 voxels): a slab, outer walls with
/// windows (beams leave through them) and a door, an inner wall with a doorway, a ceiling with a
/// skylight, furniture at random places (a chair-like stack, tables, a cabinet), and a few
/// steps. Deterministic for a seed.
inline std::shared_ptr<VoxelModel> buildingModel(unsigned seed) {
  const GridGeometry g(Eigen::Vector3i(160, 120, 66), Eigen::Vector3d(0, 0, 0), 0.05);
  auto m = std::make_shared<VoxelModel>(g, kAir);
  VoxelModel& v = *m;
  using V = Eigen::Vector3d;
  fillBox(v, V(0, 0, 0), V(8, 6, 0.2), kHard);                  // slab
  fillBox(v, V(0, 0, 3.1), V(8, 6, 3.3), kHard);                // ceiling
  fillBox(v, V(3.0, 2.0, 3.1), V(4.0, 3.2, 3.3), kAir);         // skylight
  fillBox(v, V(0, 0, 0.2), V(8, 0.2, 3.1), kHard);              // south wall
  fillBox(v, V(0, 5.8, 0.2), V(8, 6, 3.1), kHard);              // north wall
  fillBox(v, V(0, 0, 0.2), V(0.2, 6, 3.1), kHard);              // west wall
  fillBox(v, V(7.8, 0, 0.2), V(8, 6, 3.1), kHard);              // east wall
  fillBox(v, V(1.0, 0, 1.0), V(2.5, 0.2, 2.2), kAir);           // windows
  fillBox(v, V(5.0, 5.8, 0.9), V(6.6, 6, 2.1), kAir);
  fillBox(v, V(7.8, 2.5, 0.2), V(8, 3.4, 2.3), kAir);           // door
  fillBox(v, V(4.6, 0.2, 0.2), V(4.75, 5.8, 3.1), kHard);       // inner wall
  fillBox(v, V(4.6, 3.5, 0.2), V(4.75, 4.4, 2.2), kAir);        // doorway
  fillBox(v, V(0.2, 4.0, 0.2), V(1.4, 5.8, 0.4), kHard);        // steps
  fillBox(v, V(0.2, 4.3, 0.4), V(1.4, 5.8, 0.6), kHard);
  fillBox(v, V(0.2, 4.6, 0.6), V(1.4, 5.8, 0.8), kHard);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.5, 7.0), uy(0.5, 5.0);
  for (int i = 0; i < 6; ++i) {  // tables: a top and four legs
    const double x = ux(rng), y = uy(rng);
    fillBox(v, V(x, y, 0.7), V(x + 0.8, y + 0.6, 0.75), kHard);
    for (int k = 0; k < 4; ++k) {
      const double lx = x + ((k & 1) ? 0.75 : 0.0), ly = y + ((k & 2) ? 0.55 : 0.0);
      fillBox(v, V(lx, ly, 0.2), V(lx + 0.05, ly + 0.05, 0.7), kHard);
    }
  }
  for (int i = 0; i < 4; ++i) {  // cabinets
    const double x = ux(rng), y = uy(rng);
    fillBox(v, V(x, y, 0.2), V(x + 0.45, y + 0.6, 1.9), kHard);
  }
  return m;
}

}  // namespace voxnav::test

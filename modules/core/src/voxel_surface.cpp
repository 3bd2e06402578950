// The boundary surface of a voxel set as a closed triangle mesh.
//
// What: for every face between a voxel holding `value` and one that does not (or the outside
// of the grid), a quad split into two triangles, oriented so that normals point out of the solid.
//
// How: one pass over the voxels, layer by layer in z. A face on the + or - side of axis a of
// voxel v lies in the lattice plane a = v[a] + 1 or v[a]; its corners are, in the two other axes
// (u, w) = (a+1, a+2) mod 3, the offsets (0,0) (1,0) (1,1) (0,1). Since e_u x e_w = e_a for this
// cyclic order, that sequence is counter-clockwise seen from +a, and the reverse is
// counter-clockwise seen from -a. Corners are deduplicated through an index of lattice
// corner -> vertex id over the two lattice planes z = k and z = k + 1 that the faces of voxel
// layer k can touch; after layer k the upper plane becomes the lower one. That keeps the index at
// 2 (nx+1)(ny+1) ints instead of one per lattice corner of the whole grid (272 MB for an office).
//
// Cost: O(nx ny nz) neighbour tests, O(nx ny) index memory, output proportional to the surface.
// This is the "cuberille" surface (Herman and Liu, 1979): exact to the voxels, not smoothed.

#include <voxnav/core/voxel_surface.h>

#include <array>
#include <limits>
#include <stdexcept>

namespace voxnav {

TriangleMesh voxelSurfaceMesh(const VoxelModel& grid, std::uint8_t value) {
  TriangleMesh mesh;
  const GridGeometry& g = grid.geometry();
  if (grid.empty()) return mesh;
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  const std::size_t planeSize = static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1);
  std::array<std::vector<int>, 2> plane{std::vector<int>(planeSize, -1), std::vector<int>(planeSize, -1)};

  // Vertex id of lattice corner (cx, cy, cz) with cz in {z, z+1} for the current layer z.
  auto vertexAt = [&](int cx, int cy, int cz, int z) -> int {
    std::vector<int>& index = plane[static_cast<std::size_t>(cz - z)];
    int& id = index[static_cast<std::size_t>(cx) + static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(cy)];
    if (id < 0) {
      if (mesh.vertices.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        throw std::length_error("voxelSurfaceMesh: more than 2^31 - 1 vertices");
      }
      id = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(g.corner(Eigen::Vector3i(cx, cy, cz)).cast<float>());
    }
    return id;
  };

  const std::array<std::array<int, 2>, 4> ccw{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (grid.at(x, y, z) != value) continue;
        const Eigen::Vector3i v(x, y, z);
        for (int a = 0; a < 3; ++a) {
          for (int side = 0; side < 2; ++side) {  // 0: the - face, 1: the + face
            Eigen::Vector3i n = v;
            n[a] += side == 0 ? -1 : 1;
            if (g.contains(n) && grid.at(n) == value) continue;
            const int u = (a + 1) % 3, w = (a + 2) % 3;
            std::array<int, 4> id{};
            for (int k = 0; k < 4; ++k) {
              const auto& o = ccw[static_cast<std::size_t>(side == 1 ? k : 3 - k)];
              Eigen::Vector3i c = v;
              c[a] += side;
              c[u] += o[0];
              c[w] += o[1];
              id[static_cast<std::size_t>(k)] = vertexAt(c.x(), c.y(), c.z(), z);
            }
            mesh.triangles.emplace_back(id[0], id[1], id[2]);
            mesh.triangles.emplace_back(id[0], id[2], id[3]);
          }
        }
      }
    }
    // The upper plane (z+1) becomes the lower one of the next layer; the new upper is empty.
    std::swap(plane[0], plane[1]);
    std::fill(plane[1].begin(), plane[1].end(), -1);
  }
  return mesh;
}

}  // namespace voxnav

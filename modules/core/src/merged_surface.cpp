// Voxel faces merged into maximal rectangles (greedy meshing).
//
// What: per axis a, orientation and lattice plane, a 2D mask of the faces that plane holds (a
// label per face, 0 for none), swept row by row: the first uncovered face starts a rectangle,
// which grows along u while the label repeats, then along w while the whole next row segment
// repeats it; the covered faces are cleared. This is the usual greedy mesher of voxel engines
// (Lysenko, "Meshing in a Minecraft game", 2012); it is not the minimum rectangle cover (that is
// NP-hard for polygons with holes) but it is within a small factor of it on building geometry.
//
// Why it is exact: a face enters a rectangle only while its label equals the seed's and it is
// not yet covered, so the rectangles partition the set of faces.
//
// Cost: O(nx ny nz) per axis and orientation; memory one slice mask.

#include <voxnav/core/merged_surface.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace voxnav {

VoxelValueSet voxelValueSet(std::initializer_list<std::uint8_t> values) {
  VoxelValueSet s{};
  for (std::uint8_t v : values) s[v] = true;
  return s;
}

namespace {

// Greedy sweep of one plane's mask (nu x nw, u fastest); appends quads in plane `planeCoord` of `axis`.
void sweepMask(std::vector<std::uint32_t>& mask, int nu, int nw, int axis, bool positive, int planeCoord,
               std::vector<VoxelQuad>& out) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  auto at = [&](int iu, int iw) -> std::uint32_t& {
    return mask[static_cast<std::size_t>(iu) + static_cast<std::size_t>(nu) * static_cast<std::size_t>(iw)];
  };
  for (int iw = 0; iw < nw; ++iw) {
    for (int iu = 0; iu < nu;) {
      const std::uint32_t label = at(iu, iw);
      if (label == 0) {
        ++iu;
        continue;
      }
      int width = 1;
      while (iu + width < nu && at(iu + width, iw) == label) ++width;
      int height = 1;
      for (; iw + height < nw; ++height) {
        bool rowSame = true;
        for (int k = 0; k < width && rowSame; ++k) rowSame = at(iu + k, iw + height) == label;
        if (!rowSame) break;
      }
      for (int h = 0; h < height; ++h) std::fill_n(&at(iu, iw + h), width, 0u);
      VoxelQuad q;
      q.axis = axis;
      q.positive = positive;
      q.lo[axis] = planeCoord;
      q.lo[u] = iu;
      q.lo[w] = iw;
      q.width = width;
      q.height = height;
      q.label = label;
      out.push_back(q);
      iu += width;
    }
  }
}

}  // namespace

std::vector<VoxelQuad> mergedBoundaryQuads(const VoxelModel& grid, const VoxelValueSet& inside) {
  std::vector<VoxelQuad> out;
  if (grid.empty()) return out;
  const Eigen::Vector3i n = grid.dims();
  const std::uint8_t* d = grid.data();
  const std::size_t sy = static_cast<std::size_t>(n.x()), sz = sy * static_cast<std::size_t>(n.y());
  auto in = [&](int x, int y, int z) {
    return inside[d[static_cast<std::size_t>(x) + sy * static_cast<std::size_t>(y) + sz * static_cast<std::size_t>(z)]];
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const int nu = n[u], nw = n[w], na = n[axis];
    std::vector<std::uint32_t> mask(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nw));
    for (int side = 0; side < 2; ++side) {
      const bool positive = side == 1;
      for (int s = 0; s < na; ++s) {
        bool any = false;
        Eigen::Vector3i v;
        v[axis] = s;
        const int t = positive ? s + 1 : s - 1;  // the neighbour's layer
        for (int iw = 0; iw < nw; ++iw) {
          v[w] = iw;
          for (int iu = 0; iu < nu; ++iu) {
            v[u] = iu;
            bool face = in(v.x(), v.y(), v.z());
            if (face && t >= 0 && t < na) {
              Eigen::Vector3i nb = v;
              nb[axis] = t;
              face = !in(nb.x(), nb.y(), nb.z());
            }
            mask[static_cast<std::size_t>(iu) + static_cast<std::size_t>(nu) * static_cast<std::size_t>(iw)] = face ? 1u : 0u;
            any = any || face;
          }
        }
        if (any) sweepMask(mask, nu, nw, axis, positive, positive ? s + 1 : s, out);
      }
    }
  }
  return out;
}

std::vector<VoxelQuad> mergedTopQuads(const Eigen::Vector3i& dims, const std::vector<LabelledVoxel>& cells) {
  std::vector<VoxelQuad> out;
  std::vector<const LabelledVoxel*> sorted;
  sorted.reserve(cells.size());
  for (const LabelledVoxel& c : cells) {
    if ((c.voxel.array() >= 0).all() && (c.voxel.array() < dims.array()).all() && c.label != 0) sorted.push_back(&c);
  }
  std::stable_sort(sorted.begin(), sorted.end(), [](const LabelledVoxel* a, const LabelledVoxel* b) { return a->voxel.z() < b->voxel.z(); });
  const int nx = dims.x(), ny = dims.y();
  std::vector<std::uint32_t> mask(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0u);
  for (std::size_t i = 0; i < sorted.size();) {
    const int z = sorted[i]->voxel.z();
    std::size_t j = i;
    for (; j < sorted.size() && sorted[j]->voxel.z() == z; ++j) {
      const Eigen::Vector3i& v = sorted[j]->voxel;
      mask[static_cast<std::size_t>(v.x()) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(v.y())] = sorted[j]->label;
    }
    sweepMask(mask, nx, ny, 2, true, z + 1, out);  // the sweep leaves the mask cleared
    i = j;
  }
  return out;
}

TriangleMesh quadsToMesh(const GridGeometry& g, const std::vector<VoxelQuad>& quads, bool shareVertices,
                         std::vector<std::uint32_t>* labels) {
  TriangleMesh mesh;
  if (labels != nullptr) labels->clear();
  std::unordered_map<std::uint64_t, int> index;
  auto vertex = [&](const Eigen::Vector3i& c, std::uint32_t label) -> int {
    if (shareVertices) {
      const std::uint64_t key = (static_cast<std::uint64_t>(c.x()) << 42) | (static_cast<std::uint64_t>(c.y()) << 21) |
                                static_cast<std::uint64_t>(c.z());
      auto [it, fresh] = index.try_emplace(key, static_cast<int>(mesh.vertices.size()));
      if (!fresh) return it->second;
    }
    if (mesh.vertices.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      throw std::length_error("quadsToMesh: more than 2^31 - 1 vertices");
    }
    mesh.vertices.push_back(g.corner(c).cast<float>());
    if (labels != nullptr) labels->push_back(label);
    return static_cast<int>(mesh.vertices.size()) - 1;
  };
  if ((g.dims.array() >= (1 << 21)).any()) throw std::length_error("quadsToMesh: a grid axis of 2^21 voxels or more");
  mesh.triangles.reserve(quads.size() * 2);
  for (const VoxelQuad& q : quads) {
    const int u = (q.axis + 1) % 3, w = (q.axis + 2) % 3;
    Eigen::Vector3i c[4] = {q.lo, q.lo, q.lo, q.lo};
    c[1][u] += q.width;
    c[2][u] += q.width;
    c[2][w] += q.height;
    c[3][w] += q.height;
    int id[4];
    for (int k = 0; k < 4; ++k) id[k] = vertex(c[k], q.label);
    // (0,0) (W,0) (W,H) (0,H) is counter-clockwise seen from +axis, because e_u x e_w = e_axis.
    if (q.positive) {
      mesh.triangles.emplace_back(id[0], id[1], id[2]);
      mesh.triangles.emplace_back(id[0], id[2], id[3]);
    } else {
      mesh.triangles.emplace_back(id[0], id[2], id[1]);
      mesh.triangles.emplace_back(id[0], id[3], id[2]);
    }
  }
  return mesh;
}

}  // namespace voxnav

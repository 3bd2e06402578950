#pragma once
/// \file merged_surface.h
/// \brief Voxel faces merged into rectangles (greedy meshing): the boundary of a voxel set, or the
///        top faces of labelled voxels, as few quads as the greedy sweep finds (src/merged_surface.cpp).
///
/// voxel_surface.h gives every boundary face as its own quad, which is what an exact mesh file
/// wants (closed, every edge matched). A viewer wants few triangles: the apartment's hard surface
/// has about 950 k faces but only a few tens of thousands of maximal coplanar rectangles. Merged
/// quads have T-junctions (a rectangle's corner on another's edge), harmless for drawing and for
/// glTF, not for a mesh that must be watertight.

#include <array>
#include <initializer_list>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/triangle_mesh.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav {

/// A rectangle of coplanar voxel faces, in lattice coordinates (voxel corner indices).
/// The plane is normal to `axis` at lattice coordinate lo[axis]; the rectangle spans
/// [lo[u], lo[u] + width] x [lo[w], lo[w] + height] with (u, w) = ((axis + 1) % 3, (axis + 2) % 3).
struct VoxelQuad {
  int axis = 2;          ///< 0 x, 1 y, 2 z: the axis of the normal
  bool positive = true;  ///< the normal points along +axis (out of the voxels it bounds)
  Eigen::Vector3i lo{0, 0, 0};
  int width = 1;               ///< voxels along u
  int height = 1;              ///< voxels along w
  std::uint32_t label = 1;     ///< what the merged faces share (1 for a boundary surface)
};

/// Which voxel values count as inside: inside[v] for value v.
using VoxelValueSet = std::array<bool, 256>;

/// The set holding exactly `values`.
[[nodiscard]] VoxelValueSet voxelValueSet(std::initializer_list<std::uint8_t> values);

/// The boundary of the voxels whose value is in `inside`: every face between such a voxel and one
/// that is not (or the outside of the grid), merged per plane and orientation into maximal
/// rectangles by a greedy row-then-column sweep (each rectangle is grown along u first, then
/// along w while the whole row is still uncovered boundary). Every boundary face is covered by
/// exactly one quad; no quad covers a face that is not a boundary face (tested against
/// voxelSurfaceMesh on random grids).
/// Cost: O(voxels) per axis and orientation, memory O(largest slice).
[[nodiscard]] std::vector<VoxelQuad> mergedBoundaryQuads(const VoxelModel& grid, const VoxelValueSet& inside);

/// A voxel with a label (> 0), for mergedTopQuads().
struct LabelledVoxel {
  Eigen::Vector3i voxel{0, 0, 0};
  std::uint32_t label = 1;
};

/// The top (+z) faces of `cells`, merged per height into maximal rectangles of equal label
/// (a floor coloured in bands: one quad per band region rather than per voxel). Cells outside
/// `dims` are ignored; a voxel listed twice keeps its last label.
/// Cost: O(cells + nx * ny per occupied height), memory O(nx * ny).
[[nodiscard]] std::vector<VoxelQuad> mergedTopQuads(const Eigen::Vector3i& dims, const std::vector<LabelledVoxel>& cells);

/// The quads as triangles in world coordinates (two per quad, counter-clockwise seen from the side
/// the normal points to). With `shareVertices`, quads share their corner vertices (fewest
/// vertices, for one-colour surfaces); without, every quad has four vertices of its own (for
/// per-quad colours). `labels`, when given, receives the quad's label per vertex.
[[nodiscard]] TriangleMesh quadsToMesh(const GridGeometry& g, const std::vector<VoxelQuad>& quads, bool shareVertices,
                                       std::vector<std::uint32_t>* labels = nullptr);

}  // namespace voxnav

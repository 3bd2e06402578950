#pragma once
/// \file voxel_surface.h
/// \brief The boundary surface of a set of voxels as a triangle mesh (src/voxel_surface.cpp).

#include <cstdint>

#include <voxnav/core/triangle_mesh.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav {

/// The boundary surface of the voxels of `grid` that hold `value`.
///
/// Every face between such a voxel and a voxel that does not hold `value` (or the outside of the
/// grid) becomes two triangles, wound counter-clockwise seen from outside, so normals point out
/// of the solid. Vertices are the lattice corners of the grid in world coordinates
/// (GridGeometry::corner), each corner stored once, so the mesh is closed: every directed edge is
/// matched by its reverse. Where two solid voxels touch only along an edge or at a corner, the
/// shared vertices make the surface non-manifold there (an edge used by four triangles), as
/// every voxel-exact surface must be.
///
/// Order: faces are emitted layer by layer (z), then y, x, then by face (-x, +x, -y, +y, -z, +z);
/// vertices in order of first use. Deterministic.
///
/// Cost: one pass over the grid with six neighbour tests per matching voxel, O(voxels) time;
/// memory O(nx * ny) for the corner index of two lattice planes plus the mesh itself
/// (12 bytes per vertex, 12 per triangle; about 1 vertex and 2 triangles per boundary face).
/// Throws std::length_error when the mesh would need more than 2^31 - 1 vertices.
/// \param[in] grid  the model.
/// \param[in] value the voxel value whose boundary is wanted (e.g. kHard).
[[nodiscard]] TriangleMesh voxelSurfaceMesh(const VoxelModel& grid, std::uint8_t value);

}  // namespace voxnav

#pragma once
/// \file mesh_export.h
/// \brief Triangle meshes as binary PLY files (MeshLab, CloudCompare, Blender, ParaView).

#include <string>

#include <voxnav/core/triangle_mesh.h>

namespace voxnav::io {

/// Writes `mesh` as a binary little-endian PLY file, atomically:
/// \code
///   ply
///   format binary_little_endian 1.0
///   comment voxnav triangle mesh, metres, z up
///   element vertex N
///   property float x
///   property float y
///   property float z
///   element face M
///   property list uchar int vertex_indices
///   end_header
///   <N * 12 bytes of vertices> <M * 13 bytes of faces: uchar 3, int i0, i1, i2>
/// \endcode
/// Throws std::invalid_argument when a triangle refers to a vertex that does not exist, and
/// std::runtime_error naming the path when the file cannot be written.
/// \param[in] path the output file (conventionally `.ply`).
/// \param[in] mesh vertices in metres, triangles counter-clockwise seen from outside.
void writeMeshPly(const std::string& path, const TriangleMesh& mesh);

}  // namespace voxnav::io

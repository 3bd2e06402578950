#pragma once
/// \file mesh_import.h
/// \brief Triangle meshes from OBJ, PLY, STL, glTF/GLB, IFC and the other formats assimp 5.2
///        reads (assimp stays inside io's mesh_import.cpp).
///
/// \code
///   voxnav::TriangleMesh mesh = voxnav::io::readMesh("duplex.ifc");         // metres, z up
///   voxnav::io::MeshImportOptions mm;  mm.scale = 0.001;                     // a file in millimetres
///   voxnav::TriangleMesh part = voxnav::io::readMesh("part.stl", mm);
/// \endcode
///
/// **Units and axes.** Coordinates are taken as the file gives them in metres where the format
/// states its unit (Collada's `<unit meter>`, applied by assimp; FBX's UnitScaleFactor,
/// centimetres per unit, applied here unless MeshImportOptions::fileUnits is false; glTF is in
/// metres by specification), else as they are, and then multiplied by MeshImportOptions::scale
/// (default 1). voxnav's world is z up. By default
/// (MeshUpAxis::Auto) the importers whose output is y up are turned back z up: glTF (`.gltf`,
/// `.glb`), y up by specification; IFC (`.ifc`), which is z up in the file, but assimp turns it y
/// up (and converts its unit to metres); Collada (`.dae`), which assimp always delivers y up. OBJ,
/// PLY and STL have no convention and are read as they are: pass MeshUpAxis::Y for an OBJ exported
/// y up (Blender's default OBJ export is).
///
/// **What is kept.** Every mesh of the scene, with its node transforms applied
/// (aiProcess_PreTransformVertices), polygons triangulated (aiProcess_Triangulate), identical
/// vertices joined (aiProcess_JoinIdenticalVertices). Points and lines are dropped. Materials,
/// names and normals are not read: voxnav is purely geometric.

#include <string>

#include <voxnav/core/triangle_mesh.h>

namespace voxnav::io {

/// Which file axis points up in the world.
enum class MeshUpAxis {
  Auto,  ///< Y for .gltf, .glb, .ifc and .dae (assimp delivers them y up), Z for the others
  Z,     ///< as in the file
  Y,     ///< the file's +y is up: (x, y, z) -> (x, -z, y), a rotation by +90 degrees about x
};

struct MeshImportOptions {
  double scale = 1.0;  ///< file units to metres (0.001 for millimetres); must be finite and > 0
  bool fileUnits = true;  ///< apply the unit the file states (FBX); false when the caller gives the unit
  MeshUpAxis up = MeshUpAxis::Auto;
};

/// Reads every triangle of a mesh file through assimp.
/// \param[in] path    the mesh file; the format follows its content and extension (assimp).
/// \param[in] options units and up axis.
/// \return vertices in metres (world frame, z up), triangles as indices; the meshes of the file
///         concatenated in assimp's order. Throws InputError naming the file when it does not
///         exist, cannot be parsed (assimp's message is quoted) or holds no triangle;
///         std::invalid_argument for a bad scale.
[[nodiscard]] TriangleMesh readMesh(const std::string& path, const MeshImportOptions& options = {});

/// The file extensions assimp can read, lower case, space-separated: ".3ds .obj ... .ifc ...".
[[nodiscard]] std::string meshImportExtensions();

}  // namespace voxnav::io

#pragma once
/// \file mesh_source.h
/// \brief The triangles of a mesh or IFC file, as `voxnav build mesh` and `voxnav simulate` read
///        them: IFC through io::readIfc with a BimElementFilter (doors open by default), any other
///        mesh through io::readMesh with its unit and up axis.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/builders/bim_elements.h>
#include <voxnav/core/triangle_mesh.h>
#include <voxnav/io/ifc_import.h>
#include <voxnav/io/mesh_import.h>

namespace CLI {
class App;
}

namespace voxnav::cli {

/// The options of a mesh source on the command line.
struct MeshSourceOptions {
  std::string units;    ///< m dm cm mm ft in; empty: the file's (metres unless it states one)
  double scale = 0.0;   ///< metres per file unit; 0: from --units
  std::string up = "auto";
  std::string doors = "open";
  std::vector<std::string> include, exclude;  ///< IFC classes made solid / left out
};

/// Registers --units, --scale, --up, --doors, --include, --exclude on `command`.
void addMeshSourceOptions(CLI::App& command, MeshSourceOptions& options);

/// Whether `path` is read as IFC (by its extension).
[[nodiscard]] bool isIfcFile(const std::string& path);

struct MeshSource {
  TriangleMesh mesh;
  std::vector<std::uint32_t> parts;  ///< IFC: the element of each triangle (MeshVoxelizer's closed parts); else empty
  double scale = 1.0;           ///< metres per file unit applied (IFC: its length unit)
  std::optional<io::IfcModel> ifc;  ///< for an IFC file: schema, storeys, counts, warnings (elements' meshes moved out)
  std::size_t elements = 0;     ///< IFC: the elements kept solid
  std::map<std::string, std::size_t> solidClasses;  ///< IFC: elements kept per base class
};

/// Reads the triangles of `path`. Throws InputError naming the file when it cannot be read, holds
/// no triangle or (IFC) no solid element; std::invalid_argument (bad usage) for an option that does
/// not apply (a unit or up axis for IFC, which states both).
[[nodiscard]] MeshSource readMeshSource(const std::string& path, const MeshSourceOptions& options);

/// The JSON of an IFC file's storeys: storey objects (json_summary.h) with floor_z_m its elevation (m).
[[nodiscard]] nlohmann::json storeysJson(const io::IfcModel& ifc);

}  // namespace voxnav::cli

/// \file mesh_source.cpp
/// \brief readMeshSource: IFC or mesh files into one triangle mesh.

#include "mesh_source.h"

#include "json_summary.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include <voxnav/core/errors.h>

#include "cli_validators.h"

namespace voxnav::cli {
namespace {

double unitScale(const std::string& units) {
  static const std::map<std::string, double> scales{{"m", 1.0},   {"dm", 0.1},    {"cm", 0.01},
                                                    {"mm", 0.001}, {"ft", 0.3048}, {"in", 0.0254}};
  const auto it = scales.find(units);
  if (it == scales.end()) throw std::invalid_argument("--units must be one of m dm cm mm ft in, got '" + units + "'");
  return it->second;
}

}  // namespace

void addMeshSourceOptions(CLI::App& c, MeshSourceOptions& o) {
  c.add_option("--units", o.units,
               "Mesh: the file's length unit, m dm cm mm ft in (default: metres, or the unit the file states: "
               "Collada, FBX; glTF is metres). IFC states its own");
  c.add_option("--scale,--mesh-scale", o.scale, "Mesh: metres per file unit (instead of --units)")->check(positiveNumber());
  c.add_option("--up,--mesh-up", o.up, "Mesh: which file axis is up: auto (y for glTF and Collada; z otherwise), y, z")
      ->check(CLI::IsMember({"auto", "y", "z"}))
      ->capture_default_str();
  c.add_option("--doors", o.doors, "IFC: open (doors and windows left out: doorways passable) or closed (solid)")
      ->check(CLI::IsMember({"open", "closed"}))
      ->capture_default_str();
  c.add_option("--include", o.include,
               "IFC: classes made solid besides the defaults (base or own class, e.g. IfcFlowTerminal)");
  c.add_option("--exclude", o.exclude, "IFC: classes left out (e.g. IfcFurnishingElement for an empty building)");
}

bool isIfcFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".ifc";
}

MeshSource readMeshSource(const std::string& path, const MeshSourceOptions& o) {
  MeshSource out;
  if (!o.units.empty() && o.scale > 0.0) throw std::invalid_argument("give --units or --scale, not both");
  if (!isIfcFile(path)) {
    if (o.doors != "open" || !o.include.empty() || !o.exclude.empty())
      throw std::invalid_argument("--doors, --include and --exclude apply to IFC files; " + path + " is a mesh");
    io::MeshImportOptions mo;
    mo.scale = o.scale > 0.0 ? o.scale : (o.units.empty() ? 1.0 : unitScale(o.units));
    mo.fileUnits = o.units.empty() && !(o.scale > 0.0);
    mo.up = o.up == "y" ? io::MeshUpAxis::Y : o.up == "z" ? io::MeshUpAxis::Z : io::MeshUpAxis::Auto;
    out.mesh = io::readMesh(path, mo);
    out.scale = mo.scale;
    return out;
  }
  if (!o.units.empty() || o.scale > 0.0 || o.up != "auto")
    throw std::invalid_argument("--units, --scale and --up do not apply to " + path +
                                ": an IFC file states its unit and is z up");
  BimElementFilter filter;
  filter.doors = o.doors == "closed" ? DoorPolicy::Closed : DoorPolicy::Open;
  for (const std::string& c : o.include) filter.include(c);
  for (const std::string& c : o.exclude) filter.exclude(c);
  io::IfcReadOptions ro;
  ro.mesh = [&filter](const std::string& base, const std::string& own) { return filter.solid(base, own); };
  io::IfcModel ifc = io::readIfc(path, ro);
  out.mesh = io::mergedMesh(ifc, &out.parts);
  out.elements = ifc.elements.size();
  for (io::IfcElement& e : ifc.elements) {
    ++out.solidClasses[e.baseClass];
    e.mesh = TriangleMesh{};  // held once, in out.mesh
  }
  if (out.mesh.empty()) throw InputError(path, "no element of a solid class has geometry (see voxnav info " + path + ")");
  out.scale = ifc.lengthUnitInMetres;
  out.ifc = std::move(ifc);
  return out;
}

nlohmann::json storeysJson(const io::IfcModel& ifc) {
  nlohmann::json list = nlohmann::json::array();
  for (const io::IfcStorey& s : ifc.storeys) list.push_back(storeyJson(s.name, s.elevation));
  return list;
}

}  // namespace voxnav::cli

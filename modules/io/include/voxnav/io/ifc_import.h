#pragma once
/// \file ifc_import.h
/// \brief IFC building models (IFC2X3 and IFC4 STEP files) as one triangle mesh per element, with
///        the storeys, through IFC++ (which stays inside io's ifc_import.cpp).
///
/// \code
///   voxnav::io::IfcModel model = voxnav::io::readIfc("duplex.ifc");      // every element but spaces and openings
///   for (const auto& e : model.elements) {
///     // e.baseClass "IfcWall", e.ifcClass "IfcWallStandardCase", e.mesh in metres, z up, world frame
///   }
///   voxnav::io::IfcReadOptions stairsOnly;
///   stairsOnly.mesh = [](const std::string& base, const std::string&) { return base == "IfcStairFlight"; };
///   voxnav::io::IfcReadOptions census;  census.geometry = false;         // schema, storeys, class counts
/// \endcode
///
/// **Why not assimp.** mesh_import.h reads `.ifc` through assimp 5.2, which knows IFC2X3 only and
/// returns one anonymous scene. IFC++ reads both schemas (an IFC2X3 file is read into IFC4 classes,
/// so class names are IFC4's), keeps the entities, and makes each element's geometry with carve:
/// extrusions, B-reps, surface models, mapped items and boolean clippings, with the openings of
/// IfcRelVoidsElement subtracted.
///
/// **What is meshed.** Physical elements (IfcElement and its subclasses) that have a `Body`
/// representation (or, for files that do not name their representations, an unnamed one); the
/// axis, footprint, box and plan representations are not read. IfcSpace and IfcOpeningElement
/// (and the other feature subtractions) are never meshed; the spatial structure (site, building,
/// storeys) is not either. An aggregate (an IfcStair) and its parts (its IfcStairFlights) are
/// separate elements, each with its own geometry (often only the parts have one).
///
/// **Units and frame.** Every vertex is in metres (IFC++ converts the file's length unit),
/// world frame (all IfcLocalPlacement chains applied), z up as IFC is. IfcMapConversion and
/// geographic references are not applied: the frame is the project's.
///
/// **Cost.** Reading is linear in the file; geometry is carve's CSG per element with openings.
/// A Revit IFC2X3 house of 2.4 MB (the duplex) takes about 0.2 s to parse and 0.1 s to mesh.
/// Not thread-safe against itself in the same process (carve has a global epsilon): calls are
/// serialised inside readIfc.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <voxnav/core/triangle_mesh.h>

namespace voxnav::io {

/// A building storey (IfcBuildingStorey).
struct IfcStorey {
  std::string name;      ///< its Name ("" when missing)
  std::string globalId;  ///< its GlobalId
  /// Metres: world z of the storey's floor, the Elevation attribute times the length unit, or the
  /// z of its placement when Elevation is missing.
  double elevation = 0.0;
};

/// One meshed element.
struct IfcElement {
  /// The entity's own class in IFC4 spelling as IFC++ gives it, e.g. "IfcWallStandardCase",
  /// "IfcStairFlight" (an IFC2X3 file's classes are read into their IFC4 counterparts).
  std::string ifcClass;
  /// The nearest of a fixed list of base classes (ifcBaseClasses()), "IfcElement" for the others.
  std::string baseClass;
  std::string name;      ///< its Name ("" when missing)
  std::string globalId;  ///< its GlobalId
  std::size_t entityId = 0;  ///< the STEP instance number (#id) in the file
  /// Index into IfcModel::storeys: the storey that contains it (IfcRelContainedInSpatialStructure,
  /// or through a space), or that of its aggregate parent (an IfcStairFlight inside an IfcStair);
  /// -1 if none.
  int storey = -1;
  /// World frame, metres, z up; all placements applied, openings already subtracted. Triangles
  /// of closed solids are wound counter-clockwise seen from outside; surface models are open.
  TriangleMesh mesh;
};

/// What readIfc found.
struct IfcModel {
  std::string schema;                ///< as FILE_SCHEMA names it: "IFC2X3", "IFC4", ...
  double lengthUnitInMetres = 1.0;   ///< the file's length unit: 0.001 for a file in millimetres
  std::vector<IfcStorey> storeys;    ///< sorted by elevation (ties by name)
  std::vector<IfcElement> elements;  ///< the meshed elements, sorted by entity id
  /// Every IfcProduct in the file per ifcClass, meshed or not (spaces, openings, storeys included).
  std::map<std::string, std::size_t> classCounts;
  /// Elements whose geometry IFC++ could not make ("IfcClass #id 'name': message"), and IFC++'s
  /// other warnings and errors (what it would print). The caller decides what they mean.
  std::vector<std::string> warnings;
};

struct IfcReadOptions {
  /// Which elements to mesh, given (baseClass, ifcClass). Empty: all. IfcSpace and
  /// IfcOpeningElement are never meshed, whatever the filter says.
  std::function<bool(const std::string& baseClass, const std::string& ifcClass)> mesh;
  /// false: schema, unit, storeys and class counts only (fast, for `voxnav info`); no element.
  bool geometry = true;
};

/// Reads an IFC STEP file.
/// \param[in] path    the `.ifc` file (STEP physical file, ISO 10303-21; not ifcXML or ifcZIP).
/// \param[in] options which elements to mesh; whether to make geometry at all.
/// \return the model; see IfcModel for units and order. Throws InputError naming the file when
///         it is missing or unreadable, is not an IFC STEP file, names a schema IFC++ does not read
///         (IFC2X3 and IFC4, IFC4X1..IFC4X3 read as IFC4 with a warning), or, with geometry asked
///         for, yields no meshed element ("holds no geometry").
[[nodiscard]] IfcModel readIfc(const std::string& path, const IfcReadOptions& options = {});

/// The elements' meshes as one (in element order) and, when `elementOfTriangle` is not null, the
/// index of the element each triangle comes from (MeshVoxelizer's closed parts).
[[nodiscard]] TriangleMesh mergedMesh(const IfcModel& model, std::vector<std::uint32_t>* elementOfTriangle = nullptr);

/// The base classes IfcElement::baseClass is chosen from, in the order they are tried (a class
/// matches the first it derives from), "IfcElement" excluded.
[[nodiscard]] const std::vector<std::string>& ifcBaseClasses();

}  // namespace voxnav::io

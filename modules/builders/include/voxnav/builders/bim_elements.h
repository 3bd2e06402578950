#pragma once
/// \file bim_elements.h
/// \brief Which BIM elements become hard voxels: a filter by IFC class, with the defaults a
///        navigation model needs (io/ifc_import.h reads the elements, MeshVoxelizer voxelizes them).
///
/// \code
///   voxnav::BimElementFilter filter;                         // walls, slabs, stairs, furniture ... solid
///   filter.doors = voxnav::DoorPolicy::Closed;               // the study with every door shut
///   filter.exclude("IfcFurnishingElement");                  // an empty building
///   bool solid = filter.solid("IfcWall", "IfcWallStandardCase");
/// \endcode
///
/// Classes are matched on the element's base class (IfcWall for IfcWallStandardCase, IfcSlab,
/// IfcStairFlight, ...) and on its own class, so `include("IfcWallStandardCase")` and
/// `include("IfcWall")` both work; an own-class entry wins over a base-class one. IfcSpace and
/// IfcOpeningElement are never solid: a space is the air of a room, an opening is already cut
/// from its wall.

#include <set>
#include <string>
#include <vector>

namespace voxnav {

/// Doors (and windows) in the model: their leaves would close every doorway.
enum class DoorPolicy {
  Open,    ///< doors and windows are left out: doorways are passable (default)
  Closed,  ///< doors and windows are solid, as if every one were shut
};

class BimElementFilter {
 public:
  /// The base classes solid by default: the building's structure, its stairs and ramps, railings,
  /// coverings, furniture and building element proxies.
  [[nodiscard]] static const std::vector<std::string>& defaultSolidClasses();

  DoorPolicy doors = DoorPolicy::Open;

  /// Makes `ifcClass` solid (base or own class name, e.g. "IfcFurnishingElement", "IfcMember").
  void include(const std::string& ifcClass) {
    included_.insert(ifcClass);
    excluded_.erase(ifcClass);
  }
  /// Leaves `ifcClass` out.
  void exclude(const std::string& ifcClass) {
    excluded_.insert(ifcClass);
    included_.erase(ifcClass);
  }

  /// Whether an element of this base class and own class becomes hard voxels.
  [[nodiscard]] bool solid(const std::string& baseClass, const std::string& ifcClass) const;

 private:
  std::set<std::string> included_, excluded_;
};

}  // namespace voxnav

/// \file bim_elements.cpp
/// \brief BimElementFilter: the default solid classes and the include/exclude lists.

#include <voxnav/builders/bim_elements.h>

#include <algorithm>

namespace voxnav {

const std::vector<std::string>& BimElementFilter::defaultSolidClasses() {
  static const std::vector<std::string> classes{
      "IfcWall",   "IfcSlab",   "IfcRoof",        "IfcStair",    "IfcStairFlight",          "IfcRamp",
      "IfcRampFlight", "IfcRailing", "IfcColumn", "IfcBeam",     "IfcCovering",             "IfcFurnishingElement",
      "IfcMember", "IfcPlate",  "IfcCurtainWall", "IfcFooting",  "IfcBuildingElementProxy"};
  return classes;
}

bool BimElementFilter::solid(const std::string& baseClass, const std::string& ifcClass) const {
  if (baseClass == "IfcSpace" || baseClass == "IfcOpeningElement" || ifcClass == "IfcSpace" ||
      ifcClass == "IfcOpeningElement")
    return false;
  if (excluded_.count(ifcClass) != 0) return false;
  if (included_.count(ifcClass) != 0) return true;
  if (excluded_.count(baseClass) != 0) return false;
  if (included_.count(baseClass) != 0) return true;
  if (baseClass == "IfcDoor" || baseClass == "IfcWindow") return doors == DoorPolicy::Closed;
  const auto& d = defaultSolidClasses();
  return std::find(d.begin(), d.end(), baseClass) != d.end();
}

}  // namespace voxnav

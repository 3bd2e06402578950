#pragma once
/// \file ifc_house.h
/// \brief IFC STEP text of a two-storey box house with a door and a straight stair, in IFC2X3 or
///        IFC4, in metres or millimetres: a small model whose every box the tests can state.
///
/// The house (all in metres, world frame, z up; the building's placement puts its corner at
/// IfcHouseParams::origin):
/// - storeys 'Ground floor' (elevation 0) and 'First floor' (storeyHeight), placed relative to
///   the building, every element placed relative to its storey (or to its host: the opening to
///   its wall, the door to its opening, the flight to its stair);
/// - per storey four walls of wallThickness and storeyHeight around the footprint
///   [0, length] x [0, width] (IfcWallStandardCase on the ground floor, IfcWall above); the west
///   and east walls placed with a rotated x axis. South: y in [0, t]; north: y in [width - t, width];
///   west: x in [0, t], east: x in [length - t, length], both y in [t, width - t];
/// - a floor slab per storey: the footprint, z in [elevation - slabThickness, elevation]; the
///   first floor's has an opening (IfcOpeningElement, IfcRelVoidsElement) over the stair;
/// - a door opening in the ground floor's south wall, x in [doorX, doorX + doorWidth],
///   z in [0, doorHeight], through the wall, filled by an IfcDoor (a 5 cm leaf in the middle of
///   the wall);
/// - an IfcStair (no shape of its own) aggregating an IfcStairFlight of `steps` solid steps, one
///   IfcExtrudedAreaSolid each: step i spans x in [stairX + i*tread, stairX + (i+1)*tread],
///   y in [stairY, stairY + stairWidth], z in [0, (i+1)*storeyHeight/steps];
/// - an IfcSpace per storey (the interior, up to the slab above), aggregated by its storey.

#include <cstdio>
#include <string>
#include <vector>

namespace voxnav::test {

enum class IfcSchema { Ifc2x3, Ifc4 };
enum class IfcUnit { Metre, Millimetre };

struct IfcHouseParams {
  double length = 6.0;  ///< footprint along x, metres
  double width = 4.0;   ///< footprint along y, metres
  double storeyHeight = 3.0;
  double wallThickness = 0.2;
  double slabThickness = 0.2;
  double doorX = 1.0;  ///< the door's west edge, metres from the house's west face
  double doorWidth = 0.9;
  double doorHeight = 2.1;
  int steps = 12;
  double tread = 0.25;
  double stairWidth = 1.0;
  double stairX = 2.0;  ///< the first step's west edge
  double stairY = 2.8;  ///< the flight's south edge
  double originX = 10.0;  ///< the building's corner in the world
  double originY = 20.0;
  IfcUnit unit = IfcUnit::Metre;
  bool storeyElevations = true;  ///< false: Elevation is $ (the placement says where the storey is)
  bool spaces = true;
  bool elements = true;  ///< false: project, site, building and storeys only (no geometry at all)
  /// true: the ground floor's north wall extrudes a point instead of a profile (IFC++ cannot make
  /// it; the other elements are whole).
  bool brokenNorthWall = false;
};

namespace ifc_house_detail {

/// A STEP real: always with a decimal point ("3.", "0.25", "1.E-05").
inline std::string real(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10G", v);
  std::string s = buf;
  const auto e = s.find('E');
  const std::string mantissa = s.substr(0, e);
  const std::string exponent = e == std::string::npos ? std::string() : s.substr(e);
  return (mantissa.find('.') == std::string::npos ? mantissa + "." : mantissa) + exponent;
}

/// Numbered entity lines, "#12=IFCWALL(...);".
class StepWriter {
 public:
  int add(const std::string& entity) {
    lines_ += "#" + std::to_string(++last_) + "=" + entity + ";\n";
    return last_;
  }
  [[nodiscard]] const std::string& text() const { return lines_; }

 private:
  std::string lines_;
  int last_ = 0;
};

inline std::string ref(int id) { return "#" + std::to_string(id); }

/// A 22-character GlobalId, distinct per number.
inline std::string guid(int n) {
  static const char* digits = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
  std::string g = "0VOXNAVTEST00000000000";
  for (int i = 21; i > 10 && n > 0; --i, n /= 64) g[static_cast<std::size_t>(i)] = digits[n % 64];
  return "'" + g + "'";
}

}  // namespace ifc_house_detail

/// The house as IFC STEP text (see the file comment for its boxes).
inline std::string ifcBoxHouse(IfcSchema schema, const IfcHouseParams& p) {
  using namespace ifc_house_detail;
  const bool ifc4 = schema == IfcSchema::Ifc4;
  const double k = p.unit == IfcUnit::Millimetre ? 1000.0 : 1.0;  // metres to file units
  const auto len = [&](double metres) { return real(metres * k); };
  StepWriter w;
  int guids = 0;
  const auto id = [&] { return guid(++guids); };

  std::string owner = "$";
  if (!ifc4) {  // IFC2X3: IfcRoot.OwnerHistory is required
    const int person = w.add("IFCPERSON($,'Tester',$,$,$,$,$,$)");
    const int org = w.add("IFCORGANIZATION($,'voxnav',$,$,$)");
    const int pando = w.add("IFCPERSONANDORGANIZATION(" + ref(person) + "," + ref(org) + ",$)");
    const int app = w.add("IFCAPPLICATION(" + ref(org) + ",'1','voxnav tests','voxnav')");
    owner = ref(w.add("IFCOWNERHISTORY(" + ref(pando) + "," + ref(app) + ",$,.ADDED.,$,$,$,0)"));
  }
  const auto point = [&](double x, double y, double z) {
    return w.add("IFCCARTESIANPOINT((" + len(x) + "," + len(y) + "," + len(z) + "))");
  };
  const auto point2 = [&](double x, double y) { return w.add("IFCCARTESIANPOINT((" + len(x) + "," + len(y) + "))"); };
  const int zAxis = w.add("IFCDIRECTION((0.,0.,1.))");
  const int xAxis = w.add("IFCDIRECTION((1.,0.,0.))");
  const int yAxis = w.add("IFCDIRECTION((0.,1.,0.))");
  /// An IfcAxis2Placement3D at (x, y, z), its x axis along +x or (rotated) +y.
  const auto axes = [&](double x, double y, double z, bool rotated = false) {
    return w.add("IFCAXIS2PLACEMENT3D(" + ref(point(x, y, z)) + "," + ref(zAxis) + "," + ref(rotated ? yAxis : xAxis) + ")");
  };
  const auto placement = [&](int relativeTo, double x, double y, double z, bool rotated = false) {
    return w.add("IFCLOCALPLACEMENT(" + (relativeTo > 0 ? ref(relativeTo) : std::string("$")) + "," +
                 ref(axes(x, y, z, rotated)) + ")");
  };

  const int lengthUnit = w.add(p.unit == IfcUnit::Millimetre ? "IFCSIUNIT(*,.LENGTHUNIT.,.MILLI.,.METRE.)"
                                                              : "IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)");
  const int angleUnit = w.add("IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.)");
  const int units = w.add("IFCUNITASSIGNMENT((" + ref(lengthUnit) + "," + ref(angleUnit) + "))");
  const int context = w.add("IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-05," + ref(axes(0, 0, 0)) + ",$)");
  const int project = w.add("IFCPROJECT(" + id() + "," + owner + ",'House',$,$,$,$,(" + ref(context) + ")," + ref(units) + ")");

  const int sitePlacement = placement(0, 0, 0, 0);
  const int site = w.add("IFCSITE(" + id() + "," + owner + ",'Site',$,$," + ref(sitePlacement) + ",$,$,.ELEMENT.,$,$,$,$,$)");
  const int buildingPlacement = placement(sitePlacement, p.originX, p.originY, 0);
  const int building =
      w.add("IFCBUILDING(" + id() + "," + owner + ",'House',$,$," + ref(buildingPlacement) + ",$,$,.ELEMENT.,$,$,$)");
  const double elevations[2] = {0.0, p.storeyHeight};
  const char* storeyNames[2] = {"Ground floor", "First floor"};
  int storeys[2];
  int storeyPlacements[2];
  for (int s = 0; s < 2; ++s) {
    storeyPlacements[s] = placement(buildingPlacement, 0, 0, elevations[s]);
    storeys[s] = w.add("IFCBUILDINGSTOREY(" + id() + "," + owner + ",'" + storeyNames[s] + "',$,$," + ref(storeyPlacements[s]) +
                       ",$,$,.ELEMENT.," + (p.storeyElevations ? len(elevations[s]) : std::string("$")) + ")");
  }
  w.add("IFCRELAGGREGATES(" + id() + "," + owner + ",$,$," + ref(project) + ",(" + ref(site) + "))");
  w.add("IFCRELAGGREGATES(" + id() + "," + owner + ",$,$," + ref(site) + ",(" + ref(building) + "))");
  w.add("IFCRELAGGREGATES(" + id() + "," + owner + ",$,$," + ref(building) + ",(" + ref(storeys[0]) + "," + ref(storeys[1]) + "))");

  /// A product shape of boxes: each a rectangle [x0, x0+dx] x [y0, y0+dy] in the local xy plane,
  /// extruded from z0 by dz.
  struct Box {
    double x0, y0, z0, dx, dy, dz;
  };
  const auto shapeOf = [&](const std::vector<Box>& boxes, bool broken = false) {
    std::string items;
    for (const Box& b : boxes) {
      const int position = w.add("IFCAXIS2PLACEMENT2D(" + ref(point2(b.dx / 2, b.dy / 2)) + ",$)");
      const int profile = broken ? position  // not a profile: IFC++ reads the reference as none
                                 : w.add("IFCRECTANGLEPROFILEDEF(.AREA.,$," + ref(position) + "," + len(b.dx) + "," + len(b.dy) + ")");
      const int solid =
          w.add("IFCEXTRUDEDAREASOLID(" + ref(profile) + "," + ref(axes(b.x0, b.y0, b.z0)) + "," + ref(zAxis) + "," + len(b.dz) + ")");
      items += (items.empty() ? "" : ",") + ref(solid);
    }
    const int rep = w.add("IFCSHAPEREPRESENTATION(" + ref(context) + ",'Body','SweptSolid',(" + items + "))");
    return w.add("IFCPRODUCTDEFINITIONSHAPE($,$,(" + ref(rep) + "))");
  };
  /// The attributes every element begins with: GlobalId, OwnerHistory, Name, Description,
  /// ObjectType, ObjectPlacement, Representation, Tag.
  const auto head = [&](const std::string& name, int place, int representation) {
    return id() + "," + owner + ",'" + name + "',$,$," + ref(place) + "," + ref(representation) + ",$";
  };

  std::vector<std::string> contained[2];
  if (p.elements) {
    const double L = p.length, W = p.width, H = p.storeyHeight, t = p.wallThickness;
    for (int s = 0; s < 2; ++s) {
      const std::string floor = s == 0 ? " (ground)" : " (first)";
      const std::string cls = s == 0 ? "IFCWALLSTANDARDCASE" : "IFCWALL";
      const std::string tail = ifc4 ? ",.STANDARD.)" : ")";
      struct WallSpec {
        const char* name;
        double x, y;
        bool rotated;
        double length;
      };
      const WallSpec walls[4] = {{"Wall south", 0, 0, false, L},
                                 {"Wall north", 0, W - t, false, L},
                                 {"Wall west", t, t, true, W - 2 * t},
                                 {"Wall east", L, t, true, W - 2 * t}};
      for (const WallSpec& ws : walls) {
        const int place = placement(storeyPlacements[s], ws.x, ws.y, 0, ws.rotated);
        const bool broken = p.brokenNorthWall && s == 0 && std::string(ws.name) == "Wall north";
        const int wall = w.add(cls + "(" + head(std::string(ws.name) + floor, place, shapeOf({{0, 0, 0, ws.length, t, H}}, broken)) + tail);
        contained[s].push_back(ref(wall));
        if (s == 0 && std::string(ws.name) == "Wall south") {
          // The door: an opening through the wall (10 cm beyond both faces), the leaf in it.
          const int openingPlace = placement(place, p.doorX, 0, 0);
          const int opening = w.add("IFCOPENINGELEMENT(" + head("Door opening", openingPlace, shapeOf({{0, -0.1, 0, p.doorWidth, t + 0.2, p.doorHeight}})) +
                                    (ifc4 ? ",.OPENING.)" : ")"));
          w.add("IFCRELVOIDSELEMENT(" + id() + "," + owner + ",$,$," + ref(wall) + "," + ref(opening) + ")");
          const int doorPlace = placement(openingPlace, 0, 0, 0);
          const int door = w.add("IFCDOOR(" + head("Door", doorPlace, shapeOf({{0, t / 2 - 0.025, 0, p.doorWidth, 0.05, p.doorHeight}})) + "," +
                                 len(p.doorHeight) + "," + len(p.doorWidth) + (ifc4 ? ",.DOOR.,.SINGLE_SWING_LEFT.,$)" : ")"));
          w.add("IFCRELFILLSELEMENT(" + id() + "," + owner + ",$,$," + ref(opening) + "," + ref(door) + ")");
          contained[0].push_back(ref(door));
        }
      }
      // The slab under the storey (its top at the storey's elevation).
      const int slabPlace = placement(storeyPlacements[s], 0, 0, -p.slabThickness);
      const int slab = w.add("IFCSLAB(" + head(s == 0 ? "Ground slab" : "First floor slab", slabPlace,
                                               shapeOf({{0, 0, 0, L, W, p.slabThickness}})) + ",.FLOOR.)");
      contained[s].push_back(ref(slab));
      if (s == 1) {  // the stairwell
        const int holePlace = placement(slabPlace, p.stairX, p.stairY, -0.1);
        const int hole = w.add("IFCOPENINGELEMENT(" + head("Stairwell", holePlace, shapeOf({{0, 0, 0, p.steps * p.tread, p.stairWidth, p.slabThickness + 0.2}})) +
                               (ifc4 ? ",.OPENING.)" : ")"));
        w.add("IFCRELVOIDSELEMENT(" + id() + "," + owner + ",$,$," + ref(slab) + "," + ref(hole) + ")");
      }
      if (p.spaces) {
        const int spacePlace = placement(storeyPlacements[s], t, t, 0);
        const int space = w.add("IFCSPACE(" + id() + "," + owner + ",'Room" + floor + "',$,$," + ref(spacePlace) + "," +
                                ref(shapeOf({{0, 0, 0, L - 2 * t, W - 2 * t, H - p.slabThickness}})) + ",$,.ELEMENT.,.INTERNAL.,$)");
        w.add("IFCRELAGGREGATES(" + id() + "," + owner + ",$,$," + ref(storeys[s]) + ",(" + ref(space) + "))");
      }
    }
    // The stair: the aggregate has no shape; its flight has one solid per step.
    const int stairPlace = placement(storeyPlacements[0], p.stairX, p.stairY, 0);
    const int stair = w.add("IFCSTAIR(" + id() + "," + owner + ",'Stair',$,$," + ref(stairPlace) + ",$,$,.STRAIGHT_RUN_STAIR.)");
    std::vector<Box> steps;
    const double riser = p.storeyHeight / p.steps;
    for (int i = 0; i < p.steps; ++i) steps.push_back({i * p.tread, 0, 0, p.tread, p.stairWidth, (i + 1) * riser});
    const int flightPlace = placement(stairPlace, 0, 0, 0);
    const int flight = w.add("IFCSTAIRFLIGHT(" + head("Flight", flightPlace, shapeOf(steps)) + "," + std::to_string(p.steps) + "," +
                             std::to_string(p.steps) + "," + len(riser) + "," + len(p.tread) + (ifc4 ? ",.STRAIGHT.)" : ")"));
    w.add("IFCRELAGGREGATES(" + id() + "," + owner + ",$,$," + ref(stair) + ",(" + ref(flight) + "))");
    contained[0].push_back(ref(stair));
    for (int s = 0; s < 2; ++s) {
      std::string list;
      for (const auto& e : contained[s]) list += (list.empty() ? "" : ",") + e;
      w.add("IFCRELCONTAINEDINSPATIALSTRUCTURE(" + id() + "," + owner + ",$,$,(" + list + ")," + ref(storeys[s]) + ")");
    }
  }

  const std::string schemaName = ifc4 ? "IFC4" : "IFC2X3";
  return "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
         "FILE_NAME('house.ifc','2024-01-01T00:00:00',('voxnav'),('voxnav'),'voxnav tests','voxnav','');\n"
         "FILE_SCHEMA(('" + schemaName + "'));\nENDSEC;\nDATA;\n" + w.text() + "ENDSEC;\nEND-ISO-10303-21;\n";
}

}  // namespace voxnav::test

// Routes as GeoJSON and CSV. The text is built in memory and written by writeTextFile (atomic);
// the GeoJSON reader takes the lines and points back for pictures (voxnav render --routes).
// The bytes are those the voxnav app wrote before the writers moved here (tests/cli checks them).

#include <voxnav/io/routes_file.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/io/text_file.h>

namespace voxnav::io {
namespace {

/// Millimetres: the routes' precision is a voxel; more digits are float noise (0.049999999999999996).
double mm(double v) { return std::round(v * 1000.0) / 1000.0; }

nlohmann::json rounded(const Eigen::Vector3d& p) { return {mm(p.x()), mm(p.y()), mm(p.z())}; }

/// The local frame as an engineering CRS in WKT 1, which OGRSpatialReference::SetFromUserInput
/// (GDAL's GeoJSON driver) accepts as a crs name.
constexpr const char* kLocalFrameWkt =
    "LOCAL_CS[\"voxnav local frame\",LOCAL_DATUM[\"building\",0],UNIT[\"metre\",1],"
    "AXIS[\"x\",EAST],AXIS[\"y\",NORTH]]";

std::string csvNumber(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << std::fixed << v;
  return s.str();
}

}  // namespace

std::string routesGeoJson(const RoutesData& data) {
  // Into the projected system of a GeoReference; the identity without one.
  const GeoReference geo = data.georef.value_or(GeoReference{});
  const double c = std::cos(geo.rotationDeg * M_PI / 180.0), s = std::sin(geo.rotationDeg * M_PI / 180.0);
  auto point = [&](const Eigen::Vector3d& p) {
    if (!data.georef) return rounded(p);
    return rounded({geo.east + c * p.x() - s * p.y(), geo.north + s * p.x() + c * p.y(), geo.height + p.z()});
  };
  nlohmann::json features = nlohmann::json::array();
  for (const RouteRecord& r : data.routes) {
    for (int smoothed = 0; smoothed < 2; ++smoothed) {
      nlohmann::json coords = nlohmann::json::array();
      for (const auto& p : smoothed ? r.smoothed : r.descent) coords.push_back(point(p));
      features.push_back({{"type", "Feature"},
                          {"geometry", {{"type", "LineString"}, {"coordinates", coords}}},
                          {"properties",
                           {{"route", r.index},
                            {"kind", smoothed ? "smoothed" : "descent"},
                            {"exit", r.exit},
                            {"exit_name", r.exitName},
                            {"length_m", mm(smoothed ? r.smoothedLength : r.descentLength)},
                            {"field_distance_m", mm(r.fieldDistance)},
                            {"from", point(r.from)}}}});
      if (r.borderUnknown) {
        features.back()["properties"]["border_unknown_voxels"] = r.borderUnknown->voxels;
        features.back()["properties"]["border_unknown_fraction"] = r.borderUnknown->fraction;
        features.back()["properties"]["inferred_floor_voxels"] = r.borderUnknown->inferredFloorVoxels;
        features.back()["properties"]["inferred_floor_fraction"] = r.borderUnknown->inferredFloorFraction;
      }
    }
  }
  for (std::size_t e = 0; e < data.exits.size(); ++e) {
    const ExitRecord& x = data.exits[e];
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", point(x.position)}}},
                        {"properties", {{"exit", e}, {"name", x.name}, {"requested", point(x.requested)}}}});
  }
  nlohmann::json unrouted = nlohmann::json::array();
  for (const UnroutedRecord& u : data.unrouted) {
    unrouted.push_back({{"route", u.index}, {"from", point(u.from)}, {"reason", u.reason}});
  }
  nlohmann::json frame = {{"units", "metre"}, {"up", "z"}};
  nlohmann::json crs;
  if (data.georef) {
    frame["kind"] = "projected";
    frame["origin"] = {geo.east, geo.north, geo.height};
    frame["rotation_deg"] = geo.rotationDeg;
    if (geo.epsg > 0) {
      frame["epsg"] = geo.epsg;
      crs = {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + std::to_string(geo.epsg)}}}};
    }
  } else {
    frame["kind"] = "local";
  }
  if (crs.is_null()) crs = {{"type", "name"}, {"properties", {{"name", kLocalFrameWkt}}}};
  const nlohmann::json doc = {{"type", "FeatureCollection"},
                              {"name", data.georef ? "voxnav routes (metres, z up)" : "voxnav routes (metres, z up, local frame)"},
                              {"crs", crs},
                              {"voxnav_frame", frame},
                              {"voxnav_unrouted", unrouted},
                              {"features", features}};
  return doc.dump(1) + "\n";
}

std::string routesCsv(const RoutesData& data) {
  std::ostringstream s;
  s << "route,kind,exit,point,x,y,z\n";
  for (const RouteRecord& r : data.routes) {
    for (int smoothed = 0; smoothed < 2; ++smoothed) {
      const auto& pts = smoothed ? r.smoothed : r.descent;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        s << r.index << ',' << (smoothed ? "smoothed" : "descent") << ',' << r.exit << ',' << i << ',' << csvNumber(pts[i].x())
          << ',' << csvNumber(pts[i].y()) << ',' << csvNumber(pts[i].z()) << '\n';
      }
    }
  }
  return s.str();
}

RoutesGeometry readRoutesGeoJson(const std::string& path, const std::string& kind) {
  const std::string text = readTextFile(path, "routes file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not JSON: ") + e.what());
  }
  // Looked up without nlohmann's value()/at(), which throw type_error on a "type" of another type.
  const auto isString = [](const nlohmann::json& j, const char* key, const char* want) {
    const auto it = j.find(key);
    return it != j.end() && it->is_string() && it->get_ref<const std::string&>() == want;
  };
  if (!doc.is_object() || !isString(doc, "type", "FeatureCollection") || !doc.contains("features") ||
      !doc["features"].is_array()) {
    throw InputError(path, "not a GeoJSON FeatureCollection");
  }
  RoutesGeometry out;
  try {
    for (const auto& f : doc["features"]) {
      const auto& geom = f.at("geometry");
      const std::string type = geom.at("type");
      const auto& props = f.contains("properties") ? f["properties"] : nlohmann::json::object();
      if (type == "LineString" && props.value("kind", kind) == kind) {
        std::vector<Eigen::Vector3d> line;
        for (const auto& p : geom.at("coordinates")) {
          line.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.size() > 2 ? p.at(2).get<double>() : 0.0);
        }
        out.lines.push_back(line);
      } else if (type == "Point") {
        const auto& p = geom.at("coordinates");
        out.points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.size() > 2 ? p.at(2).get<double>() : 0.0);
        out.pointNames.push_back(props.value("name", std::string()));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed feature: ") + e.what());
  }
  return out;
}

void writeRoutesGeoJson(const std::string& path, const RoutesData& data) { writeTextFile(path, routesGeoJson(data)); }

void writeRoutesCsv(const std::string& path, const RoutesData& data) { writeTextFile(path, routesCsv(data)); }

}  // namespace voxnav::io

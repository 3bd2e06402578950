// Routes as GeoJSON and CSV. The text is built in memory and written by writeTextFile (atomic);
// the GeoJSON reader takes the lines and points back for pictures (voxnav render --routes).
// The bytes are those the voxnav app wrote before the writers moved here (tests/cli checks them).

#include <voxnav/io/routes_file.h>

#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/io/text_file.h>

namespace voxnav::io {
namespace {

nlohmann::json point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

std::string csvNumber(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << std::fixed << v;
  return s.str();
}

}  // namespace

std::string routesGeoJson(const RoutesData& data) {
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
                            {"length_m", smoothed ? r.smoothedLength : r.descentLength},
                            {"field_distance_m", r.fieldDistance},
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
  const nlohmann::json doc = {{"type", "FeatureCollection"},
                              {"name", "voxnav routes (metres, z up, local frame)"},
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

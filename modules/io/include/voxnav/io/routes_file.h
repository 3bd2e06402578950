#pragma once
/// \file routes_file.h
/// \brief Evacuation routes as files: GeoJSON (3D LineStrings and Points) and CSV.
///
/// The writers take plain data, so io does not depend on navigation (both sit on core): the
/// caller converts its routes and exits into RoutesData (the voxnav app does it in
/// navigation_job.cpp). All coordinates are metres in the model's local frame, z up.
///
/// GeoJSON (`doc.dump(1)` of nlohmann::json, keys in alphabetical order, one trailing newline): a
/// FeatureCollection named "voxnav routes (metres, z up, local frame)" holding, per route in order,
/// a LineString of its descent points and one of its smoothed points (properties route, kind
/// "descent" / "smoothed", exit, exit_name, length_m, field_distance_m, from, and
/// border_unknown_voxels / border_unknown_fraction when known), then one Point per exit at its
/// standing point (properties exit, name, requested). Coordinates are rounded to the millimetre.
/// The frame is stated twice: a `crs` member (the 2008 GeoJSON form that GDAL/OGR, and so QGIS,
/// read; RFC 7946 readers ignore it) and a `voxnav_frame` member. Without a GeoReference the crs is
/// an engineering (local) system in WKT, `LOCAL_CS["voxnav local frame", ...]`, so that GIS tools
/// do not take the metres for WGS 84 degrees; with one, the coordinates are transformed into it and
/// the crs is `urn:ogc:def:crs:EPSG::CODE`. Starts without a route are listed in `voxnav_unrouted`
/// (route, from, reason).
/// CSV: the header `route,kind,exit,point,x,y,z`, then one line per point, descent points before
/// smoothed ones per route, coordinates with 4 decimals.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace voxnav::io {

/// How much of a route borders unknown space (carved models only).
struct RouteBorderUnknown {
  std::size_t voxels = 0;  ///< descent voxels with an unknown voxel beside or above the actor's feet
  double fraction = 0.0;   ///< of the route's descent voxels (0..1)
  std::size_t inferredFloorVoxels = 0;  ///< descent voxels standing on inferred floor (carving/evidence_completion.h)
  double inferredFloorFraction = 0.0;   ///< of the route's descent voxels (0..1)
};

/// One route as it is written.
struct RouteRecord {
  std::size_t index = 0;                     ///< "route": its number among all requested routes
  int exit = 0;                              ///< index of the exit it reaches (into RoutesData::exits)
  std::string exitName;
  std::vector<Eigen::Vector3d> descent;      ///< m: the descent polyline
  std::vector<Eigen::Vector3d> smoothed;     ///< m: the smoothed polyline
  double descentLength = 0.0;                ///< m
  double smoothedLength = 0.0;               ///< m
  double fieldDistance = 0.0;                ///< m: the distance field's value at the start
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  ///< m: the requested start
  std::optional<RouteBorderUnknown> borderUnknown;
};

/// One exit as it is written.
struct ExitRecord {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   ///< m: where the field starts (the snapped standing point)
  Eigen::Vector3d requested = Eigen::Vector3d::Zero();  ///< m: the position the user asked for
};

/// A requested route start that leads to no exit, and why.
struct UnroutedRecord {
  std::size_t index = 0;  ///< its number among all requested routes
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  ///< m: the requested start
  std::string reason;
};

/// Where the model's local frame (x, y, z in metres, z up) sits in a projected coordinate system,
/// for GIS tools: E = east + cos(r) x - sin(r) y, N = north + sin(r) x + cos(r) y, H = height + z,
/// r the rotation of the model's x axis from east, counter-clockwise.
struct GeoReference {
  double east = 0.0, north = 0.0, height = 0.0;  ///< m: the model origin in the projected system
  double rotationDeg = 0.0;
  int epsg = 0;  ///< the projected system's EPSG code (metres); 0: unknown (coordinates shifted only)
};

struct RoutesData {
  std::vector<RouteRecord> routes;  ///< the routes to write (e.g. the reached ones), in order
  std::vector<ExitRecord> exits;
  std::vector<UnroutedRecord> unrouted;  ///< requested starts without a route
  std::optional<GeoReference> georef;    ///< empty: coordinates stay in the local frame
};


/// The GeoJSON text of `data` (see the file comment).
[[nodiscard]] std::string routesGeoJson(const RoutesData& data);
/// The CSV text of `data` (see the file comment).
[[nodiscard]] std::string routesCsv(const RoutesData& data);

/// What readRoutesGeoJson() finds in a GeoJSON file: lines and labelled points (m).
struct RoutesGeometry {
  std::vector<std::vector<Eigen::Vector3d>> lines;  ///< the LineStrings of the requested kind
  std::vector<Eigen::Vector3d> points;              ///< every Point (z = 0 when given in 2D)
  std::vector<std::string> pointNames;              ///< per point, its "name" property ("" when none)
};

/// Reads the LineStrings whose "kind" property is `kind` (or that have no "kind") and every Point
/// of a GeoJSON FeatureCollection, e.g. a routes.geojson written by writeRoutesGeoJson().
/// Throws InputError naming the file when it cannot be read, is not JSON ("not JSON: ..."), not a
/// FeatureCollection, or holds a malformed feature.
[[nodiscard]] RoutesGeometry readRoutesGeoJson(const std::string& path, const std::string& kind);

/// Writes routesGeoJson(data) to `path` atomically; std::runtime_error naming `path` on failure.
void writeRoutesGeoJson(const std::string& path, const RoutesData& data);
/// Writes routesCsv(data) to `path` atomically; std::runtime_error naming `path` on failure.
void writeRoutesCsv(const std::string& path, const RoutesData& data);

}  // namespace voxnav::io

#include "navigation_job.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <iomanip>
#include <sstream>

#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/routes_file.h>
#include <voxnav/io/text_file.h>
#include <voxnav/render/render.h>

#include "cli.h"
#include "json_summary.h"

namespace voxnav::cli {
namespace {

/// The JSON summary of a navigation run: actor, kernel, space, field, exits, routes, timings
/// (docs/json.md); the files are the caller's to list (NavigationOutcome::files, pictures).
nlohmann::json summaryOf(const NavigationOutcome& res, const NavigationOptions& o, const std::vector<StoreyArea>& storeys,
                         const nlohmann::json& seconds) {
  const NavigableSpaceResult& space = *res.space;
  const DistanceFieldResult& field = *res.field;
  nlohmann::json j;
  j["grid"] = gridJson(space.geometry);
  j["actor"] = {{"name", o.actor.name},
                {"height_m", o.actor.height},
                {"clearance_m", o.actor.clearance},
                {"max_step_m", o.actor.maxStep},
                {"layer_m", o.actor.layerThickness},
                {"kernel_voxels", {{"stick", space.kernel.stick}, {"cylinder_height", space.kernel.cylinderHeight},
                                   {"disk_diameter", 2 * space.kernel.reach() + 1}, {"layer", space.kernel.layer},
                                   {"taps", space.kernel.taps()}}}};
  j["mode"] = o.mode == NavigableSpace::Mode::Actor ? "actor" : "air-layer";
  j["floor_candidates"] = space.candidates;
  j["components_found"] = space.components.size();
  std::size_t kept = 0;
  for (const auto& c : space.components) kept += c.kept ? 1 : 0;
  j["components_kept"] = kept;
  j["navigable_floor_voxels"] = space.floorVoxels;
  j["navigable_layer_voxels"] = space.layerVoxels;
  j["navigable_area_m2"] = space.floorArea();
  nlohmann::json st = nlohmann::json::array();
  for (std::size_t k = 0; k < storeys.size(); ++k) {
    const StoreyArea& s = storeys[k];
    const std::string name = std::isfinite(s.floorZ) ? "storey " + std::to_string(k) : "other levels (stairs, ramps)";
    nlohmann::json one = storeyJson(name, s.floorZ);
    one["voxels"] = s.voxels;
    one["area_m2"] = s.area;
    st.push_back(one);
  }
  j["storeys"] = st;
  j["metric"] = distanceMetricName(o.metric);
  nlohmann::json ex = nlohmann::json::array();
  for (std::size_t e = 0; e < field.exits.size(); ++e) {
    ex.push_back({{"name", field.exits[e].name}, {"position_m", pointJson(field.exits[e].position)},
                  {"voxel", {field.exitVoxels[e].x(), field.exitVoxels[e].y(), field.exitVoxels[e].z()}}});
  }
  j["exits"] = ex;
  j["reachable_voxels"] = field.reachable;
  j["unreachable_voxels"] = field.unreachable;
  j["max_distance_m"] = field.maxDistance;
  nlohmann::json rs = nlohmann::json::array();
  for (std::size_t k = 0; k < res.routes.size(); ++k) {
    const Route& r = res.routes[k];
    rs.push_back({{"from_m", pointJson(r.from)}, {"reached", r.reached}, {"exit", r.exit}, {"field_distance_m", r.fieldDistance},
                  {"length_m", r.length}, {"smoothed_length_m", r.smoothedLength}, {"voxels", r.voxels.size()}});
    if (!r.reached) rs.back()["reason"] = r.why;
    if (k < res.reliability.size()) {
      rs.back()["border_unknown_voxels"] = res.reliability[k].borderUnknown;
      rs.back()["border_unknown_fraction"] = res.reliability[k].fraction();
      rs.back()["inferred_floor_voxels"] = res.reliability[k].inferredFloor;
      rs.back()["inferred_floor_fraction"] = res.reliability[k].inferredFraction();
    }
  }
  j["routes"] = rs;
  j["seconds"] = seconds;
  return j;
}

}  // namespace

io::RoutesData routesData(const std::vector<Route>& routes, const DistanceFieldResult& field,
                          const std::vector<RouteReliability>* reliability) {
  io::RoutesData data;
  for (std::size_t k = 0; k < routes.size(); ++k) {
    const Route& r = routes[k];
    if (!r.reached) {
      data.unrouted.push_back({k, r.from, r.why});
      continue;
    }
    io::RouteRecord rec;
    rec.index = k;
    rec.exit = r.exit;
    rec.exitName = field.exits[static_cast<std::size_t>(r.exit)].name;
    rec.descent = r.points;
    rec.smoothed = r.smoothed;
    rec.descentLength = r.length;
    rec.smoothedLength = r.smoothedLength;
    rec.fieldDistance = r.fieldDistance;
    rec.from = r.from;
    if (reliability != nullptr && k < reliability->size()) {
      const RouteReliability& rel = (*reliability)[k];
      rec.borderUnknown = io::RouteBorderUnknown{rel.borderUnknown, rel.fraction(), rel.inferredFloor, rel.inferredFraction()};
    }
    data.routes.push_back(std::move(rec));
  }
  for (std::size_t e = 0; e < field.exits.size(); ++e) {
    data.exits.push_back({field.exits[e].name, standingPoint(field, field.exitVoxels[e]), field.exits[e].position});
  }
  return data;
}

nlohmann::json navigationManifest(const NavigationOptions& o, const DistanceFieldResult& field, const std::vector<Route>& routes) {
  nlohmann::json exits = nlohmann::json::array();
  for (std::size_t e = 0; e < field.exits.size(); ++e) {
    const Eigen::Vector3i& v = field.exitVoxels[e];
    const Eigen::Vector3d& p = field.exits[e].position;
    exits.push_back({{"name", field.exits[e].name}, {"voxel", {v.x(), v.y(), v.z()}}, {"position_m", {p.x(), p.y(), p.z()}}});
  }
  nlohmann::json lines = nlohmann::json::array();
  for (const Route& r : routes) {
    if (!r.reached) continue;
    nlohmann::json pts = nlohmann::json::array();
    for (const Eigen::Vector3d& p : r.points) pts.push_back({p.x(), p.y(), p.z()});
    lines.push_back(pts);
  }
  std::string model;
  if (!o.modelPath.empty()) model = std::filesystem::absolute(o.modelPath).lexically_normal().string();
  return {{"voxnav_navigation", 1},
          {"model", model},
          {"prefix", o.prefix},
          {"metric", distanceMetricName(o.metric)},
          {"snap_m", o.snap},
          {"actor", o.actor.name},
          {"exits", exits},
          {"descent_routes_m", lines}};
}

NavigationOutcome runNavigation(const VoxelModel& model, ClassScheme scheme, const NavigationOptions& o, const std::string& outDir,
                                const Context* ctx) {
  std::optional<StepProgress> step;
  auto show = [&](const std::string& label) {
    step.reset();
    if (ctx != nullptr) step.emplace(*ctx, label);
  };
  namespace fs = std::filesystem;
  auto out = [&](const std::string& name) { return (fs::path(outDir) / (o.prefix + name)).string(); };
  nlohmann::json seconds = nlohmann::json::object();
  const GridGeometry& g = model.geometry();

  // 1.-3. Navigable space, distance field from the exits, routes.
  show("navigable space, distance field and routes");
  pipeline::NavigationRun run = pipeline::navigate(model, scheme, o);
  NavigationOutcome res;
  res.space = run.space;
  res.field = run.field;
  res.routes = run.routes;
  res.reliability = run.reliability;
  const NavigableSpaceResult& space = *res.space;
  const DistanceFieldResult& field = *res.field;
  seconds["navigable_space"] = space.seconds;
  seconds["distance_field"] = field.seconds;
  seconds["routes"] = run.routesSeconds;

  // 4. Files.
  show("writing the navigation files into " + outDir);
  Stopwatch sw;
  io::writeNrrd(out("navigable.nrrd"), space.labels(),
                {{"voxnav_labels", "0 none, 1 rejected floor, 2 navigable floor, 3 navigable layer, 4 rejected layer"},
                 {"voxnav_actor", o.actor.name}});
  PointSet floorPts;
  for (const auto& v : space.floor()) floorPts.push_back(g.center(v).cast<float>());
  io::writePointCloud(out("navigable_floor.pcd"), floorPts);
  // NaN where no exit is reached: VTK (ParaView, 3D Slicer) leaves NaN out of the scalar range, where
  // +inf made the range (0, inf) and the first picture one colour.
  io::writeNrrd(out("distance.nrrd"), field.denseDistance(std::numeric_limits<float>::quiet_NaN()),
                {{"voxnav_field", std::string("distance to the nearest exit (m), ") + distanceMetricName(o.metric)},
                 {"voxnav_unreached", "nan"},
                 {"voxnav_range_m", formatted("0 %.3f", field.maxDistance)}});
  io::writeNrrd(out("nearest_exit.nrrd"), field.denseNearestExit(), {{"voxnav_labels", "0 none, k + 1 exit k"}});
  io::RoutesData routeFiles = routesData(res.routes, field, res.reliability.empty() ? nullptr : &res.reliability);
  routeFiles.georef = o.georef;
  io::writeRoutesGeoJson(out("routes.geojson"), routeFiles);
  io::writeRoutesCsv(out("routes.csv"), routeFiles);
  io::writeTextFile(out("navigation.json"), navigationManifest(o, field, res.routes).dump(1) + "\n");
  res.files = {o.prefix + "navigable.nrrd", o.prefix + "navigable_floor.pcd", o.prefix + "distance.nrrd",
               o.prefix + "nearest_exit.nrrd", o.prefix + "routes.geojson", o.prefix + "routes.csv", o.prefix + "navigation.json"};
  seconds["write"] = sw.seconds();

  // 5. Pictures like the paper's Figs. 1-3, one cut-away per storey.
  const std::vector<StoreyArea> storeys = space.storeys();
  if (o.pictures) {
    show("drawing the pictures");
    sw = Stopwatch();
    for (const pipeline::NamedImage& p : pipeline::navigationPictures(model, scheme, run)) {
      io::writePng(out(p.name), p.image);
      res.pictures.push_back(o.prefix + p.name);
    }
    seconds["render"] = sw.seconds();
  }

  step.reset();
  // 6. Summary.
  res.summary = summaryOf(res, o, storeys, seconds);
  return res;
}

}  // namespace voxnav::cli

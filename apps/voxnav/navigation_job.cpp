#include "navigation_job.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/render/render.h>

#include "cli.h"

namespace voxnav::cli {
namespace {

void writeText(const std::string& path, const std::string& text) {
  io::writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path);
  });
}

std::string num(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << std::fixed << v;
  return s.str();
}

nlohmann::json point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

const Rgb kFloorGreen{88, 176, 72};
const Rgb kRejectedOrange{232, 150, 52};

/// A label grid for pictures: navigable floor 1 (green), rejected floor candidates 2 (orange).
DenseGrid<std::uint32_t> floorLabels(const NavigableSpaceResult& nav) {
  DenseGrid<std::uint32_t> out(nav.geometry, 0u);
  nav.space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      if (nav.kind[run.first + static_cast<std::uint32_t>(z - run.z0)] == static_cast<std::uint8_t>(NavLabel::Floor)) out.at(x, y, z) = 1;
    }
  });
  nav.rejected.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      if (nav.rejectedKind[run.first + static_cast<std::uint32_t>(z - run.z0)] == static_cast<std::uint8_t>(NavLabel::RejectedFloor)) out.at(x, y, z) = 2;
    }
  });
  return out;
}

}  // namespace

void writeRoutesGeoJson(const std::string& path, const std::vector<Route>& routes, const DistanceFieldResult& field,
                        const std::vector<RouteReliability>* reliability) {
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t k = 0; k < routes.size(); ++k) {
    const Route& r = routes[k];
    if (!r.reached) continue;
    for (int smoothed = 0; smoothed < 2; ++smoothed) {
      nlohmann::json coords = nlohmann::json::array();
      for (const auto& p : smoothed ? r.smoothed : r.points) coords.push_back(point(p));
      features.push_back({{"type", "Feature"},
                          {"geometry", {{"type", "LineString"}, {"coordinates", coords}}},
                          {"properties",
                           {{"route", k},
                            {"kind", smoothed ? "smoothed" : "descent"},
                            {"exit", r.exit},
                            {"exit_name", field.exits[static_cast<std::size_t>(r.exit)].name},
                            {"length_m", smoothed ? r.smoothedLength : r.length},
                            {"field_distance_m", r.fieldDistance},
                            {"from", point(r.from)}}}});
      if (reliability != nullptr && k < reliability->size()) {
        features.back()["properties"]["border_unknown_voxels"] = (*reliability)[k].borderUnknown;
        features.back()["properties"]["border_unknown_fraction"] = (*reliability)[k].fraction();
      }
    }
  }
  for (std::size_t e = 0; e < field.exits.size(); ++e) {
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", point(standingPoint(field, field.exitVoxels[e]))}}},
                        {"properties", {{"exit", e}, {"name", field.exits[e].name}, {"requested", point(field.exits[e].position)}}}});
  }
  nlohmann::json doc = {{"type", "FeatureCollection"},
                        {"name", "voxnav routes (metres, z up, local frame)"},
                        {"features", features}};
  writeText(path, doc.dump(1) + "\n");
}

void writeRoutesCsv(const std::string& path, const std::vector<Route>& routes) {
  std::ostringstream s;
  s << "route,kind,exit,point,x,y,z\n";
  for (std::size_t k = 0; k < routes.size(); ++k) {
    const Route& r = routes[k];
    if (!r.reached) continue;
    for (int smoothed = 0; smoothed < 2; ++smoothed) {
      const auto& pts = smoothed ? r.smoothed : r.points;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        s << k << ',' << (smoothed ? "smoothed" : "descent") << ',' << r.exit << ',' << i << ',' << num(pts[i].x()) << ','
          << num(pts[i].y()) << ',' << num(pts[i].z()) << '\n';
      }
    }
  }
  writeText(path, s.str());
}

NavigationOutcome runNavigation(const VoxelModel& model, ClassScheme scheme, const NavigationOptions& o, const std::string& outDir) {
  namespace fs = std::filesystem;
  auto out = [&](const std::string& name) { return (fs::path(outDir) / (o.prefix + name)).string(); };
  NavigationOutcome res;
  nlohmann::json seconds = nlohmann::json::object();
  const GridGeometry& g = model.geometry();

  // 1. Navigable space.
  NavigableSpace nav;
  nav.setInputGrid(model, scheme);  // borrowed for the call
  nav.setActor(o.actor);
  nav.setMode(o.mode);
  nav.setConnectivity(o.connectivity);
  if (o.keep == "seed") nav.keepContaining(o.seedPoint);
  else if (o.keep == "all") nav.keepAllAbove(o.minArea);
  else nav.keepLargest();
  res.space = std::make_shared<NavigableSpaceResult>();
  nav.compute(*res.space);
  const NavigableSpaceResult& space = *res.space;
  seconds["navigable_space"] = space.seconds;

  // 2. Distance field from the exits.
  DistanceField df;
  df.setInputSpace(res.space);
  for (const auto& e : o.exits) df.addExit(e.position, e.name);
  df.setSnapTolerance(o.snap);
  df.setMetric(o.metric);
  res.field = std::make_shared<DistanceFieldResult>();
  df.compute(*res.field);
  const DistanceFieldResult& field = *res.field;
  seconds["distance_field"] = field.seconds;

  // 3. Routes.
  Stopwatch sw;
  RoutePlanner planner;
  planner.setInputField(res.field);
  planner.setSnapTolerance(o.snap);
  std::vector<Eigen::Vector3d> sources = o.from;
  const std::vector<Eigen::Vector3d> random = planner.randomSources(o.randomSources, o.seed);
  sources.insert(sources.end(), random.begin(), random.end());
  res.routes = planner.routes(sources);
  if (scheme == ClassScheme::Carved) {
    for (const Route& r : res.routes) res.reliability.push_back(routeReliability(r, model));
  }
  seconds["routes"] = sw.seconds();

  // 4. Files.
  sw = Stopwatch();
  io::writeNrrd(out("navigable.nrrd"), space.labels(),
                {{"voxnav_labels", "0 none, 1 rejected floor, 2 navigable floor, 3 navigable layer, 4 rejected layer"},
                 {"voxnav_actor", o.actor.name}});
  PointSet floorPts;
  for (const auto& v : space.floor()) floorPts.push_back(g.center(v).cast<float>());
  io::writePointCloud(out("navigable_floor.pcd"), floorPts);
  io::writeNrrd(out("distance.nrrd"), field.denseDistance(),
                {{"voxnav_field", std::string("distance to the nearest exit (m), ") + distanceMetricName(o.metric)}});
  io::writeNrrd(out("nearest_exit.nrrd"), field.denseNearestExit(), {{"voxnav_labels", "0 none, k + 1 exit k"}});
  writeRoutesGeoJson(out("routes.geojson"), res.routes, field, res.reliability.empty() ? nullptr : &res.reliability);
  writeRoutesCsv(out("routes.csv"), res.routes);
  res.files = {o.prefix + "navigable.nrrd", o.prefix + "navigable_floor.pcd", o.prefix + "distance.nrrd",
               o.prefix + "nearest_exit.nrrd", o.prefix + "routes.geojson", o.prefix + "routes.csv"};
  seconds["write"] = sw.seconds();

  // 5. Pictures like the paper's Figs. 1-3, one cut-away per storey.
  const std::vector<StoreyArea> storeys = space.storeys();
  if (o.pictures) {
    sw = Stopwatch();
    const DenseGrid<std::uint32_t> labels = floorLabels(space);
    const DenseGrid<float> dist = field.denseDistance();
    VoxelColouring navColours;
    navColours.labels = &labels;
    navColours.labelColours = {{1, kFloorGreen}, {2, kRejectedOrange}};
    navColours.labelNames = {{1, "navigable floor"}, {2, "flat but not navigable"}};
    VoxelColouring distColours;
    distColours.field = &dist;
    distColours.fieldName = std::string("distance to the nearest exit (m)");
    Overlay exitsOverlay;
    for (std::size_t e = 0; e < field.exits.size(); ++e) {
      exitsOverlay.markers.push_back(standingPoint(field, field.exitVoxels[e]));
      exitsOverlay.markerLabels.push_back(field.exits[e].name.empty() ? "exit " + std::to_string(e) : field.exits[e].name);
    }
    Overlay routesOverlay = exitsOverlay;
    for (const auto& r : res.routes) {
      if (r.reached) routesOverlay.polylines.push_back(r.smoothed);  // the descent zig-zags on stairs
    }
    std::vector<double> cuts;
    for (const auto& s : storeys) {
      if (std::isfinite(s.floorZ)) cuts.push_back(s.floorZ + 1.2);
    }
    if (cuts.empty()) cuts.push_back(INFINITY);
    struct Pic {
      const char* name;
      const char* title;
      const VoxelColouring* colours;
      const Overlay* overlay;
    };
    const Pic pics[] = {{"navigable", "Navigable floor", &navColours, &exitsOverlay},
                        {"distance", "Distance to the nearest exit", &distColours, &exitsOverlay},
                        {"routes", "Routes to the nearest exit", &navColours, &routesOverlay}};
    // Each storey's picture shows only its own markers and route pieces (points below its cut and
    // above the cut of the storey beneath), so routes of other storeys do not clutter it.
    auto storeyOverlay = [&](const Overlay& all, std::size_t s) {
      return overlayBetweenHeights(all, s == 0 ? -std::numeric_limits<double>::infinity() : cuts[s - 1] - 0.7, cuts[s]);
    };
    for (const Pic& p : pics) {
      for (std::size_t s = 0; s < cuts.size(); ++s) {
        ObliqueView v;
        v.maxZ = cuts[s];
        v.frameUncut = true;
        v.title = std::string(p.title) + (std::isfinite(cuts[s]) ? " (cut at " + num(cuts[s], 2) + " m)" : "");
        const std::string name = o.prefix + p.name + (cuts.size() > 1 ? "_storey" + std::to_string(s) : "") + ".png";
        writePng((fs::path(outDir) / name).string(), renderOblique(model, scheme, v, *p.colours, storeyOverlay(*p.overlay, s)));
        res.pictures.push_back(name);
      }
    }
    for (std::size_t s = 0; s < cuts.size() && std::isfinite(cuts[0]); ++s) {
      PlanView plan;
      plan.title = "Distance to the nearest exit, plan cut at " + num(cuts[s], 2) + " m";
      const std::string name = o.prefix + "distance_plan" + std::to_string(s) + ".png";
      // Colour the floor voxels under the cut: the plan shows what lies below it faintly.
      writePng((fs::path(outDir) / name).string(),
               renderPlanCut(model, scheme, cuts[s], plan, distColours, storeyOverlay(routesOverlay, s)));
      res.pictures.push_back(name);
    }
    seconds["render"] = sw.seconds();
  }

  // 6. Summary.
  nlohmann::json j;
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
  for (const auto& s : storeys) {
    st.push_back({{"floor_z_m", std::isfinite(s.floorZ) ? nlohmann::json(s.floorZ) : nlohmann::json("other levels (stairs, ramps)")},
                  {"voxels", s.voxels},
                  {"area_m2", s.area}});
  }
  j["storeys"] = st;
  j["metric"] = distanceMetricName(o.metric);
  nlohmann::json ex = nlohmann::json::array();
  for (std::size_t e = 0; e < field.exits.size(); ++e) {
    ex.push_back({{"name", field.exits[e].name}, {"requested", point(field.exits[e].position)},
                  {"voxel", {field.exitVoxels[e].x(), field.exitVoxels[e].y(), field.exitVoxels[e].z()}}});
  }
  j["exits"] = ex;
  j["reachable_voxels"] = field.reachable;
  j["unreachable_voxels"] = field.unreachable;
  j["max_distance_m"] = field.maxDistance;
  nlohmann::json rs = nlohmann::json::array();
  for (std::size_t k = 0; k < res.routes.size(); ++k) {
    const Route& r = res.routes[k];
    rs.push_back({{"from", point(r.from)}, {"reached", r.reached}, {"exit", r.exit}, {"field_distance_m", r.fieldDistance},
                  {"length_m", r.length}, {"smoothed_length_m", r.smoothedLength}, {"voxels", r.voxels.size()}});
    if (k < res.reliability.size()) {
      rs.back()["border_unknown_voxels"] = res.reliability[k].borderUnknown;
      rs.back()["border_unknown_fraction"] = res.reliability[k].fraction();
    }
  }
  j["routes"] = rs;
  j["seconds"] = seconds;
  j["files"] = res.files;
  j["pictures"] = res.pictures;
  res.summary = j;
  return res;
}

}  // namespace voxnav::cli

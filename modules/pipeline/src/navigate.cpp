// The navigation workflow: NavigableSpace (the actor's kernel over the model), DistanceField from
// the exits over the kept space, RoutePlanner from the sources; then the pictures. The steps'
// costs are those of the operators (docs/navigation.md); this file adds only the glue.

#include <voxnav/pipeline/navigate.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <voxnav/core/format.h>
#include <voxnav/navigation/label_grids.h>
#include <voxnav/pipeline/panels.h>

namespace voxnav::pipeline {
namespace {

const Rgb kFloorGreen{88, 176, 72};
const Rgb kRejectedOrange{232, 150, 52};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

NavigationRun navigate(const VoxelModel& model, ClassScheme scheme, const NavigationSettings& s) {
  // Before any work: a count no one meant (4000000000) is refused at once.
  if (s.randomSources > kMaxRandomSources) {
    throw std::invalid_argument("--random-sources: at most " + std::to_string(kMaxRandomSources) +
                                " random route sources (pipeline::kMaxRandomSources), got " +
                                std::to_string(s.randomSources));
  }
  NavigationRun run;

  // 1. Navigable space.
  NavigableSpace nav;
  nav.setInputGrid(model, scheme);
  nav.setActor(s.actor);
  nav.setMode(s.mode);
  nav.setConnectivity(s.connectivity);
  if (s.keep == KeepComponents::Exits) {
    std::vector<Eigen::Vector3d> points;
    std::vector<std::string> names;
    for (const auto& e : s.exits) {
      names.push_back("exit " + std::to_string(points.size()) + (e.name.empty() ? "" : " '" + e.name + "'"));
      points.push_back(e.position);
    }
    nav.keepContaining(points, s.snap, names);
  } else if (s.keep == KeepComponents::Containing) nav.keepContaining(s.seedPoint);
  else if (s.keep == KeepComponents::AllAbove) nav.keepAllAbove(s.minArea);
  else nav.keepLargest();
  run.space = std::make_shared<NavigableSpaceResult>();
  nav.compute(*run.space);

  // 2. Distance field from the exits.
  DistanceField df;
  df.setInputSpace(run.space);
  for (const auto& e : s.exits) df.addExit(e.position, e.name);
  df.setSnapTolerance(s.snap);
  df.setMetric(s.metric);
  run.field = std::make_shared<DistanceFieldResult>();
  df.compute(*run.field);

  // 3. Routes.
  const auto t0 = std::chrono::steady_clock::now();
  RoutePlanner planner;
  planner.setInputField(run.field);
  planner.setSnapTolerance(s.snap);
  std::vector<Eigen::Vector3d> sources = s.from;
  if (s.randomSources > 0) {
    std::size_t floors = 0;  // what randomRouteSources draws from: floor voxels with a way out
    for (std::size_t i = 0; i < run.field->distance.size(); ++i) {
      floors += run.field->kind[i] == static_cast<std::uint8_t>(NavLabel::Floor) && std::isfinite(run.field->distance[i]);
    }
    if (s.randomSources > floors) {
      throw std::invalid_argument("--random-sources: " + std::to_string(s.randomSources) +
                                  " random route sources, more than the " + std::to_string(floors) +
                                  " navigable floor voxels with a way to an exit");
    }
  }
  const std::vector<Eigen::Vector3d> random = planner.randomSources(s.randomSources, s.seed);
  sources.insert(sources.end(), random.begin(), random.end());
  run.routes = planner.routes(sources);
  if (scheme == ClassScheme::Carved) {
    for (const Route& r : run.routes) run.reliability.push_back(routeReliability(r, model));
  }
  run.routesSeconds = secondsSince(t0);
  return run;
}

std::vector<NamedImage> navigationPictures(const VoxelModel& model, ClassScheme scheme, const NavigationRun& run) {
  const NavigableSpaceResult& space = *run.space;
  const DistanceFieldResult& field = *run.field;
  const DenseGrid<std::uint32_t> labels = navigableLabels(space, NavigableVoxels::Floor);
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
  for (const auto& r : run.routes) {
    if (r.reached) routesOverlay.polylines.push_back(r.smoothed);  // the descent zig-zags on stairs
  }
  std::vector<double> cuts;
  for (const auto& s : space.storeys()) {
    if (std::isfinite(s.floorZ)) cuts.push_back(s.floorZ + 1.2);
  }
  if (cuts.empty()) cuts.push_back(INFINITY);
  struct Kind {
    const char* name;
    const char* title;
    const VoxelColouring* colours;
    const Overlay* overlay;
  };
  const Kind kinds[] = {{"navigable", "Navigable floor", &navColours, &exitsOverlay},
                        {"distance", "Distance to the nearest exit", &distColours, &exitsOverlay},
                        {"routes", "Routes to the nearest exit", &navColours, &routesOverlay}};
  // Each storey's picture shows only its own markers and route pieces (points below its cut and
  // above the cut of the storey beneath), so routes of other storeys do not clutter it.
  auto storeyOverlay = [&](const Overlay& all, std::size_t s) {
    return overlayBetweenHeights(all, s == 0 ? -std::numeric_limits<double>::infinity() : cuts[s - 1] - 0.7, cuts[s]);
  };
  std::vector<std::string> names;
  std::vector<Panel> panels;
  for (const Kind& k : kinds) {
    for (std::size_t s = 0; s < cuts.size(); ++s) {
      ObliqueView v;
      v.maxZ = cuts[s];
      v.frameUncut = true;
      v.title = std::string(k.title) + (std::isfinite(cuts[s]) ? " (cut at " + formatted("%.2f", cuts[s]) + " m)" : "");
      names.push_back(std::string(k.name) + (cuts.size() > 1 ? "_storey" + std::to_string(s) : "") + ".png");
      panels.push_back(Panel::obliqueView(v, *k.colours, storeyOverlay(*k.overlay, s)));
    }
  }
  for (std::size_t s = 0; s < cuts.size() && std::isfinite(cuts[0]); ++s) {
    PlanView plan;
    plan.title = "Distance to the nearest exit, plan cut at " + formatted("%.2f", cuts[s]) + " m";
    names.push_back("distance_plan" + std::to_string(s) + ".png");
    // Colour the floor voxels under the cut: the plan shows what lies below it faintly.
    panels.push_back(Panel::planCut(cuts[s], plan, distColours, storeyOverlay(routesOverlay, s)));
  }
  std::vector<Image> images = renderPanels(model, scheme, panels);
  std::vector<NamedImage> out;
  for (std::size_t i = 0; i < images.size(); ++i) out.push_back({names[i], std::move(images[i])});
  return out;
}

}  // namespace voxnav::pipeline

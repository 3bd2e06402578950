/// \file demo_office.cpp
/// \brief `voxnav demo --dataset office`: the paper's last case study (section "Arboretum
///        Professional Centre, reconstruction from floorplans", Figs. 7-10) on datasets/office/.
///
/// The plans are drawn in-process by the dataset's own generator (datasets/office/office_plans.h)
/// into OUT/plans/, so the demo needs no files beside the program and shows exactly the committed
/// images; the floor plan builder reads them back from there like any user's plans. Then the
/// two navigations of the report: the paper's variant (NavigableSpace::Mode::AirLayer: a 5-voxel
/// air layer above every hard voxel, no headroom test, the largest component) and the full actor
/// test with the pedestrian. Each runs through runNavigation() (navigation_job.h, the files of
/// `voxnav navigate`) with both exits; a second DistanceField on the same navigable space gives the
/// field to the main entrance alone; the floor census (pipeline/floor_census.h) sums each
/// navigation per storey and stair. The figures are rows of panels, one per storey, rendered on all
/// cores (pipeline/panels.h) and composed (render/compose.h). report.md is written from the
/// results in one function (writeOfficeReport).

#include "demo_office.h"

#include "json_summary.h"

#include <filesystem>
#include <functional>
#include <limits>
#include <thread>

#include <voxnav/builders/floorplan.h>
#include <voxnav/core/format.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/label_grids.h>
#include <voxnav/pipeline/floor_census.h>
#include <voxnav/pipeline/panels.h>
#include <voxnav/pipeline/scene.h>
#include <voxnav/render/render.h>

#include "navigation_job.h"
#include "office_plans.h"
#include "view_page.h"

namespace voxnav::cli {
namespace {

namespace fs = std::filesystem;

/// The paper's office variant: only the layer matters in AirLayer mode (5 voxels); the step is set
/// below it so the actor validates, and is not used.
Actor airLayerActor(double voxelSize) {
  Actor a;
  a.name = "air layer (paper)";
  a.layerThickness = 5 * voxelSize;
  a.maxStep = 2.5 * voxelSize;
  return a;
}

/// The office's storeys, stairs and elevator shaft, for the floor census.
pipeline::BuildingPlaces officePlaces(const office::OfficeFacts& f) {
  pipeline::BuildingPlaces p;
  for (const auto& s : f.storeys) p.storeyFloorZ.push_back(s.floorZ);
  for (const auto& st : f.stairs) p.stairs.push_back({st.run.x0, st.run.y0, st.run.x1, st.run.y1});
  p.hole = {f.elevatorHole.x0, f.elevatorHole.y0, f.elevatorHole.x1, f.elevatorHole.y1};
  return p;
}

// ---------------------------------------------------------------------------------------------
// Pictures

const Rgb kFloorGreen{88, 176, 72};
const Rgb kRejectedOrange{232, 150, 52};
const Rgb kEntranceBlue{31, 119, 180};
const Rgb kEmergencyRed{214, 39, 40};

using pipeline::Panel;

/// The panels of the office's figures: one per storey, all framed alike.
struct Pictures {
  const VoxelModel& model;
  const office::OfficeFacts& facts;
  int panelWidth = 1200;

  [[nodiscard]] double cutOf(std::size_t storey) const { return facts.storeys[storey].floorZ + 1.2; }
  /// Seen from the south-south-east, so both exits (south and east facades) face the camera.
  [[nodiscard]] ObliqueView view() const {
    ObliqueView v;
    v.width = panelWidth;
    v.azimuthDeg = 300.0;
    return v;
  }

  /// Horizontal cuts (plans) 1.2 m above each storey's floor, `groundOverlay` on the ground floor.
  [[nodiscard]] std::vector<Panel> plans(const std::string& what, const VoxelColouring& colours,
                                         const Overlay& groundOverlay) const {
    std::vector<Panel> out;
    for (std::size_t s = 0; s < facts.storeys.size(); ++s) {
      PlanView v;
      v.pixelsPerMetre = 0.7 * panelWidth / model.geometry().extent().x();
      v.title = what + ", " + facts.storeys[s].name + " (plan cut at " + formatted("%.2f", cutOf(s)) + " m)";
      out.push_back(Panel::planCut(cutOf(s), v, colours, s == 0 ? groundOverlay : Overlay{}));
    }
    return out;
  }

  /// The part of `all` that belongs to storey s's picture: markers and polyline pieces between the
  /// storey below's floor (+0.5 m) and this storey's cut, so routes of other storeys do not clutter it.
  [[nodiscard]] Overlay band(const Overlay& all, std::size_t s) const {
    return overlayBetweenHeights(all, s == 0 ? -std::numeric_limits<double>::infinity() : cutOf(s - 1) - 0.7, cutOf(s));
  }

  /// One oblique cut-away per storey (cut 1.2 m above its floor); `overlay(s)` gives storey s's
  /// overlay.
  [[nodiscard]] std::vector<Panel> storeys(const std::string& what, const VoxelColouring& colours,
                                           const std::function<Overlay(std::size_t)>& overlay) const {
    std::vector<Panel> out;
    for (std::size_t s = 0; s < facts.storeys.size(); ++s) {
      ObliqueView v = view();
      v.maxZ = cutOf(s);
      v.frameUncut = true;
      v.title = what + ", " + facts.storeys[s].name + " (cut at " + formatted("%.2f", v.maxZ) + " m)";
      out.push_back(Panel::obliqueView(v, colours, overlay ? overlay(s) : Overlay{}));
    }
    return out;
  }

  /// Renders the panels on all cores (pipeline/panels.h).
  [[nodiscard]] std::vector<Image> render(const std::vector<Panel>& panels) const {
    return pipeline::renderPanels(model, ClassScheme::Model, panels);
  }
};

/// Overlays for storeys(): `ground` on the ground floor, nothing above.
std::function<Overlay(std::size_t)> onGround(const Overlay& ground) {
  return [ground](std::size_t s) { return s == 0 ? ground : Overlay{}; };
}

/// Appends b to a.
void append(std::vector<Panel>& a, const std::vector<Panel>& b) { a.insert(a.end(), b.begin(), b.end()); }

/// Pointers to images [first, first + n) of v.
std::vector<const Image*> pointers(const std::vector<Image>& v, std::size_t first = 0, std::size_t n = 3) {
  std::vector<const Image*> out;
  for (std::size_t i = first; i < first + n && i < v.size(); ++i) out.push_back(&v[i]);
  return out;
}

Overlay exitMarkers(const DistanceFieldResult& field) {
  Overlay ov;
  for (std::size_t e = 0; e < field.exits.size(); ++e) {
    ov.markers.push_back(standingPoint(field, field.exitVoxels[e]));
    ov.markerLabels.push_back(field.exits[e].name);
  }
  ov.markerColours = {kEntranceBlue, kEmergencyRed};
  return ov;
}

/// A distance field over the navigable space of `space` from the given exits.
std::shared_ptr<DistanceFieldResult> fieldFrom(const std::shared_ptr<NavigableSpaceResult>& space,
                                               const std::vector<ExitPoint>& exits) {
  DistanceField df;
  df.setInputSpace(space);
  for (const auto& e : exits) df.addExit(e.position, e.name);
  auto out = std::make_shared<DistanceFieldResult>();
  df.compute(*out);
  return out;
}

nlohmann::json checksOf(const pipeline::FloorCensus& c, const NavigationOutcome& nav, const DistanceFieldResult& one) {
  nlohmann::json j;
  j["storey_area_m2"] = c.storeyArea;
  j["stair_area_m2"] = c.stairArea;
  j["other_area_m2"] = c.otherArea;
  j["elevator_floor_voxels"] = c.holeFloorVoxels;
  j["components_kept"] = nav.summary["components_kept"];
  j["unreachable_voxels_one_exit"] = one.unreachable;
  j["unreachable_voxels_two_exits"] = nav.field->unreachable;
  j["max_distance_one_exit_m"] = one.maxDistance;
  j["max_distance_two_exits_m"] = nav.field->maxDistance;
  j["storey_max_distance_one_exit_m"] = c.storeyMaxFirst;
  j["storey_max_distance_two_exits_m"] = c.storeyMaxNearest;
  j["nearest_exit_floor_voxels"] = c.nearestExitFloor;
  j["routes"] = nav.routes.size();
  j["routes_reached"] = c.routesReached;
  std::vector<int> routeExits;
  for (const Route& r : nav.routes) routeExits.push_back(r.reached ? r.exit : -1);
  j["route_exits"] = routeExits;
  return j;
}

/// One of the report's two navigations of the office.
struct Variant {
  std::string key, title;
  NavigationOptions options;
  NavigationOutcome outcome;  ///< both exits (files written by runNavigation)
  std::shared_ptr<DistanceFieldResult> one;  ///< the main entrance alone
  pipeline::FloorCensus census;
  double oneSeconds = 0;
};

/// What the demo measured, for report.md and the summary.
struct OfficeRun {
  std::vector<std::string> planFiles;  ///< the plan images and the config
  FloorplanBuildReport built;
  int downscale = 0;  ///< the builder's
  GridGeometry geometry;
  std::size_t hard = 0;
  std::vector<ExitPoint> exits;   ///< main entrance, emergency exit
  std::vector<Variant> variants;  ///< paper, pedestrian
  nlohmann::json steps = nlohmann::json::object();  ///< seconds per step
  bool page = false;  ///< view/ written (three.js installed)
};

/// The two variants: the paper's air layer and the pedestrian's actor test.
std::vector<Variant> officeVariants(double voxelSize) {
  std::vector<Variant> variants(2);
  variants[0].key = "paper";
  variants[0].title = "paper: 5-voxel air layer, no headroom test";
  variants[0].options.actor = airLayerActor(voxelSize);
  variants[0].options.mode = NavigableSpace::Mode::AirLayer;
  variants[0].options.pictures = false;  // its figures are Figs. 9 and 10 below
  variants[1].key = "pedestrian";
  variants[1].title = "pedestrian: 1.80 m, 0.20 m clearance, 0.25 m steps";
  variants[1].options.actor = Actor::pedestrian();
  variants[1].options.mode = NavigableSpace::Mode::Actor;
  variants[1].options.pictures = false;  // its routes are drawn below (one figure per variant is enough)
  return variants;
}

/// The common colour scale of Fig. 10: the paper variant's farthest voxel from the main entrance.
float fieldMaxOf(const std::vector<Variant>& variants) { return variants[0].one->maxDistance; }

/// Renders and writes the figures; returns their file names.
std::vector<std::string> writeFigures(const VoxelModel& model, const std::vector<Variant>& variants, const std::string& outDir) {
  auto out = [&](const std::string& name) { return (fs::path(outDir) / name).string(); };
  // Three batches of panels rendered in parallel (each batch holds at most two dense colouring
  // grids of 4 bytes per voxel): Fig. 8 (the building and cut-away models at three heights) and
  // Fig. 9 (the paper's navigable layer); Fig. 10 (distances to the main entrance and to both
  // exits); the nearest exit (plans) and the pedestrian's routes.
  const office::OfficeFacts& facts = office::officeFacts();
  const GridGeometry& g = model.geometry();
  const Variant& paper = variants[0];
  const Pictures pics{model, facts};
  const Overlay markers = exitMarkers(*paper.outcome.field);
  Overlay entranceMarker = markers;
  entranceMarker.markers.resize(1);
  entranceMarker.markerLabels.resize(1);
  {
    const DenseGrid<std::uint32_t> labels = navigableLabels(*paper.outcome.space, NavigableVoxels::FloorAndLayer);
    VoxelColouring c;
    c.labels = &labels;
    c.labelColours = {{1, kFloorGreen}, {2, kRejectedOrange}};
    c.labelNames = {{1, "navigable layer (largest component)"}, {2, "other components"}};
    ObliqueView whole = pics.view();
    whole.title = "The office, " + std::to_string(g.dims.x()) + " x " + std::to_string(g.dims.y()) + " x " +
                  std::to_string(g.dims.z()) + " voxels of " + formatted("%.2f", g.voxelSize * 100) + " cm";
    std::vector<Panel> panels = {Panel::obliqueView(whole)};
    append(panels, pics.storeys("The office", {}, {}));
    append(panels, pics.storeys("Navigable layer", c, onGround(markers)));
    const std::vector<Image> im = pics.render(panels);
    io::writePng(out("office_fig8.png"), composeRows({{&im[0], &im[1]}, {&im[2], &im[3]}}));
    io::writePng(out("office_fig9.png"), composeRows({pointers(im, 4)}));
  }
  const float fieldMax = fieldMaxOf(variants);
  {
    const DenseGrid<float> one = paper.one->denseDistance();
    const DenseGrid<float> two = paper.outcome.field->denseDistance();
    VoxelColouring c1, c2;
    c1.field = &one;
    c2.field = &two;
    c1.fieldMin = c2.fieldMin = 0.0f;
    c1.fieldMax = c2.fieldMax = fieldMax;
    c1.fieldName = "distance to the main entrance (m)";
    c2.fieldName = "distance to the nearest exit (m)";
    std::vector<Panel> panels = pics.storeys("Distance to the main entrance", c1, onGround(entranceMarker));
    append(panels, pics.storeys("Distance to the nearest exit", c2, onGround(markers)));
    const std::vector<Image> im = pics.render(panels);
    io::writePng(out("office_fig10.png"), composeRows({pointers(im, 0), pointers(im, 3)}));
  }
  {
    const DenseGrid<std::uint32_t> labels = nearestExitLabels(*paper.outcome.field);
    VoxelColouring cn;
    cn.labels = &labels;
    cn.labelColours = {{1, kEntranceBlue}, {2, kEmergencyRed}};
    cn.labelNames = {{1, "nearest: main entrance"}, {2, "nearest: emergency exit"}};
    Overlay unlabelled = markers;  // the emergency exit is on the plan's edge: its label would be cut off
    unlabelled.markerLabels.clear();
    // The pedestrian's routes over its distance field (two exits), each storey with its own pieces.
    const Variant& ped = variants[1];
    const DenseGrid<float> d = ped.outcome.field->denseDistance();
    VoxelColouring cd;
    cd.field = &d;
    cd.fieldMin = 0.0f;
    cd.fieldMax = ped.one->maxDistance;
    cd.fieldName = "pedestrian: distance to the nearest exit (m)";
    Overlay routes = exitMarkers(*ped.outcome.field);
    for (const Route& rt : ped.outcome.routes) {
      if (rt.reached) routes.polylines.push_back(rt.smoothed);
    }
    std::vector<Panel> panels = pics.plans("Nearest exit", cn, unlabelled);
    append(panels, pics.storeys("Pedestrian routes", cd, [&](std::size_t st) { return pics.band(routes, st); }));
    const std::vector<Image> im = pics.render(panels);
    io::writePng(out("office_nearest_exit.png"), composeRows({pointers(im, 0)}));
    io::writePng(out("office_routes.png"), composeRows({pointers(im, 3)}));
  }
  return {"office_fig8.png", "office_fig9.png", "office_fig10.png", "office_nearest_exit.png", "office_routes.png"};
}

/// report.md, from what the demo measured.
void writeOfficeReport(const OfficeRun& run, const OfficeDemoOptions& o, const Stopwatch& total, const std::string& path) {
  const office::OfficeFacts& facts = office::officeFacts();
  const std::vector<std::string>& planFiles = run.planFiles;
  const FloorplanBuildReport& built = run.built;
  const GridGeometry& g = run.geometry;
  const std::size_t hard = run.hard;
  const nlohmann::json& steps = run.steps;
  const std::vector<ExitPoint>& exits = run.exits;
  const std::vector<Variant>& variants = run.variants;
  const Variant& paper = variants[0];
  const float fieldMax = fieldMaxOf(variants);
  MarkdownReport r;
  r.line("# voxnav demo: the office (the paper's floor plan case)");
  r.line();
  r.line("Generated by `voxnav demo --dataset office" + std::string(o.downscale > 0 ? " --downscale " + std::to_string(o.downscale) : "") +
         "`. Every figure below was measured in this run. The building is described in `datasets/office/README.md`.");
  r.line();
  r.line("## The model (Fig. 8)");
  r.line();
  r.line("| | |");
  r.line("|---|---|");
  r.line("| plans | `plans/`: " + std::to_string(planFiles.size() - 1) + " images of " + std::to_string(built.imageWidth) + " x " +
         std::to_string(built.imageHeight) + " px (4 slabs, 3 walls) and `office.json`, drawn by the dataset's generator |");
  r.line("| scale | 20 px per foot (" + formatted("%.3f", office::kPixelSize * 100) + " cm), downscale " +
         std::to_string(run.downscale) + " |");
  r.line("| grid | " + g.describe() + " |");
  r.line("| extent | " + formatted("%.2f", g.extent().x()) + " x " + formatted("%.2f", g.extent().y()) + " x " + formatted("%.2f", g.extent().z()) + " m |");
  r.line("| hard voxels | " + withThousandsSeparators(hard) + " (" + formatted("%.1f", 100.0 * static_cast<double>(hard) / static_cast<double>(g.voxelCount())) +
         "% of " + withThousandsSeparators(g.voxelCount()) + ") |");
  r.line("| wall / slab / step columns | " + withThousandsSeparators(built.wallColumns) + " / " + withThousandsSeparators(built.slabColumns) + " / " +
         withThousandsSeparators(built.stepColumns) + " (summed over storeys and slabs) |");
  r.line("| draw plans / build (read + fill) / write model | " + formatted("%.2f", steps["draw_plans"].get<double>()) + " s / " +
         formatted("%.2f", steps["build"].get<double>()) + " s (" + formatted("%.2f", built.secondsRead) + " + " + formatted("%.2f", built.secondsBuild) +
         ") / " + formatted("%.2f", steps["write_model"].get<double>()) + " s |");
  r.line();
  r.line("| storey | floor (m) | ceiling (m) |");
  r.line("|---|---|---|");
  for (const auto& s : facts.storeys) r.line("| " + s.name + " | " + formatted("%.3f", s.floorZ) + " | " + formatted("%.3f", s.ceilingZ) + " |");
  r.line("| roof | " + formatted("%.3f", facts.roofTop) + " (top) | |");
  r.line();
  r.line("![Fig. 8](office_fig8.png)");
  r.line();
  r.line("## Navigation (Figs. 9 and 10)");
  r.line();
  r.line("Two variants on the same model. **paper**: the paper's office set-up, a " +
         std::to_string(paper.outcome.space->kernel.layer) + "-voxel layer of air above every hard voxel with air above it "
         "(`NavigableSpace::Mode::AirLayer`), no headroom or clearance test, the largest 6-connected component kept. "
         "**pedestrian**: the full actor test (1.80 m of headroom, 0.20 m clearance, steps up to 0.25 m, a 0.30 m layer; "
         "at this voxel size a " + std::to_string(variants[1].outcome.space->kernel.stick) + "-voxel stick, a cylinder " +
         std::to_string(variants[1].outcome.space->kernel.cylinderHeight) + " voxels high and " +
         std::to_string(2 * variants[1].outcome.space->kernel.reach() + 1) + " across, a " +
         std::to_string(variants[1].outcome.space->kernel.layer) + "-voxel layer).");
  r.line("Exits: the " + facts.mainEntrance.name + " at (" + formatted("%.3f", exits[0].position.x()) + ", " + formatted("%.3f", exits[0].position.y()) +
         ", " + formatted("%.3f", exits[0].position.z()) + ") and the " + facts.emergencyExit.name + " at (" + formatted("%.3f", exits[1].position.x()) +
         ", " + formatted("%.3f", exits[1].position.y()) + ", " + formatted("%.3f", exits[1].position.z()) + "), both on the ground floor in the "
         "door gap. Distances: chamfer <3,4,5>. Routes from 20 random navigable floor voxels (seed 1) to the nearest exit.");
  r.line();
  r.line("| | paper | pedestrian |");
  r.line("|---|---|---|");
  auto row = [&](const std::string& what, const std::function<std::string(const Variant&)>& f) {
    r.line("| " + what + " | " + f(variants[0]) + " | " + f(variants[1]) + " |");
  };
  row("floor candidates", [](const Variant& v) { return withThousandsSeparators(v.outcome.space->candidates); });
  row("layer components (largest kept)", [](const Variant& v) { return withThousandsSeparators(v.outcome.space->components.size()); });
  row("navigable floor", [](const Variant& v) { return formatted("%.2f", v.outcome.space->floorArea()) + " m² (" + withThousandsSeparators(v.outcome.space->floorVoxels) + " voxels)"; });
  for (int s = 0; s < 3; ++s) {
    row("&nbsp;&nbsp;" + facts.storeys[static_cast<std::size_t>(s)].name, [s](const Variant& v) { return formatted("%.2f", v.census.storeyArea[s]) + " m²"; });
  }
  for (int k = 0; k < 2; ++k) {
    row("&nbsp;&nbsp;" + facts.stairs[static_cast<std::size_t>(k)].name + " (treads)", [k](const Variant& v) { return formatted("%.2f", v.census.stairArea[k]) + " m²"; });
  }
  row("&nbsp;&nbsp;elsewhere", [](const Variant& v) { return formatted("%.2f", v.census.otherArea) + " m²"; });
  row("navigable voxels (floor + layer)", [](const Variant& v) { return withThousandsSeparators(v.outcome.space->space.voxelCount()); });
  row("floor voxels in the elevator hole", [](const Variant& v) { return withThousandsSeparators(v.census.holeFloorVoxels); });
  row("farthest from the main entrance", [](const Variant& v) {
    return formatted("%.2f", v.one->maxDistance) + " m (storeys " + formatted("%.1f", v.census.storeyMaxFirst[0]) + " / " +
           formatted("%.1f", v.census.storeyMaxFirst[1]) + " / " + formatted("%.1f", v.census.storeyMaxFirst[2]) + ")";
  });
  row("farthest from the nearest exit", [](const Variant& v) {
    return formatted("%.2f", v.outcome.field->maxDistance) + " m (storeys " + formatted("%.1f", v.census.storeyMaxNearest[0]) + " / " +
           formatted("%.1f", v.census.storeyMaxNearest[1]) + " / " + formatted("%.1f", v.census.storeyMaxNearest[2]) + ")";
  });
  row("unreachable navigable voxels", [](const Variant& v) { return withThousandsSeparators(v.outcome.field->unreachable); });
  row("floor nearest to entrance / emergency exit", [](const Variant& v) {
    const double n = static_cast<double>(v.census.nearestExitFloor[0] + v.census.nearestExitFloor[1]);
    return formatted("%.0f", 100.0 * static_cast<double>(v.census.nearestExitFloor[0]) / n) + "% / " +
           formatted("%.0f", 100.0 * static_cast<double>(v.census.nearestExitFloor[1]) / n) + "%";
  });
  row("routes reaching an exit", [](const Variant& v) { return std::to_string(v.census.routesReached) + " of " + std::to_string(v.outcome.routes.size()); });
  row("mean route: descent / smoothed", [](const Variant& v) { return formatted("%.2f", v.census.meanRoute) + " / " + formatted("%.2f", v.census.meanSmoothed) + " m"; });
  row("time: navigable space", [](const Variant& v) { return formatted("%.3f", v.outcome.summary["seconds"]["navigable_space"].get<double>()) + " s"; });
  row("time: distance field, 1 exit / 2 exits", [](const Variant& v) {
    return formatted("%.3f", v.oneSeconds) + " / " + formatted("%.3f", v.outcome.summary["seconds"]["distance_field"].get<double>()) + " s";
  });
  row("time: 20 routes", [](const Variant& v) { return formatted("%.3f", v.outcome.summary["seconds"]["routes"].get<double>()) + " s"; });
  row("time: writing the files", [](const Variant& v) { return formatted("%.2f", v.outcome.summary["seconds"]["write"].get<double>()) + " s"; });
  r.line();
  r.line("Fig. 9: the navigable layer of the paper's variant (green) and the other components of the air layer (orange: the "
         "closed pockets under the stair landings; the roof carries no layer, the grid ends at its top), with the exits.");
  r.line();
  r.line("![Fig. 9](office_fig9.png)");
  r.line();
  r.line("Fig. 10: distances through the navigable space of the paper's variant, to the main entrance alone (top) and to the "
         "nearest of both exits (bottom), on one colour scale (0 - " + formatted("%.1f", fieldMax) + " m); and which exit is nearest.");
  r.line();
  r.line("![Fig. 10](office_fig10.png)");
  r.line();
  r.line("![Nearest exit](office_nearest_exit.png)");
  r.line();
  for (const Variant& v : variants) {
    r.line("### Routes, " + v.key);
    r.line();
    r.line("| route | from (m) | exit | field distance (m) | descent (m) | smoothed (m) |");
    r.line("|---|---|---|---|---|---|");
    for (std::size_t k = 0; k < v.outcome.routes.size(); ++k) {
      const Route& rt = v.outcome.routes[k];
      r.line("| " + std::to_string(k) + " | (" + formatted("%.2f", rt.from.x()) + ", " + formatted("%.2f", rt.from.y()) + ", " + formatted("%.2f", rt.from.z()) +
             ") | " + (rt.reached ? exits[static_cast<std::size_t>(rt.exit)].name : std::string("not reached")) + " | " +
             formatted("%.2f", rt.fieldDistance) + " | " + formatted("%.2f", rt.length) + " | " + formatted("%.2f", rt.smoothedLength) + " |");
    }
    r.line();
  }
  r.line("The pedestrian's routes (smoothed) over its distance field to the nearest exit; each storey shows the pieces "
         "between the floor below and its cut.");
  r.line();
  r.line("![Routes](office_routes.png)");
  r.line();
  r.line("Files: `office.nrrd` (the model), `plans/` (the images and config it was built from); per variant (`paper_`, "
         "`pedestrian_`) `navigable.nrrd`, `navigable_floor.pcd`, `distance.nrrd` and `nearest_exit.nrrd` (both exits), "
         "`routes.geojson`, `routes.csv`.");
  r.line();
  if (run.page) {
    r.line("In 3D: open `view/index.html` in a browser (no server needed) for the pedestrian's navigation: turn the building, cut "
           "it at a height, click the floor for its distance and route (docs/viewing.md).");
    r.line();
  }
  r.line("Time: " + formatted("%.1f", total.seconds()) + " s for everything up to this report (the pictures " +
         formatted("%.1f", steps["render"].get<double>()) + " s on " + std::to_string(std::thread::hardware_concurrency()) + " threads), peak memory " +
         formatted("%.0f", static_cast<double>(peakResidentBytes()) / 1048576.0) + " MB.");
  r.write(path);
}

}  // namespace

void runOfficeDemo(Context& ctx, const OfficeDemoOptions& o) {
  ensureDirectory(o.outDir);
  auto out = [&](const std::string& name) { return (fs::path(o.outDir) / name).string(); };
  const office::OfficeFacts& facts = office::officeFacts();
  OfficeRun run;
  nlohmann::json& steps = run.steps;
  Stopwatch total;

  // 1. The plans, drawn by the dataset's generator, and the model built from them.
  Stopwatch sw;
  run.planFiles = office::writeOfficePlans(out("plans"));
  steps["draw_plans"] = sw.seconds();
  sw = Stopwatch();
  FloorplanBuilder builder;
  builder.setInputFile(out("plans/" + std::string(office::kConfigFile)), io::tryReadTextFile);
  builder.setImageReader(io::readGreyImage);
  if (o.downscale > 0) builder.setDownscale(o.downscale);
  VoxelModel model;
  builder.compute(model);
  steps["build"] = sw.seconds();
  run.built = builder.report();
  run.downscale = builder.config().downscale;
  run.geometry = model.geometry();
  const GridGeometry& g = run.geometry;
  run.hard = model.count(kHard);
  ctx.say("built the office from " + std::to_string(run.planFiles.size() - 1) + " plan images: " + g.describe() + ", " +
          withThousandsSeparators(run.hard) + " hard voxels");
  sw = Stopwatch();
  io::writeModel(out("office.nrrd"), model, ClassScheme::Model, {{"voxnav_source", "datasets/office/office.json"}});
  steps["write_model"] = sw.seconds();

  // 2. Navigation: the paper's air layer, then the pedestrian; both exits in runNavigation, the
  //    main entrance alone in a second field on the same space; the floor census of each.
  run.exits = {
      {{facts.mainEntrance.point[0], facts.mainEntrance.point[1], facts.mainEntrance.point[2]}, facts.mainEntrance.name},
      {{facts.emergencyExit.point[0], facts.emergencyExit.point[1], facts.emergencyExit.point[2]}, facts.emergencyExit.name}};
  const std::vector<ExitPoint>& exits = run.exits;
  run.variants = officeVariants(g.voxelSize);
  for (Variant& v : run.variants) {
    v.options.exits = exits;
    v.options.randomSources = 20;
    v.options.seed = 1;
    v.options.prefix = v.key + "_";
    v.options.modelPath = out("office.nrrd");
    sw = Stopwatch();
    v.outcome = runNavigation(model, ClassScheme::Model, v.options, o.outDir);
    steps[v.key] = v.outcome.summary["seconds"];
    steps[v.key]["total"] = sw.seconds();
    v.one = fieldFrom(v.outcome.space, {exits[0]});
    v.oneSeconds = v.one->seconds;
    steps[v.key]["distance_field_one_exit"] = v.oneSeconds;
    v.census = pipeline::floorCensus(officePlaces(facts), *v.outcome.space, *v.one, *v.outcome.field, v.outcome.routes);
    ctx.say(v.key + ": navigable floor " + formatted("%.1f", v.outcome.space->floorArea()) + " m2, farthest " +
            formatted("%.1f", v.one->maxDistance) + " m from the entrance, " + formatted("%.1f", v.outcome.field->maxDistance) +
            " m from the nearest exit (" + formatted("%.1f", steps[v.key]["total"].get<double>()) + " s)");
  }

  // 3. The figures.
  sw = Stopwatch();
  const std::vector<std::string> figures = writeFigures(model, run.variants, o.outDir);
  steps["render"] = sw.seconds();
  ctx.say("rendered the figures (" + formatted("%.1f", steps["render"].get<double>()) + " s)");

  // 4. The interactive page (voxnav view) of the pedestrian's navigation, then report.md.
  sw = Stopwatch();
  run.page = threeJsInstalled();
  const bool page = run.page;
  if (!page) ctx.warn("no view/ page: three.js is not installed (apt install libjs-three)");
  if (page) {
    const Variant& walk = run.variants.back();
    const Scene view = pipeline::navigationScene(model, ClassScheme::Model, walk.outcome.field.get(), walk.outcome.routes);
    const ViewNavigation viewNav = viewNavigation(*walk.outcome.field, walk.options.snap);
    (void)writeViewPage(out("view"), "office (" + walk.key + "): distance to the nearest exit and routes", view, &viewNav);
  }
  steps["view"] = sw.seconds();
  writeOfficeReport(run, o, total, out("report.md"));

  // 5. Summary.
  const std::vector<Variant>& variants = run.variants;
  const Variant& paper = variants[0];
  nlohmann::json checks;
  for (const Variant& v : variants) checks[v.key] = checksOf(v.census, v.outcome, *v.one);
  ctx.summary["dataset"] = "office";
  ctx.summary["grid"] = gridJson(g);
  ctx.summary["downscale"] = run.downscale;
  ctx.summary["hard_voxels"] = run.hard;
  ctx.summary["exits"] = nlohmann::json::array();
  for (std::size_t e = 0; e < exits.size(); ++e) {
    const Eigen::Vector3i& ev = paper.outcome.field->exitVoxels[e];
    ctx.summary["exits"].push_back({{"name", exits[e].name},
                                   {"position_m", pointJson(exits[e].position)},
                                   {"paper_voxel", {ev.x(), ev.y(), ev.z()}}});
  }
  ctx.summary["checks"] = checks;
  ctx.summary["navigation"] = {{"paper", variants[0].outcome.summary}, {"pedestrian", variants[1].outcome.summary}};
  for (const std::string& f : run.planFiles) {
    const FileKind kind = fileKindOf(f) == FileKind::Data ? FileKind::FloorplanConfig : FileKind::Image;
    addOutput(ctx.summary, out("plans/" + f), kind);
  }
  addOutput(ctx.summary, out("office.nrrd"), FileKind::Model);
  for (const Variant& v : variants) addOutputs(ctx.summary, o.outDir, v.outcome.files);
  addOutputs(ctx.summary, o.outDir, figures);
  addOutput(ctx.summary, out("report.md"), FileKind::Report);
  if (page) {
    addOutput(ctx.summary, out("view/index.html"), FileKind::Page);
    addOutput(ctx.summary, out("view/scene.glb"), FileKind::Scene);
  }
  // One level of steps (each navigation's own are in navigation.<variant>.seconds).
  for (const auto& [step, value] : steps.items()) {
    setSeconds(ctx.summary, step, value.is_number() ? value.get<double>() : value.value("total", secondsSum(value)));
  }
  ctx.say("wrote the plans, the model, both navigations, " + std::to_string(figures.size()) + " pictures and report.md to " +
          o.outDir + " in " + formatted("%.1f", total.seconds()) + " s");
}

}  // namespace voxnav::cli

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
/// field to the main entrance alone. The figures are composed here from oblique cut-aways (the
/// render module), one panel per storey.

#include "demo_office.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <fstream>
#include <sstream>

#include <voxnav/builders/floorplan.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/text_file.h>
#include <voxnav/render/render.h>

#include "navigation_job.h"
#include "office_plans.h"

namespace voxnav::cli {
namespace {

namespace fs = std::filesystem;

std::string count(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

/// The paper's office variant: only the layer matters in AirLayer mode (5 voxels); the step is set
/// below it so the actor validates, and is not used.
Actor airLayerActor(double voxelSize) {
  Actor a;
  a.name = "air layer (paper)";
  a.layerThickness = 5 * voxelSize;
  a.maxStep = 2.5 * voxelSize;
  return a;
}

/// Where a navigable floor voxel lies: storey 0..2, a stair (3 + k), or elsewhere (-1: e.g. the
/// pockets at other heights, none expected).
int placeOf(const GridGeometry& g, const Eigen::Vector3i& v) {
  const office::OfficeFacts& f = office::officeFacts();
  const Eigen::Vector3d c = g.center(v);
  for (std::size_t k = 0; k < f.stairs.size(); ++k) {
    if (f.stairs[k].run.contains(c.x(), c.y())) return 3 + static_cast<int>(k);
  }
  const double top = c.z() + 0.5 * g.voxelSize;
  for (std::size_t s = 0; s < f.storeys.size(); ++s) {
    if (std::abs(top - f.storeys[s].floorZ) <= g.voxelSize) return static_cast<int>(s);
  }
  return -1;
}

/// What one navigation found, per place of the building.
struct Census {
  double storeyArea[3] = {0, 0, 0};  ///< m^2 of navigable floor
  double stairArea[2] = {0, 0};
  double otherArea = 0;
  std::size_t elevatorFloor = 0;     ///< navigable floor voxels inside the elevator hole (expected 0)
  float storeyMaxOne[3] = {0, 0, 0};  ///< farthest floor voxel from the main entrance, per storey (m)
  float storeyMaxTwo[3] = {0, 0, 0};  ///< ... from the nearest of both exits
  std::size_t nearest[2] = {0, 0};    ///< floor voxels whose nearest exit is the entrance / the emergency exit
  std::size_t routesReached = 0;
  double meanRoute = 0, meanSmoothed = 0;
};

Census census(const NavigableSpaceResult& space, const DistanceFieldResult& one, const DistanceFieldResult& two,
              const std::vector<Route>& routes) {
  Census c;
  const GridGeometry& g = space.geometry;
  const double cell = g.voxelSize * g.voxelSize;
  const office::Box2& hole = office::officeFacts().elevatorHole;
  for (const Eigen::Vector3i& v : space.floor()) {
    const Eigen::Vector3d p = g.center(v);
    if (hole.contains(p.x(), p.y())) ++c.elevatorFloor;
    const int at = placeOf(g, v);
    if (at >= 3) c.stairArea[at - 3] += cell;
    else if (at >= 0) c.storeyArea[at] += cell;
    else c.otherArea += cell;
    if (at >= 0 && at < 3) {
      c.storeyMaxOne[at] = std::max(c.storeyMaxOne[at], one.at(v.x(), v.y(), v.z()));
      c.storeyMaxTwo[at] = std::max(c.storeyMaxTwo[at], two.at(v.x(), v.y(), v.z()));
    }
    const std::uint32_t i = two.space.find(v.x(), v.y(), v.z());
    if (i != ColumnRuns::npos && two.nearestExit[i] < 2) ++c.nearest[two.nearestExit[i]];
  }
  for (const Route& r : routes) {
    if (!r.reached) continue;
    ++c.routesReached;
    c.meanRoute += r.length;
    c.meanSmoothed += r.smoothedLength;
  }
  if (c.routesReached > 0) {
    c.meanRoute /= static_cast<double>(c.routesReached);
    c.meanSmoothed /= static_cast<double>(c.routesReached);
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// Pictures

const Rgb kWhite{255, 255, 255};
const Rgb kFloorGreen{88, 176, 72};
const Rgb kRejectedOrange{232, 150, 52};
const Rgb kEntranceBlue{31, 119, 180};
const Rgb kEmergencyRed{214, 39, 40};

/// Panels side by side (one row per inner vector), white between them and around.
Image compose(const std::vector<std::vector<const Image*>>& rows, int gap = 16) {
  int width = 0, height = gap;
  std::vector<int> rowHeights;
  for (const auto& row : rows) {
    int w = gap, h = 0;
    for (const Image* im : row) {
      w += im->width + gap;
      h = std::max(h, im->height);
    }
    width = std::max(width, w);
    rowHeights.push_back(h);
    height += h + gap;
  }
  Image out(width, height, kWhite);
  int y = gap;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int x = gap;
    for (const Image* im : rows[r]) {
      for (int j = 0; j < im->height; ++j) {
        std::copy(im->pixels.begin() + static_cast<std::ptrdiff_t>(j) * im->width,
                  im->pixels.begin() + static_cast<std::ptrdiff_t>(j + 1) * im->width,
                  out.pixels.begin() + static_cast<std::ptrdiff_t>(y + j) * width + x);
      }
      x += im->width + gap;
    }
    y += rowHeights[r] + gap;
  }
  return out;
}

/// The navigable layer and floor (1) and the rejected candidates and layers (2) as a label grid.
DenseGrid<std::uint32_t> navigableLabels(const NavigableSpaceResult& nav) {
  DenseGrid<std::uint32_t> out(nav.geometry, 0u);
  nav.rejected.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) out.at(x, y, z) = 2;
  });
  nav.space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) out.at(x, y, z) = 1;
  });
  return out;
}

/// The nearest exit (k + 1) of every voxel of the field's space.
DenseGrid<std::uint32_t> nearestExitLabels(const DistanceFieldResult& field) {
  DenseGrid<std::uint32_t> out(field.geometry, 0u);
  field.space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      const std::uint16_t e = field.nearestExit[run.first + static_cast<std::uint32_t>(z - run.z0)];
      if (e != kNoExit) out.at(x, y, z) = e + 1u;
    }
  });
  return out;
}

using RenderTask = std::function<Image()>;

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

  /// Horizontal cuts (plans) 1.2 m above each storey's floor. The colouring's grids are borrowed
  /// until the tasks have run.
  [[nodiscard]] std::vector<RenderTask> plans(const std::string& what, const VoxelColouring& colours,
                                              const Overlay& groundOverlay) const {
    std::vector<RenderTask> out;
    for (std::size_t s = 0; s < facts.storeys.size(); ++s) {
      PlanView v;
      v.pixelsPerMetre = 0.7 * panelWidth / model.geometry().extent().x();
      v.title = what + ", " + facts.storeys[s].name + " (plan cut at " + formatted("%.2f", cutOf(s)) + " m)";
      const double z = cutOf(s);
      const Overlay ov = s == 0 ? groundOverlay : Overlay{};
      const VoxelModel* m = &model;
      out.push_back([m, z, v, colours, ov] { return renderPlanCut(*m, ClassScheme::Model, z, v, colours, ov); });
    }
    return out;
  }

  /// The part of `all` that belongs to storey s's picture: markers and polyline pieces between the
  /// storey below's floor (+0.5 m) and this storey's cut, so routes of other storeys do not clutter it.
  [[nodiscard]] Overlay band(const Overlay& all, std::size_t s) const {
    return overlayBetweenHeights(all, s == 0 ? -std::numeric_limits<double>::infinity() : cutOf(s - 1) - 0.7, cutOf(s));
  }

  /// One oblique cut-away per storey (cut 1.2 m above its floor), all framed alike; `overlay(s)`
  /// gives storey s's overlay. The colouring's grids are borrowed until the tasks have run.
  [[nodiscard]] std::vector<RenderTask> storeys(const std::string& what, const VoxelColouring& colours,
                                                const std::function<Overlay(std::size_t)>& overlay) const {
    std::vector<RenderTask> out;
    for (std::size_t s = 0; s < facts.storeys.size(); ++s) {
      ObliqueView v = view();
      v.maxZ = cutOf(s);
      v.frameUncut = true;
      v.title = what + ", " + facts.storeys[s].name + " (cut at " + formatted("%.2f", v.maxZ) + " m)";
      const Overlay ov = overlay ? overlay(s) : Overlay{};
      const VoxelModel* m = &model;
      out.push_back([m, v, colours, ov] { return renderOblique(*m, ClassScheme::Model, v, colours, ov); });
    }
    return out;
  }
};

/// Overlays for storeys(): `ground` on the ground floor, nothing above.
std::function<Overlay(std::size_t)> onGround(const Overlay& ground) {
  return [ground](std::size_t s) { return s == 0 ? ground : Overlay{}; };
}

/// Runs the tasks on all cores (the renderers are single-threaded and share only read-only
/// inputs), results in task order; the first exception is rethrown after all have finished.
std::vector<Image> renderAll(const std::vector<RenderTask>& tasks) {
  std::vector<Image> out(tasks.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex errorMutex;
  const auto worker = [&] {
    for (std::size_t i = next++; i < tasks.size(); i = next++) {
      try {
        out[i] = tasks[i]();
      } catch (...) {
        const std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const std::size_t n = std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), tasks.size()));
  std::vector<std::thread> threads;
  for (std::size_t k = 1; k < n; ++k) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

/// Appends b to a.
void append(std::vector<RenderTask>& a, std::vector<RenderTask> b) {
  for (auto& t : b) a.push_back(std::move(t));
}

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

nlohmann::json checksOf(const Census& c, const NavigationOutcome& nav, const DistanceFieldResult& one) {
  nlohmann::json j;
  j["storey_area_m2"] = {c.storeyArea[0], c.storeyArea[1], c.storeyArea[2]};
  j["stair_area_m2"] = {c.stairArea[0], c.stairArea[1]};
  j["other_area_m2"] = c.otherArea;
  j["elevator_floor_voxels"] = c.elevatorFloor;
  j["components_kept"] = nav.summary["components_kept"];
  j["unreachable_voxels_one_exit"] = one.unreachable;
  j["unreachable_voxels_two_exits"] = nav.field->unreachable;
  j["max_distance_one_exit_m"] = one.maxDistance;
  j["max_distance_two_exits_m"] = nav.field->maxDistance;
  j["storey_max_distance_one_exit_m"] = {c.storeyMaxOne[0], c.storeyMaxOne[1], c.storeyMaxOne[2]};
  j["storey_max_distance_two_exits_m"] = {c.storeyMaxTwo[0], c.storeyMaxTwo[1], c.storeyMaxTwo[2]};
  j["nearest_exit_floor_voxels"] = {c.nearest[0], c.nearest[1]};
  j["routes"] = nav.routes.size();
  j["routes_reached"] = c.routesReached;
  std::vector<int> routeExits;
  for (const Route& r : nav.routes) routeExits.push_back(r.reached ? r.exit : -1);
  j["route_exits"] = routeExits;
  return j;
}

}  // namespace

void runOfficeDemo(Context& ctx, const OfficeDemoOptions& o) {
  ensureDirectory(o.outDir);
  auto out = [&](const std::string& name) { return (fs::path(o.outDir) / name).string(); };
  const office::OfficeFacts& facts = office::officeFacts();
  nlohmann::json steps = nlohmann::json::object();
  Stopwatch total;

  // 1. The plans, drawn by the dataset's generator, and the model built from them.
  Stopwatch sw;
  const std::vector<std::string> planFiles = office::writeOfficePlans(out("plans"));
  steps["draw_plans"] = sw.seconds();
  sw = Stopwatch();
  FloorplanBuilder builder;
  builder.setInputFile(out("plans/" + std::string(office::kConfigFile)), io::tryReadTextFile);
  builder.setImageReader(io::readGreyImage);
  if (o.downscale > 0) builder.setDownscale(o.downscale);
  VoxelModel model;
  builder.compute(model);
  steps["build"] = sw.seconds();
  const FloorplanBuildReport& built = builder.report();
  const GridGeometry& g = model.geometry();
  const std::size_t hard = model.count(kHard);
  ctx.say("built the office from " + std::to_string(planFiles.size() - 1) + " plan images: " + g.describe() + ", " +
          count(hard) + " hard voxels");
  sw = Stopwatch();
  io::writeModel(out("office.nrrd"), model, ClassScheme::Model, {{"voxnav_source", "datasets/office/office.json"}});
  steps["write_model"] = sw.seconds();

  // 2. Navigation: the paper's air layer, then the pedestrian; both exits in runNavigation, the
  //    main entrance alone in a second field on the same space.
  const std::vector<ExitPoint> exits = {
      {{facts.mainEntrance.point[0], facts.mainEntrance.point[1], facts.mainEntrance.point[2]}, facts.mainEntrance.name},
      {{facts.emergencyExit.point[0], facts.emergencyExit.point[1], facts.emergencyExit.point[2]}, facts.emergencyExit.name}};
  struct Variant {
    std::string key, title;
    NavigationOptions options;
    NavigationOutcome outcome;
    std::shared_ptr<DistanceFieldResult> one;
    Census census;
    double oneSeconds = 0;
  };
  std::vector<Variant> variants(2);
  variants[0].key = "paper";
  variants[0].title = "paper: 5-voxel air layer, no headroom test";
  variants[0].options.actor = airLayerActor(g.voxelSize);
  variants[0].options.mode = NavigableSpace::Mode::AirLayer;
  variants[0].options.pictures = false;  // its figures are Figs. 9 and 10 below
  variants[1].key = "pedestrian";
  variants[1].title = "pedestrian: 1.80 m, 0.20 m clearance, 0.25 m steps";
  variants[1].options.actor = Actor::pedestrian();
  variants[1].options.mode = NavigableSpace::Mode::Actor;
  variants[1].options.pictures = false;  // its routes are drawn below (one figure per variant is enough)
  for (Variant& v : variants) {
    v.options.exits = exits;
    v.options.randomSources = 20;
    v.options.seed = 1;
    v.options.prefix = v.key + "_";
    sw = Stopwatch();
    v.outcome = runNavigation(model, ClassScheme::Model, v.options, o.outDir);
    steps[v.key] = v.outcome.summary["seconds"];
    steps[v.key]["total"] = sw.seconds();
    sw = Stopwatch();
    v.one = fieldFrom(v.outcome.space, {exits[0]});
    v.oneSeconds = v.one->seconds;
    steps[v.key]["distance_field_one_exit"] = v.oneSeconds;
    v.census = census(*v.outcome.space, *v.one, *v.outcome.field, v.outcome.routes);
    ctx.say(v.key + ": navigable floor " + formatted("%.1f", v.outcome.space->floorArea()) + " m2, farthest " +
            formatted("%.1f", v.one->maxDistance) + " m from the entrance, " + formatted("%.1f", v.outcome.field->maxDistance) +
            " m from the nearest exit (" + formatted("%.1f", steps[v.key]["total"].get<double>()) + " s)");
  }
  const Variant& paper = variants[0];

  // 3. The figures, in three batches of panels rendered in parallel (each batch holds at most two
  //    dense colouring grids of 4 bytes per voxel): Fig. 8 (the building and cut-away models at
  //    three heights) and Fig. 9 (the paper's navigable layer); Fig. 10 (distances to the main
  //    entrance and to both exits); the nearest exit (plans) and the pedestrian's routes.
  sw = Stopwatch();
  const Pictures pics{model, facts};
  const Overlay markers = exitMarkers(*paper.outcome.field);
  Overlay entranceMarker = markers;
  entranceMarker.markers.resize(1);
  entranceMarker.markerLabels.resize(1);
  {
    const DenseGrid<std::uint32_t> labels = navigableLabels(*paper.outcome.space);
    VoxelColouring c;
    c.labels = &labels;
    c.labelColours = {{1, kFloorGreen}, {2, kRejectedOrange}};
    c.labelNames = {{1, "navigable layer (largest component)"}, {2, "other components"}};
    ObliqueView whole = pics.view();
    whole.title = "The office, " + std::to_string(g.dims.x()) + " x " + std::to_string(g.dims.y()) + " x " +
                  std::to_string(g.dims.z()) + " voxels of " + formatted("%.2f", g.voxelSize * 100) + " cm";
    std::vector<RenderTask> tasks = {[&model, whole] { return renderOblique(model, ClassScheme::Model, whole); }};
    append(tasks, pics.storeys("The office", {}, {}));
    append(tasks, pics.storeys("Navigable layer", c, onGround(markers)));
    const std::vector<Image> im = renderAll(tasks);
    io::writePng(out("office_fig8.png"), compose({{&im[0], &im[1]}, {&im[2], &im[3]}}));
    io::writePng(out("office_fig9.png"), compose({pointers(im, 4)}));
  }
  const float fieldMax = paper.one->maxDistance;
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
    std::vector<RenderTask> tasks = pics.storeys("Distance to the main entrance", c1, onGround(entranceMarker));
    append(tasks, pics.storeys("Distance to the nearest exit", c2, onGround(markers)));
    const std::vector<Image> im = renderAll(tasks);
    io::writePng(out("office_fig10.png"), compose({pointers(im, 0), pointers(im, 3)}));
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
    std::vector<RenderTask> tasks = pics.plans("Nearest exit", cn, unlabelled);
    append(tasks, pics.storeys("Pedestrian routes", cd, [&](std::size_t st) { return pics.band(routes, st); }));
    const std::vector<Image> im = renderAll(tasks);
    io::writePng(out("office_nearest_exit.png"), compose({pointers(im, 0)}));
    io::writePng(out("office_routes.png"), compose({pointers(im, 3)}));
  }
  steps["render"] = sw.seconds();
  ctx.say("rendered the figures (" + formatted("%.1f", steps["render"].get<double>()) + " s)");
  const std::vector<std::string> figures = {"office_fig8.png", "office_fig9.png", "office_fig10.png",
                                            "office_nearest_exit.png", "office_routes.png"};

  // 4. report.md.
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
         std::to_string(builder.config().downscale) + " |");
  r.line("| grid | " + g.describe() + " |");
  r.line("| extent | " + formatted("%.2f", g.extent().x()) + " x " + formatted("%.2f", g.extent().y()) + " x " + formatted("%.2f", g.extent().z()) + " m |");
  r.line("| hard voxels | " + count(hard) + " (" + formatted("%.1f", 100.0 * static_cast<double>(hard) / static_cast<double>(g.voxelCount())) +
         "% of " + count(g.voxelCount()) + ") |");
  r.line("| wall / slab / step columns | " + count(built.wallColumns) + " / " + count(built.slabColumns) + " / " +
         count(built.stepColumns) + " (summed over storeys and slabs) |");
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
  row("floor candidates", [](const Variant& v) { return count(v.outcome.space->candidates); });
  row("layer components (largest kept)", [](const Variant& v) { return count(v.outcome.space->components.size()); });
  row("navigable floor", [](const Variant& v) { return formatted("%.2f", v.outcome.space->floorArea()) + " m² (" + count(v.outcome.space->floorVoxels) + " voxels)"; });
  for (int s = 0; s < 3; ++s) {
    row("&nbsp;&nbsp;" + facts.storeys[static_cast<std::size_t>(s)].name, [s](const Variant& v) { return formatted("%.2f", v.census.storeyArea[s]) + " m²"; });
  }
  for (int k = 0; k < 2; ++k) {
    row("&nbsp;&nbsp;" + facts.stairs[static_cast<std::size_t>(k)].name + " (treads)", [k](const Variant& v) { return formatted("%.2f", v.census.stairArea[k]) + " m²"; });
  }
  row("&nbsp;&nbsp;elsewhere", [](const Variant& v) { return formatted("%.2f", v.census.otherArea) + " m²"; });
  row("navigable voxels (floor + layer)", [](const Variant& v) { return count(v.outcome.space->space.voxelCount()); });
  row("floor voxels in the elevator hole", [](const Variant& v) { return count(v.census.elevatorFloor); });
  row("farthest from the main entrance", [](const Variant& v) {
    return formatted("%.2f", v.one->maxDistance) + " m (storeys " + formatted("%.1f", v.census.storeyMaxOne[0]) + " / " +
           formatted("%.1f", v.census.storeyMaxOne[1]) + " / " + formatted("%.1f", v.census.storeyMaxOne[2]) + ")";
  });
  row("farthest from the nearest exit", [](const Variant& v) {
    return formatted("%.2f", v.outcome.field->maxDistance) + " m (storeys " + formatted("%.1f", v.census.storeyMaxTwo[0]) + " / " +
           formatted("%.1f", v.census.storeyMaxTwo[1]) + " / " + formatted("%.1f", v.census.storeyMaxTwo[2]) + ")";
  });
  row("unreachable navigable voxels", [](const Variant& v) { return count(v.outcome.field->unreachable); });
  row("floor nearest to entrance / emergency exit", [](const Variant& v) {
    const double n = static_cast<double>(v.census.nearest[0] + v.census.nearest[1]);
    return formatted("%.0f", 100.0 * static_cast<double>(v.census.nearest[0]) / n) + "% / " +
           formatted("%.0f", 100.0 * static_cast<double>(v.census.nearest[1]) / n) + "%";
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
  r.line("Time: " + formatted("%.1f", total.seconds()) + " s for everything up to this report (the pictures " +
         formatted("%.1f", steps["render"].get<double>()) + " s on " + std::to_string(std::thread::hardware_concurrency()) + " threads), peak memory " +
         formatted("%.0f", static_cast<double>(peakResidentBytes()) / 1048576.0) + " MB.");
  r.write(out("report.md"));

  // 5. Summary.
  nlohmann::json checks;
  for (const Variant& v : variants) checks[v.key] = checksOf(v.census, v.outcome, *v.one);
  nlohmann::json pictures = figures;
  ctx.summary["dataset"] = "office";
  ctx.summary["output_dir"] = o.outDir;
  ctx.summary["dims"] = {g.dims.x(), g.dims.y(), g.dims.z()};
  ctx.summary["voxel_size"] = g.voxelSize;
  ctx.summary["downscale"] = builder.config().downscale;
  ctx.summary["hard_voxels"] = hard;
  ctx.summary["exits"] = nlohmann::json::array();
  for (std::size_t e = 0; e < exits.size(); ++e) {
    const Eigen::Vector3i& ev = paper.outcome.field->exitVoxels[e];
    ctx.summary["exits"].push_back({{"name", exits[e].name},
                                   {"point", {exits[e].position.x(), exits[e].position.y(), exits[e].position.z()}},
                                   {"paper_voxel", {ev.x(), ev.y(), ev.z()}}});
  }
  ctx.summary["checks"] = checks;
  ctx.summary["navigation"] = {{"paper", variants[0].outcome.summary}, {"pedestrian", variants[1].outcome.summary}};
  ctx.summary["pictures"] = pictures;
  ctx.summary["seconds"] = steps;
  ctx.summary["seconds"]["total"] = total.seconds();
  ctx.summary["peak_memory_bytes"] = peakResidentBytes();
  ctx.say("wrote the plans, the model, both navigations, " + std::to_string(pictures.size()) + " pictures and report.md to " +
          o.outDir + " in " + formatted("%.1f", total.seconds()) + " s");
}

}  // namespace voxnav::cli

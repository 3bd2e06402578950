/// \file cmd_demo.cpp
/// \brief `voxnav demo [-o DIR]`: the main job on the embedded apartment, with pictures and a
///        report. Each later capability (navigation, scanning, carving) adds its steps here.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <voxnav/builders/box_script.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/voxel_surface.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/mesh_export.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/stations.h>
#include <voxnav/pipeline/scene.h>
#include <voxnav/render/render.h>
#include <voxnav/simulation/voxel_scene.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "cli_validators.h"
#include "json_summary.h"
#include "simulation_job.h"
#include "demo_carving.h"
#include "demo_office.h"
#include "view_page.h"
#include "embedded_datasets.h"
#include "navigation_job.h"

namespace voxnav::cli {
namespace {

/// Scan points on the demo's page: every k-th return of the seven scans, about 2 MB of the .glb.
constexpr std::size_t kDemoViewScanPoints = 120000;

/// What the demo knows about a dataset beyond its script.
struct Storey {
  std::string name;
  double floorZ;  ///< top of the floor slab (m)
};
struct DemoDataset {
  std::string name;
  std::string script;  ///< path relative to datasets/
  std::vector<Storey> storeys;
  std::vector<ExitPoint> exits;  ///< datasets/<name>/README.md documents them
  std::string stations;          ///< scanner stations CSV, relative to datasets/
};

DemoDataset apartment() {
  return {"apartment", "apartment/apartment.boxes", {{"ground floor", 0.10}, {"upper floor", 2.50}},
          {{{10.125, 5.125, 0.10}, "entrance"}}, "apartment/stations.csv"};
}

struct DemoOptions {
  std::string outDir = "out/demo";
  /// Angular step of the demo scanner (degrees). At 0.2 degrees the beams meet the floors of the
  /// apartment's rooms closer than one 5 cm voxel apart, so a carved floor has no unobserved holes
  /// (at the preset's 0.5 degrees the far floor is a sieve, and unknown voxels block).
  double scanStep = 0.2;
  bool plan = true;  ///< section 4's planned stations beside the hand-placed ones
};

/// The built model (the demo's step 1).
struct BuiltModel {
  BoxProgram program;
  std::size_t clipped = 0;  ///< boxes clipped at the grid's edge
  VoxelModel model;
  std::size_t hard = 0;
};

/// Evaluates and rasterises the dataset's embedded box script.
BuiltModel buildModel(const DemoDataset& ds) {
  const std::optional<std::string> script = embeddedFile(ds.script);
  if (!script) throw std::logic_error("demo: dataset " + ds.script + " is not embedded");
  BuiltModel b;
  b.program = evaluateBoxScript(*script, ds.script, [](const std::string& p) { return embeddedFile(p); });
  b.model = rasterizeBoxes(b.program, &b.clipped);
  b.hard = b.model.count(kHard);
  return b;
}

/// The report's model section.
void reportModel(MarkdownReport& report, const DemoDataset& ds, const BuiltModel& built, const std::vector<std::string>& pictures,
                 const nlohmann::json& steps) {
  const GridGeometry& g = built.model.geometry();
  const BoxProgram& program = built.program;
  const std::size_t hard = built.hard, clipped = built.clipped;
  report.line("## The model");
  report.line();
  report.line("| | |");
  report.line("|---|---|");
  report.line("| source | `datasets/" + ds.script + "` (" + std::to_string(program.operations.size()) + " boxes) |");
  report.line("| grid | " + g.describe() + " |");
  report.line("| extent | " + formatted("%.2f", g.extent().x()) + " x " + formatted("%.2f", g.extent().y()) + " x " +
              formatted("%.2f", g.extent().z()) + " m |");
  report.line("| hard voxels | " + std::to_string(hard) + " (" + formatted("%.1f", 100.0 * static_cast<double>(hard) / static_cast<double>(g.voxelCount())) + "% of the grid) |");
  report.line("| boxes clipped at the grid's edge | " + std::to_string(clipped) + " |");
  report.line("| build time | " + formatted("%.3f", steps["build"].get<double>()) + " s |");
  report.line();
  for (const auto& p : pictures) report.line("![" + p + "](" + p + ")");
  report.line();
  report.line("Files: `" + ds.name + ".nrrd` (the model, opens in 3D Slicer / ParaView), `" + ds.name +
              "_hard.pcd` (hard-voxel centres), `" + ds.name + "_surface.ply` (voxel surface mesh for MeshLab, "
              "CloudCompare, Blender).");
  report.line();
}

/// The pictures of the model: the whole, a cut-away and a plan cut per storey, the height map.
/// Writes them into outDir and returns their names.
std::vector<std::string> writeModelPictures(const VoxelModel& model, const DemoDataset& ds, const std::string& outDir) {
  auto out = [&](const std::string& name) { return (std::filesystem::path(outDir) / name).string(); };
  const GridGeometry& g = model.geometry();
  ObliqueView view;
  view.title = "The " + ds.name + " (" + std::to_string(g.dims.x()) + " x " + std::to_string(g.dims.y()) + " x " +
               std::to_string(g.dims.z()) + " voxels of " + formatted("%.0f", g.voxelSize * 100) + " cm)";
  io::writePng(out(ds.name + ".png"), renderOblique(model, ClassScheme::Model, view));
  std::vector<std::string> pictures = {ds.name + ".png"};
  for (std::size_t s = 0; s < ds.storeys.size(); ++s) {
    const Storey& st = ds.storeys[s];
    ObliqueView cut = view;
    cut.maxZ = st.floorZ + 1.2;
    cut.title = "The " + ds.name + ", " + st.name + " (cut at " + formatted("%.2f", cut.maxZ) + " m)";
    const std::string name = ds.name + "_storey" + std::to_string(s) + ".png";
    io::writePng(out(name), renderOblique(model, ClassScheme::Model, cut));
    PlanView plan;
    plan.title = st.name + ": horizontal cut at " + formatted("%.2f", st.floorZ + 1.2) + " m";
    const std::string planName = ds.name + "_plan" + std::to_string(s) + ".png";
    io::writePng(out(planName), renderPlanCut(model, ClassScheme::Model, st.floorZ + 1.2, plan));
    pictures.push_back(name);
    pictures.push_back(planName);
  }
  PlanView top;
  top.maxZ = ds.storeys.back().floorZ + 2.1;  // below the roof, so the upper floor shows
  top.title = "Height map below " + formatted("%.2f", top.maxZ) + " m (top-down, highest hard voxel)";
  io::writePng(out(ds.name + "_height.png"), renderHeightMap(model, ClassScheme::Model, top));
  pictures.push_back(ds.name + "_height.png");
  return pictures;
}

/// The report's navigation section.
void reportNavigation(MarkdownReport& report, const DemoDataset& ds, const GridGeometry& g, const NavigationOutcome& navOut) {
  const nlohmann::json& ns = navOut.summary;
  const NavigableSpaceResult& space = *navOut.space;
  report.line("## Navigation (section 3 of the paper)");
  report.line();
  report.line("Actor: the paper's pedestrian, 1.80 m high, 0.20 m clearance, steps up to 0.25 m, a 0.30 m layer. At " +
              formatted("%.0f", g.voxelSize * 100) + " cm its kernel is a " + std::to_string(space.kernel.stick) +
              "-voxel stick under a cylinder " + std::to_string(space.kernel.cylinderHeight) + " voxels high and " +
              std::to_string(2 * space.kernel.reach() + 1) + " voxels across (" + std::to_string(space.kernel.taps()) +
              " taps), and a " + std::to_string(space.kernel.layer) + "-voxel layer.");
  report.line();
  report.line("| | |");
  report.line("|---|---|");
  report.line("| floor candidates | " + std::to_string(space.candidates) + " voxels |");
  report.line("| layer components | " + std::to_string(space.components.size()) + " found, the largest kept (" +
              std::to_string(space.components.empty() ? 0 : space.components[0].layerVoxels) + " layer voxels) |");
  report.line("| navigable floor | " + formatted("%.2f", space.floorArea()) + " m² (" + std::to_string(space.floorVoxels) + " voxels) |");
  for (const auto& s : space.storeys()) {
    report.line("| &nbsp;&nbsp;" + (std::isfinite(s.floorZ) ? "at z = " + formatted("%.2f", s.floorZ) + " m" : std::string("other levels (stairs)")) +
                " | " + formatted("%.2f", s.area) + " m² |");
  }
  report.line("| exit | " + ds.exits[0].name + " at (" + formatted("%.3f", ds.exits[0].position.x()) + ", " +
              formatted("%.3f", ds.exits[0].position.y()) + ", " + formatted("%.3f", ds.exits[0].position.z()) + ") |");
  report.line("| farthest navigable voxel from the exit | " + formatted("%.2f", navOut.field->maxDistance) + " m (chamfer <3,4,5>) |");
  report.line("| time: navigable space / distance field / 20 routes | " + formatted("%.3f", ns["seconds"]["navigable_space"].get<double>()) +
              " s / " + formatted("%.3f", ns["seconds"]["distance_field"].get<double>()) + " s / " +
              formatted("%.3f", ns["seconds"]["routes"].get<double>()) + " s |");
  report.line();
  report.line("Routes from 20 random navigable floor voxels (seed 1): the descent through the field and its");
  report.line("line-of-sight smoothed version.");
  report.line();
  report.line("| route | from (m) | field distance (m) | descent length (m) | smoothed length (m) |");
  report.line("|---|---|---|---|---|");
  for (std::size_t k = 0; k < navOut.routes.size(); ++k) {
    const Route& r = navOut.routes[k];
    report.line("| " + std::to_string(k) + " | (" + formatted("%.2f", r.from.x()) + ", " + formatted("%.2f", r.from.y()) + ", " +
                formatted("%.2f", r.from.z()) + ") | " + formatted("%.2f", r.fieldDistance) + " | " + formatted("%.2f", r.length) + " | " +
                formatted("%.2f", r.smoothedLength) + " |");
  }
  report.line();
  for (const auto& p : navOut.pictures) report.line("![" + p + "](" + p + ")");
  report.line();
}

/// The demo scanner at an angular step of `step` degrees (elevation 90 to -60).
ScannerModel demoScanner(double step) {
  ScannerModel scanner = ScannerModel::demo();
  if (step != scanner.azimuthStepDeg) {
    scanner.name = "demo at " + formatted("%g", step) + " deg";
    scanner.azimuthStepDeg = step;
    scanner.elevationStepDeg = step;
    scanner.columns = static_cast<int>(std::lround(360.0 / step));
    scanner.rows = static_cast<int>(std::floor(150.0 / step + 1e-9)) + 1;  // 90 down to -60
  }
  return scanner;
}

/// The report's scan simulation section.
void reportSimulation(MarkdownReport& report, const DemoDataset& ds, const ScannerModel& scanner, const SimulationOutcome& simOut,
                      const std::string& scanDir) {
  const nlohmann::json& sim = simOut.summary;
  report.line("## Scan simulation (section 4 of the paper)");
  report.line();
  report.line("The seven stations of `datasets/" + ds.stations + "`, scanned in the voxel model: a beam stops where it");
  report.line("enters the first hard voxel (an exact voxel traversal), as the paper's simulation does. Scanner `" +
              scanner.name + "`: " + std::to_string(scanner.columns) + " x " + std::to_string(scanner.rows) + " beams (" +
              formatted("%.1f", scanner.azimuthStepDeg) + " deg steps, elevation " + formatted("%.0f", scanner.elevationMaxDeg) +
              " to " + formatted("%.0f", sim["scanner"]["elevation_min_deg"].get<double>()) + " deg), " +
              formatted("%.1f", scanner.minRange) + "-" + formatted("%.0f", scanner.maxRange) + " m, no noise.");
  report.line();
  report.line("| station | position (m) | returns | of the beams | time (s) | rays/s |");
  report.line("|---|---|---|---|---|---|");
  for (const auto& st : sim["stations"]) {
    const auto& p = st["position_m"];
    const double beams = st["beams"].get<double>();
    report.line("| " + st["name"].get<std::string>() + " | (" + formatted("%.2f", p[0].get<double>()) + ", " +
                formatted("%.2f", p[1].get<double>()) + ", " + formatted("%.2f", p[2].get<double>()) + ") | " +
                std::to_string(st["returns"].get<std::size_t>()) + " | " +
                formatted("%.1f", 100.0 * st["returns"].get<double>() / beams) + "% | " + formatted("%.3f", st["simulate_s"].get<double>()) +
                " | " + formatted("%.1f", st["rays_per_second"].get<double>() / 1e6) + " M |");
  }
  report.line("| **all** | | **" + std::to_string(sim["returns"].get<std::size_t>()) + "** | " +
              formatted("%.1f", 100.0 * sim["returns"].get<double>() / sim["beams"].get<double>()) + "% of " +
              std::to_string(sim["beams"].get<std::size_t>()) + " | " + formatted("%.3f", sim["seconds"]["simulate"].get<double>()) +
              " | " + formatted("%.1f", sim["rays_per_second"].get<double>() / 1e6) + " M |");
  report.line();
  report.line("Writing the clouds and range images took " + formatted("%.2f", sim["seconds"]["write"].get<double>()) +
              " s, the pictures " + formatted("%.2f", sim["seconds"]["render"].get<double>()) + " s.");
  report.line("Beams without a return leave the building through a window, a door or the open balcony and meet");
  report.line("nothing within " + formatted("%.0f", scanner.maxRange) + " m; they are NaN points in the organised clouds and 0 in the range PNGs.");
  report.line();
  report.line("Range images (Fig. 3 of the paper), seen from the station: azimuth grows to the left.");
  report.line();
  std::vector<std::string> scanPictures;
  for (const auto& p : simOut.pictures) {
    const std::string rel = scanDir + "/" + p;
    if (p.find("_range_colour.png") != std::string::npos) {
      report.line("![" + p + "](" + rel + ")");
    } else {
      scanPictures.push_back(rel);
    }
  }
  report.line();
  report.line("Point clouds (Fig. 4 of the paper): one scan, coloured by range, and the seven combined, coloured by");
  report.line("station; the ceilings are cut away.");
  report.line();
  for (const auto& p : scanPictures) report.line("![" + p + "](" + p + ")");
  report.line();
  report.line("Files in `" + scanDir + "/`: per station `<name>.pcd` (organised: WIDTH " + std::to_string(scanner.columns) +
              " x HEIGHT " + std::to_string(scanner.rows) + ", NaN where no return, VIEWPOINT = the station pose), "
              "`<name>_range.png` (16-bit, millimetres), `<name>_range_colour.png`; `merged.pcd` (all returns).");
  report.line();
}

void runDemo(Context& ctx, const DemoOptions& o) {
  namespace fs = std::filesystem;
  ensureDirectory(o.outDir);
  const DemoDataset ds = apartment();
  auto out = [&](const std::string& name) { return (fs::path(o.outDir) / name).string(); };
  nlohmann::json steps = nlohmann::json::object();
  MarkdownReport report;
  report.line("# voxnav demo: the " + ds.name);
  report.line();
  report.line("Generated by `voxnav demo`. Every figure below was measured in this run.");
  report.line();

  // 1. Build the model from the embedded box script.
  Stopwatch sw;
  const BuiltModel built = buildModel(ds);
  const VoxelModel& model = built.model;
  steps["build"] = sw.seconds();
  const GridGeometry& g = model.geometry();
  ctx.say("built the " + ds.name + ": " + g.describe() + ", " + std::to_string(built.hard) + " hard voxels");

  sw = Stopwatch();
  io::writeModel(out(ds.name + ".nrrd"), model, ClassScheme::Model, {{"voxnav_source", ds.script}});
  io::writeVoxelCloud(out(ds.name + "_hard.pcd"), model, kHard);
  io::writeMeshPly(out(ds.name + "_surface.ply"), voxelSurfaceMesh(model, kHard));
  steps["write_model_cloud_mesh"] = sw.seconds();

  // 2. Pictures: the whole model, a cut-away per storey, plan cuts and the height map.
  sw = Stopwatch();
  std::vector<std::string> pictures = writeModelPictures(model, ds, o.outDir);
  steps["render"] = sw.seconds();
  reportModel(report, ds, built, pictures, steps);

  // 3. Navigation (the paper's section 3): navigable space, distances from the exits, 20 routes.
  NavigationOptions nav;
  nav.exits = ds.exits;
  nav.randomSources = 20;
  nav.seed = 1;
  nav.prefix = "nav_";
  nav.modelPath = out(ds.name + ".nrrd");
  const NavigationOutcome navOut = runNavigation(model, ClassScheme::Model, nav, o.outDir);
  const nlohmann::json& ns = navOut.summary;
  steps["navigation"] = ns["seconds"];
  reportNavigation(report, ds, g, navOut);
  pictures.insert(pictures.end(), navOut.pictures.begin(), navOut.pictures.end());

  // 4. Scan simulation (the paper's section 4): the seven stations, the demo scanner, the voxels.
  const std::optional<std::string> stationsText = embeddedFile(ds.stations);
  if (!stationsText) throw std::logic_error("demo: dataset " + ds.stations + " is not embedded");
  const std::vector<Station> stations = io::parseStations(*stationsText, "datasets/" + ds.stations);
  const ScannerModel scanner = demoScanner(o.scanStep);
  const auto scene = std::make_shared<VoxelScene>(std::make_shared<const VoxelModel>(model.clone()), ClassScheme::Model);
  SimulationOptions so;
  so.merged = true;      // the demo's report lists merged.pcd and the 16-bit range images
  so.rangePng16 = true;
  so.rangeTiff = true;
  so.keepScans = true;  // carved below
  const std::string scanDir = "scans";
  const SimulationOutcome simOut =
      runSimulation(scene, Eigen::AlignedBox3d(g.minCorner(), g.maxCorner()), stations, scanner, so, out(scanDir));
  const nlohmann::json& sim = simOut.summary;
  steps["simulation"] = sim["seconds"];
  for (const auto& p : simOut.pictures) pictures.push_back(scanDir + "/" + p);
  ctx.say("simulated " + std::to_string(stations.size()) + " scans: " + std::to_string(sim["returns"].get<std::size_t>()) +
          " returns of " + std::to_string(sim["beams"].get<std::size_t>()) + " beams, " +
          formatted("%.1f", sim["rays_per_second"].get<double>() / 1e6) + " M rays/s");
  reportSimulation(report, ds, scanner, simOut, scanDir);

  // 5. Carving the scans, navigation on the carved model, the comparison and the stations study.
  sw = Stopwatch();
  CarvingDemoInputs carvingIn;
  carvingIn.truth = &model;
  carvingIn.scans = &simOut.scans;
  carvingIn.truthNavigation = &navOut;
  carvingIn.navigation = nav;
  for (const Storey& st : ds.storeys) carvingIn.storeyFloorZ.push_back(st.floorZ);
  carvingIn.scanner = scanner;
  nlohmann::json carving = runCarvingDemo(ctx, report, carvingIn, o.outDir, pictures);
  steps["carving_section"] = sw.seconds();
  if (o.plan) {
    sw = Stopwatch();
    carving["planned"] = runPlannedDemo(ctx, report, carvingIn, o.outDir, pictures);
    steps["planned_section"] = sw.seconds();
  }
  // 6. The interactive page (voxnav view): the navigation with the stations and their scans.
  sw = Stopwatch();
  const bool page = threeJsInstalled();
  if (!page) ctx.warn("no view/ page: three.js is not installed (apt install libjs-three)");
  if (page) {
    Scene view = pipeline::navigationScene(model, ClassScheme::Model, navOut.field.get(), navOut.routes);
    pipeline::addStations(view, stations);
    std::vector<ScanCloud> clouds;
    for (const ScanResult& scan : simOut.scans) clouds.push_back(scanCloudFrom(scan));
    std::vector<const ScanCloud*> cloudPtrs;
    for (const ScanCloud& c : clouds) cloudPtrs.push_back(&c);
    pipeline::addScanPoints(view, cloudPtrs, kDemoViewScanPoints);
    const ViewNavigation viewNav = viewNavigation(*navOut.field, nav.snap);
    (void)writeViewPage(out("view"), "apartment: distance to the exit, routes, the seven stations and their scans", view, &viewNav);
  }
  steps["view"] = sw.seconds();
  if (page) {
    report.line("## In 3D");
    report.line();
    report.line("Open `view/index.html` in a browser (no server needed): turn the model, cut it at a height, toggle the floor, "
                "routes, stations and scans, and click the floor for its distance and route (docs/viewing.md).");
    report.line();
  }
  report.write(out("report.md"));

  ctx.say("wrote " + std::to_string(pictures.size()) + " pictures, the model, cloud, mesh, scans and report.md to " +
          o.outDir);
  ctx.summary["dataset"] = ds.name;
  ctx.summary["grid"] = gridJson(g);
  ctx.summary["hard_voxels"] = built.hard;
  ctx.summary["boxes"] = built.program.operations.size();
  addOutput(ctx.summary, out(ds.name + ".nrrd"), FileKind::Model);
  addOutput(ctx.summary, out(ds.name + "_hard.pcd"), FileKind::PointCloud);
  addOutput(ctx.summary, out(ds.name + "_surface.ply"), FileKind::SurfaceMesh);
  addOutputs(ctx.summary, o.outDir, navOut.files);
  addOutputs(ctx.summary, out(scanDir), simOut.files);
  addOutputs(ctx.summary, carving["outputs"]);
  carving.erase("outputs");
  if (carving.contains("planned")) {
    addOutputs(ctx.summary, carving["planned"]["outputs"]);
    carving["planned"].erase("outputs");
  }
  addOutputs(ctx.summary, o.outDir, pictures);
  addOutput(ctx.summary, out("report.md"), FileKind::Report);
  if (page) {
    addOutput(ctx.summary, out("view/index.html"), FileKind::Page);
    addOutput(ctx.summary, out("view/scene.glb"), FileKind::Scene);
  }
  ctx.summary["navigation"] = ns;
  ctx.summary["simulation"] = sim;
  ctx.summary["carving"] = carving;
  // One level of steps (the nested jobs keep their own "seconds").
  for (const auto& [step, value] : steps.items()) {
    setSeconds(ctx.summary, step, value.is_number() ? value.get<double>() : secondsSum(value));
  }
}

}  // namespace

Command addDemoCommand(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* c = app.add_subcommand(
      "demo", "The main job on the embedded apartment: build, navigate, route, simulate 7 scans, carve them, navigate the carved model, compare; pictures and report.md");
  c->add_option("-o,--output", o->outDir, "Directory for the results")->capture_default_str();
  c->add_option("--scan-step", o->scanStep, "apartment: the simulated scanner's angular step (degrees; elevation 90 to -60)")
      ->check(CLI::Range(0.05, 5.0))
      ->capture_default_str();
  c->add_flag("!--no-plan", o->plan, "apartment: skip the stations planned for the scanner beside the seven hand-placed ones");
  // --dataset office: the floor plan case (demo_office.cpp, datasets/office/README.md).
  auto dataset = std::make_shared<std::string>("apartment");
  auto downscale = std::make_shared<int>(0);
  c->add_option("--dataset", *dataset, "apartment (box script, scans) or office (floor plans, the paper's Figs. 7-10)")
      ->check(CLI::IsMember({"apartment", "office"}))
      ->capture_default_str();
  c->add_option("--downscale", *downscale,
                "office only: image pixels per voxel (default: the plans' 3 = 4.57 cm voxels; 6 = 9.14 cm, a quick run)")
      ->check(positiveNumber());
  return {c, [o, dataset, downscale](Context& ctx) {
            if (*dataset == "office") return runOfficeDemo(ctx, {o->outDir, *downscale});
            if (*downscale != 0) throw std::invalid_argument("demo: --downscale applies to --dataset office only");
            runDemo(ctx, *o);
          }};
}

}  // namespace voxnav::cli

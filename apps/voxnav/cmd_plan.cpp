/// \file cmd_plan.cpp
/// \brief `voxnav plan MODEL [scanner options] [options] -o DIR`: where to put the scanner (issue
///        11). Candidates on the navigable floor (or from a stations CSV), what each sees with the
///        scanner that will scan, a greedy set cover with a registration constraint improved by
///        reverse-delete and swaps; stations.csv (what `voxnav simulate --stations` reads), a plan
///        picture per storey, coverage.png and plan.json; then (unless --no-verify) the stations
///        simulated, carved and compared with the model (pipeline::evaluateStations).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <voxnav/core/errors.h>
#include <voxnav/core/format.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/pipeline/station_evaluation.h>
#include <voxnav/planning/candidates.h>
#include <voxnav/planning/station_planner.h>
#include <voxnav/planning/visibility.h>
#include <voxnav/render/chart.h>
#include <voxnav/render/colouring.h>
#include <voxnav/render/plan.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

#include <optional>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "json_summary.h"
#include "plan_job.h"
#include "scanner_options.h"

namespace voxnav::cli {
namespace {

namespace fs = std::filesystem;



nlohmann::json scannerJson(const ScannerModel& s) {
  return {{"name", s.name},
          {"columns", s.columns},
          {"rows", s.rows},
          {"azimuth_step_deg", s.azimuthStepDeg},
          {"elevation_max_deg", s.elevationMaxDeg},
          {"elevation_min_deg", s.elevationMaxDeg - (s.rows - 1) * s.elevationStepDeg},
          {"elevation_step_deg", s.elevationStepDeg},
          {"min_range_m", s.minRange},
          {"max_range_m", s.maxRange}};
}

/// Station k's colour (k >= 1): hues a golden angle apart at fixed saturation and value, so that
/// neighbours in the order differ and no station is grey (the palette's tenth colour is grey and it
/// repeats after ten).
Rgb stationColour(std::uint32_t k) {
  const double h = std::fmod(0.61803398875 * static_cast<double>(k), 1.0) * 6.0;
  const double s = 0.70, v = 0.92;
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i) {
    case 0: r = v; g = t; b = p; break;
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    default: r = v; g = p; b = q; break;
  }
  auto c = [](double x) { return static_cast<std::uint8_t>(std::lround(255.0 * x)); };
  return Rgb{c(r), c(g), c(b)};
}

/// The plan of one storey: the floor coloured by the station that first covers it, stations as
/// numbered markers in the chosen order.
Image storeyPicture(const VoxelModel& model, const PlanTargets& targets, const Visibility& vis, const StationPlan& plan,
                    const std::vector<Station>& stations, std::size_t storey, double scannerHeight) {
  std::vector<std::uint8_t> coverable(targets.floorCells, 0);
  for (const auto& seen : vis.seen) {
    for (std::uint32_t x : seen) {
      if (x < targets.floorCells) coverable[x] = 1;
    }
  }
  const std::size_t K = plan.stations.size();
  const std::uint32_t notCovered = static_cast<std::uint32_t>(K + 1), unseen = static_cast<std::uint32_t>(K + 2);
  DenseGrid<std::uint32_t> labels(model.geometry(), 0);
  for (std::size_t c = 0; c < targets.floorCells; ++c) {
    const std::int32_t f = plan.firstCover[c];
    const std::uint32_t l = f >= 0 ? static_cast<std::uint32_t>(f + 1) : coverable[c] ? notCovered : unseen;
    for (std::uint32_t k = targets.voxelStart[c]; k < targets.voxelStart[c + 1]; ++k) labels.at(targets.voxel[k]) = l;
  }
  VoxelColouring colours;
  colours.labels = &labels;
  for (std::uint32_t k = 1; k <= K; ++k) colours.labelColours[k] = stationColour(k);
  colours.labelColours[notCovered] = Rgb{185, 185, 185};
  colours.labelColours[unseen] = Rgb{120, 30, 30};
  colours.labelNames[notCovered] = "floor seen by a candidate, not by the plan";
  colours.labelNames[unseen] = "floor no candidate sees";
  const double z0 = targets.storeyZ[storey];
  const double z1 = storey + 1 < targets.storeyZ.size() ? targets.storeyZ[storey + 1] : INFINITY;
  Overlay overlay;
  for (std::size_t k = 0; k < K; ++k) {
    const Eigen::Vector3d p = stations[plan.stations[k].candidate].pose.position;
    const double floorZ = p.z() - scannerHeight;
    if (floorZ < z0 - 0.3 || floorZ >= z1 - 0.3) continue;
    overlay.markers.push_back(p);
    overlay.markerLabels.push_back(std::to_string(k + 1));
    overlay.markerColours.push_back(stationColour(static_cast<std::uint32_t>(k + 1)));
  }
  PlanView view;
  view.maxZ = z0 + 1.2;
  view.title = "Planned stations, storey " + std::to_string(storey) + " (floor at " + formatted("%.2f", z0) +
               " m): floor coloured by the first station that sees it";
  return renderHeightMap(model, ClassScheme::Model, view, colours, overlay);
}

/// How the plan's scans are carved and compared with the model: the completion by carving and the
/// verification judge a plan alike.
pipeline::StationEvaluationSettings evaluationSettings(const PlanArgs& a) {
  pipeline::StationEvaluationSettings es;
  es.threads = a.threads;
  if (a.strict) es.stationPrior = es.floorInference = es.airInference = false;
  if (a.keep == "seed") es.keepAt = parseVec3(a.seedPoint, "--seed-point");
  return es;
}

/// The simulator of the plan's scans: `scanner` in `scene`.
void setUpSimulator(ScanSimulator& sim, const std::shared_ptr<VoxelScene>& scene, const ScannerModel& scanner, int threads) {
  sim.setScene(scene);
  sim.setScanner(scanner);
  sim.setThreads(threads);
}

ScanCloud simulatedScan(const ScanSimulator& sim, const Station& station) {
  ScanResult r;
  sim.simulate(station, r);
  return scanCloudFrom(r);
}

}  // namespace

Actor actorFrom(const PlanArgs& a) { return actorFrom(a.actor); }

PlanOutcome makePlan(const std::shared_ptr<const VoxelModel>& model, const PlanArgs& a, const ScannerModel& scanner,
                     const std::string& modelName) {
  Stopwatch total;
  const GridGeometry& g = model->geometry();
  const Actor actor = actorFrom(a);
  // Where the survey starts, read before minutes of visibility (a bad --start fails at once).
  std::optional<Eigen::Vector3d> start;
  if (!a.start.empty()) start = parseVec3(a.start, "--start");
  else if (a.keep == "seed" && !a.seedPoint.empty()) start = parseVec3(a.seedPoint, "--seed-point");
  PlanOutcome o;
  // 1. The navigable floor.
  Stopwatch sw;
  NavigableSpace nav;
  nav.setInputGrid(*model);
  nav.setActor(actor);
  if (a.keep == "seed") {
    if (a.seedPoint.empty()) throw std::invalid_argument("--keep seed needs --seed-point X,Y,Z");
    nav.keepContaining(parseVec3(a.seedPoint, "--seed-point"));
  } else if (a.keep == "all") {
    nav.keepAllAbove(a.minArea);
  }
  auto& space = o.space;
  space = std::make_shared<NavigableSpaceResult>();
  nav.compute(*space);
  if (space->floorVoxels == 0) throw InputError(modelName, "the model has no navigable floor for the " + actor.name);
  PlanTargets& targets = o.targets;
  TargetOptions to;
  to.cellSize = a.cellSize;
  to.surfaceStride = a.surfaceStride;
  to.doorHalfWidth = a.doorHalfWidth;
  buildTargets(*model, *space, to, targets);
  o.navSeconds = sw.seconds();

  // 2. Candidates.
  sw = Stopwatch();
  std::vector<Station>& candidates = o.candidates;
  nlohmann::json& candJson = o.candidatesJson;
  if (!a.candidatesFile.empty()) {
    candidates = io::readStations(a.candidatesFile);
    for (const Station& st : candidates) {
      const Eigen::Vector3i v = g.voxelOf(st.pose.position);
      if (g.contains(v) && model->at(v) != kAir) {
        throw InputError(a.candidatesFile, "candidate '" + st.name + "' lies inside a hard voxel of " + modelName);
      }
    }
    candJson = {{"file", a.candidatesFile}, {"count", candidates.size()}};
  } else {
    CandidateGenerator gen;
    gen.setInputModel(*model);
    gen.setInputSpace(*space);
    if (a.candidates > 0) {
      gen.setCount(a.candidates);
    } else {
      gen.setSpacing(std::isfinite(a.spacing) ? a.spacing : 0.5);
    }
    gen.setScannerHeight(a.scannerHeight);
    gen.setClearance(std::isfinite(a.clearance) ? a.clearance : actor.clearance + 0.1);
    gen.setClearanceFrom(actor.maxStep);  // a tripod stands on a stair tread; the next one does not block it
    CandidateSet cs;
    gen.compute(cs);
    candidates = cs.stations;
    candJson = {{"count", candidates.size()},
                {"spacing_m", cs.spacing},
                {"lattice_points", cs.latticePoints},
                {"floor_spots", cs.floorSpots},
                {"dropped_headroom", cs.droppedHeadroom},
                {"dropped_clearance", cs.droppedClearance},
                {"scanner_height_m", gen.options().scannerHeight},
                {"clearance_m", gen.options().clearance},
                {"clearance_from_m", gen.options().clearanceFrom}};
  }
  if (candidates.empty()) {
    throw InputError(a.candidatesFile.empty() ? modelName : a.candidatesFile,
                     "no candidate station (the navigable floor leaves none at this spacing, height and clearance)");
  }
  o.candSeconds = sw.seconds();
  o.summary = (std::to_string(candidates.size()) + " candidates, " + withThousandsSeparators(targets.floorCells) + " floor cells in " +
          std::to_string(targets.zones.size()) + " zones, " + withThousandsSeparators(targets.surfaces()) + " surface targets");

  // 3. Visibility and 4. selection.
  auto& scene = o.scene;
  scene = std::make_shared<VoxelScene>(model, ClassScheme::Model);
  VisibilityAnalysis va;
  va.setScene(*scene);
  va.setInputTargets(targets);
  va.setInputCandidates(candidates);
  va.setScanner(scanner);
  va.setIncidenceLimit(a.incidence);
  // How sparse a floor sampling still counts. Strict carving recovers only floor sampled at least
  // once per voxel. With floor inference every gap up to the predicted spacing is closed, so the
  // bound is the actor's: a hole narrower than its step is one it steps over, so sampling every
  // maxStep shows every hole that matters to it.
  va.setMaxFloorSpacing(std::isfinite(a.floorSpacing) ? a.floorSpacing : a.strict ? 0.0 : actorFrom(a).maxStep);
  va.setThreads(a.threads);
  Visibility& vis = o.vis;
  va.compute(vis);
  StationPlanner planner;
  planner.setInputTargets(targets);
  planner.setInputVisibility(vis);
  planner.setFloorTarget(a.floorTarget);
  planner.setSurfaceTarget(a.surfaceTarget);
  planner.setOverlap(a.overlap);
  planner.setMaxStations(a.maxStations);
  planner.setImprove(!a.noImprove);
  if (start) planner.setStartNear(*start);
  StationPlan& plan = o.plan;
  planner.compute(plan);
  if (plan.coverableFloor == 0) {
    throw InputError(modelName, "no candidate sees any navigable floor with this scanner (range, blind cone, incidence and "
                              "floor spacing limits): nothing to plan");
  }
  if (plan.stations.empty()) throw InputError(modelName, "the plan has no station: no admissible candidate sees anything");

  auto addStation = [&](std::size_t candidate) {
    Station st = candidates[candidate];
    const std::size_t k = o.chosen.size();
    st.name = (k + 1 < 10 ? "p0" : "p") + std::to_string(k + 1);
    o.chosen.push_back(st);
  };
  for (const PlannedStation& ps : plan.stations) addStation(ps.candidate);
  o.planSeconds = total.seconds();  // the cover; the completion reports its own seconds

  // 5. The completion by carving: what the cover counts (floor cells seen) is not all carving needs
  // (the air of the actor's kernel observed, every tread of a flight): while the cover's stations,
  // simulated and carved, recover less navigable floor than the floor target, the candidates that
  // most raise it are added (pipeline::completeByCarving, docs/planning.md).
  if (!a.noCarvedCompletion) {
    ScanSimulator sim;
    setUpSimulator(sim, scene, scanner, a.threads);
    pipeline::CarvedCompletionSettings cs;
    cs.targetIoU = a.floorTarget;
    cs.trials = a.completionTrials;
    cs.maxAdded = a.maxStations > 0 ? std::min(a.completionMax, a.maxStations - std::min(a.maxStations, o.chosen.size()))
                                    : a.completionMax;
    std::vector<Eigen::Vector3d> positions;
    for (const Station& st : candidates) positions.push_back(st.pose.position);
    const std::vector<Station> cover = o.chosen;
    o.completion = pipeline::completeByCarving(
        *model, cover.size(), [&](std::size_t k) { return simulatedScan(sim, cover[k]); }, positions,
        [&](std::size_t c) { return simulatedScan(sim, candidates[c]); }, evaluationSettings(a), cs);
    for (const std::size_t c : o.completion.added) addStation(c);
  }
  return o;
}

namespace {

void runPlan(Context& ctx, const PlanArgs& a) {
  const ScannerModel scanner = scannerFrom(a.scanner);
  const Actor actor = actorFrom(a);
  if (a.threads < 0) throw std::invalid_argument("--threads must be >= 0");
  if (!a.candidatesFile.empty() && (std::isfinite(a.spacing) || a.candidates > 0)) {
    throw std::invalid_argument("--candidates-file excludes --spacing and --candidates");
  }
  if (std::isfinite(a.spacing) && a.candidates > 0) throw std::invalid_argument("--spacing and --candidates exclude each other");
  ensureDirectory(a.outDir);  // before the model is read and the stations planned
  Stopwatch total;
  io::ModelFile file = io::readModel(a.model);
  if (file.scheme != ClassScheme::Model) {
    throw InputError(a.model, "plan needs a hand-made (air/hard) model, not a carved one");
  }
  auto model = std::make_shared<const VoxelModel>(std::move(file.grid));
  const GridGeometry& g = model->geometry();
  ensureDirectory(a.outDir);
  auto out = [&](const std::string& name) { return (fs::path(a.outDir) / name).string(); };
  for (const char* name : {"stations.csv", "coverage.png", "plan.json"}) {
    io::refuseToOverwriteInput(out(name), {a.model, a.candidatesFile});
  }

  std::optional<StepProgress> step(std::in_place, ctx, "planning the stations");
  const PlanOutcome po = makePlan(model, a, scanner, a.model);
  step.reset();
  ctx.say(po.summary);
  const auto& space = po.space;
  const PlanTargets& targets = po.targets;
  const std::vector<Station>& candidates = po.candidates;
  const nlohmann::json& candJson = po.candidatesJson;
  const auto& scene = po.scene;
  const Visibility& vis = po.vis;
  const StationPlan& plan = po.plan;
  const double navSeconds = po.navSeconds, candSeconds = po.candSeconds, planSeconds = po.planSeconds;
  // Outputs: stations.csv, plan pictures, JSON.
  const std::vector<Station>& chosen = po.chosen;
  io::writeTextFile(out("stations.csv"), "# voxnav plan of " + a.model + ": stations in the order chosen\n" + io::formatStations(chosen));
  std::vector<std::string> files{"stations.csv"};
  const double cell = g.voxelSize * g.voxelSize;
  for (std::size_t k = 0; k < targets.storeyZ.size(); ++k) {
    const std::string name = "plan_storey" + std::to_string(k) + ".png";
    io::refuseToOverwriteInput(out(name), {a.model, a.candidatesFile});
    io::writePng(out(name), storeyPicture(*model, targets, vis, plan, candidates, k, a.candidatesFile.empty() ? a.scannerHeight : 1.5));
    files.push_back(name);
  }

  nlohmann::json& s = ctx.summary;
  addInput(s, a.model, FileKind::Model);
  addInput(s, a.candidatesFile, FileKind::Stations);
  s["grid"] = gridJson(g);
  s["scanner"] = scannerJson(scanner);
  s["actor"] = actor.name;
  s["navigable_floor_m2"] = space->floorArea();
  s["candidates"] = candJson;
  nlohmann::json zones = nlohmann::json::array();
  for (std::size_t z = 0; z < targets.zones.size(); ++z) {
    const PlanZone& pz = targets.zones[z];
    const ZoneCoverage& zc = plan.zones[z];
    zones.push_back({{"name", pz.name},
                     {"kind", pz.kind == PlanZone::Kind::Storey ? "storey" : pz.kind == PlanZone::Kind::Stairs ? "stairs" : "room"},
                     {"area_m2", pz.area},
                     {"cells", zc.cells},
                     {"coverable_cells", zc.coverable},
                     {"covered_cells", zc.covered},
                     {"covered_fraction_of_coverable", zc.fraction()},
                     {"target_met", zc.met}});
  }
  s["zones"] = zones;
  s["targets"] = {{"floor_cells", targets.floorCells},
                  {"surfaces", targets.surfaces()},
                  {"coverable_floor_cells", plan.coverableFloor},
                  {"coverable_surfaces", plan.coverableSurfaces}};
  s["visibility"] = {{"tests", vis.tests},
                     {"rays", vis.rays},
                     {"incidence_limit_deg", a.incidence},
                     {"max_floor_spacing_m", vis.maxFloorSpacing}};
  s["selection"] = {{"floor_target", a.floorTarget},
                    {"surface_target", a.surfaceTarget},
                    {"overlap", a.overlap},
                    {"greedy_stations", plan.greedyStations},
                    {"after_reverse_delete", plan.afterReverseDelete},
                    {"after_swaps", plan.afterSwaps},
                    {"swaps", plan.swaps},
                    {"targets_met", plan.met},
                    {"unmet", plan.unmet}};
  nlohmann::json st = nlohmann::json::array();
  for (std::size_t k = 0; k < plan.stations.size(); ++k) {
    const PlannedStation& ps = plan.stations[k];
    std::size_t newVoxels = 0;
    for (std::size_t c = 0; c < targets.floorCells; ++c) {
      if (plan.firstCover[c] == static_cast<std::int32_t>(k)) newVoxels += targets.cellVoxels[c];
    }
    const Eigen::Vector3d p = chosen[k].pose.position;
    st.push_back({{"name", chosen[k].name},
                  {"candidate", candidates[ps.candidate].name},
                  {"position_m", pointJson(p)},
                  {"new_floor_cells", ps.newFloorCells},
                  {"new_floor_m2", static_cast<double>(newVoxels) * cell},
                  {"new_surfaces", ps.newSurfaces},
                  {"overlap", ps.overlap},
                  {"floor_coverage", ps.floorCoverage},
                  {"surface_coverage", ps.surfaceCoverage}});
  }
  s["stations"] = st;
  s["seconds"] = {{"navigable_space_and_targets", navSeconds}, {"candidates", candSeconds}, {"visibility", vis.seconds},
                  {"selection", plan.seconds}, {"planning_total", planSeconds}};
  ctx.say("visibility: " + withThousandsSeparators(vis.rays) + " rays in " + formatted("%.2f", vis.seconds) + " s; selection " +
          formatted("%.2f", plan.seconds) + " s: greedy " + std::to_string(plan.greedyStations) + ", reverse-delete " +
          std::to_string(plan.afterReverseDelete) + ", swaps " + std::to_string(plan.afterSwaps) + " stations");
  for (std::size_t k = 0; k < plan.stations.size(); ++k) {
    const PlannedStation& ps = plan.stations[k];
    const Eigen::Vector3d p = chosen[k].pose.position;
    ctx.say("  " + chosen[k].name + " (" + formatted("%.2f", p.x()) + ", " + formatted("%.2f", p.y()) + ", " +
            formatted("%.2f", p.z()) + "): +" + std::to_string(ps.newFloorCells) + " floor cells, +" +
            std::to_string(ps.newSurfaces) + " surfaces, overlap " + formatted("%.2f", ps.overlap) + "; floor " +
            formatted("%.3f", ps.floorCoverage) + ", surfaces " + formatted("%.3f", ps.surfaceCoverage));
  }
  ctx.say(plan.met ? "every zone and the surfaces reach their targets"
                   : "targets missed: " + std::to_string(plan.unmet.size()) + " (" + plan.unmet.front() + (plan.unmet.size() > 1 ? ", ..." : "") + ")");
  const pipeline::CarvedCompletion& cc = po.completion;
  if (!a.noCarvedCompletion) {
    nlohmann::json added = nlohmann::json::array();
    for (std::size_t k = 0; k < cc.added.size(); ++k) {
      const Station& stn = chosen[plan.stations.size() + k];
      added.push_back({{"name", stn.name}, {"candidate", candidates[cc.added[k]].name},
                       {"position_m", pointJson(stn.pose.position)}, {"floor_iou", cc.iou[k]}});
      ctx.say("  " + stn.name + " (" + formatted("%.2f", stn.pose.position.x()) + ", " + formatted("%.2f", stn.pose.position.y()) +
              ", " + formatted("%.2f", stn.pose.position.z()) + "): added by carving, floor IoU " + formatted("%.3f", cc.iou[k]));
    }
    s["carved_completion"] = {{"floor_iou_before", cc.iouBefore}, {"floor_iou_after", cc.iouAfter}, {"added", added},
                              {"trials", cc.trials}, {"seconds", cc.seconds}};
    ctx.say("completion by carving: floor IoU " + formatted("%.3f", cc.iouBefore) + " -> " + formatted("%.3f", cc.iouAfter) +
            " with " + std::to_string(cc.added.size()) + " more stations (" + std::to_string(cc.trials) + " candidates tried, " +
            formatted("%.1f", cc.seconds) + " s)");
  }

  // 5. Verification: the planned stations simulated, carved, compared (pipeline::evaluateStations).
  LineChart chart;
  chart.title = "Coverage against the number of planned stations";
  chart.xLabel = "stations";
  chart.yLabel = "fraction";
  ChartSeries floorCov{"planned floor coverage (of coverable)", {}, {}, Rgb{31, 119, 180}, true};
  ChartSeries surfCov{"planned surface coverage", {}, {}, Rgb{148, 103, 189}, true};
  for (std::size_t k = 0; k < plan.stations.size(); ++k) {
    floorCov.x.push_back(static_cast<double>(k + 1));
    floorCov.y.push_back(plan.stations[k].floorCoverage);
    surfCov.x.push_back(static_cast<double>(k + 1));
    surfCov.y.push_back(plan.stations[k].surfaceCoverage);
  }
  chart.series = {floorCov, surfCov};
  if (!a.noVerify) {
    const StepProgress verifying(ctx, "verifying the plan: simulating, carving and comparing its stations");
    Stopwatch sw;
    ScanSimulator sim;
    setUpSimulator(sim, scene, scanner, a.threads);
    const pipeline::StationEvaluationSettings es = evaluationSettings(a);
    const pipeline::StationEvaluation ev = pipeline::evaluateStations(
        *model, chosen.size(), [&](std::size_t k) { return simulatedScan(sim, chosen[k]); }, es);
    nlohmann::json rows = nlohmann::json::array();
    ChartSeries iou{"floor IoU after carving", {}, {}, Rgb{214, 39, 40}, false};
    ChartSeries prec{"floor precision", {}, {}, Rgb{44, 160, 44}, false};
    ChartSeries rec{"floor recall", {}, {}, Rgb{255, 127, 14}, false};
    ChartSeries iouAll{"floor IoU, all components >= 1 m2", {}, {}, Rgb{140, 86, 75}, false};
    ChartSeries area{"recovered navigable floor / the model's (area)", {}, {}, Rgb{23, 190, 207}, true};
    ctx.say("verification (simulated, carved, compared with the model; kept: the " +
            std::string(es.keepAt ? "component at the seed" : "largest component") + "):");
    for (const pipeline::StationEvaluationRow& r : ev.rows) {
      rows.push_back({{"stations", r.stations},
                      {"floor_iou", r.floors.iou()},
                      {"floor_precision", r.floors.precision()},
                      {"floor_recall", r.floors.recall()},
                      {"navigable_floor_m2", r.floorArea},
                      {"truth_navigable_floor_m2", r.truthFloorArea},
                      {"all_components", {{"floor_iou", r.allFloors.iou()},
                                          {"floor_precision", r.allFloors.precision()},
                                          {"floor_recall", r.allFloors.recall()},
                                          {"navigable_floor_m2", r.allFloorArea}}},
                      {"surface_observed", r.surfaceObserved}});
      iou.x.push_back(static_cast<double>(r.stations));
      iou.y.push_back(r.floors.iou());
      prec.x.push_back(static_cast<double>(r.stations));
      prec.y.push_back(r.floors.precision());
      rec.x.push_back(static_cast<double>(r.stations));
      rec.y.push_back(r.floors.recall());
      iouAll.x.push_back(static_cast<double>(r.stations));
      iouAll.y.push_back(r.allFloors.iou());
      area.x.push_back(static_cast<double>(r.stations));
      area.y.push_back(r.truthFloorArea > 0.0 ? r.floorArea / r.truthFloorArea : 0.0);
      ctx.say("  " + std::to_string(r.stations) + " stations: floor IoU " + formatted("%.3f", r.floors.iou()) + ", precision " +
              formatted("%.3f", r.floors.precision()) + ", recall " + formatted("%.3f", r.floors.recall()) + ", " +
              formatted("%.2f", r.floorArea) + " of " + formatted("%.2f", r.truthFloorArea) + " m2 navigable; all components: IoU " +
              formatted("%.3f", r.allFloors.iou()) + ", " + formatted("%.2f", r.allFloorArea) + " m2");
    }
    chart.series.push_back(iou);
    chart.series.push_back(prec);
    chart.series.push_back(rec);
    chart.series.push_back(iouAll);
    chart.series.push_back(area);
    s["verification"] = {{"rows", rows},
                         {"carving", "ThreeClassCarver, misses carved to the maximum range, the model's grid"}};
    setSeconds(s, "verification", sw.seconds());
  }
  io::writePng(out("coverage.png"), renderLineChart(chart));
  files.push_back("coverage.png");
  files.push_back("plan.json");
  addOutputs(s, a.outDir, files);
  s["seconds"]["total"] = total.seconds();
  io::writeTextFile(out("plan.json"), s.dump(2) + "\n");
  ctx.say("wrote " + std::to_string(files.size()) + " files to " + a.outDir);
}

}  // namespace

Command addPlanCommand(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* c = app.add_subcommand(
      "plan", "Scanner stations for a model: candidates, visibility with the scanner, greedy set cover with "
              "registration overlap; then the plan simulated, carved and compared (issue 11)");
  c->add_option("model", a->model, "The model to plan for (.nrrd, air/hard)")->required();
  c->add_option("-o,--output", a->outDir, "Output directory (created when missing)")->required();
  addScannerOptions(*c, a->scanner);
  c->add_option("--spacing", a->spacing, "Candidate lattice spacing (m; default 0.5 when --candidates is not given)");
  c->add_option("--candidates", a->candidates, "Target number of candidates (the spacing derived from the floor area)");
  c->add_option("--candidates-file", a->candidatesFile, "Candidate stations from a stations CSV instead of a lattice");
  c->add_option("--scanner-height", a->scannerHeight, "Scanner above the floor (m)")->capture_default_str();
  c->add_option("--clearance", a->clearance,
                "Free horizontal radius around a candidate's tripod (m; default: the actor's clearance + 0.1)");
  c->add_option("--incidence-limit", a->incidence, "Targets seen at a larger incidence angle do not count (degrees)")
      ->capture_default_str();
  c->add_option("--floor-spacing", a->floorSpacing,
                "Floor seen with a sparser beam spacing than this does not count (m; 0: the voxel size; default: "
                "the actor's step height, or with --strict the voxel size)");
  c->add_option("--floor-target", a->floorTarget, "Per zone, the fraction of its coverable floor to cover")->capture_default_str();
  c->add_option("--surface-target", a->surfaceTarget, "The fraction of the coverable surfaces to cover")->capture_default_str();
  c->add_option("--overlap", a->overlap,
                "Registration: each station after the first sees at least this fraction of its surfaces among those "
                "seen before")
      ->capture_default_str();
  c->add_option("--max-stations", a->maxStations, "At most this many stations (0: no limit)")->capture_default_str();
  c->add_option("--cell-size", a->cellSize, "Floor target cells (m)")->capture_default_str();
  c->add_option("--surface-stride", a->surfaceStride, "One surface target per stride^3 voxels")->capture_default_str();
  c->add_option("--door-half-width", a->doorHalfWidth, "Rooms: the floor eroded by this much (m) falls apart at doors")
      ->capture_default_str();
  c->add_flag("--no-improve", a->noImprove, "Keep the greedy choice (no reverse-delete, no swaps)");
  c->add_flag("--no-verify", a->noVerify, "Skip simulating, carving and comparing the planned stations");
  c->add_flag("--no-carved-completion", a->noCarvedCompletion,
              "Keep the cover's stations only: do not add, while their carved navigable floor falls short of "
              "--floor-target, the candidates whose simulated scans raise it most (docs/planning.md)");
  c->add_option("--completion-trials", a->completionTrials,
                "Completion by carving: candidates carved and compared per added station (the best ranked)")
      ->capture_default_str();
  c->add_option("--completion-max", a->completionMax, "Completion by carving: stations added at most")
      ->capture_default_str();
  c->add_flag("--strict", a->strict,
              "Verify with the paper's strict rule (observed floor only, unknown blocks) instead of the evidence the "
              "stations leave (station prior, floor and air inference; docs/carving.md)");
  addActorOptions(*c, a->actor, "--actor-clearance");
  c->add_option("--keep", a->keep, "Layer components planned for: largest, seed (the one at --seed-point) or all (above --min-area)")
      ->check(CLI::IsMember({"largest", "seed", "all"}))
      ->capture_default_str();
  c->add_option("--seed-point", a->seedPoint, "With --keep seed: X,Y,Z (m) in the component to keep");
  c->add_option("--start", a->start,
                "X,Y,Z (m) where the survey starts: the stations are ordered from one that sees the floor nearest it "
                "(default: --seed-point with --keep seed, else the station that adds the most)");
  c->add_option("--min-area", a->minArea, "With --keep all: smallest floor area kept (m^2)")->capture_default_str();
  c->add_option("--threads", a->threads, "Threads (0: all cores)")->capture_default_str();
  return {c, [a](Context& ctx) { runPlan(ctx, *a); }};
}

}  // namespace voxnav::cli

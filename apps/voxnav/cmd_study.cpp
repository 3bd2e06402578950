/// \file cmd_study.cpp
/// \brief `voxnav study [MODEL] --exit X,Y,Z [--stations CSV] -o DIR`: the scanning study the paper
///        suggests ("design and evaluate different scanning strategies and station setups"): for
///        each scanner (by default the demo scanner at 0.2 degrees with its -60 degree blind cone and
///        with a full dome), planned stations (voxnav plan) against hand-placed ones and against
///        random stations of the planned count, each simulated, carved with the evidence, navigated
///        and compared with the model: coverage, floor IoU at the exit, storeys joined, routable
///        sources, stations needed for IoU 0.9 and 0.95. Without MODEL: the embedded apartment,
///        its exit and its seven hand-placed stations.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include <voxnav/builders/box_script.h>
#include <voxnav/core/errors.h>
#include <voxnav/core/format.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/routes.h>
#include <voxnav/pipeline/carving_study.h>
#include <voxnav/pipeline/station_evaluation.h>
#include <voxnav/render/chart.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/simulation/scan_simulator.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "embedded_datasets.h"
#include "plan_job.h"
#include "scanner_options.h"

namespace voxnav::cli {
namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  std::string model, outDir, stations, exit;
  std::vector<double> lowest{-60.0, -89.9};  ///< scanners: the lowest beam elevation of each
  double step = 0.2;                          ///< their angular step (degrees)
  std::size_t draws = 3, sources = 20;
  std::uint64_t seed = 1;
  int threads = 0;
};

/// One station set of the study, measured.
struct SetResult {
  std::string name;
  std::size_t stations = 0;
  double surfaceObserved = 0.0;
  FloorAgreement floors;  ///< at the exit, after all stations
  bool storeysJoined = false;
  std::size_t routable = 0;
  std::size_t forIou90 = 0, forIou95 = 0;  ///< first station count with IoU >= 0.9 / 0.95 (0: never)
  std::vector<double> iou;                 ///< after 1, 2, ... stations
  double seconds = 0.0;
};

/// Simulates, carves (with the evidence), navigates and compares one station set.
SetResult measure(const std::string& name, const std::vector<Station>& stations, const std::shared_ptr<const VoxelModel>& model,
                  const VoxelScene& scene, const ScannerModel& scanner, const Eigen::Vector3d& exit,
                  const std::vector<Eigen::Vector3d>& sources, const std::vector<double>& storeyZ, int threads) {
  Stopwatch sw;
  SetResult r;
  r.name = name;
  r.stations = stations.size();
  ScanSimulator sim;
  sim.setScene(scene);
  sim.setScanner(scanner);
  sim.setThreads(threads);
  pipeline::StationEvaluationSettings es;
  es.keepAt = exit;
  es.threads = threads;
  const pipeline::StationEvaluation ev = pipeline::evaluateStations(*model, stations.size(), [&](std::size_t k) {
    ScanResult s;
    sim.simulate(stations[k], s);
    return scanCloudFrom(s);
  }, es);
  for (const pipeline::StationEvaluationRow& row : ev.rows) {
    r.iou.push_back(row.floors.iou());
    if (r.forIou90 == 0 && row.floors.iou() >= 0.9) r.forIou90 = row.stations;
    if (r.forIou95 == 0 && row.floors.iou() >= 0.95) r.forIou95 = row.stations;
  }
  if (!ev.rows.empty()) {
    r.floors = ev.rows.back().floors;
    r.surfaceObserved = ev.rows.back().surfaceObserved;
  }
  // Routes from the sources to the exit, and whether the component at the exit holds every storey.
  const VoxelModel& carved = ev.completed.model.empty() ? ev.carved.model : ev.completed.model;
  NavigableSpace ns;
  ns.setInputGrid(carved, ClassScheme::Carved);
  ns.keepContaining(exit);
  auto space = std::make_shared<NavigableSpaceResult>();
  try {
    ns.compute(*space);
  } catch (const std::invalid_argument&) {
    r.seconds = sw.seconds();
    return r;  // nothing navigable at the exit
  }
  const double s = space->geometry.voxelSize;
  r.storeysJoined = true;
  for (const double z : storeyZ) {
    std::size_t at = 0;
    for (const StoreyArea& sa : space->storeys(0.0)) at += std::isfinite(sa.floorZ) && std::abs(sa.floorZ - z) < 1.5 * s ? sa.voxels : 0;
    r.storeysJoined = r.storeysJoined && at > 0;
  }
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(exit, "exit");
  auto field = std::make_shared<DistanceFieldResult>();
  try {
    df.compute(*field);
    RoutePlanner rp;
    rp.setInputField(field);
    for (const Route& route : rp.routes(sources)) r.routable += route.reached ? 1 : 0;
  } catch (const std::invalid_argument&) {
  }
  r.seconds = sw.seconds();
  return r;
}

std::string countOrNever(std::size_t n) { return n == 0 ? std::string("not reached") : std::to_string(n); }

void runStudy(Context& ctx, const StudyArgs& a) {
  Stopwatch total;
  // The model, its exit and the hand-placed stations.
  std::shared_ptr<const VoxelModel> model;
  std::vector<Station> hand;
  Eigen::Vector3d exit;
  std::string modelName = a.model;
  if (a.model.empty()) {
    modelName = "datasets/apartment/apartment.boxes";
    const std::optional<std::string> script = embeddedFile("apartment/apartment.boxes");
    const std::optional<std::string> stationsText = embeddedFile("apartment/stations.csv");
    if (!script || !stationsText) throw std::logic_error("study: the apartment is not embedded");
    const BoxProgram program = evaluateBoxScript(*script, "apartment/apartment.boxes", [](const std::string& p) { return embeddedFile(p); });
    model = std::make_shared<const VoxelModel>(rasterizeBoxes(program));
    hand = io::parseStations(*stationsText, "datasets/apartment/stations.csv");
    exit = a.exit.empty() ? Eigen::Vector3d(10.125, 5.125, 0.10) : parseVec3(a.exit, "--exit");  // datasets/apartment/README.md
  } else {
    io::ModelFile file = io::readModel(a.model);
    if (file.scheme != ClassScheme::Model) throw InputError(a.model, "study needs a hand-made (air/hard) model");
    model = std::make_shared<const VoxelModel>(std::move(file.grid));
    if (a.exit.empty()) throw std::invalid_argument("--exit X,Y,Z is needed with a model file");
    exit = parseVec3(a.exit, "--exit");
    if (!a.stations.empty()) hand = io::readStations(a.stations);
  }
  ensureDirectory(a.outDir);
  auto out = [&](const std::string& name) { return (fs::path(a.outDir) / name).string(); };
  for (const char* f : {"study.md", "study.json"}) io::refuseToOverwriteInput(out(f), {a.model, a.stations});

  MarkdownReport report;
  report.line("# Scanner placement study: " + modelName);
  report.line();
  report.line("Generated by `voxnav study`. For each scanner: the stations `voxnav plan` chooses, " +
              (hand.empty() ? std::string() : std::to_string(hand.size()) + " hand-placed stations, ") + std::to_string(a.draws) +
              " draws of random stations (as many as planned, from the planner's candidates: on the navigable floor, clear of "
              "walls, at the scanner height), each simulated in the model, carved with the evidence the stations leave "
              "(docs/carving.md) and compared with the model. IoU: navigable floor at the exit against the model's. Storeys "
              "joined: the component at the exit holds floor on every storey. Routable: of " +
              std::to_string(a.sources) + " random sources on the model's floor, those with a route to the exit.");
  report.line();
  nlohmann::json js = nlohmann::json::array();
  for (const double lowest : a.lowest) {
    ScannerArgs sa;
    sa.scanner = "demo";
    sa.hRes = a.step;
    sa.vRes = a.step;
    sa.elevationMin = lowest;
    const ScannerModel scanner = scannerFrom(sa);
    PlanArgs pa;
    pa.scanner = sa;
    pa.threads = a.threads;
    pa.keep = "seed";
    pa.seedPoint = formatted("%.6f", exit.x()) + "," + formatted("%.6f", exit.y()) + "," + formatted("%.6f", exit.z());
    const PlanOutcome po = makePlan(model, pa, scanner, modelName);
    const std::size_t n = po.chosen.size();
    ctx.say("scanner lowest beam " + formatted("%.1f", lowest) + " deg: " + std::to_string(n) + " planned stations (" +
            formatted("%.2f", po.planSeconds) + " s)");
    // Truth storeys and the route sources.
    std::vector<double> storeyZ;
    for (const StoreyArea& st : po.space->storeys()) {
      if (std::isfinite(st.floorZ)) storeyZ.push_back(st.floorZ);
    }
    std::vector<Eigen::Vector3d> sources;
    {
      DistanceField df;
      df.setInputSpace(po.space);
      df.addExit(exit, "exit");
      DistanceFieldResult f;
      df.compute(f);
      sources = randomRouteSources(f, a.sources, a.seed);
    }
    std::vector<SetResult> sets;
    sets.push_back(measure("planned", po.chosen, model, *po.scene, scanner, exit, sources, storeyZ, a.threads));
    if (!hand.empty()) {
      sets.push_back(measure("hand-placed", hand, model, *po.scene, scanner, exit, sources, storeyZ, a.threads));
      if (hand.size() < n) {
        const std::vector<Station> prefix(po.chosen.begin(), po.chosen.begin() + static_cast<std::ptrdiff_t>(hand.size()));
        sets.push_back(measure("planned, first " + std::to_string(hand.size()), prefix, model, *po.scene, scanner, exit, sources,
                               storeyZ, a.threads));
      }
    }
    std::mt19937_64 rng(a.seed);
    for (std::size_t d = 0; d < a.draws; ++d) {
      std::vector<std::size_t> idx(po.candidates.size());
      for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
      std::shuffle(idx.begin(), idx.end(), rng);
      std::vector<Station> random;
      for (std::size_t i = 0; i < std::min(n, idx.size()); ++i) {
        Station st = po.candidates[idx[i]];
        st.name = "r" + std::to_string(i + 1);
        random.push_back(st);
      }
      sets.push_back(measure("random " + std::to_string(d + 1), random, model, *po.scene, scanner, exit, sources, storeyZ, a.threads));
    }
    for (const SetResult& r : sets) ctx.say("  " + r.name + ": " + std::to_string(r.stations) + " stations, IoU " + formatted("%.3f", r.floors.iou()));

    // Report.
    report.line("## Scanner: " + scanner.name + ", elevation 90 to " + formatted("%.1f", lowest) + " deg (blind cone " +
                formatted("%.1f", 90.0 + lowest) + " deg)");
    report.line();
    report.line("| stations | count | surface observed | floor IoU at the exit | precision | storeys joined | routable (of " +
                std::to_string(sources.size()) + ") | stations for IoU 0.9 | for IoU 0.95 |");
    report.line("|---|---|---|---|---|---|---|---|---|");
    nlohmann::json jsets = nlohmann::json::array();
    for (const SetResult& r : sets) {
      report.line("| " + r.name + " | " + std::to_string(r.stations) + " | " + formatted("%.1f", 100.0 * r.surfaceObserved) + "% | " +
                  formatted("%.3f", r.floors.iou()) + " | " + formatted("%.4f", r.floors.precision()) + " | " +
                  (r.storeysJoined ? "yes" : "no") + " | " + std::to_string(r.routable) + " | " + countOrNever(r.forIou90) + " | " +
                  countOrNever(r.forIou95) + " |");
      jsets.push_back({{"name", r.name},
                       {"stations", r.stations},
                       {"surface_observed", r.surfaceObserved},
                       {"floor_iou", r.floors.iou()},
                       {"floor_precision", r.floors.precision()},
                       {"floor_recall", r.floors.recall()},
                       {"storeys_joined", r.storeysJoined},
                       {"routable_sources", r.routable},
                       {"stations_for_iou_0_9", r.forIou90},
                       {"stations_for_iou_0_95", r.forIou95},
                       {"iou_by_station_count", r.iou},
                       {"seconds", r.seconds}});
    }
    report.line();
    // IoU against the station count, every set.
    LineChart chart;
    chart.title = "Floor IoU at the exit against the number of stations (lowest beam " + formatted("%.1f", lowest) + " deg)";
    chart.xLabel = "stations";
    chart.yLabel = "floor IoU";
    const Rgb palette[] = {{214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {148, 103, 189}, {140, 86, 75}, {127, 127, 127}, {188, 189, 34}};
    for (std::size_t k = 0; k < sets.size(); ++k) {
      ChartSeries cs{sets[k].name, {}, {}, palette[k % 7], false};
      for (std::size_t i = 0; i < sets[k].iou.size(); ++i) {
        cs.x.push_back(static_cast<double>(i + 1));
        cs.y.push_back(sets[k].iou[i]);
      }
      chart.series.push_back(cs);
    }
    const std::string png = "study_iou_" + formatted("%.0f", -lowest) + ".png";
    io::writePng(out(png), renderLineChart(chart));
    report.line("![" + png + "](" + png + ")");
    report.line();
    js.push_back({{"scanner", scanner.name},
                  {"lowest_elevation_deg", lowest},
                  {"planned_stations", n},
                  {"planning_seconds", po.planSeconds},
                  {"candidates", po.candidates.size()},
                  {"sets", jsets}});
  }
  report.line("Command: `" + std::string("voxnav study") + (a.model.empty() ? "" : " " + a.model) + " -o " + a.outDir + "`; " +
              formatted("%.0f", total.seconds()) + " s.");
  report.write(out("study.md"));
  io::writeTextFile(out("study.json"), nlohmann::json({{"model", modelName}, {"scanners", js}}).dump(2) + "\n");
  ctx.summary = {{"model", modelName}, {"scanners", js}, {"output_dir", a.outDir}, {"seconds", total.seconds()}};
  ctx.say("wrote study.md, study.json and the IoU charts to " + a.outDir);
}

}  // namespace

Command addStudyCommand(CLI::App& app) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App* c = app.add_subcommand(
      "study", "Scanner placement study: planned stations against hand-placed and random ones, simulated, carved, "
               "navigated and compared (without MODEL: the embedded apartment and its seven stations)");
  c->add_option("model", a->model, "A hand-made model (.nrrd, air/hard); default: the embedded apartment")->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->outDir, "Output directory (created when missing)")->required();
  c->add_option("--exit", a->exit, "The exit X,Y,Z (m); needed with MODEL (the apartment's is its entrance)");
  c->add_option("--stations", a->stations, "Hand-placed stations CSV to compare (with MODEL)")->check(CLI::ExistingFile);
  c->add_option("--scanners", a->lowest,
                "The scanners' lowest beam elevations (degrees; the demo scanner otherwise): -60 has a 30 deg blind cone, "
                "-89.9 sees to the nadir")
      ->capture_default_str();
  c->add_option("--step", a->step, "The scanners' angular step (degrees)")->capture_default_str();
  c->add_option("--random-draws", a->draws, "Random station sets per scanner")->capture_default_str();
  c->add_option("--sources", a->sources, "Random route sources on the model's floor")->capture_default_str();
  c->add_option("--seed", a->seed, "Seed of the random stations and sources")->capture_default_str();
  c->add_option("--threads", a->threads, "Threads (0: all cores)")->capture_default_str();
  return {c, [a](Context& ctx) { runStudy(ctx, *a); }};
}

}  // namespace voxnav::cli

/// \file demo_carving.cpp
/// \brief The demo's carving section (demo_carving.h): the paper's Figs. 5 and 6 and its claim that
///        more scanning gives more, not less, navigable space.

#include "demo_carving.h"

#include <cmath>
#include <filesystem>

#include <voxnav/carving/carving_evaluation.h>
#include <voxnav/carving/evidence_completion.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/render/chart.h>
#include <voxnav/pipeline/carve_scans.h>
#include <voxnav/pipeline/carving_study.h>
#include <voxnav/sensor/scan_cloud.h>

#include "carving_job.h"
#include "json_summary.h"
#include "plan_job.h"
#include "study_job.h"

namespace voxnav::cli {
namespace {

std::string pct(double f) { return formatted("%.1f", 100.0 * f) + "%"; }

/// What the carving section measured (runCarvingDemo), for its JSON and its report.
struct CarvingSection {
  CarvedModel carved;  ///< all scans, observed classes only
  CompletedModel completed;  ///< with the evidence (station prior, floor inference)
  ClassCounts classes;       ///< of `completed`
  int padding = 0;           ///< voxels added around the hand-made model's grid in x and y
  pipeline::TruthComparison strict;  ///< the paper's strict rule (observed floor only) against the truth
  std::vector<pipeline::StationsStudyRow> study;  ///< after 1, 2, ... stations, with the evidence
  std::vector<pipeline::StationsStudyRow> studyStrict;  ///< the same, strict
  std::size_t sources = 0;                        ///< route sources of the study and of carvedNav
  std::vector<std::string> fig5;                  ///< the carved model's pictures
  pipeline::TruthComparison cmp;
  std::string unreachableExit;  ///< why the carved model has no route out (empty: it has)
  NavigationOutcome carvedNav;
  std::size_t routableOnBoth = 0;   ///< sources routable on both models
  double meanAbsDifference = 0.0;   ///< their mean |field distance difference| (m)
};

/// Routes of the same sources on both models: how many reach an exit on both, and their mean
/// absolute field distance difference (m).
void compareRoutes(const std::vector<Route>& truth, const std::vector<Route>& carved, CarvingSection& s) {
  double sumAbs = 0.0;
  std::size_t both = 0;
  for (std::size_t k = 0; k < carved.size() && k < truth.size(); ++k) {
    if (carved[k].reached && truth[k].reached) {
      sumAbs += std::abs(static_cast<double>(carved[k].fieldDistance - truth[k].fieldDistance));
      ++both;
    }
  }
  s.routableOnBoth = both;
  s.meanAbsDifference = both == 0 ? 0.0 : sumAbs / static_cast<double>(both);
}

/// The section of report.md, from what runCarvingDemo measured.
void reportCarving(MarkdownReport& report, const CarvingSection& s, const NavigationOutcome& truthNavigation) {
  const pipeline::TruthComparison& cmp = s.cmp;
  const CarvedModel& carved = s.carved;
  const ClassCounts& n = s.classes;
  const std::vector<std::string>& fig5 = s.fig5;
  const std::string& unreachableExit = s.unreachableExit;
  const NavigationOutcome& carvedNav = s.carvedNav;
  const CarvingEvaluation& e = cmp.classes;
  const double cell = carved.model.geometry().voxelSize * carved.model.geometry().voxelSize;
  report.line("## Carving the scans into three classes (section 4 of the paper)");
  report.line();
  report.line("Every beam makes the voxels it crosses *transparent* and the voxel it ends in *hard*; hard wins over");
  report.line("transparent whatever the order; voxels no beam reached stay *unknown*. A simulated beam without a return");
  report.line("met nothing within the scanner's range (it left through a door or a window), so it is carved up to that");
  report.line("range (`--misses carve`); real scans default to `--misses ignore`, as a missing return may be a dark surface.");
  report.line("The grid is the hand-made model's, so the two compare voxel by voxel.");
  report.line();
  report.line("| | |");
  report.line("|---|---|");
  report.line("| scans / beams / returns | " + std::to_string(carved.stats.scans) + " / " + std::to_string(carved.stats.beams()) +
              " / " + std::to_string(carved.stats.returns) + " |");
  report.line("| hard / transparent / unknown voxels | " + std::to_string(n.hard) + " / " + std::to_string(n.transparent) +
              " / " + std::to_string(n.unknown) + " |");
  report.line("| carving time | " + formatted("%.3f", carved.stats.seconds) + " s (" +
              formatted("%.1f", static_cast<double>(carved.stats.beams()) / std::max(carved.stats.seconds, 1e-9) / 1e6) +
              " M beams/s, " + formatted("%.1f", static_cast<double>(carved.stats.voxelSteps) / static_cast<double>(std::max<std::size_t>(carved.stats.returns, 1))) +
              " voxels per beam) |");
  report.line("| hand-made surface voxels (hard, facing air) observed hard | " + pct(e.surfaceObservedFraction()) + " (" +
              std::to_string(e.surfaceObserved) + " of " + std::to_string(e.truthSurface) + "; within one voxel " +
              pct(e.surfaceNearFraction()) + ") |");
  report.line("| hand-made air carved transparent | " + pct(e.airRecoveredFraction()) + " (the rest is unknown: behind furniture, outside) |");
  report.line("| errors: hard carved transparent / air carved hard | " + std::to_string(e.hardTransparent) + " / " +
              std::to_string(e.airHard) + " |");
  report.line();
  report.line("The carved model (the paper's Fig. 5): hard voxels, transparent voxels, and hard + unknown (what blocks");
  report.line("an actor), cut away above the upper floor and above the ground floor.");
  report.line();
  for (const auto& p : fig5) report.line("![" + p + "](" + p + ")");
  report.line();
  report.line("### The evidence the scanner leaves (evidence completion)");
  report.line();
  report.line("Carved, the model knows only what beams showed. Two kinds of unknown voxels are explained by the scans");
  report.line("themselves (docs/carving.md): the **station prior** (the scanner stood there: the blind cone under it,");
  report.line("down to the floor observed around the cone, is air, and the floor under it floor) and **floor inference");
  report.line("from sparse sampling** (an unknown voxel");
  report.line("at observed floor height, under carved air, in a gap no wider than the beam spacing the station's geometry");
  report.line("predicts there, is floor). Both become *inferred* classes, never overwriting an observation. The grid is");
  report.line("the hand-made model's padded by " + std::to_string(s.padding) +
              " voxels in x and y, so the doorway at its east face keeps the air outside it.");
  report.line();
  report.line("| | |");
  report.line("|---|---|");
  std::size_t applied = 0;
  double coneSum = 0.0;
  for (const StationPrior& sp : s.completed.stats.stations) {
    applied += sp.applied ? 1 : 0;
    coneSum += sp.applied ? sp.coneRadius : 0.0;
  }
  report.line("| station prior | " + std::to_string(applied) + " of " + std::to_string(s.completed.stats.stations.size()) +
              " stations, blind cone radius on the floor " +
              formatted("%.2f", applied ? coneSum / static_cast<double>(applied) : 0.0) + " m on average: " +
              std::to_string(s.completed.stats.priorAir) + " voxels inferred air, " + std::to_string(s.completed.stats.priorFloor) +
              " inferred floor |");
  report.line("| air inference | " + std::to_string(s.completed.stats.fanAir) + " of " + std::to_string(s.completed.stats.airCandidates) +
              " unknown voxels near carved air lie inside a station's beam fan: inferred air |");
  report.line("| floor inference | " + std::to_string(s.completed.stats.inferredFloor) + " of " +
              std::to_string(s.completed.stats.candidates) + " candidate voxels (unknown, at floor height, under carved air) inferred floor, " +
              std::to_string(s.completed.stats.inferredAir) + " voxels above them inferred air |");
  report.line("| inferred where the hand-made model disagrees | " + std::to_string(e.airInferredHard) + " floor voxels on air, " +
              std::to_string(e.hardInferredTransparent) + " air voxels on hard |");
  report.line();
  report.line("### Navigation on the carved model (Fig. 6)");
  report.line();
  report.line("Hard and unknown voxels block; a floor must be a hard voxel, observed or (with the evidence) inferred.");
  report.line("The same actor, exit and route sources as on the hand-made model; the navigable space kept is the");
  report.line("component at the exit. *Strict* is the paper's rule: observed floor only, no evidence (the same grid).");
  report.line();
  const pipeline::TruthComparison& st = s.strict;
  report.line("| | hand-made model | carved, with the evidence | carved, strict |");
  report.line("|---|---|---|---|");
  report.line("| navigable floor | " + formatted("%.2f", cmp.truthSpace->floorArea()) + " m² | " +
              formatted("%.2f", cmp.carvedSpace->floorArea()) + " m² | " +
              (st.carvedSpace ? formatted("%.2f", st.carvedSpace->floorArea()) + " m²" : std::string("exit not reached")) + " |");
  auto agreement = [&](const pipeline::TruthComparison& c) {
    return formatted("%.2f", static_cast<double>(c.floors.common) * cell) + " m²: IoU " + formatted("%.3f", c.floors.iou()) +
           ", precision " + formatted("%.3f", c.floors.precision()) + ", recall " + formatted("%.3f", c.floors.recall());
  };
  report.line("| navigable floor in common with the hand-made model | | " + agreement(cmp) + " | " +
              (st.carvedSpace ? agreement(st) : std::string()) + " |");
  if (!unreachableExit.empty()) {
    report.line();
    report.line("These stations did not observe the exit's surroundings as navigable, so the carved model has no route");
    report.line("out (`" + unreachableExit + "`); the floors above are the largest components.");
    report.line();
  } else {
    report.line("| farthest point from the exit | " + formatted("%.2f", truthNavigation.field->maxDistance) + " m | " +
                formatted("%.2f", carvedNav.field->maxDistance) + " m |");
    report.line();
    report.line("Routes from the same 20 sources: field distance at the source, route length (smoothed), and how many");
    report.line("of the carved route's voxels border unknown space (its reliability: 0 = seen all around).");
    report.line();
    report.line("| route | distance hand-made (m) | distance carved (m) | difference (m) | length hand-made (m) | length carved (m) | voxels next to unknown | voxels on inferred floor |");
    report.line("|---|---|---|---|---|---|---|---|");
    for (std::size_t k = 0; k < carvedNav.routes.size() && k < truthNavigation.routes.size(); ++k) {
      const Route& t = truthNavigation.routes[k];
      const Route& c = carvedNav.routes[k];
      const RouteReliability& rel = carvedNav.reliability[k];
      report.line("| " + std::to_string(k) + " | " + formatted("%.2f", t.fieldDistance) + " | " +
                  (c.reached ? formatted("%.2f", c.fieldDistance) : std::string("not routable")) + " | " +
                  (c.reached ? formatted("%+.2f", static_cast<double>(c.fieldDistance - t.fieldDistance)) : std::string("")) + " | " +
                  formatted("%.2f", t.smoothedLength) + " | " + (c.reached ? formatted("%.2f", c.smoothedLength) : std::string("")) +
                  " | " + (c.reached ? std::to_string(rel.borderUnknown) + " of " + std::to_string(rel.voxels) : std::string("")) +
                  " | " + (c.reached ? std::to_string(rel.inferredFloor) + " of " + std::to_string(rel.voxels) : std::string("")) + " |");
    }
    report.line();
    report.line(std::to_string(s.routableOnBoth) + " of " + std::to_string(carvedNav.routes.size()) +
                " sources are routable on both; their field distances differ by " +
                formatted("%.2f", s.meanAbsDifference) + " m on average.");
    report.line();

  }
  for (const auto& p : carvedNav.pictures) report.line("![" + p + "](" + p + ")");
  report.line();
  report.line("### More stations, more navigable space");
  report.line();
  report.line("The paper's claim, measured: the first k stations of `stations.csv` carved together, for k = 1 .. " +
              std::to_string(s.study.size()) + ". Unknown space blocks, so an unscanned room is not navigable; each");
  report.line("added station can only turn unknown voxels into transparent or hard ones.");
  report.line();
  report.line("With the evidence, and (in brackets) strict:");
  report.line();
  report.line("| stations | hard | transparent | unknown | surface observed | navigable floor at the exit (m²) | all navigable floor ≥ 1 m² (m²) | floor IoU with hand-made | precision | exit reachable | routable sources (of " +
              std::to_string(s.sources) + ") |");
  report.line("|---|---|---|---|---|---|---|---|---|---|---|");
  for (std::size_t k = 0; k < s.study.size(); ++k) {
    const pipeline::StationsStudyRow& r = s.study[k];
    const pipeline::StationsStudyRow& t = s.studyStrict[k];
    report.line("| " + std::to_string(r.stations) + " | " + std::to_string(r.classes.hard + r.classes.inferredHard) + " | " +
                std::to_string(r.classes.transparent + r.classes.inferredTransparent) + " | " + std::to_string(r.classes.unknown) + " | " +
                pct(r.surfaceObserved) + " | " + formatted("%.2f", r.floorArea) + " (" + formatted("%.2f", t.floorArea) + ") | " +
                formatted("%.2f", r.allFloorArea) + " (" + formatted("%.2f", t.allFloorArea) + ") | " + formatted("%.3f", r.floors.iou()) +
                " (" + formatted("%.3f", t.floors.iou()) + ") | " + formatted("%.3f", r.floors.precision()) + " | " +
                (r.exitReached ? "yes" : "no") + " (" + (t.exitReached ? "yes" : "no") + ") | " + std::to_string(r.routable) + " (" +
                std::to_string(t.routable) + ") |");
  }
  report.line();
  report.line("Files: `carved.nrrd` (0 unknown, 1 transparent, 2 hard, 3 inferred transparent, 4 inferred hard),");
  report.line("`carved_strict.nrrd` (the observed classes only), `carved_nav_*` (navigation on `carved.nrrd`; the routes'");
  report.line("GeoJSON carries `border_unknown_voxels` and `inferred_floor_voxels` per route).");
  report.line();
}

}  // namespace

nlohmann::json runCarvingDemo(Context& ctx, MarkdownReport& report, const CarvingDemoInputs& in,
                              const std::string& outDir, std::vector<std::string>& pictures) {
  namespace fs = std::filesystem;
  auto out = [&](const std::string& name) { return (fs::path(outDir) / name).string(); };
  const VoxelModel& truth = *in.truth;
  const GridGeometry& g = truth.geometry();
  nlohmann::json summary = nlohmann::json::object();

  // The navigable space kept on the carved model is the component at the exit: unobserved stairs
  // may cut a storey off, and the largest component is then not the one people leave by.
  NavigationOptions nav = in.navigation;
  nav.keep = pipeline::KeepComponents::Containing;
  nav.seedPoint = nav.exits.front().position;
  nav.prefix = "carved_nav_";
  nav.modelPath = (std::filesystem::path(outDir) / "carved.nrrd").string();  // written below, navigated in step 3
  nav.from.clear();
  for (const Route& r : in.truthNavigation->routes) nav.from.push_back(r.from);
  nav.randomSources = 0;

  // 1. The scans carved one after the other into the hand-made model's grid, padded so that the
  //    doorway at its east face keeps the air outside it; after each, the number-of-stations
  //    study measures what the stations so far recovered, with the evidence and strict.
  std::vector<ScanCloudConstPtr> clouds;
  std::vector<EvidenceStation> stations;
  for (const ScanResult& s : *in.scans) {
    clouds.push_back(std::make_shared<const ScanCloud>(scanCloudFrom(s)));
    stations.push_back(evidenceStation(*clouds.back()));
  }
  CarvingSection s;
  s.padding = pipeline::doorwayPadding(nav.actor, g.voxelSize);
  const GridGeometry padded = paddedGeometry(g, s.padding);
  const VoxelModel truthPadded = paddedGrid(truth, s.padding, 0, kAir);
  ThreeClassCarver carver;
  carver.setGeometry(padded);
  // In a simulation a beam without a return truly met nothing within the scanner's range: it left
  // through a door or a window. Carving it keeps the doorways (and the exit in one) transparent.
  carver.setMissPolicy(MissPolicy::CarveToMaxRange);
  CarvedModel& carved = s.carved;
  s.sources = nav.from.size();
  double studySeconds = 0.0;
  std::shared_ptr<NavigableSpaceResult> truthSpace;
  {
    NavigableSpace ns;
    ns.setInputGrid(truthPadded, ClassScheme::Model);
    ns.setActor(nav.actor);
    ns.keepContaining(nav.seedPoint);
    truthSpace = std::make_shared<NavigableSpaceResult>();
    ns.compute(*truthSpace);
  }
  EvidenceCompletion completion;
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    carver.setInputScan(clouds[k]);
    carver.addScans(carved);  // accumulates: after k + 1 scans, the model of the first k + 1
    Stopwatch sw;
    completion.setInputGrid(carved.model, ClassScheme::Carved);
    completion.setStations(std::vector<EvidenceStation>(stations.begin(), stations.begin() + static_cast<std::ptrdiff_t>(k + 1)));
    completion.compute(s.completed);
    s.study.push_back(pipeline::stationsStudyRow(s.completed.model, k + 1, truthPadded, *truthSpace, nav, nav.from));
    s.studyStrict.push_back(pipeline::stationsStudyRow(carved.model, k + 1, truthPadded, *truthSpace, nav, nav.from));
    studySeconds += sw.seconds();
  }
  setSeconds(summary, "study", studySeconds);
  setSeconds(summary, "carve", carved.stats.seconds);
  setSeconds(summary, "evidence", s.completed.stats.seconds);
  const std::string source = std::to_string(clouds.size()) + " simulated scans of the apartment";
  io::writeModel(out("carved.nrrd"), s.completed.model, ClassScheme::Carved,
                 {{"voxnav_source", source + ", with the station prior and floor inference"}});
  io::writeModel(out("carved_strict.nrrd"), carved.model, ClassScheme::Carved, {{"voxnav_source", source}});
  addOutput(summary, out("carved.nrrd"), FileKind::CarvedModel);
  addOutput(summary, out("carved_strict.nrrd"), FileKind::CarvedModel);
  summary["carving"] = carvingJson(carved);
  summary["evidence"] = evidenceJson(s.completed.stats);
  summary["padding_voxels"] = s.padding;
  s.classes = countClasses(s.completed.model);
  const ClassCounts& n = s.classes;
  ctx.say("carved " + std::to_string(clouds.size()) + " scans: " + std::to_string(n.hard) + " hard, " +
          std::to_string(n.transparent) + " transparent, " + std::to_string(n.unknown) + " unknown voxels in " +
          formatted("%.3f", carved.stats.seconds) + " s; inferred " + std::to_string(n.inferredHard) + " floor and " +
          std::to_string(n.inferredTransparent) + " air voxels in " + formatted("%.3f", s.completed.stats.seconds) + " s");
  const VoxelModel& model = s.completed.model;

  const double upperCut = in.storeyFloorZ.empty() ? NAN : in.storeyFloorZ.back() + 1.2;
  std::vector<std::string>& fig5 = s.fig5;
  fig5 = writeCarvedPictures(model, outDir, "carved_", upperCut);
  if (in.storeyFloorZ.size() > 1) {
    const double groundCut = in.storeyFloorZ.front() + 1.2;
    const std::vector<std::string> ground = writeCarvedPictures(model, outDir, "carved_ground_", groundCut);
    fig5.insert(fig5.end(), ground.begin(), ground.end());
  }
  pictures.insert(pictures.end(), fig5.begin(), fig5.end());

  // 2. Against the hand-made model, with the evidence and strict.
  // The component at the exit, or, when these stations left the exit's surroundings unobserved,
  // the largest one (said in the report).
  std::string& unreachableExit = s.unreachableExit;
  pipeline::TruthComparison& cmp = s.cmp;
  try {
    cmp = pipeline::compareWithTruth(model, truthPadded, in.navigation.exits.front().position);
  } catch (const std::invalid_argument& e) {
    unreachableExit = e.what();
    cmp = pipeline::compareWithTruth(model, truthPadded);
  }
  try {
    s.strict = pipeline::compareWithTruth(carved.model, truthPadded, in.navigation.exits.front().position);
  } catch (const std::invalid_argument&) {
    s.strict = pipeline::TruthComparison{};  // strict: the exit's surroundings not navigable (said in the report)
  }
  summary["truth"] = truthJson(cmp);
  if (s.strict.carvedSpace) summary["truth_strict"] = truthJson(s.strict);

  // 3. Navigation on the carved model, from the hand-made model's route sources.
  NavigationOutcome& carvedNav = s.carvedNav;
  if (unreachableExit.empty()) {
    try {
      carvedNav = runNavigation(model, ClassScheme::Carved, nav, outDir);
    } catch (const std::invalid_argument& e) {
      unreachableExit = e.what();
    }
  }
  summary["navigation"] = carvedNav.summary;
  addOutputs(summary, outDir, carvedNav.files);
  summary["exit_unreachable"] = unreachableExit;
  pictures.insert(pictures.end(), carvedNav.pictures.begin(), carvedNav.pictures.end());

  // 4. The number-of-stations study (measured above).
  nlohmann::json studyJson = nlohmann::json::array();
  for (std::size_t k = 0; k < s.study.size(); ++k) {
    const pipeline::StationsStudyRow& r = s.study[k];
    const pipeline::StationsStudyRow& t = s.studyStrict[k];
    studyJson.push_back({{"stations", r.stations}, {"hard", r.classes.hard}, {"transparent", r.classes.transparent},
                         {"unknown", r.classes.unknown}, {"surface_observed_fraction", r.surfaceObserved},
                         {"navigable_floor_m2", r.floorArea}, {"navigable_floor_all_components_m2", r.allFloorArea},
                         {"floor_iou", r.floors.iou()},
                         {"floor_precision", r.floors.precision()}, {"floor_recall", r.floors.recall()},
                         {"exit_reached", r.exitReached}, {"routable_sources", r.routable},
                         {"strict", {{"navigable_floor_m2", t.floorArea}, {"floor_iou", t.floors.iou()},
                                     {"floor_precision", t.floors.precision()}, {"exit_reached", t.exitReached},
                                     {"routable_sources", t.routable}}}});
  }
  summary["stations_study"] = studyJson;
  if (unreachableExit.empty()) {
    compareRoutes(in.truthNavigation->routes, carvedNav.routes, s);
    summary["mean_abs_distance_difference_m"] = s.meanAbsDifference;
    summary["routable_on_both"] = s.routableOnBoth;
  }

  reportCarving(report, s, *in.truthNavigation);
  return summary;
}

}  // namespace voxnav::cli

namespace voxnav::cli {

nlohmann::json runPlannedDemo(Context& ctx, MarkdownReport& report, const CarvingDemoInputs& in, const std::string& outDir,
                              std::vector<std::string>& pictures) {
  namespace fs = std::filesystem;
  auto out = [&](const std::string& name) { return (fs::path(outDir) / name).string(); };
  const Eigen::Vector3d exit = in.navigation.exits.front().position;
  auto model = std::make_shared<const VoxelModel>(in.truth->clone());
  PlanArgs pa;
  // The cover alone: on the apartment it reaches the floor target already (IoU 0.962 with this
  // scanner), so the completion by carving would add nothing and cost the demo a carving of the
  // whole plan (docs/planning.md).
  pa.noCarvedCompletion = true;
  pa.keep = "seed";
  pa.seedPoint = formatted("%.6f", exit.x()) + "," + formatted("%.6f", exit.y()) + "," + formatted("%.6f", exit.z());
  const PlanOutcome po = makePlan(model, pa, in.scanner, "the apartment");
  io::writeTextFile(out("planned_stations.csv"), "# voxnav plan of the apartment for the demo scanner, in the order chosen\n" +
                                                     io::formatStations(po.chosen));
  nlohmann::json j;
  addOutput(j, out("planned_stations.csv"), FileKind::Stations);
  std::vector<double> storeyZ(in.storeyFloorZ);
  std::vector<Eigen::Vector3d> sources;
  for (const Route& r : in.truthNavigation->routes) sources.push_back(r.from);
  const SetResult planned =
      measureStations("planned", po.chosen, model, *po.scene, in.scanner, exit, sources, storeyZ, 0);
  const std::vector<Station> hand = [&] {
    std::vector<Station> h;
    for (const ScanResult& s : *in.scans) h.push_back(s.station);
    return h;
  }();
  const SetResult handSet = measureStations("hand-placed", hand, model, *po.scene, in.scanner, exit, sources, storeyZ, 0);
  ctx.say("planned " + std::to_string(po.chosen.size()) + " stations: floor IoU at the exit " + formatted("%.3f", planned.floors.iou()) +
          " (the " + std::to_string(hand.size()) + " hand-placed: " + formatted("%.3f", handSet.floors.iou()) + ")");

  LineChart chart;
  chart.title = "Floor IoU at the exit: planned and hand-placed stations";
  chart.xLabel = "stations";
  chart.yLabel = "floor IoU";
  for (const SetResult* r : {&planned, &handSet}) {
    ChartSeries cs{r->name, {}, {}, r == &planned ? Rgb{214, 39, 40} : Rgb{31, 119, 180}, false};
    for (std::size_t i = 0; i < r->iou.size(); ++i) {
      cs.x.push_back(static_cast<double>(r->iouAt[i]));
      cs.y.push_back(r->iou[i]);
    }
    chart.series.push_back(cs);
  }
  io::writePng(out("planned_iou.png"), renderLineChart(chart));
  pictures.push_back("planned_iou.png");

  report.line("### Planned stations beside the hand-placed ones");
  report.line();
  report.line("`voxnav plan` on the hand-made model for the same scanner: " + std::to_string(po.candidates.size()) +
              " candidate stations on the navigable floor, what each sees (line of sight within range, outside the blind "
              "cone, incidence below 80 degrees, floor sampled at least every step height), greedy weighted set cover of "
              "every storey, the stairs and every room to 95 % of the coverable floor with a registration overlap of 30 %, "
              "then reverse-delete and swaps (docs/planning.md). Planning took " + formatted("%.2f", po.planSeconds) +
              " s. Both sets simulated, carved with the evidence and compared at the exit (the same 20 route sources):");
  report.line();
  report.line("| stations | count | surface observed | floor IoU at the exit | precision | storeys joined | routable (of " +
              std::to_string(sources.size()) + ") | stations for IoU 0.9 | for IoU 0.95 |");
  report.line("|---|---|---|---|---|---|---|---|---|");
  for (const SetResult* r : {&handSet, &planned}) {
    report.line("| " + r->name + " | " + std::to_string(r->stations) + " | " + formatted("%.1f", 100.0 * r->surfaceObserved) + "% | " +
                formatted("%.3f", r->floors.iou()) + " | " + formatted("%.4f", r->floors.precision()) + " | " +
                (r->storeysJoined ? "yes" : "no") + " | " + std::to_string(r->routable) + " | " + countOrNever(r->forIou90) + " | " +
                countOrNever(r->forIou95) + " |");
  }
  report.line();
  report.line("![planned_iou.png](planned_iou.png)");
  report.line();
  report.line("Files: `planned_stations.csv` (what `voxnav simulate --stations` reads). `voxnav study` compares plans, "
              "hand-placed and random stations at two scanners (docs/station_study.md).");
  report.line();
  for (const SetResult* r : {&handSet, &planned}) {
    j[r->name] = {{"stations", r->stations},         {"surface_observed", r->surfaceObserved}, {"floor_iou", r->floors.iou()},
                  {"floor_precision", r->floors.precision()}, {"storeys_joined", r->storeysJoined}, {"routable_sources", r->routable},
                  {"stations_for_iou_0_9", r->forIou90},      {"stations_for_iou_0_95", r->forIou95}};
  }
  j["planning_s"] = po.planSeconds;
  j["candidates"] = po.candidates.size();
  return j;
}

}  // namespace voxnav::cli

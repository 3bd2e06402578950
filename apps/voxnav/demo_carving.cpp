/// \file demo_carving.cpp
/// \brief The demo's carving section (demo_carving.h): the paper's Figs. 5 and 6 and its claim that
///        more scanning gives more, not less, navigable space.

#include "demo_carving.h"

#include <cmath>
#include <filesystem>

#include <voxnav/carving/carving_evaluation.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/pipeline/carving_study.h>
#include <voxnav/sensor/scan_cloud.h>

#include "carving_job.h"

namespace voxnav::cli {
namespace {

std::string pct(double f) { return formatted("%.1f", 100.0 * f) + "%"; }

/// What the carving section measured (runCarvingDemo), for its JSON and its report.
struct CarvingSection {
  CarvedModel carved;  ///< all scans
  ClassCounts classes;
  std::vector<pipeline::StationsStudyRow> study;  ///< after 1, 2, ... stations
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
  report.line("### Navigation on the carved model (Fig. 6)");
  report.line();
  report.line("Hard and unknown voxels block; a floor must be an observed hard voxel. The same actor, exit and route");
  report.line("sources as on the hand-made model; the navigable space kept is the component at the exit.");
  report.line();
  report.line("| | hand-made model | carved model |");
  report.line("|---|---|---|");
  report.line("| navigable floor | " + formatted("%.2f", cmp.truthSpace->floorArea()) + " m² | " +
              formatted("%.2f", cmp.carvedSpace->floorArea()) + " m² |");
  report.line("| navigable floor in common | " + formatted("%.2f", static_cast<double>(cmp.floors.common) * cell) +
              " m²: IoU " + formatted("%.3f", cmp.floors.iou()) + ", precision " + formatted("%.3f", cmp.floors.precision()) +
              ", recall " + formatted("%.3f", cmp.floors.recall()) + " | |");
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
    report.line("| route | distance hand-made (m) | distance carved (m) | difference (m) | length hand-made (m) | length carved (m) | voxels next to unknown |");
    report.line("|---|---|---|---|---|---|---|");
    for (std::size_t k = 0; k < carvedNav.routes.size() && k < truthNavigation.routes.size(); ++k) {
      const Route& t = truthNavigation.routes[k];
      const Route& c = carvedNav.routes[k];
      const RouteReliability& rel = carvedNav.reliability[k];
      report.line("| " + std::to_string(k) + " | " + formatted("%.2f", t.fieldDistance) + " | " +
                  (c.reached ? formatted("%.2f", c.fieldDistance) : std::string("not routable")) + " | " +
                  (c.reached ? formatted("%+.2f", static_cast<double>(c.fieldDistance - t.fieldDistance)) : std::string("")) + " | " +
                  formatted("%.2f", t.smoothedLength) + " | " + (c.reached ? formatted("%.2f", c.smoothedLength) : std::string("")) +
                  " | " + (c.reached ? std::to_string(rel.borderUnknown) + " of " + std::to_string(rel.voxels) : std::string("")) + " |");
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
  report.line("| stations | hard | transparent | unknown | surface observed | navigable floor at the exit (m²) | all navigable floor ≥ 1 m² (m²) | floor IoU with hand-made | exit reachable | routable sources (of " +
              std::to_string(s.sources) + ") |");
  report.line("|---|---|---|---|---|---|---|---|---|---|");
  for (const pipeline::StationsStudyRow& r : s.study) {
    report.line("| " + std::to_string(r.stations) + " | " + std::to_string(r.classes.hard) + " | " +
                std::to_string(r.classes.transparent) + " | " + std::to_string(r.classes.unknown) + " | " +
                pct(r.surfaceObserved) + " | " + formatted("%.2f", r.floorArea) + " | " + formatted("%.2f", r.allFloorArea) +
                " | " + formatted("%.3f", r.floors.iou()) +
                " | " + (r.exitReached ? "yes" : "no") + " | " + std::to_string(r.routable) + " |");
  }
  report.line();
  report.line("Files: `carved.nrrd` (0 unknown, 1 transparent, 2 hard), `carved_nav_*` (navigation on it; the routes'");
  report.line("GeoJSON carries `border_unknown_voxels` per route).");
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
  nav.from.clear();
  for (const Route& r : in.truthNavigation->routes) nav.from.push_back(r.from);
  nav.randomSources = 0;

  // 1. The scans carved one after the other into the hand-made model's grid; after each, the
  //    number-of-stations study measures what the stations so far recovered.
  std::vector<ScanCloudConstPtr> clouds;
  for (const ScanResult& s : *in.scans) clouds.push_back(std::make_shared<const ScanCloud>(scanCloudFrom(s)));
  ThreeClassCarver carver;
  carver.setGeometry(g);
  // In a simulation a beam without a return truly met nothing within the scanner's range: it left
  // through a door or a window. Carving it keeps the doorways (and the exit in one) transparent.
  carver.setMissPolicy(MissPolicy::CarveToMaxRange);
  CarvingSection s;
  CarvedModel& carved = s.carved;
  std::vector<pipeline::StationsStudyRow>& study = s.study;
  s.sources = nav.from.size();
  double studySeconds = 0.0;
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    carver.setInputScan(clouds[k]);
    carver.addScans(carved);  // accumulates: after k + 1 scans, the model of the first k + 1
    Stopwatch sw;
    study.push_back(pipeline::stationsStudyRow(carved.model, k + 1, truth, *in.truthNavigation->space, nav, nav.from));
    studySeconds += sw.seconds();
  }
  summary["seconds_study"] = studySeconds;
  io::writeModel(out("carved.nrrd"), carved.model, ClassScheme::Carved,
                 {{"voxnav_source", std::to_string(clouds.size()) + " simulated scans of the apartment"}});
  summary["carving"] = carvingJson(carved);
  s.classes = countClasses(carved.model);
  const ClassCounts& n = s.classes;
  ctx.say("carved " + std::to_string(clouds.size()) + " scans: " + std::to_string(n.hard) + " hard, " +
          std::to_string(n.transparent) + " transparent, " + std::to_string(n.unknown) + " unknown voxels in " +
          formatted("%.3f", carved.stats.seconds) + " s");

  const double upperCut = in.storeyFloorZ.empty() ? NAN : in.storeyFloorZ.back() + 1.2;
  std::vector<std::string>& fig5 = s.fig5;
  fig5 = writeCarvedPictures(carved.model, outDir, "carved_", upperCut);
  if (in.storeyFloorZ.size() > 1) {
    const double groundCut = in.storeyFloorZ.front() + 1.2;
    const std::vector<std::string> ground = writeCarvedPictures(carved.model, outDir, "carved_ground_", groundCut);
    fig5.insert(fig5.end(), ground.begin(), ground.end());
  }
  pictures.insert(pictures.end(), fig5.begin(), fig5.end());

  // 2. Against the hand-made model.
  // The component at the exit, or, when these stations left the exit's surroundings unobserved,
  // the largest one (said in the report).
  std::string& unreachableExit = s.unreachableExit;
  pipeline::TruthComparison& cmp = s.cmp;
  try {
    cmp = pipeline::compareWithTruth(carved.model, truth, in.navigation.exits.front().position);
  } catch (const std::invalid_argument& e) {
    unreachableExit = e.what();
    cmp = pipeline::compareWithTruth(carved.model, truth);
  }
  summary["truth"] = truthJson(cmp);

  // 3. Navigation on the carved model, from the hand-made model's route sources.
  NavigationOutcome& carvedNav = s.carvedNav;
  if (unreachableExit.empty()) {
    try {
      carvedNav = runNavigation(carved.model, ClassScheme::Carved, nav, outDir);
    } catch (const std::invalid_argument& e) {
      unreachableExit = e.what();
    }
  }
  summary["navigation"] = carvedNav.summary;
  summary["exit_unreachable"] = unreachableExit;
  pictures.insert(pictures.end(), carvedNav.pictures.begin(), carvedNav.pictures.end());

  // 4. The number-of-stations study (measured above).
  nlohmann::json studyJson = nlohmann::json::array();
  for (const pipeline::StationsStudyRow& r : study) {
    studyJson.push_back({{"stations", r.stations}, {"hard", r.classes.hard}, {"transparent", r.classes.transparent},
                         {"unknown", r.classes.unknown}, {"surface_observed_fraction", r.surfaceObserved},
                         {"navigable_floor_m2", r.floorArea}, {"navigable_floor_all_components_m2", r.allFloorArea},
                         {"floor_iou", r.floors.iou()},
                         {"floor_precision", r.floors.precision()}, {"floor_recall", r.floors.recall()},
                         {"exit_reached", r.exitReached}, {"routable_sources", r.routable}});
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

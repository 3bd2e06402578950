/// \file cmd_carve.cpp
/// \brief `voxnav carve SCANS... -o MODEL.nrrd`: scans with poses carved into a three-class model
///        (unknown / transparent / hard), completed with the evidence the scanners leave (the
///        station prior and floor inference: inferred transparent / inferred hard), optionally
///        evaluated against a truth model.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include <voxnav/carving/carving_evaluation.h>
#include <voxnav/carving/evidence_completion.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/stations.h>
#include <voxnav/registration/scan_registration.h>
#include <voxnav/pipeline/carve_scans.h>

#include "carving_job.h"
#include <CLI/CLI.hpp>

#include "cli.h"
#include "json_summary.h"

namespace voxnav::cli {
namespace {

struct CarveArgs {
  std::vector<std::string> scans;
  std::string output, like, truth, misses = "ignore", keepAt, poses;
  double voxelSize = NAN, maxRange = 0.0, cutZ = NAN;
  int padding = -1, threads = 0;
  double margin = 1.0;
  bool noPictures = false, noStationPrior = false, noFloorInference = false, noAirInference = false;
  std::string method = "walk", beams = "through";
};

void runCarve(Context& ctx, const CarveArgs& a) {
  namespace fs = std::filesystem;
  std::vector<std::string> inputs = a.scans;
  if (!a.poses.empty()) inputs.push_back(a.poses);
  if (!a.like.empty()) inputs.push_back(a.like);
  if (!a.truth.empty()) inputs.push_back(a.truth);
  io::refuseToOverwriteInput(a.output, inputs);
  prepareOutputFile(a.output);  // the folder is made (or refused) before minutes of reading and carving
  if (!a.like.empty() && std::isfinite(a.voxelSize)) {
    throw std::invalid_argument("give --like MODEL or --voxel-size M, not both");
  }

  pipeline::CarveSettings settings;
  settings.method = a.method == "projection" ? CarvingMethod::Projection : CarvingMethod::Walk;
  settings.misses = a.misses == "carve" ? MissPolicy::CarveToMaxRange : MissPolicy::Ignore;
  settings.maxRange = a.maxRange;
  settings.beams = a.beams == "first-surface" ? BeamExtent::ToFirstSurface : BeamExtent::ThroughSurfaces;
  if (settings.beams == BeamExtent::ToFirstSurface && settings.method != CarvingMethod::Walk) {
    throw std::invalid_argument("--beams first-surface needs --carving walk (the projection does not stop beams)");
  }
  settings.stationPrior = !a.noStationPrior;
  settings.floorInference = !a.noFloorInference;
  settings.airInference = !a.noAirInference;
  settings.margin = a.margin;
  settings.threads = a.threads;

  // --poses: each scan moved rigidly from the pose it came with to the one the file gives it
  // (e.g. `voxnav register`'s poses.csv), so that the original files, with their beams without a
  // return, are carved where registration put them.
  std::vector<Station> poses;
  if (!a.poses.empty()) poses = io::readStations(a.poses);
  Stopwatch readClock;
  double readSeconds = 0.0;
  std::set<std::string> warnedPose;  // the files already warned about (the bounds pass reads them too)
  // Scans stream: each file is read, its scans carved and dropped (one file's scans in memory).
  auto forEachScan = [&](const std::string& doing, auto&& fn) {
    for (std::size_t file = 0; file < a.scans.size(); ++file) {
      const std::string& path = a.scans[file];
      const StepProgress step(ctx, doing + " " + path + " (" + std::to_string(file + 1) + " of " +
                                       std::to_string(a.scans.size()) + ")");
      readClock = Stopwatch();
      std::vector<ScanCloud> scans = io::readScans(path);
      for (ScanCloud& s : scans) {
        if (a.poses.empty() && !s.poseStated && warnedPose.insert(path).second) {
          ctx.warn("scan '" + s.name + "' in " + path + " states no pose (a PLY, or a PCD without VIEWPOINT): it is carved "
                   "as seen from (0, 0, 0), which is most likely wrong; give the poses with --poses FILE.csv");
        }
        if (!a.poses.empty()) {
          const auto it = std::find_if(poses.begin(), poses.end(), [&](const Station& st) { return st.name == s.name; });
          if (it == poses.end()) throw InputError(a.poses, "no pose for scan '" + s.name + "' (from " + path + ")");
          applyCorrection(s, toIsometry(it->pose) * toIsometry(s.pose).inverse());
        }
      }
      readSeconds += readClock.seconds();
      for (ScanCloud& s : scans) {
        fn(path, s);
        s = ScanCloud{};  // its memory goes before the next file's
      }
    }
  };

  // The grid: --like, else the truth's, else the scans' bounds at --voxel-size (a first pass over
  // the files, so that no two scans are in memory at once).
  std::optional<io::ModelFile> truth;
  if (!a.truth.empty()) truth = io::readModel(a.truth);
  GridGeometry geometry;
  if (!a.like.empty()) {
    geometry = io::readNrrdInfo(a.like).geometry;
  } else if (std::isfinite(a.voxelSize)) {
    if (!(a.voxelSize > 0.0)) throw std::invalid_argument("--voxel-size must be > 0 m, got " + formatted("%g", a.voxelSize));
    // Room for the clearance disk of an actor in a doorway at the scans' edge.
    const int padding = a.padding >= 0 ? a.padding : pipeline::doorwayPadding(Actor::pedestrian(), a.voxelSize);
    // Non-finite or absurd coordinates (a file read with the wrong byte order) are refused here,
    // naming the file, before a grid is sized from them.
    pipeline::ScanBounds bounds;
    forEachScan("reading the bounds of", [&](const std::string& path, const ScanCloud& s) { bounds.add(s, path); });
    if (bounds.empty()) throw std::invalid_argument("the scan files hold no scans");
    geometry = bounds.geometry(a.voxelSize, padding);
  } else if (truth) {
    geometry = truth->grid.geometry();
  } else {
    throw std::invalid_argument("carve needs the grid: --like MODEL, --voxel-size M or --truth MODEL");
  }
  if (truth && !(geometry == truth->grid.geometry())) {
    throw std::invalid_argument("--truth " + a.truth + " has the grid " + truth->grid.geometry().describe() +
                                ", the carved model " + geometry.describe() +
                                ": carve --like the truth (or leave --like and --voxel-size out)");
  }

  pipeline::ScanCarving carving(geometry, settings);
  if (settings.beams == BeamExtent::ToFirstSurface) {  // every scan's surfaces before any beam is walked
    forEachScan("finding the surfaces of", [&](const std::string&, const ScanCloud& s) { carving.addSurfaces(s); });
  }
  nlohmann::json perScan = nlohmann::json::array();
  forEachScan("carving", [&](const std::string& path, ScanCloud& s) {
    perScan.push_back({{"file", path}, {"name", s.name}, {"returns", s.points.size()}, {"misses", s.misses.size()},
                       {"position_m", pointJson(s.pose.position)}});
    carving.add(s);
  });
  if (carving.scans() == 0) throw std::invalid_argument("the scan files hold no scans");
  std::optional<StepProgress> step(std::in_place, ctx, settings.completes() ? "completing the model with the stations' evidence"
                                                                             : "finishing the carving");
  const pipeline::CarvedScans result = std::move(carving).finish();
  step.emplace(ctx, "writing " + a.output);
  const CarvedModel& carved = result.carved;
  const CompletedModel& completed = result.completed;
  const bool complete = settings.completes();
  const VoxelModel& model = result.model();
  Stopwatch sw;
  io::writeModel(a.output, model, ClassScheme::Carved,
                 {{"voxnav_source", std::to_string(carved.stats.scans) + " scans carved" +
                                        (complete ? std::string(", with the evidence of the stations") : std::string())}});
  const double writeSeconds = sw.seconds();
  step.reset();

  ctx.summary = carvingJson(carved);
  for (const std::string& path : a.scans) addInput(ctx.summary, path, FileKind::Scan);
  addInput(ctx.summary, a.poses, FileKind::Poses);
  addInput(ctx.summary, a.like, FileKind::Model);
  addInput(ctx.summary, a.truth, FileKind::Model);
  addOutput(ctx.summary, a.output, FileKind::CarvedModel);
  setSeconds(ctx.summary, "carve", carved.stats.seconds);
  if (complete) {
    ctx.summary["evidence"] = evidenceJson(completed.stats);
    setSeconds(ctx.summary, "evidence", completed.stats.seconds);
  }
  ctx.summary["scans"] = perScan;
  ctx.summary["miss_policy"] = a.misses;
  ctx.summary["beam_extent"] = a.beams;
  const ClassCounts n = countClasses(model);
  ctx.say("carved " + std::to_string(carved.stats.scans) + " scans (" + std::to_string(carved.stats.beams()) +
          " beams) into " + carved.model.geometry().describe() + ": " + std::to_string(n.hard) + " hard, " +
          std::to_string(n.transparent) + " transparent, " + std::to_string(n.unknown) + " unknown (" +
          formatted("%.2f", carved.stats.seconds) + " s, " +
          formatted("%.1f", static_cast<double>(carved.stats.beams()) / std::max(carved.stats.seconds, 1e-9) / 1e6) +
          " M beams/s)");
  if (complete) {
    std::size_t applied = 0;
    for (const StationPrior& p : completed.stats.stations) applied += p.applied ? 1 : 0;
    ctx.say("evidence: the station prior at " + std::to_string(applied) + " of " + std::to_string(carved.stats.scans) +
            " stations, " + std::to_string(n.inferredHard) + " voxels inferred floor and " + std::to_string(n.inferredTransparent) +
            " inferred air (" + formatted("%.2f", completed.stats.seconds) + " s)");
    for (const StationPrior& p : completed.stats.stations) {
      if (!p.applied && !a.noStationPrior) ctx.say("  station prior not applied at " + p.name + ": " + p.why);
    }
  }

  if (truth) {
    sw = Stopwatch();
    const StepProgress comparing(ctx, "comparing with " + a.truth);
    std::optional<Eigen::Vector3d> seed;
    if (!a.keepAt.empty()) seed = parseVec3(a.keepAt, "--keep-at");
    const pipeline::TruthComparison cmp = pipeline::compareWithTruth(model, truth->grid, seed);
    ctx.summary["truth"] = truthJson(cmp);
    ctx.summary["truth"]["file"] = a.truth;
    setSeconds(ctx.summary, "evaluate", sw.seconds());
    const CarvingEvaluation& e = cmp.classes;
    ctx.say("against " + a.truth + ": " + formatted("%.1f", 100 * e.surfaceObservedFraction()) +
            "% of the hard surface observed (" + formatted("%.1f", 100 * e.surfaceNearFraction()) + "% within a voxel), " +
            formatted("%.1f", 100 * e.airRecoveredFraction()) + "% of the air transparent; navigable floor precision " +
            formatted("%.3f", cmp.floors.precision()) + ", recall " + formatted("%.3f", cmp.floors.recall()) +
            ", IoU " + formatted("%.3f", cmp.floors.iou()));
  }
  if (!a.noPictures) {
    sw = Stopwatch();
    const StepProgress drawing(ctx, "drawing the pictures");
    const fs::path outPath(a.output);
    const std::string dir = outPath.has_parent_path() ? outPath.parent_path().string() : ".";
    std::string stem = outPath.filename().string();
    if (stem.size() > 5 && stem.substr(stem.size() - 5) == ".nrrd") stem.resize(stem.size() - 5);
    addOutputs(ctx.summary, dir, writeCarvedPictures(model, dir, stem + "_", a.cutZ));
    setSeconds(ctx.summary, "pictures", sw.seconds());
  }
  setSeconds(ctx.summary, "read", readSeconds);
  setSeconds(ctx.summary, "write", writeSeconds);
}

}  // namespace

Command addCarveCommand(CLI::App& app) {
  auto a = std::make_shared<CarveArgs>();
  CLI::App* c = app.add_subcommand(
      "carve", "Scans with poses carved into a three-class model: 0 unknown, 1 transparent (crossed by a beam), "
               "2 hard (a beam ended there; hard wins over transparent); then completed with what the stations imply: "
               "3 inferred transparent, 4 inferred hard (docs/carving.md)");
  c->footer(io::describeScanFormats());
  c->add_option("scans", a->scans, "Scan files (.pcd .ply .3d .ptx .e57), each with its pose")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->output, "The carved model (.nrrd, voxnav_classes unknown/transparent/hard/inferred-transparent/inferred-hard)")->required();
  c->add_option("--poses", a->poses,
                "Stations CSV (name,x,y,z,yaw,pitch,roll; e.g. voxnav register's poses.csv): each scan is moved "
                "rigidly to the pose of its name before carving")
      ->check(CLI::ExistingFile);
  c->add_option("--like", a->like, "Carve into the grid (dims, origin, voxel size) of this model")->check(CLI::ExistingFile);
  c->add_option("--voxel-size", a->voxelSize, "Voxel size (m) of a grid around the scans' returns and positions");
  c->add_option("--padding", a->padding,
                "With --voxel-size: empty voxels around the scans' bounds (default: the pedestrian's clearance disk "
                "plus one, so that a doorway at the edge keeps the air outside it)");
  c->add_flag("--no-station-prior", a->noStationPrior,
              "Do not complete the blind cone under each station (the air down to the floor observed around it, "
              "and that floor)");
  c->add_flag("--no-floor-inference", a->noFloorInference,
              "Do not infer floor in gaps no wider than the beam spacing the station geometry predicts (with "
              "--no-station-prior and --no-air-inference: the paper's strict rule, only observed classes)");
  c->add_flag("--no-air-inference", a->noAirInference,
              "Do not infer air between beams one angular step apart that all went farther (the sieve far from "
              "a scanner)");
  c->add_option("--margin", a->margin, "Floor inference: voxels added to the predicted beam spacing")->capture_default_str();
  c->add_option("--truth", a->truth,
                "A hand-made model (air/hard) to evaluate against: class counts, hard surface observed, air "
                "recovered, navigable-floor precision and recall (its grid is used when --like and --voxel-size are absent)")
      ->check(CLI::ExistingFile);
  c->add_option("--keep-at", a->keepAt,
                "With --truth: compare the navigable floor component at X,Y,Z (m; e.g. the exit) instead of the largest");
  c->add_option("--misses", a->misses,
                "Beams without a return: ignore (carve nothing: a dark or shiny surface is not open space) or carve "
                "(transparent up to --max-range or the scanner's)")
      ->check(CLI::IsMember({"ignore", "carve"}))
      ->capture_default_str();
  c->add_option("--max-range", a->maxRange, "With --misses carve: range (m) of a beam without a return (0: the scan's own)")
      ->capture_default_str();
  c->add_option("--carving", a->method,
                "How beams become voxels: walk (every beam through the voxels it crosses, the paper's method) or "
                "projection (every unknown voxel asked whether a beam meets it: faster than the walk at a terrestrial "
                "scanner's 0.1 degrees, slower at coarse steps; differs from the walk only beside voxel edges a beam "
                "passes exactly; docs/carving.md)")
      ->check(CLI::IsMember({"walk", "projection"}))
      ->capture_default_str();
  c->add_option("--beams", a->beams,
                "How far a beam carves: through (every voxel it crosses, even one another beam ended in: the paper's "
                "rule) or first-surface (up to the first voxel any scan's return ended in: a beam cannot pass through a "
                "surface, so one that seems to, a return mirrored by a shiny floor or scans registered centimetres "
                "apart, observes nothing beyond it; the files are read twice; docs/carving.md)")
      ->check(CLI::IsMember({"through", "first-surface"}))
      ->capture_default_str();
  c->add_option("--threads", a->threads, "Threads (0: all cores); the result does not depend on it")->capture_default_str();
  c->add_option("--cut-z", a->cutZ, "Pictures: cut the oblique views at this height (m; default: 1.2 m above the floor seen most)");
  c->add_flag("--no-pictures", a->noPictures, "Write the model only (else also <stem>_hard.png, _transparent.png, _hard_unknown.png)");
  return {c, [a](Context& ctx) { runCarve(ctx, *a); }};
}

}  // namespace voxnav::cli

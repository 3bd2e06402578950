/// \file cmd_navigate.cpp
/// \brief `voxnav navigate MODEL --exit X,Y,Z ... -o DIR`: navigable space, distances to the exits,
///        nearest-exit labels and routes (the paper's section 3).

#include <optional>

#include <voxnav/io/atomic_file.h>
#include <voxnav/io/nrrd.h>

#include <CLI/CLI.hpp>

#include "actor_options.h"
#include "cli.h"
#include "json_summary.h"
#include "navigation_job.h"

namespace voxnav::cli {
namespace {

struct NavigateArgs {
  std::string model, outDir;
  std::vector<std::string> exits, exitNames, from;
  ActorArgs actor;
  std::string mode = "actor", keep = "exits", seedPoint, metric = "chamfer";
  double minArea = 1.0, snap = 1.0;
  int connectivity = 6;
  std::string georef;
  int epsg = 0;
  std::size_t randomSources = 0;
  std::uint64_t seed = 1;
  bool noPictures = false;
};

NavigationOptions toOptions(const NavigateArgs& a) {
  NavigationOptions o;
  o.actor = actorFrom(a.actor, false);
  o.mode = a.mode == "air-layer" ? NavigableSpace::Mode::AirLayer : NavigableSpace::Mode::Actor;
  // The air-layer mode tests no steps (only the layer is used): do not hold the layer to the step.
  if (o.mode == NavigableSpace::Mode::AirLayer && !std::isfinite(a.actor.maxStep)) o.actor.maxStep = 0.0;
  o.actor.validate();
  o.connectivity = static_cast<Connectivity>(a.connectivity);
  o.keep = a.keep == "seed"      ? pipeline::KeepComponents::Containing
           : a.keep == "all"     ? pipeline::KeepComponents::AllAbove
           : a.keep == "largest" ? pipeline::KeepComponents::Largest
                                 : pipeline::KeepComponents::Exits;
  if (a.keep == "seed") {
    if (a.seedPoint.empty()) throw std::invalid_argument("--keep seed needs --seed-point X,Y,Z");
    o.seedPoint = parseVec3(a.seedPoint, "--seed-point");
  }
  o.minArea = a.minArea;
  o.metric = parseDistanceMetric(a.metric);
  o.snap = a.snap;
  o.modelPath = a.model;
  if (a.exits.empty()) throw std::invalid_argument("navigate needs at least one --exit X,Y,Z");
  if (!a.exitNames.empty() && a.exitNames.size() != a.exits.size()) {
    throw std::invalid_argument("--exit-name must be given once per --exit (or not at all)");
  }
  for (std::size_t i = 0; i < a.exits.size(); ++i) {
    o.exits.push_back({parseVec3(a.exits[i], "--exit"), a.exitNames.empty() ? "exit " + std::to_string(i) : a.exitNames[i]});
  }
  for (const auto& f : a.from) o.from.push_back(parseVec3(f, "--from"));
  if (!a.georef.empty()) {
    const std::vector<double> v =
        parseNumbers(a.georef, "--georef", 2, 4, "EAST,NORTH[,HEIGHT[,ROTATION_DEG]] (metres, degrees)");
    o.georef = io::GeoReference{v[0], v[1], v.size() > 2 ? v[2] : 0.0, v.size() > 3 ? v[3] : 0.0};
  }
  if (a.epsg != 0) {
    if (a.epsg < 1024 || a.epsg > 999999) throw std::invalid_argument("--epsg expects an EPSG code of a projected system (e.g. 25832), got " + std::to_string(a.epsg));
    if (!o.georef) o.georef = io::GeoReference{};
    o.georef->epsg = a.epsg;
  }
  o.randomSources = a.randomSources;
  o.seed = a.seed;
  o.pictures = !a.noPictures;
  return o;
}

void runNavigate(Context& ctx, const NavigateArgs& a) {
  const NavigationOptions o = toOptions(a);
  ensureDirectory(a.outDir);
  Stopwatch sw;
  std::optional<StepProgress> reading(std::in_place, ctx, "reading " + a.model);
  const io::ModelFile model = io::readModel(a.model);
  reading.reset();
  const double readSeconds = sw.seconds();
  NavigationOutcome res = runNavigation(model.grid, model.scheme, o, a.outDir, &ctx);
  ctx.summary = res.summary;
  addInput(ctx.summary, a.model, model.scheme == ClassScheme::Carved ? FileKind::CarvedModel : FileKind::Model);
  addOutputs(ctx.summary, a.outDir, res.files);
  addOutputs(ctx.summary, a.outDir, res.pictures);
  setSeconds(ctx.summary, "read", readSeconds);
  const auto& s = *res.space;
  char line[256];
  std::snprintf(line, sizeof line, "navigable floor: %.2f m^2 (%zu voxels) in %zu of %zu components; %zu floor candidates",
                s.floorArea(), s.floorVoxels, static_cast<std::size_t>(ctx.summary["components_kept"]), s.components.size(),
                s.candidates);
  ctx.say(line);
  std::snprintf(line, sizeof line, "distance field (%s): %zu voxels reached, %zu unreachable, farthest %.2f m from an exit",
                a.metric.c_str(), res.field->reachable, res.field->unreachable, res.field->maxDistance);
  ctx.say(line);
  std::size_t reached = 0;
  for (std::size_t k = 0; k < res.routes.size(); ++k) {
    const Route& r = res.routes[k];
    reached += r.reached ? 1 : 0;
    if (!r.reached) {
      std::snprintf(line, sizeof line, "route %zu from (%.3f, %.3f, %.3f) reaches no exit: ", k, r.from.x(), r.from.y(),
                    r.from.z());
      ctx.warn(line + r.why);
    }
  }
  ctx.say(std::to_string(reached) + " of " + std::to_string(res.routes.size()) + " routes reach an exit; files in " + a.outDir);
}

}  // namespace

Command addNavigateCommand(CLI::App& app) {
  auto a = std::make_shared<NavigateArgs>();
  CLI::App* c = app.add_subcommand("navigate", "Navigable space, distance field to the exits, nearest-exit labels and routes");
  c->add_option("model", a->model, "The model (.nrrd; air/hard, or unknown/transparent/hard from carving)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->outDir, "Output directory")->required();
  c->add_option("--exit", a->exits, "An exit X,Y,Z (m), snapped to the nearest navigable floor voxel; repeat for several")->required();
  c->add_option("--exit-name", a->exitNames, "A name per --exit, in order");
  c->add_option("--from", a->from, "A route start X,Y,Z (m); repeat for several");
  c->add_option("--random-sources", a->randomSources, "Also route from N random navigable floor voxels")->capture_default_str();
  c->add_option("--seed", a->seed, "Seed of --random-sources (std::mt19937_64)")->capture_default_str();
  addActorOptions(*c, a->actor, "--clearance");
  c->add_option("--mode", a->mode, "actor (headroom, clearance, steps) or air-layer (the paper's office variant: a layer of air above hard voxels)")
      ->check(CLI::IsMember({"actor", "air-layer"}))
      ->capture_default_str();
  c->add_option("--connectivity", a->connectivity, "Layer components: 6 (faces), 18 (edges) or 26 (corners)")
      ->check(CLI::IsMember({6, 18, 26}))
      ->capture_default_str();
  c->add_option("--keep", a->keep,
                "Layer components kept: exits (every one holding an --exit), largest, seed (the one at --seed-point) or "
                "all (above --min-area)")
      ->check(CLI::IsMember({"exits", "largest", "seed", "all"}))
      ->capture_default_str();
  c->add_option("--seed-point", a->seedPoint, "With --keep seed: X,Y,Z (m) in the component to keep");
  c->add_option("--min-area", a->minArea, "With --keep all: smallest floor area kept (m^2)")->capture_default_str();
  c->add_option("--metric", a->metric, "chamfer (the paper's <3,4,5>) or accurate (5x5x5, within 1.4% in the floor plane)")
      ->check(CLI::IsMember({"chamfer", "accurate"}))
      ->capture_default_str();
  c->add_option("--snap", a->snap, "Exits and route starts snap to navigable voxels within this distance (m)")->capture_default_str();
  c->add_option("--georef", a->georef,
                "routes.geojson in a projected system: EAST,NORTH[,HEIGHT[,ROTATION_DEG]] of the model origin (m; "
                "the rotation of the model's x axis from east, counter-clockwise); default: the local frame, stated "
                "as such in the file (docs/formats.md)");
  c->add_option("--epsg", a->epsg, "With --georef: the EPSG code of that projected system (metres, e.g. 25832 for "
                                   "ETRS89 / UTM 32N), written as the file's crs");
  c->add_flag("--no-pictures", a->noPictures, "Write the data files only");
  return {c, [a](Context& ctx) { runNavigate(ctx, *a); }};
}

}  // namespace voxnav::cli

/// \file cmd_export.cpp
/// \brief `voxnav export INPUT -o scene.glb` and `voxnav view INPUT -o DIR`: a model, a carved
///        model or a navigation result folder (with scans and stations) as a glTF scene, and as
///        an interactive page around it (view_page.h).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/gltf.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/pipeline/scene.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "json_summary.h"
#include "view_page.h"

namespace voxnav::cli {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string input, model, output, stations, title;
  std::vector<std::string> scans;
  std::size_t scanPoints = 300000;
  int bands = 20;
};

/// What a scene is made from, read from the files.
struct SceneSource {
  Scene scene;
  std::optional<ViewNavigation> nav;
  std::string title;
  std::size_t triangles = 0;
};

nlohmann::json readManifest(const std::string& path) {
  const std::string text = io::readTextFile(path, "the navigation manifest");
  try {
    nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object() || !j.contains("voxnav_navigation")) throw InputError(path, "not a navigation.json written by voxnav navigate");
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not JSON: ") + e.what());
  }
}

void checkSameGrid(const GridGeometry& a, const GridGeometry& b, const std::string& file) {
  if (a.dims != b.dims || std::abs(a.voxelSize - b.voxelSize) > 1e-9 || (a.origin - b.origin).norm() > 1e-6) {
    throw InputError(file, "its grid is not the model's (" + std::to_string(b.dims.x()) + " x " + std::to_string(b.dims.y()) + " x " +
                               std::to_string(b.dims.z()) + " against " + std::to_string(a.dims.x()) + " x " +
                               std::to_string(a.dims.y()) + " x " + std::to_string(a.dims.z()) + "): give the model with --model");
  }
}

/// Whether `p` names a navigation manifest (navigation.json, or PREFIXnavigation.json).
bool isManifest(const fs::path& p) {
  const std::string name = p.filename().string(), suffix = "navigation.json";
  return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The manifest of INPUT: the file itself, or the folder's navigation.json, or its one
/// PREFIXnavigation.json (the demos write nav_navigation.json, paper_navigation.json, ...).
std::string manifestOf(const std::string& input) {
  if (!fs::is_directory(input)) return input;
  if (fs::is_regular_file(fs::path(input) / "navigation.json")) return (fs::path(input) / "navigation.json").string();
  std::vector<std::string> found;
  for (const fs::directory_entry& e : fs::directory_iterator(input)) {
    if (e.is_regular_file() && isManifest(e.path())) found.push_back(e.path().string());
  }
  std::sort(found.begin(), found.end());
  if (found.size() == 1) return found[0];
  if (found.empty()) throw InputError(input, "holds no navigation.json: give a folder written by voxnav navigate, or a model (.nrrd)");
  std::string list;
  for (const std::string& f : found) list += (list.empty() ? "" : ", ") + fs::path(f).filename().string();
  throw InputError(input, "holds several navigations (" + list + "): give one of these files instead of the folder");
}

/// A navigation folder: the model (its manifest's or --model), the space and distances from the
/// .nrrd files, the exits and descent routes from navigation.json.
void addNavigationFolder(Context& ctx, const ExportArgs& a, SceneSource& src) {
  const std::string manifestPath = manifestOf(a.input);
  const fs::path dir = fs::path(manifestPath).parent_path();
  const nlohmann::json m = readManifest(manifestPath);
  const std::string prefix = m.value("prefix", "");
  std::string modelPath = a.model.empty() ? m.value("model", "") : a.model;
  if (modelPath.empty() || !fs::is_regular_file(modelPath)) {
    throw InputError(manifestPath, "names the model '" + modelPath + "', which is not a file: give the model with --model");
  }
  const io::ModelFile model = io::readModel(modelPath);
  const GridGeometry& g = model.grid.geometry();
  const std::string labelsPath = (dir / (prefix + "navigable.nrrd")).string(), distancePath = (dir / (prefix + "distance.nrrd")).string(),
                    exitPath = (dir / (prefix + "nearest_exit.nrrd")).string();
  const DenseGrid<std::uint8_t> labels = io::readNrrd<std::uint8_t>(labelsPath);
  const DenseGrid<float> distance = io::readNrrd<float>(distancePath);
  const DenseGrid<std::uint16_t> nearest = io::readNrrd<std::uint16_t>(exitPath);
  checkSameGrid(g, labels.geometry(), labelsPath);
  checkSameGrid(g, distance.geometry(), distancePath);
  checkSameGrid(g, nearest.geometry(), exitPath);

  ViewNavigation nav;
  nav.geometry = g;
  try {
    nav.metric = parseDistanceMetric(m.value("metric", "chamfer"));
    nav.snap = m.value("snap_m", 1.0);
    for (const nlohmann::json& e : m.at("exits")) {
      nav.exits.push_back(e.at("name").get<std::string>());
      const auto v = e.at("voxel").get<std::vector<int>>();
      if (v.size() != 3) throw InputError(manifestPath, "an exit's voxel is not three numbers");
      nav.exitVoxels.emplace_back(v[0], v[1], v[2]);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifestPath, std::string("malformed: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(manifestPath, e.what());
  }
  pipeline::FloorValues floor;
  for (int z = 0; z < g.dims.z(); ++z) {
    for (int y = 0; y < g.dims.y(); ++y) {
      for (int x = 0; x < g.dims.x(); ++x) {
        const std::uint8_t l = labels.at(x, y, z);
        if (l != static_cast<std::uint8_t>(NavLabel::Floor) && l != static_cast<std::uint8_t>(NavLabel::Layer)) continue;
        const float d = std::isfinite(distance.at(x, y, z)) ? distance.at(x, y, z) : std::numeric_limits<float>::infinity();
        nav.index.push_back(static_cast<std::uint32_t>(g.index(x, y, z)));
        nav.distance.push_back(d);
        nav.kind.push_back(l);
        if (l == static_cast<std::uint8_t>(NavLabel::Floor)) {
          floor.floor.emplace_back(x, y, z);
          floor.distance.push_back(d);
          floor.exit.push_back(static_cast<int>(nearest.at(x, y, z)) - 1);
        }
      }
    }
  }
  if (floor.floor.empty()) throw InputError(labelsPath, "holds no navigable floor (label 2)");

  std::vector<std::vector<Eigen::Vector3d>> routes;
  try {
    for (const nlohmann::json& line : m.at("descent_routes_m")) {
      routes.emplace_back();
      for (const nlohmann::json& p : line) routes.back().emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifestPath, std::string("malformed routes: ") + e.what());
  }
  pipeline::addGridExtras(src.scene, g);
  src.triangles += pipeline::addModelSurface(src.scene, model.grid, model.scheme);
  pipeline::SceneOptions options;
  options.distanceBands = a.bands;
  pipeline::addNavigation(src.scene, g, floor, nav.exits, nav.exitVoxels, routes, options);
  src.nav = std::move(nav);
  src.title = fs::path(modelPath).stem().string() + ": navigation (" + m.value("actor", std::string("actor")) + ")";
  addInput(ctx.summary, manifestPath, FileKind::NavigationResult);
  addInput(ctx.summary, modelPath, model.scheme == ClassScheme::Carved ? FileKind::CarvedModel : FileKind::Model);
  ctx.summary["grid"] = gridJson(g);
  ctx.summary["navigable_floor_voxels"] = floor.floor.size();
}

SceneSource loadScene(Context& ctx, const ExportArgs& a) {
  SceneSource src;
  if (fs::is_directory(a.input) || isManifest(a.input)) {
    addNavigationFolder(ctx, a, src);
  } else {
    const io::ModelFile model = io::readModel(a.input);
    pipeline::addGridExtras(src.scene, model.grid.geometry());
    src.triangles += pipeline::addModelSurface(src.scene, model.grid, model.scheme);
    src.title = fs::path(a.input).stem().string() + (model.scheme == ClassScheme::Carved ? ": carved model" : ": model");
    addInput(ctx.summary, a.input, model.scheme == ClassScheme::Carved ? FileKind::CarvedModel : FileKind::Model);
    ctx.summary["grid"] = gridJson(model.grid.geometry());
  }
  if (!a.stations.empty()) {
    pipeline::addStations(src.scene, io::readStations(a.stations));
    addInput(ctx.summary, a.stations, FileKind::Stations);
  }
  if (!a.scans.empty()) {
    std::vector<ScanCloud> clouds;
    for (const std::string& f : a.scans) {
      for (ScanCloud& c : io::readScans(f)) clouds.push_back(std::move(c));
      addInput(ctx.summary, f, FileKind::Scan);
    }
    std::vector<const ScanCloud*> ptrs;
    for (const ScanCloud& c : clouds) ptrs.push_back(&c);
    pipeline::addScanPoints(src.scene, ptrs, a.scanPoints);
  }
  if (!a.title.empty()) src.title = a.title;
  return src;
}

void summarise(Context& ctx, const SceneSource& src, std::size_t glbBytes) {
  nlohmann::json layers = nlohmann::json::object();
  for (const SceneNode& n : src.scene.nodes) layers[n.layer] = layers.value(n.layer, 0) + 1;
  ctx.summary["layers"] = layers;
  ctx.summary["model_triangles"] = src.triangles;
  ctx.summary["glb_bytes"] = glbBytes;
}

void addSceneOptions(CLI::App* c, ExportArgs& a) {
  c->add_option("input", a.input,
                "A model or carved model (.nrrd), or what voxnav navigate wrote: its folder or the folder's navigation.json (which names the model)")
      ->required()
      ->check(CLI::ExistingPath);
  c->add_option("--model", a.model, "The model of a navigation folder, when it moved since voxnav navigate ran")->check(CLI::ExistingFile);
  c->add_option("--stations", a.stations, "Scanner stations to mark (CSV name,x,y,z[,yaw_deg,pitch_deg,roll_deg])")->check(CLI::ExistingFile);
  c->add_option("--scans", a.scans, "Scan files to show as points (.pcd, .ply, .3d, .ptx, .e57)")->check(CLI::ExistingFile);
  c->add_option("--scan-points", a.scanPoints, "At most this many scan points in all (every k-th return of each scan)")
      ->check(CLI::Range(1, 50000000))
      ->capture_default_str();
  c->add_option("--bands", a.bands, "Colour bands of the floor's distance to the exit")->check(CLI::Range(2, 256))->capture_default_str();
  c->add_option("--title", a.title, "Title of the scene");
}

void runExport(Context& ctx, const ExportArgs& a) {
  std::vector<std::string> inputs = {a.input, a.model, a.stations};
  inputs.insert(inputs.end(), a.scans.begin(), a.scans.end());
  io::refuseToOverwriteInput(a.output, inputs);
  prepareOutputFile(a.output);
  Stopwatch sw;
  const SceneSource src = loadScene(ctx, a);
  setSeconds(ctx.summary, "read", sw.seconds());
  sw = Stopwatch();
  const std::vector<std::uint8_t> glb = io::encodeGlb(src.scene);
  io::writeTextFile(a.output, std::string(glb.begin(), glb.end()));
  setSeconds(ctx.summary, "write", sw.seconds());
  addOutput(ctx.summary, a.output, FileKind::Scene);
  summarise(ctx, src, glb.size());
  ctx.say("exported " + std::to_string(src.scene.nodes.size()) + " nodes (" + std::to_string(src.triangles) +
          " model triangles) -> " + a.output + " (" + std::to_string(glb.size() / 1024) + " KiB)");
}

void runView(Context& ctx, const ExportArgs& a) {
  ensureDirectory(a.output);
  Stopwatch sw;
  const SceneSource src = loadScene(ctx, a);
  setSeconds(ctx.summary, "read", sw.seconds());
  sw = Stopwatch();
  const std::vector<std::string> files = writeViewPage(a.output, src.title, src.scene, src.nav ? &*src.nav : nullptr);
  setSeconds(ctx.summary, "write", sw.seconds());
  for (const std::string& f : files) addOutput(ctx.summary, (fs::path(a.output) / f).string(), f == "index.html" ? FileKind::Page : f == "scene.glb" ? FileKind::Scene : FileKind::Data);
  summarise(ctx, src, static_cast<std::size_t>(fs::file_size(fs::path(a.output) / "scene.glb")));
  ctx.say("wrote the page " + (fs::path(a.output) / "index.html").string() + " (open it in a browser; " +
          std::to_string(src.scene.nodes.size()) + " nodes" + (src.nav ? ", click the floor for its route" : "") + ")");
}

}  // namespace

Command addExportCommand(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* c = app.add_subcommand("export", "A model, carved model or navigation result (with scans and stations) as a glTF 2.0 "
                                             "scene (.glb) for Blender, three.js and BIM viewers (docs/viewing.md)");
  addSceneOptions(c, *a);
  c->add_option("-o,--output", a->output, "The scene to write (.glb)")->required();
  return {c, [a](Context& ctx) { runExport(ctx, *a); }};
}

Command addViewCommand(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* c = app.add_subcommand("view", "An interactive page (index.html, opens from the file system) of a model or navigation "
                                           "result: orbit, cut at a height, toggle layers, click the floor for its route (docs/viewing.md)");
  addSceneOptions(c, *a);
  c->add_option("-o,--output", a->output, "The folder to write the page into (created when missing)")->required();
  return {c, [a](Context& ctx) { runView(ctx, *a); }};
}

}  // namespace voxnav::cli

/// \file cmd_simulate.cpp
/// \brief `voxnav simulate SCENE --stations FILE -o DIR`: simulated laser scans (the paper's
///        section 4), station by station (simulated, written, dropped): the scan files of
///        `--formats` (by default the organised PCD with its pose; also E57 of all stations, PLY,
///        range images as TIFF and 16-bit PNG, all returns merged) and the pictures (the range
///        image per station, point views of the first scan and of all scans: the paper's Figs. 3
///        and 4). Also runSimulation(), which `voxnav demo` shares.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <optional>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/progress.h>
#include <voxnav/core/voxel_surface.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/mesh_import.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/stations.h>
#include <voxnav/core/image.h>
#include <voxnav/pipeline/scan_pictures.h>
#include <voxnav/render/range_image.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/simulation/mesh_scene.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "json_summary.h"
#include "mesh_source.h"
#include "output_formats.h"
#include "scanner_options.h"
#include "simulation_job.h"

namespace voxnav::cli {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::size_t estimatedOutputBytes(const SimulationOptions& o, std::size_t stations, std::size_t beams) {
  std::size_t perBeam = 0;
  if (o.clouds) perBeam += o.normals ? 28 : 12;
  if (o.ply) perBeam += 12;
  if (o.merged) perBeam += 12;
  if (o.e57) perBeam += 13;
  if (o.rangeTiff) perBeam += 4;
  if (o.rangePng16) perBeam += 2;
  if (o.rangeColour) perBeam += 3;
  return checkedBytes(checkedBytes(stations, beams, "the scans"), perBeam, "the scan files");
}

SimulationOutcome runSimulation(const RayScene::ConstPtr& scene, const Eigen::AlignedBox3d& sceneBounds,
                                const std::vector<Station>& stations, const ScannerModel& scanner,
                                const SimulationOptions& o, const std::string& outDir) {
  scanner.validate();
  const std::size_t beams = scanner.beams();
  // Two scans at a time (one cast while the one before is written: range image, points,
  // normals), or all of them with keepScans; the E57 writer encodes a scan in about 55 bytes a
  // record; the point views keep at most kMaxPicturePoints labelled returns, whatever the number
  // of stations.
  const std::size_t perBeam = sizeof(float) + sizeof(Eigen::Vector3f) + (o.normals ? sizeof(Eigen::Vector3f) + sizeof(float) : 0) +
                              (o.e57 ? 55 + sizeof(Eigen::Vector3f) : 0);
  const std::size_t held = o.keepScans ? stations.size() : std::min<std::size_t>(2, stations.size());
  const std::size_t views = o.pointViews ? pipeline::kMaxPicturePoints * (sizeof(Eigen::Vector3f) + sizeof(std::uint32_t)) : 0;
  requireMemory(checkedBytes(beams, perBeam * held, "simulate") + views,
                "the range images and clouds of " + std::to_string(held) + " scan(s) of " + withThousandsSeparators(beams) + " beams");

  ensureDirectory(outDir);
  SimulationOutcome out;
  auto path = [&](const std::string& name) { return (fs::path(outDir) / (o.prefix + name)).string(); };
  auto wrote = [&](const std::string& name) { out.files.push_back(o.prefix + name); };
  for (const Station& s : stations) {
    for (const char* suffix : {".pcd", ".ply", "_range.png", "_range.tiff", "_range_colour.png"}) {
      io::refuseToOverwriteInput(path(s.name + suffix), o.inputs);
    }
  }
  for (const char* name : {"merged.pcd", "scans.e57", "scans_all.png"}) io::refuseToOverwriteInput(path(name), o.inputs);

  ScanSimulator sim;
  sim.setScene(scene);
  sim.setScanner(scanner);
  sim.setThreads(o.threads);
  sim.setWantNormals(o.normals);

  // The files that gather every station are written as the stations come.
  std::unique_ptr<io::PcdStreamWriter> mergedFile;
  if (o.merged) mergedFile = std::make_unique<io::PcdStreamWriter>(path("merged.pcd"));
  std::unique_ptr<io::E57Writer> e57File;
  if (o.e57) e57File = std::make_unique<io::E57Writer>(path("scans.e57"));
  pipeline::LabelledReturns merged;  // the returns for scans_all.png, every stride-th
  merged.stride = pipeline::LabelledReturns::strideFor(beams * stations.size());

  nlohmann::json perStation = nlohmann::json::array();
  std::size_t totalHits = 0;
  double simSeconds = 0.0, writeSeconds = 0.0, renderSeconds = 0.0;
  Progress progress("simulating " + std::to_string(stations.size()) + " scans", stations.size() * beams);
  // Station k's files and pictures are written on a second thread while station k + 1 is cast
  // (in the order of the stations: one writer at a time, waited for before the next).
  // It hands the scan back when it is not kept, so that its buffers (tens of megabytes, already
  // faulted in) take the station after next: fresh ones would cost a page fault and the kernel's
  // zeroing per page (a tenth of `simulate`'s time at the terrestrial preset, measured with perf).
  auto emit = [&](std::size_t k, ScanResult r) -> ScanResult {
    const Station& st = stations[k];
    Stopwatch ws;
    std::vector<std::string> files;
    auto add = [&](const std::string& name) {
      wrote(name);
      files.push_back(o.prefix + name);
    };
    if (o.clouds) {
      io::writeOrganisedCloud(path(st.name + ".pcd"), r, o.cloudEncoding);
      add(st.name + ".pcd");
    }
    if (o.ply) {
      io::writeOrganisedCloud(path(st.name + ".ply"), r, o.cloudEncoding);
      add(st.name + ".ply");
    }
    if (o.rangePng16) {
      io::writeRangePng16(path(st.name + "_range.png"), r.image);
      add(st.name + "_range.png");
    }
    if (o.rangeTiff) {
      io::writeRangeTiff(path(st.name + "_range.tiff"), r.image);
      add(st.name + "_range.tiff");
    }
    if (mergedFile) mergedFile->append(r.points);
    if (e57File) e57File->add(scanCloudFrom(r));
    writeSeconds += ws.seconds();

    Stopwatch rs;
    // One colour scale for the range image and the point view: [0, the longest range rounded up].
    const double maxRange = pipeline::rangeScale(r.image);
    if (o.rangeColour) {
      io::writePng(path(st.name + "_range_colour.png"), pipeline::rangePicture(r, maxRange));
      add(st.name + "_range_colour.png");
      out.pictures.push_back(o.prefix + st.name + "_range_colour.png");
    }
    if (o.pointViews && k == 0) {
      const std::string name = "scan_" + st.name + ".png";
      io::writePng(path(name), pipeline::scanPointView(r, maxRange, sceneBounds));
      wrote(name);
      out.pictures.push_back(o.prefix + name);
    }
    if (o.pointViews) merged.add(r, static_cast<std::uint32_t>(k + 1), st.name);
    renderSeconds += rs.seconds();

    nlohmann::json js;
    js["name"] = st.name;
    js["position_m"] = pointJson(st.pose.position);
    js["beams"] = r.beams;
    js["returns"] = r.hits;
    js["simulate_s"] = r.seconds;
    js["rays_per_second"] = r.seconds > 0 ? static_cast<double>(r.beams) / r.seconds : 0.0;
    perStation.push_back(js);
    if (!o.keepScans) return r;
    out.scans.push_back(std::move(r));
    return ScanResult{};
  };
  std::future<ScanResult> writing;
  ScanResult spare;  // a written station's buffers, for the next one
  for (std::size_t k = 0; k < stations.size(); ++k) {
    ScanResult r = std::move(spare);
    spare = ScanResult{};
    sim.simulate(stations[k], r);  // every beam is written: what the buffers held is overwritten
    progress.advance(beams);
    simSeconds += r.seconds;
    totalHits += r.hits;
    if (writing.valid()) spare = writing.get();  // the previous station's files (rethrows what failed there)
    writing = std::async(std::launch::async, emit, k, std::move(r));
  }
  if (writing.valid()) writing.get();

  Stopwatch ws;
  if (mergedFile) {
    mergedFile->close();
    wrote("merged.pcd");
  }
  if (e57File) {
    e57File->close();
    wrote("scans.e57");
  }
  writeSeconds += ws.seconds();
  Stopwatch rs;
  if (o.pointViews && !stations.empty()) {
    io::writePng(path("scans_all.png"), pipeline::mergedPointView(merged, stations, sceneBounds));
    wrote("scans_all.png");
    out.pictures.push_back(o.prefix + "scans_all.png");
  }
  renderSeconds += rs.seconds();

  nlohmann::json& s = out.summary;
  s["scanner"] = {{"name", scanner.name},
                  {"columns", scanner.columns},
                  {"rows", scanner.rows},
                  {"azimuth_start_deg", scanner.azimuthStartDeg},
                  {"azimuth_step_deg", scanner.azimuthStepDeg},
                  {"elevation_max_deg", scanner.elevationMaxDeg},
                  {"elevation_min_deg", scanner.elevationMaxDeg - (scanner.rows - 1) * scanner.elevationStepDeg},
                  {"elevation_step_deg", scanner.elevationStepDeg},
                  {"min_range_m", scanner.minRange},
                  {"max_range_m", scanner.maxRange},
                  {"noise_sigma_m", scanner.rangeNoiseSigma},
                  {"seed", scanner.seed}};
  s["stations"] = perStation;
  s["station_count"] = stations.size();
  s["beams_per_station"] = beams;
  s["beams"] = beams * stations.size();
  s["returns"] = totalHits;
  s["rays_per_second"] = simSeconds > 0 ? static_cast<double>(beams * stations.size()) / simSeconds : 0.0;
  s["seconds"] = {{"simulate", simSeconds}, {"write", writeSeconds}, {"render", renderSeconds}};
  return out;
}

namespace {

struct SimulateArgs {
  std::string scene, stations, outDir;
  ScannerArgs scanner;  // scanner_options.h, shared with `voxnav plan`
  bool normals = false, sceneMesh = false, noPictures = false, noPly = false;
  std::string formats = "pcd", pcdCompression = "none";
  int threads = 0;
  MeshSourceOptions mesh;  // mesh_source.h, shared with `voxnav build mesh`
};

const std::vector<std::string> kSimulateFormats = {"pcd", "e57", "ply", "tiff", "png", "merged"};

bool isModelFile(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".nrrd";
}

void runSimulate(Context& ctx, const SimulateArgs& a) {
  const ScannerModel scanner = scannerFrom(a.scanner);
  const OutputFormats f = parseOutputFormats(a.formats, kSimulateFormats);  // a bad list fails before any work
  if (a.threads < 0) throw std::invalid_argument("--threads must be >= 0");
  ensureDirectory(a.outDir);  // before the scene is read and the scans simulated
  Stopwatch sw;
  const std::vector<Station> stations = io::readStations(a.stations);
  if (stations.empty()) throw InputError(a.stations, "no stations (the file has only its header)");

  std::optional<StepProgress> step(std::in_place, ctx, "reading the scene " + a.scene);
  RayScene::ConstPtr scene;
  nlohmann::json sceneInfo;
  nlohmann::json grid;  // a model's
  FileKind sceneKind = FileKind::Mesh;
  if (isModelFile(a.scene)) {
    io::ModelFile model = io::readModel(a.scene);
    const GridGeometry g = model.grid.geometry();
    const std::uint8_t hard = model.scheme == ClassScheme::Carved ? kCarvedHard : kHard;
    // A station inside a blocking voxel would see nothing but that voxel.
    for (const Station& st : stations) {
      const Eigen::Vector3i v = g.voxelOf(st.pose.position);
      if (g.contains(v) && isBlocking(model.grid.at(v.x(), v.y(), v.z()), model.scheme)) {
        throw InputError(a.stations, "station '" + st.name + "' lies inside a " +
                                         (model.grid.at(v.x(), v.y(), v.z()) == hard ? "hard" : "unknown") +
                                         " voxel of " + a.scene);
      }
    }
    grid = gridJson(g);
    sceneKind = model.scheme == ClassScheme::Carved ? FileKind::CarvedModel : FileKind::Model;
    if (a.sceneMesh) {
      const TriangleMesh mesh = voxelSurfaceMesh(model.grid, hard);
      if (mesh.empty()) throw InputError(a.scene, "the model has no hard voxels to make a surface mesh of");
      sceneInfo["kind"] = "mesh (voxel surface)";
      sceneInfo["triangles"] = mesh.triangles.size();
      scene = std::make_shared<MeshScene>(mesh);
    } else {
      sceneInfo["kind"] = "voxels";
      scene = std::make_shared<VoxelScene>(std::make_shared<const VoxelModel>(std::move(model.grid)), model.scheme);
    }
  } else {
    if (a.sceneMesh) throw std::invalid_argument("--scene-mesh applies to a .nrrd model; " + a.scene + " is a mesh already");
    const MeshSource source = readMeshSource(a.scene, a.mesh);
    const TriangleMesh& mesh = source.mesh;
    if (source.ifc) {
      sceneKind = FileKind::Ifc;
      sceneInfo["ifc_schema"] = source.ifc->schema;
      sceneInfo["storeys"] = storeysJson(*source.ifc);
      sceneInfo["elements"] = source.elements;
    }
    sceneInfo["kind"] = "mesh";
    sceneInfo["triangles"] = mesh.triangles.size();
    sceneInfo["vertices"] = mesh.vertices.size();
    scene = std::make_shared<MeshScene>(mesh);
  }
  step.reset();
  const Eigen::AlignedBox3f fb = scene->bounds();
  const Eigen::AlignedBox3d bounds(fb.min().cast<double>(), fb.max().cast<double>());
  sceneInfo["bounds_min_m"] = pointJson(bounds.min());
  sceneInfo["bounds_max_m"] = pointJson(bounds.max());
  const double sceneSeconds = sw.seconds();
  for (const Station& st : stations) {
    if (!bounds.contains(st.pose.position)) {
      ctx.say("note: station '" + st.name + "' lies outside the scene's bounding box");
    }
  }

  SimulationOptions o;
  o.threads = a.threads;
  o.normals = a.normals;
  o.clouds = f.pcd;
  o.merged = f.merged;
  o.ply = f.ply && !a.noPly;
  o.e57 = f.e57;
  o.rangeTiff = f.tiff;
  o.rangePng16 = f.png;
  o.cloudEncoding.pcd = pcdEncodingFor(a.pcdCompression);
  o.rangeColour = !a.noPictures;
  o.pointViews = !a.noPictures;
  o.inputs = {a.scene, a.stations};
  warnAboutOutputSize(ctx, estimatedOutputBytes(o, stations.size(), scanner.beams()), a.outDir,
                      "--formats with fewer files, or a coarser --h-res / --v-res");
  ctx.say("simulating " + std::to_string(stations.size()) + " scans of " + withThousandsSeparators(scanner.beams()) + " beams (" +
          std::to_string(scanner.columns) + " x " + std::to_string(scanner.rows) + ") in " +
          sceneInfo["kind"].get<std::string>() + " of " + a.scene);
  SimulationOutcome res = runSimulation(scene, bounds, stations, scanner, o, a.outDir);

  ctx.summary = res.summary;
  ctx.summary["scene"] = sceneInfo;
  if (!grid.is_null()) ctx.summary["grid"] = grid;
  addInput(ctx.summary, a.scene, sceneKind);
  addInput(ctx.summary, a.stations, FileKind::Stations);
  addOutputs(ctx.summary, a.outDir, res.files);
  setSeconds(ctx.summary, "read", sceneSeconds);
  for (const auto& st : res.summary["stations"]) {
    ctx.say("  " + st["name"].get<std::string>() + ": " + withThousandsSeparators(st["returns"].get<std::size_t>()) + " of " +
            withThousandsSeparators(st["beams"].get<std::size_t>()) + " beams returned, " +
            formatted("%.3f", st["simulate_s"].get<double>()) + " s");
  }
  ctx.say(withThousandsSeparators(res.summary["beams"].get<std::size_t>()) + " beams, " +
          withThousandsSeparators(res.summary["returns"].get<std::size_t>()) + " returns, " +
          formatted("%.1f", res.summary["rays_per_second"].get<double>() / 1e6) + " M rays/s; " +
          std::to_string(res.files.size()) + " files in " + a.outDir);
}

}  // namespace

Command addSimulateCommand(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* c = app.add_subcommand(
      "simulate", "Simulated laser scans from stations: range images and point clouds (the paper's section 4)");
  c->add_option("scene", a->scene,
                "What the beams hit: a model (.nrrd; hard voxels, and unknown ones in carved models) or a mesh file "
                "(OBJ, PLY, STL, glTF/GLB, IFC, ... through assimp)")
      ->required();
  c->add_option("--stations", a->stations,
                "Scanner stations CSV: name,x,y,z[,yaw_deg,pitch_deg,roll_deg] (m, degrees; docs/formats.md)")
      ->required();
  c->add_option("-o,--output", a->outDir, "Output directory (created when missing)")->required();
  addScannerOptions(*c, a->scanner);
  c->add_flag("--normals", a->normals,
              "Also compute the surface normal per return (written to the PCDs as normal_x/y/z)");
  c->add_option("--threads", a->threads, "Threads for ray casting (0: all cores)")->capture_default_str();
  c->add_flag("--scene-mesh", a->sceneMesh,
              "With a .nrrd model: cast the beams at its voxel surface mesh (Embree) instead of the voxels");
  addMeshSourceOptions(*c, a->mesh);
  c->add_flag("--no-pictures", a->noPictures, "Skip the colour range images and the point views");
  addOutputFormatOptions(
      *c, a->formats, a->pcdCompression,
      "pcd (<name>.pcd: the organised cloud, NaN where no return, the pose as VIEWPOINT; what carve and register "
      "read), e57 (scans.e57: every station with its pose), ply (<name>.ply: the returns, the pose in PCL's camera "
      "element), tiff (<name>_range.tiff: the range image, float32 metres), png (<name>_range.png: the range image, "
      "16-bit millimetres), merged (merged.pcd: every return of every station). The pictures (<name>_range_colour.png, "
      "scan_<first>.png, scans_all.png) are written unless --no-pictures");
  c->add_flag("--no-ply", a->noPly, "Leave ply out of --formats (for scripts of earlier versions, where PLY was a default)");
  return {c, [a](Context& ctx) { runSimulate(ctx, *a); }};
}

}  // namespace voxnav::cli

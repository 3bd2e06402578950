/// \file cmd_build.cpp
/// \brief `voxnav build boxes SCRIPT -o MODEL.nrrd`: a model from a box script;
///        `voxnav build floorplan CONFIG -o MODEL.nrrd`: a model from floor plan images;
///        `voxnav build mesh FILE --voxel-size M -o MODEL.nrrd`: a model from a mesh or IFC file.

#include <voxnav/builders/box_script.h>
#include <voxnav/builders/floorplan.h>
#include <voxnav/builders/mesh_voxelizer.h>
#include <voxnav/core/voxel_surface.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/mesh_export.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/text_file.h>

#include <limits>
#include <map>

#include <optional>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "cli_validators.h"
#include "json_summary.h"
#include "mesh_source.h"

namespace voxnav::cli {
namespace {

struct BuildBoxesOptions {
  std::string script;
  std::string output;
  bool raw = false;
};

/// The summary keys every build writes (docs/json.md).
void summarizeModel(Context& ctx, const VoxelModel& model, const std::string& output, std::size_t hard) {
  const GridGeometry& g = model.geometry();
  addOutput(ctx.summary, output, FileKind::Model);
  ctx.summary["grid"] = gridJson(g);
  ctx.summary["voxels"] = g.voxelCount();
  ctx.summary["hard_voxels"] = hard;
}

void runBuildBoxes(Context& ctx, const BuildBoxesOptions& o) {
  io::refuseToOverwriteInput(o.output, {o.script});
  prepareOutputFile(o.output);
  Stopwatch sw;
  BoxScriptBuilder builder;
  builder.setInputFile(o.script, io::tryReadTextFile);
  VoxelModel model;
  builder.compute(model);
  const double buildSeconds = sw.seconds();
  Stopwatch ws;
  io::writeModel(o.output, model, ClassScheme::Model, {{"voxnav_source", o.script}});
  const GridGeometry& g = model.geometry();
  const std::size_t hard = model.count(kHard);
  ctx.say("built " + g.describe() + " from " + std::to_string(builder.program().operations.size()) + " boxes: " +
          std::to_string(hard) + " hard voxels -> " + o.output);
  if (builder.clippedBoxes() > 0) {
    ctx.say("note: " + std::to_string(builder.clippedBoxes()) + " boxes reach outside the grid and were clipped");
  }
  summarizeModel(ctx, model, o.output, hard);
  ctx.summary["boxes"] = builder.program().operations.size();
  ctx.summary["clipped_boxes"] = builder.clippedBoxes();
  for (const std::string& f : builder.program().files) addInput(ctx.summary, f, FileKind::BoxScript);
  setSeconds(ctx.summary, "build", buildSeconds);
  setSeconds(ctx.summary, "write", ws.seconds());
}

struct BuildFloorplanOptions {
  std::string config;
  std::string output;
  int downscale = 0;  // 0: the config's
  std::string surface, cloud;
};

void runBuildFloorplan(Context& ctx, const BuildFloorplanOptions& o) {
  Stopwatch sw;
  FloorplanBuilder builder;
  FloorplanConfig config = readFloorplanConfig(o.config, io::tryReadTextFile);
  std::vector<std::string> inputs = config.imageFiles();
  inputs.push_back(o.config);
  for (const std::string* out : {&o.output, &o.surface, &o.cloud}) {
    if (!out->empty()) io::refuseToOverwriteInput(*out, inputs);
  }
  prepareOutputFile(o.output);  // a folder in the way fails now, not after the build
  if (!o.surface.empty()) prepareOutputFile(o.surface, "--surface");
  if (!o.cloud.empty()) {
    prepareOutputFile(o.cloud, "--cloud");
    (void)io::cloudFormatFromPath(o.cloud);
  }
  builder.setConfig(config);
  builder.setImageReader(io::readGreyImage);
  if (o.downscale != 0) builder.setDownscale(o.downscale);
  VoxelModel model;
  builder.compute(model);
  const double buildSeconds = sw.seconds();
  Stopwatch ws;
  io::writeModel(o.output, model, ClassScheme::Model, {{"voxnav_source", o.config}});
  const double writeSeconds = ws.seconds();
  Stopwatch es;
  if (!o.surface.empty()) io::writeMeshPly(o.surface, voxelSurfaceMesh(model, kHard));
  if (!o.cloud.empty()) io::writeVoxelCloud(o.cloud, model, kHard);
  const FloorplanBuildReport& r = builder.report();
  const GridGeometry& g = model.geometry();
  ctx.say("built " + g.describe() + " from " + std::to_string(builder.config().slabs.size()) + " slabs and " +
          std::to_string(builder.config().storeys.size()) + " storeys (" + std::to_string(r.imageWidth) + " x " +
          std::to_string(r.imageHeight) + " pixel images, downscale " + std::to_string(builder.config().downscale) +
          "): " + std::to_string(r.hardVoxels) + " hard voxels -> " + o.output);
  summarizeModel(ctx, model, o.output, r.hardVoxels);
  const FloorplanConfig& fc = builder.config();
  ctx.summary["name"] = fc.name;
  ctx.summary["pixels_per_metre"] = fc.pixelsPerMetre;
  ctx.summary["downscale"] = fc.downscale;
  ctx.summary["image_size_px"] = {r.imageWidth, r.imageHeight};
  nlohmann::json slabs = nlohmann::json::array(), storeys = nlohmann::json::array();
  for (const FloorplanSlab& slab : fc.slabs) {
    slabs.push_back({{"elevation_m", slab.elevation}, {"thickness_m", slab.thickness}});
  }
  for (std::size_t k = 0; k < fc.storeys.size(); ++k) {
    const FloorplanStorey& st = fc.storeys[k];
    const auto slab = static_cast<std::size_t>(st.slab);
    const double floorZ = slab < fc.slabs.size() ? fc.slabs[slab].elevation : NAN;
    nlohmann::json j = storeyJson("storey " + std::to_string(k), floorZ);
    j["height_m"] = st.height;
    j["slab"] = st.slab;
    storeys.push_back(j);
  }
  ctx.summary["slabs"] = slabs;
  ctx.summary["storeys"] = storeys;
  ctx.summary["slab_columns"] = r.slabColumns;
  ctx.summary["step_columns"] = r.stepColumns;
  ctx.summary["wall_columns"] = r.wallColumns;
  addInput(ctx.summary, o.config, FileKind::FloorplanConfig);
  for (const std::string& f : fc.imageFiles()) addInput(ctx.summary, f, FileKind::Image);
  addOutput(ctx.summary, o.surface, FileKind::SurfaceMesh);
  addOutput(ctx.summary, o.cloud, FileKind::PointCloud);
  setSeconds(ctx.summary, "read", r.secondsRead);
  setSeconds(ctx.summary, "build", buildSeconds - r.secondsRead);
  setSeconds(ctx.summary, "write", writeSeconds);
  setSeconds(ctx.summary, "extras", es.seconds());
}

struct BuildMeshOptions {
  std::string mesh;
  std::string output;
  double voxelSize = 0.05;
  MeshSourceOptions source;
  std::string fill = "closed";
  int padding = 1;
  std::string surface, cloud;
};

/// A building is metres to kilometres across: a mesh outside [0.5 m, 2 km] was almost surely read
/// in the wrong unit. Refused (exit 3) with the unit that would fit, unless the unit was given.
void checkPlausibleExtent(const std::string& path, const TriangleMesh& mesh, bool unitGiven) {
  Eigen::Vector3f mn = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), mx = -mn;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      mn = mn.cwiseMin(mesh.vertices[static_cast<std::size_t>(t[k])]);
      mx = mx.cwiseMax(mesh.vertices[static_cast<std::size_t>(t[k])]);
    }
  }
  const double extent = (mx - mn).maxCoeff();
  if (unitGiven || (extent >= 0.5 && extent <= 2000.0)) return;
  const char* hint = extent > 2000.0 ? "--units mm, or cm, ft, in" : "--scale";
  throw InputError(path, "the mesh is " + formatted("%.4g", extent) +
                             " units across, implausible for a building in metres; give its unit (" + hint + ")");
}

void runBuildMesh(Context& ctx, const BuildMeshOptions& o) {
  for (const std::string* out : {&o.output, &o.surface, &o.cloud}) {
    if (!out->empty()) io::refuseToOverwriteInput(*out, {o.mesh});
  }
  prepareOutputFile(o.output);
  if (!o.surface.empty()) prepareOutputFile(o.surface, "--surface");
  if (!o.cloud.empty()) {
    prepareOutputFile(o.cloud, "--cloud");
    (void)io::cloudFormatFromPath(o.cloud);
  }
  Stopwatch rs;
  std::optional<StepProgress> step(std::in_place, ctx, "reading " + o.mesh);
  MeshSource source = readMeshSource(o.mesh, o.source);
  step.reset();
  const TriangleMesh& mesh = source.mesh;
  const double readSeconds = rs.seconds();
  if (!source.ifc) checkPlausibleExtent(o.mesh, mesh, !o.source.units.empty() || o.source.scale > 0.0);

  MeshVoxelizer voxelizer;
  voxelizer.setInputMesh(mesh);
  voxelizer.setVoxelSize(o.voxelSize);
  voxelizer.setPadding(o.padding);
  voxelizer.setTriangleParts(source.parts);
  voxelizer.setFill(o.fill == "none" ? MeshFill::None : MeshFill::Closed);
  VoxelModel model;
  step.emplace(ctx, "voxelizing " + std::to_string(mesh.triangles.size()) + " triangles");
  voxelizer.compute(model);
  const MeshVoxelizerStats& st = voxelizer.stats();
  Stopwatch ws;
  step.emplace(ctx, "writing " + o.output);
  io::writeModel(o.output, model, ClassScheme::Model, {{"voxnav_source", o.mesh}});
  step.reset();
  const double writeSeconds = ws.seconds();
  if (!o.surface.empty()) io::writeMeshPly(o.surface, voxelSurfaceMesh(model, kHard));
  if (!o.cloud.empty()) io::writeVoxelCloud(o.cloud, model, kHard);
  const std::size_t hard = st.surfaceVoxels + st.filledVoxels;
  ctx.say("built " + model.geometry().describe() + " from " + withThousandsSeparators(st.triangles) +
          " triangles: " + withThousandsSeparators(hard) + " hard voxels (" + withThousandsSeparators(st.filledVoxels) +
          " filled inside closed volumes) -> " + o.output);
  if (st.unclosedColumns > 0) {
    ctx.say("note: " + withThousandsSeparators(st.unclosedColumns) +
            " columns cross the mesh an odd number of times (it is not closed there) and were not filled");
  }
  summarizeModel(ctx, model, o.output, hard);
  ctx.summary["triangles"] = st.triangles;
  ctx.summary["degenerate_triangles"] = st.degenerateTriangles;
  ctx.summary["surface_voxels"] = st.surfaceVoxels;
  ctx.summary["filled_voxels"] = st.filledVoxels;
  ctx.summary["unclosed_columns"] = st.unclosedColumns;
  ctx.summary["overlap_tests"] = st.overlapTests;
  ctx.summary["overlaps"] = st.overlaps;
  ctx.summary["length_unit_m"] = source.scale;
  addInput(ctx.summary, o.mesh, source.ifc ? FileKind::Ifc : FileKind::Mesh);
  if (source.ifc) {
    ctx.summary["ifc_schema"] = source.ifc->schema;
    ctx.summary["storeys"] = storeysJson(*source.ifc);
    ctx.summary["elements"] = source.elements;
    ctx.summary["solid_classes"] = source.solidClasses;
    ctx.summary["warnings"] = source.ifc->warnings;
    std::string storeys;
    for (const io::IfcStorey& storey : source.ifc->storeys)
      storeys += (storeys.empty() ? "" : ", ") + storey.name + " at " + formatted("%.2f", storey.elevation) + " m";
    ctx.say(source.ifc->schema + ": " + std::to_string(source.elements) + " solid elements; storeys " + storeys);
    if (!source.ifc->warnings.empty())
      ctx.say("note: " + std::to_string(source.ifc->warnings.size()) + " IFC warnings (the JSON summary lists them)");
  }
  addOutput(ctx.summary, o.surface, FileKind::SurfaceMesh);
  addOutput(ctx.summary, o.cloud, FileKind::PointCloud);
  setSeconds(ctx.summary, "read", readSeconds);
  setSeconds(ctx.summary, "surface", st.secondsSurface);
  setSeconds(ctx.summary, "fill", st.secondsFill);
  setSeconds(ctx.summary, "write", writeSeconds);
}

}  // namespace

Command addBuildCommand(CLI::App& app) {
  CLI::App* build = app.add_subcommand("build", "Build a voxel model (0 air, 1 hard) from a source");
  build->require_subcommand(1);
  auto boxes = std::make_shared<BuildBoxesOptions>();
  CLI::App* b = build->add_subcommand("boxes", "A model from a box script (grammar: docs/formats.md)");
  b->add_option("script", boxes->script, "The box script (.boxes)")->required()->check(CLI::ExistingFile);
  b->add_option("-o,--output", boxes->output, "The model to write (.nrrd, gzip-encoded uint8)")->required();
  auto plan = std::make_shared<BuildFloorplanOptions>();
  CLI::App* f = build->add_subcommand("floorplan", "A model from floor plan images: walls per storey, slabs with stair steps "
                                                   "(config format: docs/floorplans.md)");
  f->add_option("config", plan->config, "The floor plan config (.json)")->required()->check(CLI::ExistingFile);
  f->add_option("-o,--output", plan->output, "The model to write (.nrrd, gzip-encoded uint8)")->required();
  f->add_option("--downscale", plan->downscale,
                "Image pixels per voxel (integer >= 1; default: the config's); voxel size = downscale / pixels per metre")
      ->check(positiveNumber());
  f->add_option("--surface", plan->surface, "Also write the hard voxels' boundary surface (.ply mesh, metres)");
  f->add_option("--cloud", plan->cloud, "Also write the hard voxels' centres as a point cloud (.pcd or .ply)");
  auto mesh = std::make_shared<BuildMeshOptions>();
  CLI::App* m = build->add_subcommand("mesh", "A model from a mesh or BIM file: IFC (IFC2X3, IFC4), OBJ, PLY, STL, "
                                              "glTF/GLB, FBX, DAE and the other formats assimp reads (docs/meshes.md)");
  m->add_option("mesh", mesh->mesh, "The mesh or .ifc file")->required()->check(CLI::ExistingFile);
  m->add_option("-o,--output", mesh->output, "The model to write (.nrrd, gzip-encoded uint8)")->required();
  m->add_option("--voxel-size", mesh->voxelSize, "Voxel edge (m)")->check(positiveNumber())->capture_default_str();
  addMeshSourceOptions(*m, mesh->source);
  m->add_option("--fill", mesh->fill,
                "closed: also fill the inside of closed volumes (solids with outward normals); none: the surface only")
      ->check(CLI::IsMember({"closed", "none"}))
      ->capture_default_str();
  m->add_option("--padding", mesh->padding, "Voxels of air around the mesh's bounds")
      ->check(positiveNumber(true))
      ->capture_default_str();
  m->add_option("--surface", mesh->surface, "Also write the hard voxels' boundary surface (.ply mesh, metres)");
  m->add_option("--cloud", mesh->cloud, "Also write the hard voxels' centres as a point cloud (.pcd or .ply)");
  return {build, [boxes, b, plan, f, mesh, m](Context& ctx) {
            if (b->parsed()) runBuildBoxes(ctx, *boxes);
            if (f->parsed()) runBuildFloorplan(ctx, *plan);
            if (m->parsed()) runBuildMesh(ctx, *mesh);
          }};
}

}  // namespace voxnav::cli

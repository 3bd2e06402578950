/// \file cmd_build.cpp
/// \brief `voxnav build boxes SCRIPT -o MODEL.nrrd`: a model from a box script;
///        `voxnav build floorplan CONFIG -o MODEL.nrrd`: a model from floor plan images.

#include <voxnav/builders/box_script.h>
#include <voxnav/builders/floorplan.h>
#include <voxnav/core/voxel_surface.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/mesh_export.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/text_file.h>

#include <CLI/CLI.hpp>

#include "cli.h"

namespace voxnav::cli {
namespace {

struct BuildBoxesOptions {
  std::string script;
  std::string output;
  bool raw = false;
};

/// The summary keys every build writes.
void summarizeModel(Context& ctx, const VoxelModel& model, const std::string& output, std::size_t hard) {
  const GridGeometry& g = model.geometry();
  ctx.summary["output"] = output;
  ctx.summary["dims"] = {g.dims.x(), g.dims.y(), g.dims.z()};
  ctx.summary["origin"] = {g.origin.x(), g.origin.y(), g.origin.z()};
  ctx.summary["voxel_size"] = g.voxelSize;
  ctx.summary["voxels"] = g.voxelCount();
  ctx.summary["hard_voxels"] = hard;
}

void runBuildBoxes(Context& ctx, const BuildBoxesOptions& o) {
  io::refuseToOverwriteInput(o.output, {o.script});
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
  ctx.summary["files"] = builder.program().files;
  ctx.summary["seconds_build"] = buildSeconds;
  ctx.summary["seconds_write"] = ws.seconds();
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
  if (!o.surface.empty()) (void)io::AtomicFile(o.surface);  // a missing directory fails now, not after the build
  if (!o.cloud.empty()) (void)io::cloudFormatFromPath(o.cloud);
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
  ctx.summary["name"] = builder.config().name;
  ctx.summary["pixels_per_metre"] = builder.config().pixelsPerMetre;
  ctx.summary["downscale"] = builder.config().downscale;
  ctx.summary["image_size"] = {r.imageWidth, r.imageHeight};
  ctx.summary["slabs"] = builder.config().slabs.size();
  ctx.summary["storeys"] = builder.config().storeys.size();
  ctx.summary["slab_columns"] = r.slabColumns;
  ctx.summary["step_columns"] = r.stepColumns;
  ctx.summary["wall_columns"] = r.wallColumns;
  ctx.summary["files"] = inputs;
  if (!o.surface.empty()) ctx.summary["surface"] = o.surface;
  if (!o.cloud.empty()) ctx.summary["cloud"] = o.cloud;
  ctx.summary["seconds_read_images"] = r.secondsRead;
  ctx.summary["seconds_build"] = buildSeconds;
  ctx.summary["seconds_write"] = writeSeconds;
  ctx.summary["seconds_extras"] = es.seconds();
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
      ->check(CLI::PositiveNumber);
  f->add_option("--surface", plan->surface, "Also write the hard voxels' boundary surface (.ply mesh, metres)");
  f->add_option("--cloud", plan->cloud, "Also write the hard voxels' centres as a point cloud (.pcd or .ply)");
  return {build, [boxes, b, plan, f](Context& ctx) {
            if (b->parsed()) runBuildBoxes(ctx, *boxes);
            if (f->parsed()) runBuildFloorplan(ctx, *plan);
          }};
}

}  // namespace voxnav::cli

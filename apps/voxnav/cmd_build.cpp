/// \file cmd_build.cpp
/// \brief `voxnav build boxes SCRIPT -o MODEL.nrrd`: a model from a box script.

#include <voxnav/builders/box_script.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/nrrd.h>

#include "cli.h"

namespace voxnav::cli {
namespace {

struct BuildBoxesOptions {
  std::string script;
  std::string output;
  bool raw = false;
};

void runBuildBoxes(Context& ctx, const BuildBoxesOptions& o) {
  io::refuseToOverwriteInput(o.output, {o.script});
  Stopwatch sw;
  BoxScriptBuilder builder;
  builder.setInputFile(o.script);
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
  ctx.summary["output"] = o.output;
  ctx.summary["dims"] = {g.dims.x(), g.dims.y(), g.dims.z()};
  ctx.summary["origin"] = {g.origin.x(), g.origin.y(), g.origin.z()};
  ctx.summary["voxel_size"] = g.voxelSize;
  ctx.summary["voxels"] = g.voxelCount();
  ctx.summary["hard_voxels"] = hard;
  ctx.summary["boxes"] = builder.program().operations.size();
  ctx.summary["clipped_boxes"] = builder.clippedBoxes();
  ctx.summary["files"] = builder.program().files;
  ctx.summary["seconds_build"] = buildSeconds;
  ctx.summary["seconds_write"] = ws.seconds();
}

}  // namespace

Command addBuildCommand(CLI::App& app) {
  CLI::App* build = app.add_subcommand("build", "Build a voxel model (0 air, 1 hard) from a source");
  build->require_subcommand(1);
  auto boxes = std::make_shared<BuildBoxesOptions>();
  CLI::App* b = build->add_subcommand("boxes", "A model from a box script (grammar: docs/formats.md)");
  b->add_option("script", boxes->script, "The box script (.boxes)")->required()->check(CLI::ExistingFile);
  b->add_option("-o,--output", boxes->output, "The model to write (.nrrd, gzip-encoded uint8)")->required();
  return {build, [boxes, b](Context& ctx) {
            if (b->parsed()) runBuildBoxes(ctx, *boxes);
          }};
}

}  // namespace voxnav::cli

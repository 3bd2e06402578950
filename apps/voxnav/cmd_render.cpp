/// \file cmd_render.cpp
/// \brief `voxnav render MODEL -o IMAGE.png`: pictures of models, labels and fields.

#include <cmath>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/routes_file.h>
#include <voxnav/render/render.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "json_summary.h"
#include "render_inputs.h"

namespace voxnav::cli {
namespace {

struct RenderOptions {
  std::string model, output, view = "oblique", labels, field, fieldName, title, routes, routeKind = "smoothed";
  double z = NAN, azimuth = 210.0, elevation = 40.0, maxZ = INFINITY, fieldMin = NAN, fieldMax = NAN;
  double pixelsPerMetre = 0.0;
  int width = 1600;
};

/// The LineStrings of kind `kind` and the Points of a voxnav routes.geojson, as an overlay.
Overlay readRoutesOverlay(const std::string& path, const std::string& kind) {
  io::RoutesGeometry geometry = io::readRoutesGeoJson(path, kind);
  Overlay ov;
  ov.polylines = std::move(geometry.lines);
  ov.markers = std::move(geometry.points);
  ov.markerLabels = std::move(geometry.pointNames);
  return ov;
}

void runRender(Context& ctx, const RenderOptions& o) {
  std::vector<std::string> inputs = {o.model};
  if (!o.routes.empty()) inputs.push_back(o.routes);
  if (!o.labels.empty()) inputs.push_back(o.labels);
  if (!o.field.empty()) inputs.push_back(o.field);
  io::refuseToOverwriteInput(o.output, inputs);
  prepareOutputFile(o.output);

  Stopwatch sw;
  const io::ModelFile model = io::readModel(o.model);
  RenderInputs extra = loadRenderInputs(model.grid.geometry(), o.labels, o.field);
  VoxelColouring colouring = extra.colouring();
  colouring.fieldMin = static_cast<float>(o.fieldMin);
  colouring.fieldMax = static_cast<float>(o.fieldMax);
  if (!o.fieldName.empty()) colouring.fieldName = o.fieldName;
  const Overlay overlay = o.routes.empty() ? Overlay{} : readRoutesOverlay(o.routes, o.routeKind);

  Image image;
  if (o.view == "oblique") {
    ObliqueView v;
    v.azimuthDeg = o.azimuth;
    v.elevationDeg = o.elevation;
    v.width = o.width;
    v.maxZ = o.maxZ;
    v.title = o.title;
    image = renderOblique(model.grid, model.scheme, v, colouring, overlay);
  } else {
    PlanView v;
    v.pixelsPerMetre = o.pixelsPerMetre;
    v.title = o.title;
    v.maxZ = o.maxZ;
    if (o.view == "plan") {
      if (!std::isfinite(o.z)) throw std::invalid_argument("render --view plan needs --z HEIGHT (m)");
      image = renderPlanCut(model.grid, model.scheme, o.z, v, colouring, overlay);
    } else {
      image = renderHeightMap(model.grid, model.scheme, v, colouring, overlay);
    }
  }
  io::writePng(o.output, image);
  ctx.say("rendered " + o.view + " view of " + o.model + " -> " + o.output + " (" + std::to_string(image.width) + " x " +
          std::to_string(image.height) + " px)");
  addInput(ctx.summary, o.model, model.scheme == ClassScheme::Carved ? FileKind::CarvedModel : FileKind::Model);
  addInput(ctx.summary, o.labels, FileKind::Labels);
  addInput(ctx.summary, o.field, FileKind::Field);
  addInput(ctx.summary, o.routes, FileKind::Routes);
  addOutput(ctx.summary, o.output, FileKind::Picture);
  ctx.summary["grid"] = gridJson(model.grid.geometry());
  ctx.summary["view"] = o.view;
  ctx.summary["width_px"] = image.width;
  ctx.summary["height_px"] = image.height;
  setSeconds(ctx.summary, "render", sw.seconds());
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* c = app.add_subcommand("render", "Draw a model (optionally coloured by labels or a field) as a PNG");
  c->add_option("model", o->model, "The model (.nrrd, air/hard or unknown/transparent/hard)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", o->output, "The picture to write (.png)")->required();
  c->add_option("--view", o->view, "oblique (3D, like the paper's Fig. 1), plan (horizontal cut at --z) or height (top-down height map)")
      ->check(CLI::IsMember({"oblique", "plan", "height"}))
      ->capture_default_str();
  c->add_option("--z", o->z, "plan: height of the horizontal cut (m, world z)");
  c->add_option("--azimuth", o->azimuth, "oblique: direction the camera looks from (degrees counter-clockwise from +x)")
      ->capture_default_str();
  c->add_option("--elevation", o->elevation, "oblique: camera angle above the horizon (degrees, 5..90)")
      ->check(CLI::Range(5.0, 90.0))
      ->capture_default_str();
  c->add_option("--width", o->width, "oblique: picture width (pixels)")->check(CLI::Range(64, 16384))->capture_default_str();
  c->add_option("--pixels-per-metre", o->pixelsPerMetre, "plan/height: scale (px per m; default: about 1200 px wide)");
  c->add_option("--max-z", o->maxZ, "cut-away: leave out voxels whose centre is above this height (m)");
  c->add_option("--labels", o->labels, "colour voxels by a label grid (.nrrd, integer, same geometry; 0 = none)")
      ->check(CLI::ExistingFile);
  c->add_option("--field", o->field, "colour voxels by a scalar field (.nrrd float32, same geometry; non-finite = none)")
      ->check(CLI::ExistingFile);
  c->add_option("--field-min", o->fieldMin, "value at the low end of the colour map (default: data minimum)");
  c->add_option("--field-max", o->fieldMax, "value at the high end of the colour map (default: data maximum)");
  c->add_option("--field-name", o->fieldName, "legend title of the field, with its unit");
  c->add_option("--routes", o->routes, "draw the routes and exits of a routes.geojson written by voxnav navigate")
      ->check(CLI::ExistingFile);
  c->add_option("--route-kind", o->routeKind, "which polylines of --routes: smoothed or descent")
      ->check(CLI::IsMember({"smoothed", "descent"}))
      ->capture_default_str();
  c->add_option("--title", o->title, "title drawn above the picture");
  return {c, [o](Context& ctx) { runRender(ctx, *o); }};
}

}  // namespace voxnav::cli

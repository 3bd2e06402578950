/// \file cmd_floorplan.cpp
/// \brief `voxnav floorplan walls IMAGE ... -o WALLS.png`: a walls image from a CAD plan drawing;
///        `voxnav floorplan mlstruct FP.json -o DIR`: the same for an MLStructFP plan, scored
///        against its wall rectangles, with a slab image and a config for `voxnav build floorplan`.

#include <cmath>
#include <filesystem>

#include <voxnav/builders/wall_extraction.h>
#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>

#include <CLI/CLI.hpp>

#include "cli.h"

namespace voxnav::cli {
namespace {

struct ExtractionArgs {
  std::vector<std::string> colours;
  double tolerance = 60.0, coverage = 0.5;
  int dark = 128;
  int reduce = 1;
  double close = 0.0, maxThickness = 0.0, minThickness = 0.10, minArea = 0.0;
};

void addExtractionOptions(CLI::App* c, ExtractionArgs& a) {
  c->add_option("--colour", a.colours,
                "Wall ink colour #RRGGBB or a name (black red green blue cyan magenta yellow); repeat for several; "
                "default: dark ink (luminance below --dark-threshold)");
  c->add_option("--colour-tolerance", a.tolerance,
                "RGB distance (0-441) of ink from a --colour mixed with white (anti-aliasing, transparency)")
      ->capture_default_str();
  c->add_option("--min-coverage", a.coverage, "Fraction (0-1] of a pixel a --colour must cover to be ink")->capture_default_str();
  c->add_option("--dark-threshold", a.dark, "Without --colour: luminance (0-255) below which a pixel is ink")->capture_default_str();
  c->add_option("--reduce", a.reduce, "Pixels per output pixel (integer >= 1; a block is ink when any pixel is)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--close", a.close, "Closing disc diameter (m): bridges breaks in strokes; 0 = none")->capture_default_str();
  c->add_option("--max-wall-thickness", a.maxThickness,
                "Fill enclosed pockets up to this width (m): walls drawn as two outlines; 0 = none")
      ->capture_default_str();
  c->add_option("--min-wall-thickness", a.minThickness,
                "Opening disc diameter (m): strokes thinner than this (text, dimension lines, furniture) are removed; 0 = none")
      ->capture_default_str();
  c->add_option("--min-area", a.minArea, "Drop wall pieces smaller than this (m^2): symbols drawn in the wall colour; 0 = none")
      ->capture_default_str();
}

WallExtractionOptions toOptions(const ExtractionArgs& a) {
  WallExtractionOptions o;
  for (const auto& c : a.colours) o.colours.push_back(parseColour(c));
  o.colourTolerance = a.tolerance;
  o.minCoverage = a.coverage;
  o.darkThreshold = a.dark;
  o.reduce = a.reduce;
  o.closeGap = a.close;
  o.maxWallThickness = a.maxThickness;
  o.minWallThickness = a.minThickness;
  o.minArea = a.minArea;
  return o;
}

nlohmann::json reportJson(const WallExtractionReport& r) {
  return {{"size", {r.width, r.height}},       {"pixels_per_metre", r.pixelsPerMetre}, {"ink_pixels", r.inkPixels},
          {"filled_pixels", r.filledPixels},   {"wall_pixels", r.wallPixels},          {"seconds_ink", r.secondsInk},
          {"seconds_morphology", r.secondsMorphology}};
}
nlohmann::json scoreJson(const WallScore& s) {
  return {{"iou", s.iou},
          {"precision", s.precision},
          {"recall", s.recall},
          {"true_positive_pixels", s.truePositive},
          {"false_positive_pixels", s.falsePositive},
          {"false_negative_pixels", s.falseNegative}};
}
std::string scoreLine(const WallScore& s) {
  char line[160];
  std::snprintf(line, sizeof line, "walls vs truth: IoU %.3f, precision %.3f, recall %.3f", s.iou, s.precision, s.recall);
  return line;
}

// ------------------------------------------------------------------------------------------------
struct WallsArgs {
  std::string image, output, truth, overlay;
  double ppm = 0.0, ppf = 0.0;
  ExtractionArgs x;
};

void runWalls(Context& ctx, const WallsArgs& a) {
  if ((a.ppm > 0) == (a.ppf > 0)) throw std::invalid_argument("floorplan walls: give exactly one of --pixels-per-metre and --pixels-per-foot");
  if (!a.overlay.empty() && a.truth.empty()) throw std::invalid_argument("floorplan walls: --overlay needs --truth");
  io::refuseToOverwriteInput(a.output, {a.image, a.truth});
  if (!a.overlay.empty()) io::refuseToOverwriteInput(a.overlay, {a.image, a.truth});
  const double ppm = a.ppm > 0 ? a.ppm : a.ppf / 0.3048;
  const WallExtractionOptions options = toOptions(a.x);
  WallExtractionReport rep;
  const GreyImage walls = extractWalls(io::readImage(a.image), ppm, options, &rep);
  // The truth is read and checked before anything is written: a failed run leaves no output.
  GreyImage truth;
  if (!a.truth.empty()) {
    truth = io::readGreyImage(a.truth);
    if (truth.width != walls.width || truth.height != walls.height) {
      throw InputError(a.truth, "is " + std::to_string(truth.width) + " x " + std::to_string(truth.height) +
                                    " pixels but the extracted walls are " + std::to_string(walls.width) + " x " +
                                    std::to_string(walls.height));
    }
  }
  io::writePng(a.output, walls);
  ctx.summary = reportJson(rep);
  ctx.summary["image"] = a.image;
  ctx.summary["output"] = a.output;
  char line[200];
  std::snprintf(line, sizeof line, "%d x %d walls image at %.4g px/m: %zu wall pixels (%.2f m^2) -> %s", rep.width, rep.height,
                rep.pixelsPerMetre, rep.wallPixels, static_cast<double>(rep.wallPixels) / (rep.pixelsPerMetre * rep.pixelsPerMetre),
                a.output.c_str());
  ctx.say(line);
  if (!a.truth.empty()) {
    const WallScore s = scoreWalls(walls, truth);
    ctx.summary["score"] = scoreJson(s);
    ctx.say(scoreLine(s));
    if (!a.overlay.empty()) io::writePng(a.overlay, wallOverlay(walls, truth));
  }
}

// ------------------------------------------------------------------------------------------------
struct MlstructArgs {
  std::string plan, outDir;
  double wallHeight = 2.6, slabThickness = 0.2, voxel = 0.05, margin = 1.0;
  ExtractionArgs x;
};

/// A sub-image: columns [c0, c0 + w), rows [r0, r0 + h).
GreyImage crop(const GreyImage& im, int c0, int r0, int w, int h) {
  GreyImage out(w, h);
  for (int r = 0; r < h; ++r) {
    std::copy_n(im.pixels.data() + static_cast<std::size_t>(r0 + r) * static_cast<std::size_t>(im.width) + static_cast<std::size_t>(c0),
                w, out.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(w));
  }
  return out;
}

void runMlstruct(Context& ctx, const MlstructArgs& a) {
  if (!(a.wallHeight > 0) || !(a.slabThickness > 0) || !(a.voxel > 0) || !(a.margin >= 0)) {
    throw std::invalid_argument("floorplan mlstruct: --wall-height, --slab-thickness and --voxel must be > 0, --margin >= 0");
  }
  ensureDirectory(a.outDir);
  const MlstructPlan plan = readMlstructPlan(a.plan, io::tryReadTextFile);
  const WallExtractionOptions o = toOptions(a.x);
  WallExtractionReport rep;
  const GreyImage walls = extractWalls(io::readImage(plan.image), plan.pixelsPerMetre, o, &rep);
  const double s = rep.pixelsPerMetre;
  Stopwatch ts;
  const GreyImage truth = rasterizePolygons(plan.walls, walls.width, walls.height, s);
  const WallScore score = scoreWalls(walls, truth);
  const double scoreSeconds = ts.seconds();
  const auto out = [&](const std::string& f) { return (std::filesystem::path(a.outDir) / f).string(); };
  io::writePng(out("walls_full.png"), walls);
  io::writePng(out("truth.png"), truth);
  io::writePng(out("overlay.png"), wallOverlay(walls, truth));

  // The model's images: cropped to the slab outline's box plus a margin (the drawing's sheet is
  // mostly empty), with the config's origin keeping the dataset's world frame.
  int c0 = 0, r0 = 0, c1 = walls.width, r1 = walls.height;
  if (!plan.slabs.empty()) {
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (const auto& poly : plan.slabs)
      for (const auto& p : poly) xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x()), ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    c0 = std::max(0, static_cast<int>(std::floor((xmin - a.margin) * s)));
    c1 = std::min(walls.width, static_cast<int>(std::ceil((xmax + a.margin) * s)));
    r0 = std::max(0, static_cast<int>(std::floor((-ymax - a.margin) * s)));
    r1 = std::min(walls.height, static_cast<int>(std::ceil((-ymin + a.margin) * s)));
    if (c1 <= c0 || r1 <= r0) c0 = 0, r0 = 0, c1 = walls.width, r1 = walls.height;
  }
  const GreyImage slab = plan.slabs.empty()
                             ? GreyImage(walls.width, walls.height, 0)
                             : rasterizePolygons(plan.slabs, walls.width, walls.height, s);
  io::writePng(out("walls.png"), crop(walls, c0, r0, c1 - c0, r1 - r0));
  io::writePng(out("slab.png"), crop(slab, c0, r0, c1 - c0, r1 - r0));
  const int downscale = std::max(1, static_cast<int>(std::lround(a.voxel * s)));
  nlohmann::json config = {
      {"name", std::filesystem::path(a.plan).stem().string()},
      {"_comment", "written by voxnav floorplan mlstruct from " + a.plan},
      {"scale", {{"pixels_per_metre", s}}},
      {"downscale", downscale},
      {"origin", {c0 / s, -r1 / s}},
      {"slabs", {{{"image", "slab.png"}, {"elevation", 0.0}, {"thickness", a.slabThickness}}}},
      {"storeys", {{{"walls", "walls.png"}, {"slab", 0}, {"height", a.wallHeight}}}}};
  io::writeTextFile(out("plan.json"), config.dump(2) + "\n");

  ctx.summary = reportJson(rep);
  ctx.summary["plan"] = a.plan;
  ctx.summary["image"] = plan.image;
  ctx.summary["truth_rectangles"] = plan.walls.size();
  ctx.summary["score"] = scoreJson(score);
  ctx.summary["seconds_score"] = scoreSeconds;
  ctx.summary["output_dir"] = a.outDir;
  ctx.summary["config"] = out("plan.json");
  ctx.summary["voxel_size"] = downscale / s;
  ctx.summary["files"] = {"walls_full.png", "truth.png", "overlay.png", "walls.png", "slab.png", "plan.json"};
  ctx.say(scoreLine(score) + " (" + std::to_string(plan.walls.size()) + " rectangles, " + std::to_string(walls.width) + " x " +
          std::to_string(walls.height) + " pixels)");
  ctx.say("config for `voxnav build floorplan`: " + out("plan.json"));
}

}  // namespace

Command addFloorplanCommand(CLI::App& app) {
  CLI::App* fp = app.add_subcommand("floorplan", "Floor plan drawings: wall extraction (docs/floorplans.md)");
  fp->require_subcommand(1);

  auto w = std::make_shared<WallsArgs>();
  CLI::App* cw = fp->add_subcommand(
      "walls", "A walls image (black wall, white not) from a CAD plan drawing, by ink colour and stroke thickness");
  cw->add_option("image", w->image, "The drawing (any image OpenCV reads; transparency = white paper)")->required()->check(CLI::ExistingFile);
  cw->add_option("-o,--output", w->output, "The walls image to write (.png)")->required();
  cw->add_option("--pixels-per-metre", w->ppm, "The drawing's scale (pixels per metre)");
  cw->add_option("--pixels-per-foot", w->ppf, "The drawing's scale (pixels per foot)");
  cw->add_option("--truth", w->truth, "A walls image of the truth at the output's size: print IoU, precision, recall");
  cw->add_option("--overlay", w->overlay, "With --truth: a picture of the agreement (black both, red extra, blue missed)");
  addExtractionOptions(cw, w->x);

  auto m = std::make_shared<MlstructArgs>();
  m->x.colours = {"#00ff00"};
  m->x.reduce = 3;
  m->x.close = 0.25;  // tuned on the MLStructFP plan of docs/floorplans.md: IoU 0.747 (0.793 unreduced)
  m->x.maxThickness = 0.30;
  m->x.minThickness = 0.12;
  m->x.minArea = 0.05;
  CLI::App* cm = fp->add_subcommand(
      "mlstruct", "Walls of an MLStructFP plan (fp.json + drawing) scored against its wall rectangles; writes walls_full.png, "
                  "truth.png, overlay.png, and walls.png + slab.png + plan.json for `voxnav build floorplan`");
  cm->add_option("plan", m->plan, "The MLStructFP JSON (fp.json)")->required()->check(CLI::ExistingFile);
  cm->add_option("-o,--output", m->outDir, "Output directory")->required();
  cm->add_option("--wall-height", m->wallHeight, "Wall height in the config (m)")->capture_default_str();
  cm->add_option("--slab-thickness", m->slabThickness, "Slab thickness in the config (m)")->capture_default_str();
  cm->add_option("--voxel", m->voxel, "Wanted voxel size (m): the config's downscale is the nearest whole number of pixels")
      ->capture_default_str();
  cm->add_option("--margin", m->margin, "The model's images: the slab outline's box plus this margin (m)")->capture_default_str();
  addExtractionOptions(cm, m->x);
  cm->get_option("--colour")->default_str("#00ff00");

  return {fp, [w, cw, m, cm](Context& ctx) {
            if (cw->parsed()) runWalls(ctx, *w);
            if (cm->parsed()) runMlstruct(ctx, *m);
          }};
}

}  // namespace voxnav::cli

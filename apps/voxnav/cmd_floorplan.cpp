/// \file cmd_floorplan.cpp
/// \brief `voxnav floorplan walls IMAGE ... -o WALLS.png`: a walls image from a CAD plan drawing,
///        its ink chosen from the drawing and the result checked for plausibility;
///        `voxnav floorplan mlstruct FP.json -o DIR`: the same for every floor of an MLStructFP
///        plan, scored against its wall rectangles, with slab images and configs for
///        `voxnav build floorplan` (one per floor, and with --stack one for the floors together).

#include <cmath>
#include <filesystem>

#include <voxnav/builders/wall_extraction.h>
#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "cli_validators.h"
#include "json_summary.h"

namespace voxnav::cli {
namespace {

/// The extraction's options; the defaults are buildingWallOptions() (wall_extraction.h: from
/// buildings, not from one drawing), `reduce` 0 meaning its scale-dependent choice.
struct ExtractionArgs {
  std::vector<std::string> colours;
  double tolerance = 60.0, coverage = buildingWallOptions(100.0).minCoverage;
  int reduce = 0;
  double close = kCloseMeasured;
  double maxThickness = buildingWallOptions(100.0).maxWallThickness;
  double minThickness = buildingWallOptions(100.0).minWallThickness;
  double minArea = buildingWallOptions(100.0).minArea;
  bool wallLikeOnly = buildingWallOptions(100.0).wallLikeOnly;
  bool force = false;
};

void addExtractionOptions(CLI::App* c, ExtractionArgs& a) {
  c->add_option("--colour", a.colours,
                "Wall ink colour #RRGGBB or a name (black red green blue cyan magenta yellow); repeat for several; "
                "default: chosen from the drawing (the ink whose strokes look like walls: docs/floorplans.md)");
  c->add_option("--colour-tolerance", a.tolerance,
                "RGB distance (0-441) of ink from a --colour mixed with white (anti-aliasing, transparency)")
      ->capture_default_str();
  c->add_option("--min-coverage", a.coverage, "Fraction (0-1] of a pixel a --colour must cover to be ink")->capture_default_str();
  c->add_option("--reduce", a.reduce,
                "Pixels per output pixel (a block is ink when any pixel is); 0: the scale / 100 px/m, rounded (1 cm pixels)")
      ->check(positiveNumber(true))
      ->capture_default_str();
  c->add_option("--close", a.close,
                "Closing disc diameter (m): bridges breaks in strokes and joins wall outline pairs; 0 = none; -1 = the "
                "spacing of the ink's outline pairs, measured + 2 pixels")
      ->capture_default_str();
  c->add_option("--max-wall-thickness", a.maxThickness,
                "Fill enclosed pockets up to this width (m): walls drawn as two outlines; 0 = none")
      ->capture_default_str();
  c->add_option("--min-wall-thickness", a.minThickness,
                "Opening disc diameter (m): strokes thinner than this (text, dimension lines, furniture) are removed; 0 = none")
      ->capture_default_str();
  c->add_option("--min-area", a.minArea, "Drop wall pieces smaller than this (m^2): symbols drawn in the wall colour; 0 = none")
      ->capture_default_str();
  c->add_flag("!--keep-blocks", a.wallLikeOnly,
              "Keep solid blocks too (by default pieces neither three times as long as thick nor open go: merged stair "
              "treads, hatching, columns)");
  c->add_flag("--force", a.force,
              "Write the walls even when they look implausible (no ink, almost nothing or everything, no room)");
}

WallExtractionOptions toOptions(const ExtractionArgs& a, double pixelsPerMetre) {
  WallExtractionOptions o;
  for (const auto& c : a.colours) o.colours.push_back(parseColour(c));
  o.colourTolerance = a.tolerance;
  o.minCoverage = a.coverage;
  o.reduce = a.reduce > 0 ? a.reduce : buildingWallOptions(pixelsPerMetre).reduce;
  o.closeGap = a.close;
  o.maxWallThickness = a.maxThickness;
  o.minWallThickness = a.minThickness;
  o.minArea = a.minArea;
  o.wallLikeOnly = a.wallLikeOnly;
  return o;
}

/// The walls of one drawing: the ink chosen from it unless --colour gave it, the extraction, and
/// the plausibility check (InputError naming the drawing, exit 3, unless --force). `summary` gets
/// "ink" and "plausibility".
GreyImage extractCheckedWalls(Context& ctx, const std::string& path, const Image& drawing, double ppm,
                              const ExtractionArgs& a, WallExtractionReport& rep, nlohmann::json& summary) {
  WallExtractionOptions o = toOptions(a, ppm);
  nlohmann::json ink = nlohmann::json::object();
  std::string candidates;
  if (o.colours.empty()) {
    const InkChoice choice = chooseWallInks(drawing, ppm, o);
    nlohmann::json list = nlohmann::json::array();
    for (const InkCandidate& c : choice.candidates) {
      list.push_back({{"colour", formatColour(c.colour)}, {"pixels", c.pixels}, {"wall_m2", c.wallArea},
                      {"wall_like_m2", c.wallLikeArea}, {"rooms", c.rooms}, {"chosen", c.chosen}});
      candidates += (candidates.empty() ? "" : ", ") + formatColour(c.colour);
    }
    ink = {{"chosen_by", "drawing"}, {"why", choice.why}, {"candidates", list}};
    ctx.say(path + ": " + choice.why);
    if (choice.colours.empty() && !a.force) {
      throw InputError(path, choice.why + "; give the wall ink with --colour" +
                                 (candidates.empty() ? std::string(" (the drawing has no ink darker than the paper)")
                                                     : " (inks found: " + candidates + ")"));
    }
    o.colours = choice.colours;
    if (o.colours.empty()) o.colours = {Rgb{0, 0, 0}};  // --force with nothing wall-like: dark ink
  } else {
    ink = {{"chosen_by", "--colour"}};
  }
  nlohmann::json colours = nlohmann::json::array();
  for (const Rgb& c : o.colours) colours.push_back(formatColour(c));
  ink["colours"] = colours;
  summary["ink"] = ink;
  const GreyImage walls = extractWalls(drawing, ppm, o, &rep);
  const WallPlausibility judged = judgeWalls(walls, rep.pixelsPerMetre, inkBoundingBox(drawing, o.reduce));
  summary["plausibility"] = {{"plausible", judged.plausible}, {"wall_m2", judged.wallArea},
                             {"ink_box_m2", judged.inkBoxArea}, {"wall_fraction", judged.wallFraction},
                             {"rooms", judged.rooms}, {"problem", judged.problem}};
  if (!judged.plausible) {
    const std::string what = judged.problem + " with ink " + colours.dump() + " (" + formatted("%.1f", judged.wallArea) +
                             " m^2 of walls, " + std::to_string(judged.rooms) + " rooms)";
    if (!a.force) {
      throw InputError(path, what + "; check the scale, give the wall ink with --colour" +
                                 (candidates.empty() ? "" : " (inks found: " + candidates + ")") + ", or --force");
    }
    ctx.say("warning: " + path + ": " + what + " (written anyway: --force)");
  }
  return walls;
}

nlohmann::json reportJson(const WallExtractionReport& r) {
  return {{"size_px", {r.width, r.height}},    {"pixels_per_metre", r.pixelsPerMetre}, {"ink_pixels", r.inkPixels},
          {"outline_spacing_m", r.outlineSpacing}, {"close_m", r.closeGap},
          {"filled_pixels", r.filledPixels},   {"wall_pixels", r.wallPixels},
          {"seconds", {{"ink", r.secondsInk}, {"morphology", r.secondsMorphology}}}};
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
  std::string image, output, truth, overlay, reference;
  double ppm = 0.0, ppf = 0.0;
  ExtractionArgs x;
};

/// --reference X1,Y1,X2,Y2,METRES: two pixels of the drawing and their distance in metres.
double referenceScale(const std::string& text) {
  std::vector<double> v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw std::invalid_argument("--reference: '" + part + "' is not a number (expected X1,Y1,X2,Y2,METRES)");
    }
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (v.size() != 5) throw std::invalid_argument("--reference: expected X1,Y1,X2,Y2,METRES, got '" + text + "'");
  const double pixels = std::hypot(v[2] - v[0], v[3] - v[1]);
  if (!(v[4] > 0.0) || !(pixels > 0.0)) throw std::invalid_argument("--reference: the points must differ and the distance be > 0");
  return pixels / v[4];
}

void runWalls(Context& ctx, const WallsArgs& a) {
  if ((a.ppm > 0) + (a.ppf > 0) + !a.reference.empty() != 1)
    throw std::invalid_argument("floorplan walls: give exactly one of --pixels-per-metre, --pixels-per-foot and --reference");
  if (!a.overlay.empty() && a.truth.empty()) throw std::invalid_argument("floorplan walls: --overlay needs --truth");
  io::refuseToOverwriteInput(a.output, {a.image, a.truth});
  if (!a.overlay.empty()) io::refuseToOverwriteInput(a.overlay, {a.image, a.truth});
  prepareOutputFile(a.output);
  if (!a.overlay.empty()) prepareOutputFile(a.overlay, "--overlay");
  const double ppm = a.ppm > 0 ? a.ppm : a.ppf > 0 ? a.ppf / 0.3048 : referenceScale(a.reference);
  WallExtractionReport rep;
  nlohmann::json checks = nlohmann::json::object();
  const GreyImage walls = extractCheckedWalls(ctx, a.image, io::readImage(a.image), ppm, a.x, rep, checks);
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
  ctx.summary.update(checks);
  ctx.summary["drawing_pixels_per_metre"] = ppm;
  addInput(ctx.summary, a.image, FileKind::Image);
  addInput(ctx.summary, a.truth, FileKind::Image);
  addOutput(ctx.summary, a.output, FileKind::Image);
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
    addOutput(ctx.summary, a.overlay, FileKind::Picture);
  }
}

// ------------------------------------------------------------------------------------------------
struct MlstructArgs {
  std::string plan, outDir, floor;
  double wallHeight = 2.6, slabThickness = 0.2, voxel = 0.05, margin = 1.0, storeyHeight = 0.0;
  bool stack = false;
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

/// One floor's model images in the dataset's world frame: pixel (c, r) of `walls` is world
/// (left + (c + 0.5) / scale, top - (r + 0.5) / scale).
struct FloorImages {
  std::string id;
  GreyImage walls, slab;
  double scale = 0.0, left = 0.0, top = 0.0;
  WallScore score;
  double seconds = 0.0;
};

/// Extracts, scores and writes one floor into `dir` (walls_full, truth, overlay, walls, slab,
/// plan.json); the images for stacking.
FloorImages runFloor(Context& ctx, const MlstructArgs& a, const MlstructPlan& plan, const std::string& dir,
                     nlohmann::json& summary) {
  Stopwatch sw;
  ensureDirectory(dir);
  WallExtractionReport rep;
  const GreyImage walls = extractCheckedWalls(ctx, plan.image, io::readImage(plan.image), plan.pixelsPerMetre, a.x, rep, summary);
  const double s = rep.pixelsPerMetre;
  const GreyImage truth = rasterizePolygons(plan.walls, walls.width, walls.height, s);
  const WallScore score = scoreWalls(walls, truth);
  const auto out = [&](const std::string& f) { return (std::filesystem::path(dir) / f).string(); };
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
  const GreyImage slab = plan.slabs.empty() ? GreyImage(walls.width, walls.height, 0)
                                            : rasterizePolygons(plan.slabs, walls.width, walls.height, s);
  FloorImages f;
  f.id = plan.floorId;
  f.walls = crop(walls, c0, r0, c1 - c0, r1 - r0);
  f.slab = crop(slab, c0, r0, c1 - c0, r1 - r0);
  f.scale = s;
  f.left = c0 / s;
  f.top = -r0 / s;
  f.score = score;
  io::writePng(out("walls.png"), f.walls);
  io::writePng(out("slab.png"), f.slab);
  const int downscale = std::max(1, static_cast<int>(std::lround(a.voxel * s)));
  const nlohmann::json config = {
      {"name", std::filesystem::path(a.plan).stem().string() + "_" + plan.floorId},
      {"_comment", "written by voxnav floorplan mlstruct from " + a.plan + ", floor " + plan.floorId},
      {"scale", {{"pixels_per_metre", s}}},
      {"downscale", downscale},
      {"origin", {c0 / s, -r1 / s}},
      {"slabs", {{{"image", "slab.png"}, {"elevation", 0.0}, {"thickness", a.slabThickness}}}},
      {"storeys", {{{"walls", "walls.png"}, {"slab", 0}, {"height", a.wallHeight}}}}};
  io::writeTextFile(out("plan.json"), config.dump(2) + "\n");
  f.seconds = sw.seconds();
  summary.update(reportJson(rep));
  summary["floor"] = plan.floorId;
  summary["drawing"] = plan.image;
  summary["drawing_pixels_per_metre"] = plan.pixelsPerMetre;
  summary["truth_rectangles"] = plan.walls.size();
  summary["score"] = scoreJson(score);
  summary["config"] = out("plan.json");
  summary["voxel_size_m"] = downscale / s;
  summary["seconds"]["total"] = f.seconds;
  for (const char* name : {"walls_full.png", "truth.png", "walls.png", "slab.png"}) {
    summary["outputs"].push_back(fileJson(out(name), FileKind::Image));
  }
  summary["outputs"].push_back(fileJson(out("overlay.png"), FileKind::Picture));
  summary["outputs"].push_back(fileJson(out("plan.json"), FileKind::FloorplanConfig));
  char line[240];
  std::snprintf(line, sizeof line, "floor %s: IoU %.3f, precision %.3f, recall %.3f (%zu rectangles, %.4g px/m, %.1f s) -> %s",
                plan.floorId.c_str(), score.iou, score.precision, score.recall, plan.walls.size(), plan.pixelsPerMetre,
                f.seconds, dir.c_str());
  ctx.say(line);
  return f;
}

/// The floors in one frame, bottom up in the file's order, storey i at i * storeyHeight: their
/// walls and slabs resampled (nearest pixel) onto a common grid at the finest floor's scale that
/// covers them all, and a config for `voxnav build floorplan`.
nlohmann::json writeStack(const MlstructArgs& a, const std::vector<FloorImages>& floors, const std::string& dir) {
  ensureDirectory(dir);
  double left = INFINITY, top = -INFINITY, right = -INFINITY, bottom = INFINITY, scale = 0.0;
  for (const FloorImages& f : floors) {
    left = std::min(left, f.left);
    top = std::max(top, f.top);
    right = std::max(right, f.left + f.walls.width / f.scale);
    bottom = std::min(bottom, f.top - f.walls.height / f.scale);
    scale = std::max(scale, f.scale);
  }
  const int width = static_cast<int>(std::ceil((right - left) * scale)), height = static_cast<int>(std::ceil((top - bottom) * scale));
  const double storeyHeight = a.storeyHeight > 0.0 ? a.storeyHeight : a.wallHeight + a.slabThickness;
  nlohmann::json slabs = nlohmann::json::array(), storeys = nlohmann::json::array(), written = nlohmann::json::array();
  for (std::size_t i = 0; i < floors.size(); ++i) {
    const FloorImages& f = floors[i];
    GreyImage walls(width, height, 255), slab(width, height, 255);
    for (int r = 0; r < height; ++r) {
      const double y = top - (r + 0.5) / scale;
      const int fr = static_cast<int>(std::floor((f.top - y) * f.scale));
      if (fr < 0 || fr >= f.walls.height) continue;
      for (int c = 0; c < width; ++c) {
        const double x = left + (c + 0.5) / scale;
        const int fc = static_cast<int>(std::floor((x - f.left) * f.scale));
        if (fc < 0 || fc >= f.walls.width) continue;
        const std::size_t src = static_cast<std::size_t>(fc) + static_cast<std::size_t>(f.walls.width) * static_cast<std::size_t>(fr);
        const std::size_t dst = static_cast<std::size_t>(c) + static_cast<std::size_t>(width) * static_cast<std::size_t>(r);
        walls.pixels[dst] = f.walls.pixels[src];
        slab.pixels[dst] = f.slab.pixels[src];
      }
    }
    const std::string wallsName = "walls_" + f.id + ".png", slabName = "slab_" + f.id + ".png";
    io::writePng((std::filesystem::path(dir) / wallsName).string(), walls);
    io::writePng((std::filesystem::path(dir) / slabName).string(), slab);
    written.push_back(fileJson((std::filesystem::path(dir) / wallsName).string(), FileKind::Image));
    written.push_back(fileJson((std::filesystem::path(dir) / slabName).string(), FileKind::Image));
    slabs.push_back({{"image", slabName}, {"elevation", static_cast<double>(i) * storeyHeight}, {"thickness", a.slabThickness}});
    storeys.push_back({{"walls", wallsName}, {"slab", i}, {"height", a.wallHeight}});
  }
  const int downscale = std::max(1, static_cast<int>(std::lround(a.voxel * scale)));
  const nlohmann::json config = {{"name", std::filesystem::path(a.plan).stem().string() + "_stacked"},
                                 {"_comment", "written by voxnav floorplan mlstruct --stack from " + a.plan},
                                 {"scale", {{"pixels_per_metre", scale}}},
                                 {"downscale", downscale},
                                 {"origin", {left, top - height / scale}},
                                 {"slabs", slabs},
                                 {"storeys", storeys}};
  const std::string file = (std::filesystem::path(dir) / "plan.json").string();
  io::writeTextFile(file, config.dump(2) + "\n");
  written.push_back(fileJson(file, FileKind::FloorplanConfig));
  return {{"config", file},          {"storey_count", floors.size()}, {"storey_height_m", storeyHeight},
          {"size_px", {width, height}}, {"pixels_per_metre", scale},      {"outputs", written}};
}

void runMlstruct(Context& ctx, const MlstructArgs& a) {
  if (!(a.wallHeight > 0) || !(a.slabThickness > 0) || !(a.voxel > 0) || !(a.margin >= 0) || !(a.storeyHeight >= 0)) {
    throw std::invalid_argument(
        "floorplan mlstruct: --wall-height, --slab-thickness and --voxel must be > 0, --margin and --storey-height >= 0");
  }
  std::vector<MlstructPlan> plans = readMlstructPlans(a.plan, io::tryReadTextFile);
  if (!a.floor.empty()) {
    std::vector<MlstructPlan> one;
    std::string ids;
    for (MlstructPlan& p : plans) {
      ids += (ids.empty() ? "" : ", ") + p.floorId;
      if (p.floorId == a.floor) one.push_back(std::move(p));
    }
    if (one.empty()) throw InputError(a.plan, "has no floor '" + a.floor + "' (its floors: " + ids + ")");
    plans = std::move(one);
  }
  for (const MlstructPlan& p : plans) {  // every drawing exists before anything is written
    if (!std::filesystem::exists(p.image)) throw InputError(p.image, "no such file (the drawing of floor " + p.floorId + " in " + a.plan + ")");
  }
  ensureDirectory(a.outDir);
  const bool single = plans.size() == 1 && !a.stack;
  std::vector<FloorImages> floors;
  nlohmann::json list = nlohmann::json::array();
  std::vector<std::string> failures;
  double iouSum = 0.0;
  for (const MlstructPlan& p : plans) {
    nlohmann::json summary = nlohmann::json::object();
    const std::string dir = single ? a.outDir : (std::filesystem::path(a.outDir) / ("floor_" + p.floorId)).string();
    try {
      floors.push_back(runFloor(ctx, a, p, dir, summary));
      iouSum += floors.back().score.iou;
    } catch (const InputError& e) {
      if (plans.size() == 1) throw;
      failures.push_back(e.what());
      summary["floor"] = p.floorId;
      summary["error"] = e.what();
      ctx.say(std::string("error: ") + e.what());
    }
    addOutputs(ctx.summary, summary["outputs"]);  // the floor's files, in the command's list
    summary.erase("outputs");
    list.push_back(summary);
  }
  ctx.summary["floors"] = list;
  addInput(ctx.summary, a.plan, FileKind::MlstructPlan);
  for (const MlstructPlan& p : plans) addInput(ctx.summary, p.image, FileKind::Image);
  if (!floors.empty()) {
    ctx.summary["mean_iou"] = iouSum / static_cast<double>(floors.size());
    if (plans.size() > 1) ctx.say("mean IoU over " + std::to_string(floors.size()) + " floors: " + formatted("%.3f", iouSum / static_cast<double>(floors.size())));
  }
  if (a.stack && !floors.empty()) {
    ctx.summary["stack"] = writeStack(a, floors, (std::filesystem::path(a.outDir) / "stacked").string());
    addOutputs(ctx.summary, ctx.summary["stack"]["outputs"]);
    ctx.summary["stack"].erase("outputs");
    ctx.say("stacked config for `voxnav build floorplan`: " + ctx.summary["stack"]["config"].get<std::string>());
  }
  if (!failures.empty()) {
    ctx.summary["failed_floors"] = failures;
    ctx.exitCode = ExitCode::BadInput;  // the other floors are written; the failed ones are named above
  }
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
  cw->add_option("--pixels-per-metre,--scale", w->ppm, "The drawing's scale (pixels per metre)");
  cw->add_option("--pixels-per-foot", w->ppf, "The drawing's scale (pixels per foot)");
  cw->add_option("--reference", w->reference,
                 "The drawing's scale from a measured reference X1,Y1,X2,Y2,METRES: two pixels (column, row) and "
                 "their distance (m)");
  cw->add_option("--truth", w->truth, "A walls image of the truth at the output's size: print IoU, precision, recall");
  cw->add_option("--overlay", w->overlay, "With --truth: a picture of the agreement (black both, red extra, blue missed)");
  addExtractionOptions(cw, w->x);

  auto m = std::make_shared<MlstructArgs>();
  CLI::App* cm = fp->add_subcommand(
      "mlstruct", "Walls of an MLStructFP plan (fp.json + drawings), every floor or --floor ID, scored against its wall "
                  "rectangles; per floor walls_full.png, truth.png, overlay.png, and walls.png + slab.png + plan.json for "
                  "`voxnav build floorplan`; --stack: the floors as one multi-storey config");
  cm->add_option("plan", m->plan, "The MLStructFP JSON (fp.json)")->required()->check(CLI::ExistingFile);
  cm->add_option("-o,--output", m->outDir, "Output directory (one sub-folder floor_ID per floor when there are several)")->required();
  cm->add_option("--floor", m->floor, "Only this floor (its id in fp.json); default: every floor");
  cm->add_flag("--stack", m->stack, "Also write stacked/plan.json: the floors bottom up in the file's order, one storey each");
  cm->add_option("--storey-height", m->storeyHeight, "With --stack: floor to floor height (m); 0: wall height + slab thickness")
      ->capture_default_str();
  cm->add_option("--wall-height", m->wallHeight, "Wall height in the config (m)")->capture_default_str();
  cm->add_option("--slab-thickness", m->slabThickness, "Slab thickness in the config (m)")->capture_default_str();
  cm->add_option("--voxel", m->voxel, "Wanted voxel size (m): the config's downscale is the nearest whole number of pixels")
      ->capture_default_str();
  cm->add_option("--margin", m->margin, "The model's images: the slab outline's box plus this margin (m)")->capture_default_str();
  addExtractionOptions(cm, m->x);

  return {fp, [w, cw, m, cm](Context& ctx) {
            if (cw->parsed()) runWalls(ctx, *w);
            if (cm->parsed()) runMlstruct(ctx, *m);
          }};
}

}  // namespace voxnav::cli

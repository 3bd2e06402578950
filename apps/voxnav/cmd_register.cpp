/// \file cmd_register.cpp
/// \brief `voxnav register SCANS... -o DIR`: scans with approximate poses aligned to each other
///        (ICP, GICP or NDT through PCL; docs/registration.md). Writes the corrected poses as a
///        stations file (poses.csv), the per-scan figures (registration.json) and every scan
///        moved to its corrected pose in the formats of `--formats` (<name>.pcd with VIEWPOINT =
///        corrected pose by default; <name>.ply; scans.e57 with every scan and its pose).
///
/// Memory: registration needs the downsampled scans only, so each input is read, downsampled
/// (one point per voxel of --voxel-size, as ScanRegistration would) and dropped; after
/// registration each input file is read again, its scans moved and written, and dropped. The
/// peak is the largest input file plus the downsampled scans, not every full scan at once.
/// Levelling runs on the downsampled scans.
///
/// Registered scans as PCD or PLY: a scan read from an organised PCD (HEIGHT > 1) is written
/// organised again (PCD), every point moved by its correction and the NaN points of its no-return
/// beams kept, so the carver infers the same miss directions as from the input. Scans from other
/// sources (3DTK, PTX, E57, unorganised PCD/PLY) keep no beam layout in a ScanCloud: their
/// returns are written as an unorganised cloud with the corrected pose, and their misses (PTX,
/// E57) are not written (registration.json says so per scan: "misses_written"). The E57 output
/// keeps every scan's misses, turned with its correction.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/io/threedtk.h>
#include <voxnav/registration/levelling.h>
#include <voxnav/registration/scan_registration.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "json_summary.h"
#include "output_formats.h"

namespace voxnav::cli {
namespace {

namespace fs = std::filesystem;

struct RegisterArgs {
  std::vector<std::string> scans;
  std::string outDir;
  std::string method = "gicp";
  std::string reference;
  double voxelSize = 0.05, maxDistance = 0.5;
  double inlierDistance = NAN, maxFitness = NAN;
  double minInliers = 0.3, minObservability = 0.02, ndtResolution = 0.5;
  double epsTranslation = 1e-4, epsRotation = 1e-3;
  int maxIterations = 100;
  std::string level = "auto";
  double maxTilt = 10.0;
  std::string formats = "pcd", pcdCompression = "none";
};

const std::vector<std::string> kRegisterFormats = {"pcd", "e57", "ply"};

/// A scan as read, full size, with the organised layout when it came from an organised PCD.
struct FullScan {
  ScanCloud cloud;
  bool organised = false;
  io::OrganisedCloud layout;  ///< when organised: the points as read (world, NaN for no return)
};

/// Where an input scan came from (registration holds its downsampled ScanCloud beside it).
struct InputScan {
  std::string file;            ///< the file or 3DTK directory it came from
  bool organised = false;      ///< read from an organised PCD
  std::size_t points = 0;      ///< returns as read
  std::size_t misses = 0;      ///< misses as read
};

bool hasExtension(const std::string& path, const char* ext) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ext;
}

/// A name that is valid in a stations file and as a file name (stations.h): letters, digits, _ - .
std::string safeName(const std::string& name) {
  std::string s = name.substr(0, 64);
  for (char& c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  }
  if (s.empty() || s.front() == '.') s.insert(s.begin(), 's');
  return s.substr(0, 64);
}

/// Every scan of one input (a file, or a 3DTK directory: scan000.3d, scan001.3d, ...). Without
/// `returns`, an organised PCD's ScanCloud gets only its name and pose (its layout holds the
/// points; inferring the misses' directions is the costly part).
std::vector<FullScan> readFullScans(const std::string& p, bool returns = true) {
  std::vector<FullScan> out;
  if (fs::is_directory(p)) {
    for (ScanCloud& c : io::readThreeDtkDirectory(p)) out.push_back({std::move(c), false, {}});
  } else if (hasExtension(p, ".pcd")) {
    FullScan s;
    s.layout = io::readOrganisedCloud(p);
    const std::string name = fs::path(p).stem().string();
    if (s.layout.organised()) {
      s.organised = true;
      if (returns) {
        s.cloud = scanCloudFromOrganised(s.layout.points, s.layout.width, s.layout.height, s.layout.viewpoint, name);
      } else {
        s.cloud.name = name;
        s.cloud.pose = s.layout.viewpoint;
      }
    } else {
      s.cloud.name = name;
      s.cloud.pose = s.layout.viewpoint;
      for (const auto& q : s.layout.points) {
        if (q.allFinite()) s.cloud.points.push_back(q);
      }
      s.layout = {};
    }
    out.push_back(std::move(s));
  } else {
    for (ScanCloud& c : io::readScans(p)) out.push_back({std::move(c), false, {}});
  }
  for (FullScan& s : out) s.cloud.name = safeName(s.cloud.name);
  return out;
}

/// Every input scan, downsampled to one point per `voxelSize` voxel (what ScanRegistration would
/// do) as soon as it is read: `clouds` gets the downsampled scans (pose, safe name), the result
/// where each came from.
std::vector<InputScan> readInputs(const std::vector<std::string>& paths, double voxelSize, std::vector<ScanCloud>& clouds) {
  std::vector<InputScan> out;
  for (const std::string& p : paths) {
    for (FullScan& s : readFullScans(p)) {
      ScanCloud c;
      c.name = s.cloud.name;
      c.pose = s.cloud.pose;
      c.maxRange = s.cloud.maxRange;
      c.points = voxelDownsample(s.cloud.points, voxelSize);
      clouds.push_back(std::move(c));
      out.push_back({p, s.organised, s.cloud.points.size(), s.cloud.misses.size()});
    }
  }
  std::map<std::string, std::string> seen;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto [it, added] = seen.emplace(clouds[i].name, out[i].file);
    if (!added) {
      throw std::invalid_argument("two scans are named '" + clouds[i].name + "' (" + it->second + " and " + out[i].file +
                                  "); the outputs are named after the scans");
    }
  }
  return out;
}

nlohmann::json poseJson(const Pose& p) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const Eigen::Quaterniond q = p.orientation.normalized();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  const double yaw = std::atan2(R(1, 0), R(0, 0)), pitch = std::asin(sp), roll = std::atan2(R(2, 1), R(2, 2));
  return {{"position_m", {p.position.x(), p.position.y(), p.position.z()}},
          {"yaw_pitch_roll_deg", {yaw * kDeg, pitch * kDeg, roll * kDeg}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json transformJson(const Eigen::Isometry3d& t) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const Eigen::AngleAxisd aa(t.linear());
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) m.push_back({t.matrix()(r, 0), t.matrix()(r, 1), t.matrix()(r, 2), t.matrix()(r, 3)});
  return {{"translation_m", {t.translation().x(), t.translation().y(), t.translation().z()}},
          {"rotation_deg", aa.angle() * kDeg},
          {"rotation_axis", {aa.axis().x(), aa.axis().y(), aa.axis().z()}},
          {"matrix", m}};
}

/// NaN (no inliers) as JSON null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// Where and how the registered scans are written.
struct RegisteredOutputs {
  std::string dir;
  OutputFormats formats;
  io::CloudWriteOptions encoding;
  io::E57Writer* e57 = nullptr;  ///< scans.e57, when chosen
};

/// The scan moved to its corrected pose, in the chosen formats (see the file comment); returns
/// the files written (scans.e57 aside).
std::vector<std::string> writeRegisteredScan(FullScan& in, const ScanAlignment& a, const RegisteredOutputs& o) {
  const std::string& name = in.cloud.name;
  auto out = [&](const std::string& ext) { return (fs::path(o.dir) / (name + ext)).string(); };
  std::vector<std::string> files;
  if (in.organised) {
    ScanResult r;
    r.station = Station{name, a.corrected};
    r.hits = in.layout.finiteCount();
    r.image.rows = in.layout.height;
    r.image.columns = in.layout.width;
    r.points = std::move(in.layout.points);
    for (auto& p : r.points) {
      if (p.allFinite()) p = (a.correction * p.cast<double>()).cast<float>();
    }
    r.beams = r.points.size();
    for (const char* ext : {".pcd", ".ply"}) {
      if (ext == std::string(".pcd") ? !o.formats.pcd : !o.formats.ply) continue;
      io::writeOrganisedCloud(out(ext), r, o.encoding);
      files.push_back(name + ext);
    }
    if (o.e57) o.e57->add(scanCloudFromOrganised(r.points, r.image.columns, r.image.rows, a.corrected, name));
    return files;
  }
  applyCorrection(in.cloud, a.correction);
  in.cloud.pose = a.corrected;
  for (const char* ext : {".pcd", ".ply"}) {
    if (ext == std::string(".pcd") ? !o.formats.pcd : !o.formats.ply) continue;
    io::writePointCloud(out(ext), in.cloud.points, a.corrected, o.encoding);
    files.push_back(name + ext);
  }
  if (o.e57) o.e57->add(in.cloud);
  return files;
}

void runRegister(Context& ctx, const RegisterArgs& a) {
  ScanRegistration reg;
  reg.setMethod(parseRegistrationMethod(a.method));
  reg.setVoxelSize(a.voxelSize);
  reg.setMaxCorrespondenceDistance(a.maxDistance);
  reg.setMaxIterations(a.maxIterations);
  reg.setConvergenceThresholds(a.epsTranslation, a.epsRotation);
  if (!std::isnan(a.inlierDistance)) reg.setInlierDistance(a.inlierDistance);
  if (!std::isnan(a.maxFitness)) reg.setMaxFitness(a.maxFitness);
  reg.setMinInlierFraction(a.minInliers);
  reg.setMinObservability(a.minObservability);
  reg.setNdtResolution(a.ndtResolution);

  const OutputFormats formats = parseOutputFormats(a.formats, kRegisterFormats);
  // The parameters are checked before any scan is read (the downsampling below uses --voxel-size),
  // against one placeholder scan; the real ones are set after reading.
  const std::vector<ScanCloud> placeholder(1);
  reg.setInputScans(placeholder);
  reg.validate();
  ensureDirectory(a.outDir);  // before minutes of reading and registering
  Stopwatch sw;
  std::vector<ScanCloud> clouds;  // the downsampled scans: all that registration and levelling need
  std::optional<StepProgress> step(std::in_place, ctx, "reading and downsampling " + std::to_string(a.scans.size()) + " scan files");
  const std::vector<InputScan> inputs = readInputs(a.scans, reg.voxelSize(), clouds);
  step.reset();
  const double readSeconds = sw.seconds();
  if (inputs.size() < 2) {
    throw std::invalid_argument("register needs at least two scans, got " + std::to_string(inputs.size()));
  }
  std::size_t reference = 0;
  if (!a.reference.empty()) {
    const auto it = std::find_if(clouds.begin(), clouds.end(),
                                 [&](const ScanCloud& s) { return s.name == a.reference; });
    if (it == clouds.end()) {
      std::string names;
      for (const auto& s : clouds) names += (names.empty() ? "" : ", ") + s.name;
      throw std::invalid_argument("--reference '" + a.reference + "' names no scan (scans: " + names + ")");
    }
    reference = static_cast<std::size_t>(it - clouds.begin());
  }
  reg.setReference(reference);
  reg.setInputScans(clouds);  // borrowed until compute() returns
  reg.validate();             // a bad parameter fails before any output is made

  ensureDirectory(a.outDir);
  std::vector<std::string> inputFiles;
  for (const auto& s : inputs) inputFiles.push_back(s.file);
  auto out = [&](const std::string& name) { return (fs::path(a.outDir) / name).string(); };
  for (const auto& s : clouds) {
    for (const char* ext : {".pcd", ".ply"}) io::refuseToOverwriteInput(out(s.name + ext), inputFiles);
  }
  for (const char* f : {"poses.csv", "registration.json", "scans.e57"}) io::refuseToOverwriteInput(out(f), inputFiles);

  RegistrationResult result;
  step.emplace(ctx, "registering " + std::to_string(clouds.size()) + " scans");
  reg.compute(result);
  step.reset();

  // Levelling (levelling.h): each scan's own floor made horizontal by a rotation about its
  // scanner, which also removes the pitch and roll errors that registration leaves along a
  // featureless corridor (0.8 degrees is 11 cm of floor height at 8 m); a scan without a floor of
  // its own is turned with the floor of all registered scans together.
  std::vector<LevellingResult> levels(inputs.size());
  LevellingResult global;
  if (a.level != "off") {
    std::vector<ScanCloud> registered = clouds;
    for (std::size_t i = 0; i < registered.size(); ++i) applyCorrection(registered[i], result.scans[i].correction);
    LevellingSettings ls;
    ls.maxTiltDeg = a.maxTilt;
    ls.reference = reference;
    global = findLevelling(registered, ls);
    std::size_t levelled = 0;
    double maxTilt = 0.0;
    for (std::size_t i = 0; i < registered.size(); ++i) {
      LevellingSettings own = ls;
      own.reference = 0;
      LevellingResult r = a.level == "per-scan" ? findLevelling({registered[i]}, own) : global;
      if (!r.found && global.found) {
        r = global;
        r.reason = "no floor of its own: the floor of all scans";
      }
      // auto: level a tilt the voxels would show (over 0.1 degrees), keep the frame otherwise.
      const bool apply = r.found && (a.level == "on" || r.tiltDeg > 0.1);
      if (!apply && a.level == "on") {
        throw std::invalid_argument("--level on: scan '" + result.scans[i].name + "': " + (r.found ? "no tilt" : r.reason));
      }
      if (apply) {
        ScanAlignment& sa = result.scans[i];
        sa.correction = r.correction * sa.correction;
        sa.corrected = toPose(r.correction * toIsometry(sa.corrected));
        ++levelled;
        maxTilt = std::max(maxTilt, r.tiltDeg);
      }
      r.found = apply;
      levels[i] = r;
    }
    if (levelled > 0) {
      ctx.say("levelled " + std::to_string(levelled) + " of " + std::to_string(inputs.size()) +
              " scans on their floor (tilted up to " + formatted("%.2f", maxTilt) + " degrees; all scans together " +
              (global.found ? formatted("%.2f", global.tiltDeg) + " degrees)" : std::string("no floor)")));
    } else {
      ctx.say("not levelled: " + (global.found ? std::string("no tilt") : global.reason));
    }
  }

  Stopwatch ws;
  std::vector<Station> stations;
  nlohmann::json perScan = nlohmann::json::array();
  std::vector<std::string> files;
  // Each input read again, its scans moved and written, then dropped (see the file comment).
  RegisteredOutputs ro;
  ro.dir = a.outDir;
  ro.formats = formats;
  ro.encoding.pcd = pcdEncodingFor(a.pcdCompression);
  std::unique_ptr<io::E57Writer> e57;
  if (formats.e57) e57 = std::make_unique<io::E57Writer>(out("scans.e57"));
  ro.e57 = e57.get();
  for (std::size_t i = 0; i < inputs.size();) {
    const std::string file = inputs[i].file;
    for (FullScan& full : readFullScans(file, /*returns=*/false)) {
      if (i >= inputs.size() || full.cloud.name != clouds[i].name) {
        throw InputError(file, "changed while it was being registered (read again, its scans differ)");
      }
      const std::vector<std::string> written = writeRegisteredScan(full, result.scans[i], ro);
      files.insert(files.end(), written.begin(), written.end());
      ++i;
    }
  }
  if (e57) {
    e57->close();
    files.push_back("scans.e57");
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const ScanAlignment& s = result.scans[i];
    const InputScan& in = inputs[i];
    stations.push_back(Station{s.name, s.corrected});
    nlohmann::json j;
    j["name"] = s.name;
    j["file"] = in.file;
    j["reference"] = s.reference;
    j["converged"] = s.converged;
    j["pcl_converged"] = s.pclConverged;
    j["reason"] = s.reason;
    j["initial"] = poseJson(s.initial);
    j["corrected"] = poseJson(s.corrected);
    j["correction"] = transformJson(s.correction);
    j["found"] = transformJson(s.found);
    j["shift_m"] = s.shiftM;
    j["rotation_deg"] = s.rotationDeg;
    j["fitness_m2"] = number(s.fitness);
    j["rms_m"] = number(s.rms);
    j["inlier_fraction"] = s.inlierFraction;
    j["plane_rms_m"] = number(s.planeRms);
    j["initial_fitness_m2"] = number(s.initialFitness);
    j["initial_plane_rms_m"] = number(s.initialPlaneRms);
    j["observability"] = s.observability;
    j["weakest_motion"] = {s.weakestMotion[0], s.weakestMotion[1], s.weakestMotion[2],
                           s.weakestMotion[3], s.weakestMotion[4], s.weakestMotion[5]};
    j["iterations"] = s.iterations;
    j["returns"] = in.points;
    j["source_points"] = s.sourcePoints;
    j["target_points"] = s.targetPoints;
    j["misses"] = in.misses;
    j["misses_written"] = in.organised || in.misses == 0 || formats.e57;
    j["register_s"] = s.seconds;
    perScan.push_back(j);
  }
  nlohmann::json summary;
  summary["method"] = registrationMethodName(result.method);
  summary["parameters"] = {{"voxel_size_m", reg.voxelSize()},
                           {"max_correspondence_distance_m", reg.maxCorrespondenceDistance()},
                           {"max_iterations", reg.maxIterations()},
                           {"epsilon_translation_m", a.epsTranslation},
                           {"epsilon_rotation_deg", a.epsRotation},
                           {"inlier_distance_m", reg.inlierDistance()},
                           {"max_fitness_m2", reg.maxFitness()},
                           {"min_inlier_fraction", reg.minInlierFraction()},
                           {"min_observability", reg.minObservability()},
                           {"ndt_resolution_m", a.ndtResolution}};
  summary["reference"] = result.scans[reference].name;
  summary["scan_count"] = inputs.size();
  summary["converged_count"] = result.convergedCount();
  summary["all_converged"] = result.allConverged();
  summary["scans"] = perScan;
  nlohmann::json lv = nlohmann::json::array();
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const LevellingResult& l = levels[i];
    lv.push_back({{"name", result.scans[i].name},
                  {"levelled", l.found},
                  {"tilt_deg", l.tiltDeg},
                  {"floor_normal", {l.normal.x(), l.normal.y(), l.normal.z()}},
                  {"floor_points", l.inliers},
                  {"points_below_scanner", l.points},
                  {"reason", l.reason}});
  }
  summary["levelling"] = {{"mode", a.level}, {"all_scans_tilt_deg", global.tiltDeg}, {"all_scans_floor_found", global.found},
                          {"scans", lv}};
  summary["seconds"] = {{"read", readSeconds}, {"register", result.seconds}};
  io::writeTextFile(out("registration.json"), summary.dump(2) + "\n");
  io::writeTextFile(out("poses.csv"), io::formatStations(stations));
  files.insert(files.begin(), {"poses.csv", "registration.json"});
  summary["seconds"]["write"] = ws.seconds();
  for (const InputScan& in : inputs) addInput(summary, in.file, FileKind::Scan);
  addOutputs(summary, a.outDir, files);
  ctx.summary = summary;

  for (const ScanAlignment& s : result.scans) {
    if (s.reference) {
      ctx.say(s.name + ": reference (" + std::to_string(s.sourcePoints) + " points after downsampling)");
      continue;
    }
    ctx.say(s.name + ": " + (s.converged ? "converged" : "NOT converged") + ", moved " + formatted("%.3f", s.shiftM) +
            " m and " + formatted("%.2f", s.rotationDeg) + " deg; RMS " + formatted("%.4f", s.rms) + " m, inliers " +
            formatted("%.1f", 100.0 * s.inlierFraction) + "%, observability " + formatted("%.3f", s.observability) + ", " +
            std::to_string(s.iterations) + " iterations, " + formatted("%.2f", s.seconds) + " s");
  }
  ctx.say(std::to_string(result.convergedCount()) + " of " + std::to_string(inputs.size()) + " scans registered (" +
          registrationMethodName(result.method) + "); " + std::to_string(files.size()) + " files in " + a.outDir);
  if (!result.allConverged()) {
    for (const ScanAlignment& s : result.scans) {
      if (!s.converged) {
        std::fprintf(stderr, "voxnav: scan '%s' did not converge: %s (its pose is left as given)\n", s.name.c_str(),
                     s.reason.c_str());
      }
    }
    ctx.exitCode = ExitCode::NotConverged;
  }
}

}  // namespace

Command addRegisterCommand(CLI::App& app) {
  auto a = std::make_shared<RegisterArgs>();
  CLI::App* c = app.add_subcommand(
      "register",
      "Align scans with approximate poses to each other (ICP, GICP or NDT; docs/registration.md). Exit code 5 when "
      "a scan did not converge (the outputs are written all the same, with \"converged\": false)");
  c->add_option("scans", a->scans,
                "Scan files (.pcd, .ply, .3d with its .pose, .ptx, .e57) or 3DTK directories (scan000.3d, ...); the "
                "first scan is the reference unless --reference")
      ->required();
  c->add_option("-o,--output", a->outDir,
                "Output directory (created when missing): poses.csv (a stations file), registration.json and the "
                "registered scans in --formats")
      ->required();
  addOutputFormatOptions(*c, a->formats, a->pcdCompression,
                         "pcd (<name>.pcd, the pose as VIEWPOINT; organised when the input was), e57 (scans.e57: every "
                         "scan with its pose and misses), ply (<name>.ply, the pose in PCL's camera element)");
  c->add_option("--level", a->level,
                "Make each scan's floor horizontal after registration (a rotation about its scanner; a scan without a "
                "floor of its own turns with the floor of all scans): auto (where a plane within --max-tilt of "
                "horizontal holds a fifth of the points below the scanner and is tilted more than 0.1 deg), on (fail "
                "without one) or off (keep the registered frame)")
      ->check(CLI::IsMember({"auto", "on", "per-scan", "off"}))
      ->capture_default_str();
  c->add_option("--max-tilt", a->maxTilt, "Levelling: the most a floor may be tilted (degrees)")->capture_default_str();
  c->add_option("--method", a->method, "Registration method: gicp (plane-to-plane), icp (point-to-point) or ndt")
      ->check(CLI::IsMember({"gicp", "icp", "ndt"}, CLI::ignore_case))
      ->capture_default_str();
  c->add_option("--reference", a->reference, "Name of the scan that stays fixed (file stem; default: the first)");
  c->add_option("--voxel-size", a->voxelSize, "Downsampling voxel edge (m): one point per voxel")->capture_default_str();
  c->add_option("--max-distance", a->maxDistance,
                "Max correspondence distance (m): ICP/GICP ignore pairs farther apart; at least the pose error")
      ->capture_default_str();
  c->add_option("--max-iterations", a->maxIterations,
                "Iteration budget; a scan that uses all of it is not converged")
      ->capture_default_str();
  c->add_option("--epsilon-translation", a->epsTranslation,
                "Converged when an iteration moves the scan less than this (m) ...")
      ->capture_default_str();
  c->add_option("--epsilon-rotation", a->epsRotation, "... and turns it less than this (degrees)")->capture_default_str();
  c->add_option("--inlier-distance", a->inlierDistance,
                "A point within this of the registered scans is an inlier (m; default 3 x --voxel-size)");
  c->add_option("--max-fitness", a->maxFitness,
                "Largest accepted fitness, the inliers' mean squared distance (m^2; default 2 x --voxel-size^2)");
  c->add_option("--min-inliers", a->minInliers, "Smallest accepted inlier fraction (0-1)")->capture_default_str();
  c->add_option("--min-observability", a->minObservability,
                "Smallest accepted observability: the weakest point-to-plane constraint on any motion (0 disables; "
                "~0.33 in a box room, ~0 in a featureless corridor)")
      ->capture_default_str();
  c->add_option("--ndt-resolution", a->ndtResolution, "NDT cell edge (m)")->capture_default_str();
  return {c, [a](Context& ctx) { runRegister(ctx, *a); }};
}

}  // namespace voxnav::cli

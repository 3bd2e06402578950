/// \file cmd_register.cpp
/// \brief `voxnav register SCANS... -o DIR`: scans with approximate poses aligned to each other
///        (ICP, GICP or NDT through PCL; docs/registration.md). Writes the corrected poses as a
///        stations file (poses.csv), the per-scan figures (registration.json) and every scan
///        moved to its corrected pose (<name>.pcd, VIEWPOINT = corrected pose).
///
/// Registered scans as PCD: a scan read from an organised PCD (HEIGHT > 1) is written organised
/// again, every point moved by its correction and the NaN points of its no-return beams kept, so
/// the carver infers the same miss directions as from the input. Scans from other sources (3DTK,
/// PTX, E57, unorganised PCD/PLY) keep no beam layout in a ScanCloud: their returns are written as
/// an unorganised PCD with the corrected VIEWPOINT, and their misses (PTX, E57) are not written
/// (registration.json says so per scan: "misses_written").

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/text_file.h>
#include <voxnav/io/threedtk.h>
#include <voxnav/registration/levelling.h>
#include <voxnav/registration/scan_registration.h>

#include <CLI/CLI.hpp>

#include "cli.h"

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
};

/// One input scan, with the organised layout when it came from an organised PCD.
struct InputScan {
  ScanCloud cloud;
  std::string file;
  bool organised = false;
  io::OrganisedCloud layout;  ///< when organised: the points as read (world, NaN for no return)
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

std::vector<InputScan> readInputs(const std::vector<std::string>& paths) {
  std::vector<InputScan> out;
  for (const std::string& p : paths) {
    if (fs::is_directory(p)) {  // a 3DTK directory: scan000.3d, scan001.3d, ...
      for (ScanCloud& c : io::readThreeDtkDirectory(p)) out.push_back({std::move(c), p, false, {}});
    } else if (hasExtension(p, ".pcd")) {
      InputScan s;
      s.file = p;
      s.layout = io::readOrganisedCloud(p);
      const std::string name = fs::path(p).stem().string();
      if (s.layout.organised()) {
        s.organised = true;
        s.cloud = scanCloudFromOrganised(s.layout.points, s.layout.width, s.layout.height, s.layout.viewpoint, name);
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
      for (ScanCloud& c : io::readScans(p)) out.push_back({std::move(c), p, false, {}});
    }
  }
  std::map<std::string, std::string> seen;
  for (InputScan& s : out) {
    s.cloud.name = safeName(s.cloud.name);
    const auto [it, added] = seen.emplace(s.cloud.name, s.file);
    if (!added) {
      throw std::invalid_argument("two scans are named '" + s.cloud.name + "' (" + it->second + " and " + s.file +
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

/// The scan moved to its corrected pose, as PCD (see the file comment).
void writeRegisteredScan(const std::string& path, const InputScan& in, const ScanAlignment& a) {
  const Eigen::Isometry3d& c = a.correction;
  if (in.organised) {
    ScanResult r;
    r.station = Station{in.cloud.name, a.corrected};
    r.image.rows = in.layout.height;
    r.image.columns = in.layout.width;
    r.points = in.layout.points;
    for (auto& p : r.points) {
      if (p.allFinite()) p = (c * p.cast<double>()).cast<float>();
    }
    r.beams = r.points.size();
    r.hits = in.layout.finiteCount();
    io::writeOrganisedCloud(path, r);
  } else {
    PointSet moved;
    moved.reserve(in.cloud.points.size());
    for (const auto& p : in.cloud.points) moved.push_back((c * p.cast<double>()).cast<float>());
    io::writePointCloud(path, moved, a.corrected.position.cast<float>(), a.corrected.orientation.normalized().cast<float>());
  }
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

  Stopwatch sw;
  std::vector<InputScan> inputs = readInputs(a.scans);
  const double readSeconds = sw.seconds();
  if (inputs.size() < 2) {
    throw std::invalid_argument("register needs at least two scans, got " + std::to_string(inputs.size()));
  }
  std::size_t reference = 0;
  if (!a.reference.empty()) {
    const auto it = std::find_if(inputs.begin(), inputs.end(),
                                 [&](const InputScan& s) { return s.cloud.name == a.reference; });
    if (it == inputs.end()) {
      std::string names;
      for (const auto& s : inputs) names += (names.empty() ? "" : ", ") + s.cloud.name;
      throw std::invalid_argument("--reference '" + a.reference + "' names no scan (scans: " + names + ")");
    }
    reference = static_cast<std::size_t>(it - inputs.begin());
  }
  reg.setReference(reference);
  std::vector<ScanCloud> clouds;
  clouds.reserve(inputs.size());
  for (const auto& s : inputs) clouds.push_back(s.cloud);
  reg.setInputScans(clouds);  // borrowed until compute() returns
  reg.validate();             // a bad parameter fails before any output is made

  ensureDirectory(a.outDir);
  std::vector<std::string> inputFiles;
  for (const auto& s : inputs) inputFiles.push_back(s.file);
  auto out = [&](const std::string& name) { return (fs::path(a.outDir) / name).string(); };
  for (const auto& s : inputs) io::refuseToOverwriteInput(out(s.cloud.name + ".pcd"), inputFiles);
  for (const char* f : {"poses.csv", "registration.json"}) io::refuseToOverwriteInput(out(f), inputFiles);

  RegistrationResult result;
  reg.compute(result);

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
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const ScanAlignment& s = result.scans[i];
    const InputScan& in = inputs[i];
    stations.push_back(Station{s.name, s.corrected});
    writeRegisteredScan(out(s.name + ".pcd"), in, s);
    files.push_back(s.name + ".pcd");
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
    j["points"] = in.cloud.points.size();
    j["source_points"] = s.sourcePoints;
    j["target_points"] = s.targetPoints;
    j["misses"] = in.cloud.misses.size();
    j["misses_written"] = in.organised || in.cloud.misses.empty();
    j["seconds"] = s.seconds;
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
  summary["output_dir"] = a.outDir;
  summary["files"] = files;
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
                "Output directory (created when missing): poses.csv (a stations file), registration.json, <name>.pcd")
      ->required();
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

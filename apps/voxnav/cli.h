#pragma once
/// \file cli.h
/// \brief What every `voxnav` subcommand shares: global options, the JSON summary, timing,
///        and the mapping from exceptions to exit codes (design.md).

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <voxnav/core/errors.h>
#include <voxnav/simulation/scan_simulator.h>

namespace voxnav::cli {

/// Options every command has, and the summary it builds.
struct Context {
  bool json = false;             ///< print the summary as JSON on stdout
  bool quiet = false;            ///< no progress, no human summary
  std::string maxMemory;         ///< --max-memory, e.g. "8G"; empty: 75% of physical memory
  nlohmann::json summary = nlohmann::json::object();
  /// The exit code of a command that completed but did not fully succeed (register: NotConverged).
  ExitCode exitCode = ExitCode::Success;

  /// Prints a line for people on stderr (unless --quiet or --json).
  void say(const std::string& line) const;
};

/// A stopwatch for the per-step timings of the JSON summaries.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Each command registers itself on the app and gives back the function that runs it.
using Runner = std::function<void(Context&)>;
struct Command {
  CLI::App* app;
  Runner run;
};

Command addBuildCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addInfoCommand(CLI::App& app);
Command addDemoCommand(CLI::App& app);
Command addNavigateCommand(CLI::App& app);
Command addSimulateCommand(CLI::App& app);
Command addFloorplanCommand(CLI::App& app);
Command addRegisterCommand(CLI::App& app);
Command addCarveCommand(CLI::App& app);

/// printf-formats one number: formatted("%.2f", 3.14159) == "3.14".
[[nodiscard]] std::string formatted(const char* format, double value);

/// The lines of a Markdown report (report.md), written atomically at the end.
class MarkdownReport {
 public:
  void line(const std::string& s = "");
  void write(const std::string& path) const;

 private:
  std::string text_;
};

/// "X,Y,Z" in metres -> vector; throws std::invalid_argument naming the option.
[[nodiscard]] Eigen::Vector3d parseVec3(const std::string& text, const std::string& option);

/// The directory for outputs: created when missing; throws std::runtime_error when impossible.
void ensureDirectory(const std::string& dir);

/// What the scan simulation of `voxnav simulate` and `voxnav demo` writes (cmd_simulate.cpp).
struct SimulationOptions {
  int threads = 0;             ///< 0: all cores
  bool normals = false;        ///< compute normals (written to the PCDs) and incidence angles
  bool clouds = true;          ///< <name>.pcd (organised, VIEWPOINT) per station and merged.pcd
  bool ply = true;             ///< <name>.ply per station (the returns)
  bool rangePng16 = true;      ///< <name>_range.png (16-bit millimetres)
  bool rangeColour = true;     ///< <name>_range_colour.png
  bool pointViews = true;      ///< scan_<first>.png and scans_all.png
  bool keepScans = false;      ///< keep every ScanResult in the outcome (memory: ~16 bytes per beam)
  std::string prefix;          ///< file name prefix inside the output directory
  std::vector<std::string> inputs;  ///< files the run reads: never overwritten
};

struct SimulationOutcome {
  std::vector<ScanResult> scans;      ///< with keepScans; else empty
  std::vector<std::string> files;     ///< written, relative to the output directory
  std::vector<std::string> pictures;  ///< written PNGs, relative to the output directory
  nlohmann::json summary;             ///< beams, hits, rays per second, per-station figures
};

/// Simulates every station in `scene` with `scanner` and writes the files of `o` into `outDir`.
/// \param[in] sceneBounds the box the point views frame (m; the scene's bounds).
[[nodiscard]] SimulationOutcome runSimulation(const RayScene::ConstPtr& scene, const Eigen::AlignedBox3d& sceneBounds,
                                              const std::vector<Station>& stations, const ScannerModel& scanner,
                                              const SimulationOptions& o, const std::string& outDir);

}  // namespace voxnav::cli

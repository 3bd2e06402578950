#pragma once
/// \file cli.h
/// \brief What every `voxnav` subcommand shares: global options, the JSON summary, timing,
///        and the mapping from exceptions to exit codes (design.md).

#include <chrono>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <voxnav/core/errors.h>
#include <voxnav/core/format.h>

// CLI11 only where options are declared (the cmd_*.cpp files and main.cpp): its header costs
// seconds per translation unit.
namespace CLI {
class App;
}  // namespace CLI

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
Command addPlanCommand(CLI::App& app);
Command addStudyCommand(CLI::App& app);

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

}  // namespace voxnav::cli

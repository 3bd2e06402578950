#pragma once
/// \file cli.h
/// \brief What every `voxnav` subcommand shares: global options, the JSON summary, timing,
///        and the mapping from exceptions to exit codes (design.md).

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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

  /// Warnings of this run, in order (printed by warn(), and kept for the JSON summary).
  std::vector<std::string> warnings;

  /// Prints a line for people on stderr (unless --quiet or --json).
  void say(const std::string& line) const;
  /// A warning: "voxnav: warning: LINE" on stderr (also with --json, not with --quiet), and kept
  /// in `warnings`.
  void warn(const std::string& line);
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

/// A step of a command, shown on a terminal while it runs: once it has taken a second,
/// "voxnav: LABEL... 3.2 s" is redrawn every quarter second by a background thread (the step
/// itself needs no progress calls), and finished with its time when the step ends. Silent when
/// stderr is not a terminal, and with --quiet or --json, so logs and pipes stay clean.
class StepProgress {
 public:
  StepProgress(const Context& ctx, std::string label);
  ~StepProgress();
  StepProgress(const StepProgress&) = delete;
  StepProgress& operator=(const StepProgress&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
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
Command addExportCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);
Command addStudyCommand(CLI::App& app);

/// The lines of a Markdown report (report.md), written atomically at the end.
class MarkdownReport {
 public:
  void line(const std::string& s = "");
  void write(const std::string& path) const;

 private:
  std::string text_;
};

/// "A,B,..." -> minCount..maxCount finite numbers; throws std::invalid_argument("OPTION expects
/// EXPECTED, got 'TEXT'") otherwise.
[[nodiscard]] std::vector<double> parseNumbers(const std::string& text, const std::string& option, std::size_t minCount,
                                               std::size_t maxCount, const std::string& expected);
/// "X,Y,Z" in metres -> vector; throws std::invalid_argument naming the option.
[[nodiscard]] Eigen::Vector3d parseVec3(const std::string& text, const std::string& option);

/// The directory for outputs: created (with its parents) when missing, and probed for writing.
/// Throws std::invalid_argument naming `option` when a file is in the way or nothing can be
/// written there (exit 2). Commands call it before any long work.
void ensureDirectory(const std::string& dir, const std::string& option = "-o");
/// Warns (Context::warn) before a run writes more than kLargeOutputBytes into `dir`, with the
/// estimate and `howToReduce`; throws std::invalid_argument when the estimate exceeds the free
/// space of the file system holding `dir` (nothing is written then).
void warnAboutOutputSize(Context& ctx, std::size_t estimatedBytes, const std::string& dir, const std::string& howToReduce);
/// 300 MB: beyond this a run says how much it is about to write.
inline constexpr std::size_t kLargeOutputBytes = std::size_t{300} << 20;

/// An output file: its folder is created when missing and must be writable, and the path must not
/// be a folder; throws std::invalid_argument naming `option` (exit 2). Called before any long work.
void prepareOutputFile(const std::string& path, const std::string& option = "-o");

}  // namespace voxnav::cli

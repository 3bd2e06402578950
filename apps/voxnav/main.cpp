/// \file main.cpp
/// \brief `voxnav <command> [options]`: navigation in indoor voxel models.
///
/// Exit codes (design.md): 0 success, 1 internal error, 2 bad usage, 3 bad input data (the message
/// names the file, and the line for text), 4 would exceed the memory limit, 5 a scan did not
/// converge (`register`; its outputs are written and say so).

#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/progress.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "cli_validators.h"
#include "json_summary.h"

using voxnav::ExitCode;

namespace {
int code(ExitCode c) { return static_cast<int>(c); }

/// Every number option of every command refuses NaN and infinities (exit 2 naming the option):
/// CLI11 reads "nan" and "inf" as doubles, and several options use NaN for "the preset's value",
/// so without this `--h-res nan` would silently mean the default.
void requireFiniteNumbers(CLI::App& app) {
  const CLI::Validator finite = voxnav::cli::finiteNumber();
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_name().find("FLOAT") != std::string::npos) o->check(finite);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) requireFiniteNumbers(*sub);
}

/// --max-memory: a positive size; the message names the option.
std::size_t memoryLimitOption(const std::string& text) {
  std::size_t bytes = 0;
  try {
    bytes = voxnav::parseByteSize(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--max-memory: ") + e.what());
  }
  if (bytes == 0) throw std::invalid_argument("--max-memory must be positive (e.g. 512M, 8G), not '" + text + "'");
  return bytes;
}

/// The subcommands parsed so far, e.g. "build boxes"; "" before the first.
std::string commandPath(const CLI::App& app) {
  std::string path;
  for (const CLI::App* a = &app;;) {
    const std::vector<const CLI::App*> subs = a->get_subcommands([](const CLI::App*) { return true; });
    const CLI::App* next = nullptr;
    for (const CLI::App* s : subs) {
      if (s->parsed()) next = s;
    }
    if (next == nullptr) return path;
    path += (path.empty() ? "" : " ") + next->get_name();
    a = next;
  }
}

/// With --json, a failed run prints what went wrong as JSON on stdout (json_summary.h); the
/// message for people still goes to stderr.
int fail(bool json, const CLI::App& app, ExitCode c, const std::string& message,
         const voxnav::InputError* input = nullptr) {
  if (json) std::cout << voxnav::cli::failureJson(commandPath(app), code(c), message, input).dump(2) << std::endl;
  return code(c);
}
}  // namespace

int main(int argc, char** argv) {
  voxnav::retainFreedMemory();  // scans are handled one after another (memory.h)
  CLI::App app{"voxnav: navigation in indoor voxel models (Gorte, Zlatanova & Fadli).\n"
               "Exit codes: 0 ok, 1 internal error, 2 bad usage, 3 bad input data, 4 memory limit,\n"
               "5 a scan did not converge (register; outputs written).",
               "voxnav"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "voxnav 0.1.0");
  voxnav::cli::Context ctx;
  app.add_flag("--json", ctx.json, "Print a machine-readable JSON summary on stdout")->group("Global");
  app.add_flag("-q,--quiet", ctx.quiet, "No progress and no summary lines on stderr")->group("Global");
  app.add_option("--max-memory", ctx.maxMemory,
                 "Bound the whole process's resident memory: each large allocation is checked first and refused (exit 4, with "
                 "what it needed) when it would exceed this (bytes, or with K/M/G/T; default 75% of physical memory; "
                 "docs/memory.md)")
      ->group("Global");
  app.fallthrough();

  std::vector<voxnav::cli::Command> commands = {
      voxnav::cli::addDemoCommand(app), voxnav::cli::addBuildCommand(app),
      voxnav::cli::addNavigateCommand(app), voxnav::cli::addSimulateCommand(app), voxnav::cli::addRenderCommand(app),
      voxnav::cli::addInfoCommand(app), voxnav::cli::addFloorplanCommand(app), voxnav::cli::addRegisterCommand(app),
      voxnav::cli::addCarveCommand(app), voxnav::cli::addPlanCommand(app),
      voxnav::cli::addStudyCommand(app), voxnav::cli::addExportCommand(app), voxnav::cli::addViewCommand(app)};

  requireFiniteNumbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    // --json may not have been reached (or parsed) when the command line failed.
    bool json = ctx.json;
    for (int i = 1; i < argc; ++i) json |= std::strcmp(argv[i], "--json") == 0;
    return fail(json, app, ExitCode::BadUsage, e.what());
  }

  try {
    if (!ctx.maxMemory.empty()) voxnav::setMemoryLimit(memoryLimitOption(ctx.maxMemory));
    if (ctx.quiet || ctx.json) voxnav::Progress::setEnabled(false);
    for (auto& c : commands) {
      if (c.app->parsed()) {
        voxnav::cli::Stopwatch total;
        c.run(ctx);
        for (const std::string& w : ctx.warnings) ctx.summary["warnings"].push_back(w);  // after a command's own
        if (ctx.json) {
          const nlohmann::json summary =
              voxnav::cli::finishedSummary(std::move(ctx.summary), commandPath(app), code(ctx.exitCode), total.seconds());
          std::cout << summary.dump(2) << std::endl;
        }
      }
    }
  } catch (const voxnav::InputError& e) {
    std::fprintf(stderr, "voxnav: error: %s\n", e.what());
    return fail(ctx.json, app, ExitCode::BadInput, e.what(), &e);
  } catch (const voxnav::MemoryLimitError& e) {
    std::fprintf(stderr, "voxnav: error: %s\n", e.what());
    return fail(ctx.json, app, ExitCode::MemoryLimit, e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "voxnav: error: %s\n", e.what());
    return fail(ctx.json, app, ExitCode::BadUsage, e.what());
  } catch (const std::bad_alloc&) {
    const char* message = "out of memory (try a smaller model or --max-memory)";
    std::fprintf(stderr, "voxnav: error: %s\n", message);
    return fail(ctx.json, app, ExitCode::MemoryLimit, message);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxnav: internal error: %s\n", e.what());
    return fail(ctx.json, app, ExitCode::InternalError, std::string("internal error: ") + e.what());
  }
  return code(ctx.exitCode);  // Success, or NotConverged from register
}

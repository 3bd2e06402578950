/// \file main.cpp
/// \brief `voxnav <command> [options]`: navigation in indoor voxel models.
///
/// Exit codes (design.md): 0 success, 1 internal error, 2 bad usage, 3 bad input data (the message
/// names the file, and the line for text), 4 would exceed the memory limit, 5 a scan did not
/// converge (`register`; its outputs are written and say so).

#include <cstdio>
#include <exception>
#include <iostream>
#include <vector>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/progress.h>

#include <CLI/CLI.hpp>

#include "cli.h"

using voxnav::ExitCode;

namespace {
int code(ExitCode c) { return static_cast<int>(c); }
}  // namespace

int main(int argc, char** argv) {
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
                 "Refuse grids larger than this (bytes, or with K/M/G/T; default 75% of physical memory)")
      ->group("Global");
  app.fallthrough();

  std::vector<voxnav::cli::Command> commands = {
      voxnav::cli::addDemoCommand(app), voxnav::cli::addBuildCommand(app),
      voxnav::cli::addNavigateCommand(app), voxnav::cli::addSimulateCommand(app), voxnav::cli::addRenderCommand(app),
      voxnav::cli::addInfoCommand(app), voxnav::cli::addFloorplanCommand(app), voxnav::cli::addRegisterCommand(app),
      voxnav::cli::addCarveCommand(app), voxnav::cli::addPlanCommand(app),
      voxnav::cli::addStudyCommand(app)};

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
    return code(ExitCode::BadUsage);
  }

  try {
    if (!ctx.maxMemory.empty()) voxnav::setMemoryLimit(voxnav::parseByteSize(ctx.maxMemory));
    if (ctx.quiet || ctx.json) voxnav::Progress::setEnabled(false);
    for (auto& c : commands) {
      if (c.app->parsed()) {
        voxnav::cli::Stopwatch total;
        c.run(ctx);
        if (ctx.json) {
          ctx.summary["command"] = c.app->get_name();
          ctx.summary["seconds_total"] = total.seconds();
          ctx.summary["peak_memory_bytes"] = voxnav::peakResidentBytes();
          std::cout << ctx.summary.dump(2) << std::endl;
        }
      }
    }
  } catch (const voxnav::InputError& e) {
    std::fprintf(stderr, "voxnav: error: %s\n", e.what());
    return code(ExitCode::BadInput);
  } catch (const voxnav::MemoryLimitError& e) {
    std::fprintf(stderr, "voxnav: error: %s\n", e.what());
    return code(ExitCode::MemoryLimit);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "voxnav: error: %s\n", e.what());
    return code(ExitCode::BadUsage);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "voxnav: error: out of memory (try a smaller model or --max-memory)\n");
    return code(ExitCode::MemoryLimit);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxnav: internal error: %s\n", e.what());
    return code(ExitCode::InternalError);
  }
  return code(ctx.exitCode);  // Success, or NotConverged from register
}

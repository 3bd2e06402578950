#pragma once
/// \file cli_runner.h
/// \brief Runs the built `voxnav` program for end-to-end tests.

#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace voxnav::test {

struct CliRun {
  int exitCode = -1;
  std::string output;  ///< stdout, plus stderr when merged
};

/// Runs `voxnav ARGS` (a shell-quoted string); stderr is merged into output unless `stdoutOnly`.
inline CliRun runCli(const std::string& args, bool stdoutOnly = false) {
  const std::string cmd = std::string(VOXNAV_EXE) + " " + args + (stdoutOnly ? " 2>/dev/null" : " 2>&1");
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace voxnav::test

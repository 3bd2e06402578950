#pragma once
// What the benchmark programs' reports share: their flags, and peak-memory measurement (Linux): each measured step runs
// in a forked child, which resets its peak RSS (echo 5 > /proc/self/clear_refs) after building its
// input and reads VmHWM (voxnav::peakResidentBytes) after the step.

#include <sys/wait.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace voxnav::bench {

/// The report flags every benchmark program with a report takes: `--no-report` (benchmarks only)
/// and `--report-only` (no benchmarks). `rest` is argv without them (argv[0] first), for
/// benchmark::Initialize and the program's own flags.
struct ReportFlags {
  bool report = true;
  bool benchmarks = true;
  std::vector<char*> rest;
};

inline ReportFlags parseReportFlags(int argc, char** argv) {
  ReportFlags f;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-report") == 0) f.report = false;
    else if (std::strcmp(argv[i], "--report-only") == 0) f.benchmarks = false;
    else f.rest.push_back(argv[i]);
  }
  return f;
}

/// Runs the registered benchmarks with `args` (argv[0] first; Google Benchmark's flags): 1 when an
/// argument is not recognised, else 0.
inline int runBenchmarks(std::vector<char*> args) {
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

/// Resets VmHWM to the current RSS (Linux >= 4.0). False when the kernel refuses.
inline bool resetPeakResident() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  f.flush();
  return static_cast<bool>(f);
}

/// The current resident set size (bytes).
inline std::size_t residentBytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;
  }
  return 0;
}

/// Runs `fn` in a forked child (fresh peak RSS, nothing cached), waits for it, and exits the
/// program with a message naming `who` when the child failed.
inline void inChild(const char* who, const std::function<void()>& fn) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    std::exit(EXIT_FAILURE);
  }
  if (pid == 0) {
    int rc = 0;
    try {
      fn();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", who, e.what());
      rc = 1;
    }
    std::fflush(stdout);
    std::fflush(stderr);
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "%s: a memory measurement child failed\n", who);
    std::exit(EXIT_FAILURE);
  }
}

}  // namespace voxnav::bench

// The libFuzzer program of every harness: one executable, `voxnav_fuzz`, and a symbolic link
// `fuzz_<name>` to it per harness (tests/fuzz/CMakeLists.txt), the harness chosen by the name the
// program is called by (or by the environment variable VOXNAV_FUZZ_HARNESS=<name>). One link step
// instead of eleven keeps the fuzz build cheap enough for CI (docs/fuzzing.md). The memory budget
// is set before the first input, so a header that claims a huge grid or cloud is refused with
// MemoryLimitError (a clean outcome) instead of running into libFuzzer's -rss_limit_mb.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <voxnav/core/memory.h>

#include "harnesses.h"

namespace {

int (*harness)(const std::uint8_t*, std::size_t) = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  std::string name;
  if (const char* env = std::getenv("VOXNAV_FUZZ_HARNESS")) name = env;
  if (name.empty() && *argc > 0) {
    name = (*argv)[0];
    const std::size_t slash = name.rfind('/');
    if (slash != std::string::npos) name.erase(0, slash + 1);
    if (name.rfind("fuzz_", 0) == 0) name.erase(0, 5);
  }
  for (const auto& h : voxnav::fuzz::harnesses()) {
    if (name == h.name) harness = h.run;
  }
  if (harness == nullptr) {
    std::fprintf(stderr, "voxnav_fuzz: no harness '%s'; run it as fuzz_<name> or with VOXNAV_FUZZ_HARNESS=<name>:",
                 name.c_str());
    for (const auto& h : voxnav::fuzz::harnesses()) std::fprintf(stderr, " %s", h.name);
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  voxnav::setMemoryLimit(voxnav::fuzz::kFuzzMemoryLimit);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return harness(data, size); }

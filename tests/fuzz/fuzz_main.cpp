// One libFuzzer program per harness: this file is compiled once per program with
// VOXNAV_FUZZ_HARNESS set to the body's name (tests/fuzz/CMakeLists.txt). The memory budget is set
// before the first input, so a header that claims a huge grid or cloud is refused with
// MemoryLimitError (a clean outcome) instead of running into libFuzzer's -rss_limit_mb.

#include <cstddef>
#include <cstdint>

#include <voxnav/core/memory.h>

#include "harnesses.h"

#ifndef VOXNAV_FUZZ_HARNESS
#error "VOXNAV_FUZZ_HARNESS must name the harness body (e.g. fuzzNrrd)"
#endif

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  voxnav::setMemoryLimit(voxnav::fuzz::kFuzzMemoryLimit);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return voxnav::fuzz::VOXNAV_FUZZ_HARNESS(data, size);
}

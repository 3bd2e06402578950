#pragma once
/// \file harnesses.h
/// \brief The fuzz harness bodies, one per parser: shared by the libFuzzer programs (fuzz_main.cpp,
///        built by clang with -fsanitize=fuzzer) and the corpus replay test (test_corpus_replay.cpp,
///        built by the normal compilers in every preset).
///
/// Each body feeds the bytes to one reader of the library and returns 0. A refusal the library
/// documents for bad data (voxnav::InputError, exit code 3) or for a size over the budget
/// (voxnav::MemoryLimitError, exit code 4) is caught: that is the clean outcome. Anything else
/// escapes on purpose (a std::invalid_argument from a grid geometry, a JSON type_error, ...):
/// libFuzzer reports it as a crash, and the replay test fails on it. Readers that take a path get
/// the bytes in a per-process file under /dev/shm (or the temp directory).
///
/// Inputs made of several files (a 3DTK scan with its pose and config.ini, a box script with the
/// scripts it includes) are split at the separator line `---` (kFuzzSeparator).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace voxnav::fuzz {

/// Splits multi-file inputs (3DTK, box scripts).
inline constexpr const char* kFuzzSeparator = "\n---\n";

/// The memory budget the harnesses run under (bytes): a grid or cloud above it is refused with
/// MemoryLimitError before allocation, so the fuzzer's RSS limit (1 GB) is never reached by a
/// header that merely claims a huge size.
inline constexpr std::size_t kFuzzMemoryLimit = std::size_t{256} << 20;

int fuzzBoxScript(const std::uint8_t* data, std::size_t size);
int fuzzNrrd(const std::uint8_t* data, std::size_t size);
int fuzzPcd(const std::uint8_t* data, std::size_t size);
int fuzzPly(const std::uint8_t* data, std::size_t size);
int fuzzE57(const std::uint8_t* data, std::size_t size);
int fuzzPtx(const std::uint8_t* data, std::size_t size);
int fuzzThreeDtk(const std::uint8_t* data, std::size_t size);
int fuzzStations(const std::uint8_t* data, std::size_t size);
int fuzzFloorplanConfig(const std::uint8_t* data, std::size_t size);
int fuzzMlstruct(const std::uint8_t* data, std::size_t size);
int fuzzRoutes(const std::uint8_t* data, std::size_t size);

/// One harness: its name (the corpus folder tests/fuzz/corpus/<name>/ and the program fuzz_<name>)
/// and its body.
struct Harness {
  const char* name;
  int (*run)(const std::uint8_t* data, std::size_t size);
};

/// Every harness, in the order above.
const std::vector<Harness>& harnesses();

/// Splits `text` at kFuzzSeparator (at most `maxParts` parts; the last keeps any further separators).
std::vector<std::string> splitParts(const std::string& text, std::size_t maxParts);

}  // namespace voxnav::fuzz

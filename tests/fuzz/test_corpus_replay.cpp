// The fuzz corpora replayed in the normal test suite (no libFuzzer): every seed of
// tests/fuzz/corpus/<harness>/ and every minimised crash input of tests/fuzz/regressions/<harness>/
// goes through the same harness body as the fuzz program, which catches InputError and
// MemoryLimitError only. So a reader that crashes, or throws anything else, on a file the fuzzer
// once found fails here under gcc, in Release and under ASan/UBSan, without clang.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include <voxnav/core/memory.h>

#include "harnesses.h"

namespace voxnav::fuzz {

/// gtest prints a harness by its name (not its bytes).
void PrintTo(const Harness& harness, std::ostream* os) { *os << harness.name; }

namespace {

std::vector<std::filesystem::path> filesIn(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytesOfFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class CorpusReplay : public ::testing::TestWithParam<Harness> {
 protected:
  void SetUp() override { setMemoryLimit(kFuzzMemoryLimit); }
  void TearDown() override { setMemoryLimit(0); }

  /// Runs every file of `dir` through the harness; returns how many there were.
  std::size_t replay(const std::filesystem::path& dir) {
    const std::vector<std::filesystem::path> files = filesIn(dir);
    for (const auto& file : files) {
      SCOPED_TRACE(file.string());
      const std::string bytes = bytesOfFile(file);
      EXPECT_NO_THROW(GetParam().run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
    }
    return files.size();
  }
};

TEST_P(CorpusReplay, SeedsAreReadOrRefusedCleanly) {
  // Every harness has a seed corpus of valid files made by voxnav (a harness without seeds would
  // start from nothing).
  EXPECT_GT(replay(std::filesystem::path(VOXNAV_FUZZ_DIR) / "corpus" / GetParam().name), 0u);
}

TEST_P(CorpusReplay, RegressionsAreRefusedCleanly) {
  replay(std::filesystem::path(VOXNAV_FUZZ_DIR) / "regressions" / GetParam().name);
}

INSTANTIATE_TEST_SUITE_P(Harnesses, CorpusReplay, ::testing::ValuesIn(harnesses()),
                         [](const ::testing::TestParamInfo<Harness>& param) {
                           std::string name = param.param.name;
                           name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
                           return name;
                         });

}  // namespace
}  // namespace voxnav::fuzz

// Whole text files: bytes kept as they are, outputs atomic (no temporary file left, the old file
// kept when a write fails), unreadable inputs reported naming the file.

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/text_file.h>

#include "../common/temp_dir.h"

namespace voxnav::io {
namespace {

std::string contentOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Lowers the file size limit for the scope of the object, so that writes beyond `bytes` fail
/// with EFBIG (SIGXFSZ ignored) the way a full disk fails them.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old_);
    oldHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lower = old_;
    lower.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &lower);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, oldHandler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit old_{};
  void (*oldHandler_)(int) = SIG_DFL;
};

}  // namespace

TEST(TextFile, WriteThenReadKeepsTheBytesAndLeavesNoTemporary) {
  test::TempDir dir;
  const std::string text = std::string("line one\r\nline two\n\0binary", 27);
  writeTextFile(dir.file("t.txt"), text);
  EXPECT_EQ(dir.entries(), 1u);
  EXPECT_EQ(readTextFile(dir.file("t.txt")), text);
  EXPECT_EQ(tryReadTextFile(dir.file("t.txt")).value_or(""), text);
  writeTextFile(dir.file("t.txt"), "replaced");
  EXPECT_EQ(contentOf(dir.file("t.txt")), "replaced");
  EXPECT_EQ(dir.entries(), 1u);
  writeTextFile(dir.file("empty.txt"), "");
  EXPECT_EQ(readTextFile(dir.file("empty.txt")), "");
}

TEST(TextFile, AFailedWriteKeepsTheOldFileAndLeavesNoTemporary) {
  test::TempDir dir;
  const std::string path = dir.file("report.md");
  writeTextFile(path, "old report\n");
  {
    const FileSizeLimit limit(64);
    EXPECT_THROW(writeTextFile(path, std::string(100000, 'x')), std::runtime_error);
  }
  EXPECT_EQ(contentOf(path), "old report\n");
  EXPECT_EQ(dir.entries(), 1u) << "the temporary file must be gone";
  // A missing directory fails before anything is written.
  try {
    writeTextFile(dir.file("none/r.md"), "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("none/r.md")), std::string::npos) << e.what();
  }
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(TextFile, MissingFileOrDirectoryIsAnInputErrorNamingIt) {
  test::TempDir dir;
  const std::string missing = dir.file("none.json");
  EXPECT_FALSE(tryReadTextFile(missing).has_value());
  EXPECT_FALSE(tryReadTextFile(dir.path().string()).has_value());
  try {
    (void)readTextFile(missing, "routes file");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open routes file");
  }
  EXPECT_THROW((void)readTextFile(dir.path().string()), InputError);
}

TEST(TextFile, DevicesAreNotReadForever) {
  // `include "/dev/zero"` in a box script never returned (issue 15): only regular files are read.
  EXPECT_FALSE(tryReadTextFile("/dev/zero").has_value());
  try {
    (void)readTextFile("/dev/zero", "box script");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: cannot open box script (not a regular file)");
  }
}

TEST(TextFile, AFileAboveTheMemoryBudgetIsRefusedBeforeReading) {
  test::TempDir dir;
  writeTextFile(dir.file("big.txt"), std::string(4096, 'x'));
  setMemoryLimit(1024);
  EXPECT_THROW((void)tryReadTextFile(dir.file("big.txt")), MemoryLimitError);
  setMemoryLimit(0);
  EXPECT_EQ(tryReadTextFile(dir.file("big.txt"))->size(), 4096u);
}

}  // namespace voxnav::io

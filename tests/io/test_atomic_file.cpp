#include <gtest/gtest.h>

#include "../common/text_files.h"

#include "../common/temp_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <voxnav/io/atomic_file.h>

using namespace voxnav::io;
namespace fs = std::filesystem;

using voxnav::test::readText;
using voxnav::test::TempDir;
using voxnav::test::writeText;

namespace {




}  // namespace

TEST(AtomicFile, TempNameIsHiddenInTheSameDirectoryAndKeepsTheExtension) {
  TempDir dir;
  AtomicFile a(dir.file("picture.png"));
  AtomicFile b(dir.file("picture.png"));
  const fs::path t(a.tempPath());
  EXPECT_EQ(t.parent_path(), dir.path());
  EXPECT_EQ(t.extension(), ".png");
  EXPECT_EQ(t.filename().string().rfind(".picture.png.tmp-", 0), 0u) << t;
  EXPECT_NE(a.tempPath(), b.tempPath());
  EXPECT_EQ(a.path(), dir.file("picture.png"));
}

TEST(AtomicFile, CommitRenamesTheTempIntoPlace) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  AtomicFile f(path);
  writeText(f.tempPath(), "complete");
  EXPECT_FALSE(fs::exists(path));
  f.commit();
  EXPECT_TRUE(f.committed());
  EXPECT_EQ(readText(path), "complete");
  EXPECT_FALSE(fs::exists(f.tempPath()));
  EXPECT_EQ(dir.entries(), 1u);
  EXPECT_THROW(f.commit(), std::logic_error);
}

TEST(AtomicFile, UncommittedTempIsRemoved) {
  TempDir dir;
  std::string temp;
  {
    AtomicFile f(dir.file("out.txt"));
    temp = f.tempPath();
    writeText(temp, "half");
    EXPECT_TRUE(fs::exists(temp));
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(AtomicFile, ExistingFileIsReplacedOnlyOnCommit) {
  TempDir dir;
  const std::string path = dir.file("model.nrrd");
  writeText(path, "old");
  {
    AtomicFile f(path);
    writeText(f.tempPath(), "new");
    EXPECT_EQ(readText(path), "old");
    f.commit();
  }
  EXPECT_EQ(readText(path), "new");
  {
    AtomicFile f(path);
    writeText(f.tempPath(), "abandoned");
  }
  EXPECT_EQ(readText(path), "new");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(AtomicFile, CommitWithoutAWrittenTempFailsNamingThePath) {
  TempDir dir;
  const std::string path = dir.file("never.txt");
  AtomicFile f(path);
  try {
    f.commit();
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(AtomicFile, MissingDirectoryIsRefusedNamingThePath) {
  TempDir dir;
  const std::string path = dir.file("missing/out.txt");
  try {
    AtomicFile f(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(AtomicFile, DirectoryAsOutputIsRefused) {
  TempDir dir;
  fs::create_directory(dir.file("sub"));
  EXPECT_THROW({ AtomicFile f(dir.file("sub")); }, std::runtime_error);
  EXPECT_THROW({ AtomicFile f(""); }, std::invalid_argument);
}

TEST(WriteAtomically, WriterThatThrowsLeavesNoFileAndNoTemp) {
  TempDir dir;
  const std::string path = dir.file("cloud.pcd");
  std::string seen;
  EXPECT_THROW(writeAtomically(path,
                               [&](const std::string& temp) {
                                 seen = temp;
                                 writeText(temp, "partial");
                                 throw std::runtime_error("disk full");
                               }),
               std::runtime_error);
  EXPECT_FALSE(seen.empty());
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(seen));
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(WriteAtomically, WriterThatThrowsKeepsTheExistingFile) {
  TempDir dir;
  const std::string path = dir.file("cloud.pcd");
  writeText(path, "previous run");
  EXPECT_THROW(writeAtomically(path, [](const std::string& temp) {
    writeText(temp, "partial");
    throw std::runtime_error("failed");
  }), std::runtime_error);
  EXPECT_EQ(readText(path), "previous run");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(WriteAtomically, SuccessfulWriterProducesTheFile) {
  TempDir dir;
  const std::string path = dir.file("a.txt");
  writeAtomically(path, [](const std::string& temp) { writeText(temp, "done"); });
  EXPECT_EQ(readText(path), "done");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(RefuseToOverwriteInput, SameFileUnderAnySpellingIsRefused) {
  TempDir dir;
  const std::string in = dir.file("model.nrrd");
  writeText(in, "x");
  fs::create_symlink(in, dir.file("link.nrrd"));
  const std::string other = dir.file("other.nrrd");
  writeText(other, "y");
  try {
    refuseToOverwriteInput(in, {other, in});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "output " + in + " is also an input");
  }
  EXPECT_THROW(refuseToOverwriteInput((dir.path() / "." / "model.nrrd").string(), {in}), std::invalid_argument);
  EXPECT_THROW(refuseToOverwriteInput(dir.file("link.nrrd"), {in}), std::invalid_argument);
}

TEST(RefuseToOverwriteInput, DifferentOrNewOutputsAreAccepted) {
  TempDir dir;
  const std::string in = dir.file("model.nrrd");
  writeText(in, "x");
  writeText(dir.file("out.nrrd"), "y");
  EXPECT_NO_THROW(refuseToOverwriteInput(dir.file("out.nrrd"), {in}));
  EXPECT_NO_THROW(refuseToOverwriteInput(dir.file("new.nrrd"), {in, dir.file("absent.nrrd")}));
  EXPECT_NO_THROW(refuseToOverwriteInput(in, {}));
}

// Atomic outputs: write to a temporary file next to the destination, rename it into place.
//
// rename(2) within one directory (one file system) replaces the destination atomically: a reader
// sees either the old file or the complete new one, never a prefix. The temporary file lives in
// the destination's directory for that reason (a temporary in /tmp could sit on another file
// system, where rename fails with EXDEV). Its name is hidden (leading '.'), unique per process
// and call (pid and a counter), and keeps the real extension last, because PCL and OpenCV pick
// the format from it. Cost: one rename; nothing is copied.

#include <voxnav/io/atomic_file.h>

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace voxnav::io {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> tempCounter{0};

[[noreturn]] void cannotWrite(const std::string& path, const std::string& why) {
  throw std::runtime_error("cannot write " + path + ": " + why);
}
}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw std::invalid_argument("AtomicFile: empty output path");
  const fs::path p(path_);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::exists(dir, ec)) cannotWrite(path_, "directory " + dir.string() + " does not exist");
  if (!fs::is_directory(dir, ec)) cannotWrite(path_, dir.string() + " is not a directory");
  if (fs::is_directory(p, ec)) cannotWrite(path_, "it is a directory");
  if (::access(dir.c_str(), W_OK) != 0) cannotWrite(path_, "directory " + dir.string() + ": " + std::strerror(errno));

  const std::string name = p.filename().string();
  const std::string ext = p.extension().string();
  for (;;) {
    const fs::path temp = dir / ("." + name + ".tmp-" + std::to_string(::getpid()) + "-" +
                                 std::to_string(tempCounter.fetch_add(1)) + ext);
    if (!fs::exists(temp, ec)) {  // a stale temporary of an earlier process with the same pid
      tempPath_ = temp.string();
      break;
    }
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(tempPath_, ec);  // may not exist: the writer failed before creating it
  }
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile: commit() called twice for " + path_);
  std::error_code ec;
  if (!fs::exists(tempPath_, ec)) cannotWrite(path_, "the writer did not create " + tempPath_);
  fs::rename(tempPath_, path_, ec);
  if (ec) cannotWrite(path_, ec.message());
  committed_ = true;
}

void writeAtomically(const std::string& path, const std::function<void(const std::string& tempPath)>& writer) {
  AtomicFile file(path);
  writer(file.tempPath());
  file.commit();
}

void refuseToOverwriteInput(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (!fs::exists(output, ec)) return;
  for (const auto& in : inputs) {
    if (fs::exists(in, ec) && fs::equivalent(output, in, ec) && !ec) {
      throw std::invalid_argument("output " + output + " is also an input");
    }
  }
}

}  // namespace voxnav::io

#include "cli.h"

#include <voxnav/core/memory.h>
#include <voxnav/io/text_file.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <unistd.h>

namespace voxnav::cli {

void Context::say(const std::string& line) const {
  if (!quiet && !json) std::fprintf(stderr, "%s\n", line.c_str());
}

void Context::warn(const std::string& line) {
  warnings.push_back(line);
  if (!quiet) std::fprintf(stderr, "voxnav: warning: %s\n", line.c_str());
}

struct StepProgress::Impl {
  std::string label;
  std::mutex mutex;
  std::condition_variable wake;
  bool finished = false;
  bool shown = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::thread ticker;

  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  void run() {
    std::unique_lock<std::mutex> lock(mutex);
    if (wake.wait_for(lock, std::chrono::seconds(1), [&] { return finished; })) return;
    do {
      shown = true;
      std::fprintf(stderr, "\rvoxnav: %s... %.1f s", label.c_str(), seconds());
      std::fflush(stderr);
    } while (!wake.wait_for(lock, std::chrono::milliseconds(250), [&] { return finished; }));
  }
};

StepProgress::StepProgress(const Context& ctx, std::string label) {
  if (ctx.quiet || ctx.json || ::isatty(STDERR_FILENO) != 1) return;
  impl_ = std::make_unique<Impl>();
  impl_->label = std::move(label);
  Impl* impl = impl_.get();
  impl_->ticker = std::thread([impl] { impl->run(); });
}

StepProgress::~StepProgress() {
  if (!impl_) return;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->finished = true;
  }
  impl_->wake.notify_all();
  impl_->ticker.join();
  if (impl_->shown) std::fprintf(stderr, "\rvoxnav: %s: %.1f s\n", impl_->label.c_str(), impl_->seconds());
}

std::vector<double> parseNumbers(const std::string& text, const std::string& option, std::size_t minCount,
                                 std::size_t maxCount, const std::string& expected) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) parts.push_back(part);
  std::vector<double> v;
  bool ok = parts.size() >= minCount && parts.size() <= maxCount && !text.empty() && text.back() != ',';
  for (std::size_t k = 0; ok && k < parts.size(); ++k) {
    std::size_t used = 0;
    try {
      v.push_back(std::stod(parts[k], &used));
    } catch (const std::exception&) {
      used = 0;
    }
    ok = used > 0 && parts[k].find_first_not_of(" \t", used) == std::string::npos && std::isfinite(v.back());
  }
  if (!ok) throw std::invalid_argument(option + " expects " + expected + ", got '" + text + "'");
  return v;
}

Eigen::Vector3d parseVec3(const std::string& text, const std::string& option) {
  const std::vector<double> v = parseNumbers(text, option, 3, 3, "X,Y,Z in metres (e.g. 1.5,2,0.1)");
  return {v[0], v[1], v[2]};
}

void MarkdownReport::line(const std::string& s) {
  text_ += s;
  text_ += '\n';
}

void MarkdownReport::write(const std::string& path) const { io::writeTextFile(path, text_); }

namespace {

/// Throws std::invalid_argument unless a file can be created in `dir` (which exists): a probe
/// file is made and removed, so read-only mounts, /proc and missing permissions show up now.
void requireWritableDirectory(const std::filesystem::path& dir, const std::string& option, const std::string& what) {
  std::string probe = (dir / ".voxnav-probe-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    const int err = errno;
    throw std::invalid_argument(option + ": cannot write " + what + ": " + std::strerror(err));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

/// Creates `dir` and its parents; the message says which part is in the way.
void createDirectories(const std::filesystem::path& dir, const std::string& option, const std::string& what) {
  std::error_code ec;
  if (dir.empty() || std::filesystem::is_directory(dir, ec)) return;
  for (std::filesystem::path p = dir; !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (std::filesystem::exists(p, ec) && !std::filesystem::is_directory(p, ec)) {
      throw std::invalid_argument(option + ": cannot create " + what + ": '" + p.string() + "' is a file, not a folder");
    }
  }
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    throw std::invalid_argument(option + ": cannot create " + what + ": " + ec.message());
  }
}

}  // namespace

void ensureDirectory(const std::string& dir, const std::string& option) {
  createDirectories(dir, option, "the output folder '" + dir + "'");
  requireWritableDirectory(dir, option, "in the output folder '" + dir + "'");
}

void warnAboutOutputSize(Context& ctx, std::size_t estimatedBytes, const std::string& dir, const std::string& howToReduce) {
  std::error_code ec;
  const std::filesystem::space_info space = std::filesystem::space(dir.empty() ? "." : dir, ec);
  if (!ec && estimatedBytes > space.available) {
    throw std::invalid_argument("the outputs would need about " + formatBytes(estimatedBytes) + " but " + dir + " has " +
                                formatBytes(space.available) + " free: choose " + howToReduce);
  }
  if (estimatedBytes > kLargeOutputBytes) {
    ctx.warn("about to write about " + formatBytes(estimatedBytes) + " into " + dir + (ec ? "" : " (" + formatBytes(space.available) + " free)") +
             "; for less, use " + howToReduce);
  }
}

void prepareOutputFile(const std::string& path, const std::string& option) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (path.empty()) throw std::invalid_argument(option + ": the output file name is empty");
  if (std::filesystem::is_directory(p, ec)) {
    throw std::invalid_argument(option + ": '" + path + "' is a folder; give a file name (e.g. " + path + "/model.nrrd)");
  }
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  createDirectories(dir, option, "the folder of '" + path + "'");
  requireWritableDirectory(dir, option, "'" + path + "'");
}

}  // namespace voxnav::cli

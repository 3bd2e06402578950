#include <voxnav/core/progress.h>

#include <cstdio>

#include <unistd.h>

namespace voxnav {
namespace {
std::atomic<bool> g_enabled{true};
}

void Progress::setEnabled(bool enabled) { g_enabled = enabled; }

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total),
      visible_(g_enabled && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {}

Progress::~Progress() {
  if (visible_) draw(true);
}

void Progress::advance(std::size_t n) {
  done_ += n;
  if (!visible_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - lastDraw_ < std::chrono::milliseconds(100)) return;
  lastDraw_ = now;
  draw(false);
}

void Progress::draw(bool final) {
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t done = done_.load();
  if (total_ > 0) {
    const double pct = 100.0 * static_cast<double>(done) / static_cast<double>(total_);
    std::fprintf(stderr, "\r%s: %5.1f%% (%.1f s)%s", label_.c_str(), pct > 100.0 ? 100.0 : pct, secs,
                 final ? "\n" : "");
  } else {
    std::fprintf(stderr, "\r%s: %zu (%.1f s)%s", label_.c_str(), done, secs, final ? "\n" : "");
  }
  std::fflush(stderr);
}

}  // namespace voxnav

#pragma once
/// \file progress.h
/// \brief Progress of long work on stderr: shown when stderr is a terminal, silent otherwise
///        (logs and CI stay clean). Thread-safe; redraws at most ten times a second.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace voxnav {

class Progress {
 public:
  /// \param[in] label what is being done ("carving"); \param[in] total units of work (0: unknown).
  Progress(std::string label, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Adds n finished units.
  void advance(std::size_t n = 1);
  /// True when progress is drawn (stderr is a terminal and not globally disabled).
  [[nodiscard]] bool visible() const { return visible_; }

  /// Globally enables/disables drawing (the CLI's --quiet). Default: enabled.
  static void setEnabled(bool enabled);

 private:
  void draw(bool final);
  std::string label_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  bool visible_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace voxnav

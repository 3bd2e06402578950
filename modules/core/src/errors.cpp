#include <voxnav/core/errors.h>

#include <limits>

#include <voxnav/core/memory.h>

namespace voxnav {
namespace {
std::string locate(const std::string& file, int line, int column) {
  std::string s = file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

/// "1.50 GB (1610612736 bytes)"; a size that saturated 64 bits (checkedGridDims) as "more than 16.00 EB".
std::string neededBytes(std::size_t bytes) {
  if (bytes == std::numeric_limits<std::size_t>::max()) return "more than " + formatBytes(bytes);
  return formatBytes(bytes) + " (" + std::to_string(bytes) + " bytes)";
}
}  // namespace

InputError::InputError(std::string file, const std::string& message, int line, int column)
    : std::runtime_error(locate(file, line, column) + ": " + message),
      file_(std::move(file)),
      message_(message),
      line_(line),
      column_(column) {}

MemoryLimitError::MemoryLimitError(const std::string& what, std::size_t requestedBytes, std::size_t limitBytes,
                                   std::size_t inUseBytes)
    : std::runtime_error(inUseBytes == 0
                             ? what + " needs " + neededBytes(requestedBytes) + ", more than the memory limit of " +
                                   formatBytes(limitBytes) + " (set with --max-memory)"
                             : what + " needs " + formatBytes(requestedBytes) + " more, and the process already uses " +
                                   formatBytes(inUseBytes) + ": over the memory limit of " + formatBytes(limitBytes) +
                                   " (set with --max-memory)"),
      requested_(requestedBytes),
      limit_(limitBytes),
      inUse_(inUseBytes) {}

}  // namespace voxnav

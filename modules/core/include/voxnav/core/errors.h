#pragma once
/// \file errors.h
/// \brief The exceptions voxnav throws, and the exit codes the command line maps them to.
///
/// Misuse of an API (no input set, negative voxel size) throws std::invalid_argument or
/// std::logic_error naming the class. Bad data from a file throws InputError, which names the
/// file and, for text formats, the line and column. A grid that would not fit the memory budget
/// throws MemoryLimitError before anything is allocated.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace voxnav {

/// Process exit codes of the `voxnav` program (design.md).
enum class ExitCode : int {
  Success = 0,
  InternalError = 1,
  BadUsage = 2,
  BadInput = 3,
  MemoryLimit = 4,
  NotConverged = 5,  ///< `voxnav register`: a scan did not converge (outputs written, marked so)
};

/// Bad data in an input file. what() reads "FILE:LINE:COLUMN: MESSAGE" (line and column only
/// when known, i.e. > 0), the form compilers use, so editors can jump to the place.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, const std::string& message, int line = 0, int column = 0);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }
  /// The message without the location prefix.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string message_;
  int line_;
  int column_;
};

/// A request for more memory than the budget allows (see memory.h). what() reads "<what> needs
/// N MB (n bytes), more than the memory limit of L MB (set with --max-memory)", or, when the
/// process's own use took it over (inUseBytes > 0), "<what> needs N MB more, and the process
/// already uses U MB: over the memory limit of L MB (set with --max-memory)".
class MemoryLimitError : public std::runtime_error {
 public:
  MemoryLimitError(const std::string& what, std::size_t requestedBytes, std::size_t limitBytes,
                   std::size_t inUseBytes = 0);
  [[nodiscard]] std::size_t requestedBytes() const { return requested_; }
  [[nodiscard]] std::size_t limitBytes() const { return limit_; }
  /// The process's resident set when the request was refused; 0 when the request alone was too big.
  [[nodiscard]] std::size_t inUseBytes() const { return inUse_; }

 private:
  std::size_t requested_;
  std::size_t limit_;
  std::size_t inUse_;
};

}  // namespace voxnav

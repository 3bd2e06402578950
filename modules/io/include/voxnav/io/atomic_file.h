#pragma once
/// \file atomic_file.h
/// \brief Outputs are written to a temporary name in the destination directory and renamed into
///        place, so a failed or interrupted run never leaves a truncated file (design.md).
///
/// \code
///   voxnav::io::AtomicFile out("results/model.nrrd");   // checks that results/ exists
///   std::FILE* f = std::fopen(out.tempPath().c_str(), "wb");
///   ...                                                  // write; throw on error
///   out.commit();                                        // rename(temp, path); throws on failure
///   // an AtomicFile destroyed without commit() removes its temporary file
/// \endcode
///
/// The temporary file is `DIR/.NAME.tmp-PID-N.EXT`: hidden, unique per process and call, in the
/// same directory (so the rename is atomic on POSIX file systems), and ending with the real
/// extension, because PCL and OpenCV choose the format from it.
///
/// The rename replaces an existing file (or a symbolic link) at `path` only in commit(). The data
/// is not fsync'ed: the guarantee is against failed runs, not against power loss.

#include <functional>
#include <string>
#include <vector>

namespace voxnav::io {

class AtomicFile {
 public:
  /// \param[in] path the final file name. Throws std::runtime_error naming `path` when its
  ///                 directory does not exist or `path` is an existing directory.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The final file name.
  [[nodiscard]] const std::string& path() const { return path_; }
  /// The temporary file name to write to (not created by AtomicFile).
  [[nodiscard]] const std::string& tempPath() const { return tempPath_; }
  /// True once commit() succeeded.
  [[nodiscard]] bool committed() const { return committed_; }

  /// Renames the temporary file to path(). Throws std::runtime_error naming path() when the
  /// temporary file does not exist or the rename fails (the temporary is then removed by the
  /// destructor). Calling it twice throws std::logic_error.
  void commit();

 private:
  std::string path_;
  std::string tempPath_;
  bool committed_ = false;
};

/// Calls `writer(tempPath)` and renames the result to `path` when it returns; when it throws,
/// the temporary file is removed and the exception propagates, leaving `path` untouched.
/// For libraries that write to a file name (PCL, OpenCV).
/// \param[in] path   the final file name.
/// \param[in] writer writes the whole file to the name it is given; throws on failure.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tempPath)>& writer);

/// Throws std::invalid_argument("output X is also an input") when `output` names the same
/// existing file as one of `inputs` (std::filesystem::equivalent, so links and different
/// spellings of one path are caught). Paths that do not exist are never equivalent.
/// \param[in] output the file about to be written.
/// \param[in] inputs the files the run reads.
void refuseToOverwriteInput(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace voxnav::io

#pragma once
// Whole files in memory and large writes: the byte layer of io's point cloud readers and writers
// (pcd_file.cpp, ply_file.cpp). A file is mapped read-only in one call (mmap, pages populated
// ahead) and parsed in place; an output goes to its temporary name (atomic_file.h) in large
// write(2) calls. Internal to the io module.

#include <cstddef>
#include <string>

namespace voxnav::io::detail {

/// A file's bytes, mapped read-only for the lifetime of the object. Throws InputError naming the
/// file when it does not exist, is a directory or cannot be opened or mapped. An empty file has
/// size() 0 and data() null.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  [[nodiscard]] const char* data() const { return data_; }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

/// A file being written: the temporary name of an AtomicFile, written with few large write(2)
/// calls. Errors throw std::runtime_error("cannot write <path>: <reason>") naming the final path.
class FileSink {
 public:
  /// \param[in] tempPath the file to create (truncated when it exists).
  /// \param[in] path     the final name, for messages.
  FileSink(const std::string& tempPath, std::string path);
  ~FileSink();
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  /// Writes `size` bytes (all of them, in as many calls as the kernel needs).
  void write(const void* data, std::size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  /// Writes `size` bytes at absolute `offset` without moving the append position (pwrite).
  void writeAt(std::size_t offset, const void* data, std::size_t size);
  /// Closes the file; throws when closing reports an error. Called by the destructor otherwise
  /// (which then ignores errors: the AtomicFile is not committed on that path).
  void close();

 private:
  [[noreturn]] void fail(const char* what) const;
  int fd_ = -1;
  std::string path_;
};

}  // namespace voxnav::io::detail

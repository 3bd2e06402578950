// Whole files mapped in one call and outputs written in large chunks (file_bytes.h).
//
// Why mmap: the point cloud readers parse a file in place, so a 78 MB scan costs one mapping and
// the page cache's copy, not a read buffer besides the decoded points; MAP_POPULATE faults the
// pages in ahead (one call instead of 20,000 page faults) and MADV_SEQUENTIAL lets the kernel
// read ahead when the file is not cached. Why write(2): a stream's buffering adds one copy and
// small calls; the writers build megabyte chunks (or hand over the points themselves) instead.

#include "file_bytes.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

namespace voxnav::io::detail {

MappedFile::MappedFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path, errno == ENOENT ? std::string("no such file") : std::string("cannot open: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    const bool dir = S_ISDIR(st.st_mode);
    ::close(fd);
    throw InputError(path, dir ? "is a directory, not a file" : "cannot read its size");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  try { requireMemory(size_, "the mapped file " + path); } catch (...) { ::close(fd); throw; }
  if (size_ > 0) {
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (p == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      throw InputError(path, std::string("cannot map the file: ") + std::strerror(err));
    }
    ::madvise(p, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const char*>(p);
  }
  ::close(fd);  // the mapping keeps the file
}

MappedFile::~MappedFile() {
  if (data_) ::munmap(const_cast<char*>(data_), size_);
}

FileSink::FileSink(const std::string& tempPath, std::string path) : path_(std::move(path)) {
  fd_ = ::open(tempPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) fail("cannot create the file");
}

FileSink::~FileSink() {
  if (fd_ >= 0) ::close(fd_);
}

void FileSink::fail(const char* what) const {
  throw std::runtime_error("cannot write " + path_ + ": " + what + ": " + std::strerror(errno));
}

void FileSink::write(const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, std::min<std::size_t>(size, std::size_t{1} << 30));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed");
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

void FileSink::writeAt(std::size_t offset, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::pwrite(fd_, p, size, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed");
    p += n;
    offset += static_cast<std::size_t>(n);
    size -= static_cast<std::size_t>(n);
  }
}

void FileSink::close() {
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close failed");
}

}  // namespace voxnav::io::detail

// Whole text files: read in one go into a string, written through the atomic writer. A stream in
// binary mode keeps the bytes; a failure of any write (short write, disk full, a file size limit)
// shows in the stream's state after close(), which throws before the rename. Only regular files
// are read: a device or a pipe (`include "/dev/zero"` in a box script) has no size to check against
// the memory budget and may never end; a regular file's size is checked (requireMemory) before it
// is read.

#include <voxnav/io/text_file.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>

namespace voxnav::io {

std::optional<std::string> tryReadTextFile(const std::string& path) {
  // Regular files only: `include "/dev/zero"` in a box script read forever (issue 15).
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;  // missing, a directory, a device, a pipe
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return std::nullopt;
  requireMemory(static_cast<std::size_t>(size), "the text of " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  // Into a string of the file's size, one copy (a stringstream would hold two or three).
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) return std::nullopt;
  if (size == 0) {  // /proc and sysfs files state no size; read what they hold
    std::ostringstream rest;
    in.clear();
    rest << in.rdbuf();
    text = rest.str();
  }
  return text;
}

std::string readTextFile(const std::string& path, const std::string& what) {
  std::optional<std::string> text = tryReadTextFile(path);
  if (!text) {
    std::error_code ec;
    const bool special = std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec) &&
                         !std::filesystem::is_regular_file(path, ec);
    throw InputError(path, "cannot open " + what + (special ? " (not a regular file)" : ""));
  }
  return std::move(*text);
}

void writeTextFile(const std::string& path, const std::string& text) {
  writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path);
  });
}

}  // namespace voxnav::io

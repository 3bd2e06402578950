#pragma once
/// \file text_file.h
/// \brief Whole text files in and out: configs, scripts, reports, JSON summaries.
///
/// The bytes are kept as they are (binary mode: no newline translation, no encoding). Outputs go
/// through writeAtomically (atomic_file.h): a failed write leaves the old file (or none) and no
/// temporary file.

#include <optional>
#include <string>

namespace voxnav::io {

/// The whole content of `path`, or nullopt when it is missing, not a regular file (a directory, a
/// device such as /dev/zero or /dev/stdin, a pipe: none of them ends, or is a text) or cannot be
/// read. A file larger than the memory budget (core/memory.h) throws MemoryLimitError. It has the signature of the builders' text readers (BoxScriptReader, builders/box_script.h):
/// pass io::tryReadTextFile to let a script or a config read the files it names from disk.
[[nodiscard]] std::optional<std::string> tryReadTextFile(const std::string& path);

/// The whole content of `path`. Throws InputError(path, "cannot open " + what) when it is
/// missing, not a regular file ("... (not a regular file)") or cannot be read; MemoryLimitError
/// when it is larger than the memory budget.
/// \param[in] path the file.
/// \param[in] what how the message names it, e.g. "routes file".
[[nodiscard]] std::string readTextFile(const std::string& path, const std::string& what = "the file");

/// Writes `text` to `path` atomically. Throws std::runtime_error naming `path` when it cannot be
/// written (missing directory, no permission, disk full); `path` is then untouched.
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace voxnav::io

#pragma once
/// \file embedded_datasets.h
/// \brief The datasets/ box scripts compiled into the program, so `voxnav demo` runs from any
///        directory (the build generates embedded_datasets.cpp from datasets/).

#include <cstddef>
#include <optional>
#include <string>

namespace voxnav::cli {

struct EmbeddedFile {
  const char* path;  ///< relative to datasets/, e.g. "apartment/apartment.boxes"
  const char* text;
};

extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;

/// The text of an embedded file, by its path relative to datasets/.
[[nodiscard]] std::optional<std::string> embeddedFile(const std::string& path);

}  // namespace voxnav::cli

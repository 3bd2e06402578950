#pragma once
/// \file readers.h
/// \brief How builders get the files a script or a config names: callbacks, never a file opened
///        here (io is the only file layer).
///
/// A builder takes its main input as a value (a script text, a config, a decoded image) or as a
/// path plus a reader; the files that input refers to (included scripts, plan images) are asked
/// for through the same readers. The file-backed readers are io's: io::tryReadTextFile
/// (io/text_file.h) and io::readGreyImage (io/image_file.h) have exactly these signatures. Tests
/// and the demo serve files from memory instead.

#include <functional>
#include <optional>
#include <string>

#include <voxnav/core/image.h>

namespace voxnav {

/// The text of the file `path`, or nullopt when it cannot be read (the builder then throws the
/// InputError that names the file and, for an include, the line that asked for it).
using TextReader = std::function<std::optional<std::string>(const std::string& path)>;

/// The decoded grey image of the file `path`; throws InputError naming it when it cannot be read.
using GreyImageReader = std::function<GreyImage(const std::string& path)>;

}  // namespace voxnav

#pragma once
/// \file output_formats.h
/// \brief The scan file formats `voxnav simulate` and `voxnav register` write (`--formats`,
///        `--pcd-compression`), shared by both commands.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <voxnav/io/cloud_export.h>

namespace voxnav::cli {

/// The chosen outputs; which names a command accepts is its own (`allowed` below).
struct OutputFormats {
  bool pcd = false;     ///< <name>.pcd per scan (organised where the scan is)
  bool e57 = false;     ///< scans.e57: every scan with its pose in one file
  bool ply = false;     ///< <name>.ply per scan (returns, the pose in PCL's camera element)
  bool tiff = false;    ///< <name>_range.tiff (float32 range image)
  bool png = false;     ///< <name>_range.png (16-bit millimetres)
  bool merged = false;  ///< merged.pcd (every return of every scan)
};

/// Parses a comma-separated list such as "pcd,e57". Throws std::invalid_argument ("--formats:
/// ...") for an empty list, an unknown name or one not in `allowed`.
/// \param[in] list    the option's value.
/// \param[in] allowed the names the command writes, in the order its help lists them.
[[nodiscard]] OutputFormats parseOutputFormats(const std::string& list, const std::vector<std::string>& allowed);

/// Adds `--formats` (default `defaults`) and `--pcd-compression none|lzf` to a command.
/// \param[in] help what each allowed format writes, for the option's help text.
void addOutputFormatOptions(CLI::App& c, std::string& formats, std::string& pcdCompression, const std::string& help);

/// The PCD encoding of `--pcd-compression`: none = binary, lzf = binary_compressed.
[[nodiscard]] io::PcdEncoding pcdEncodingFor(const std::string& pcdCompression);

}  // namespace voxnav::cli

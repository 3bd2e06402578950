/// \file output_formats.cpp
/// \brief `--formats` and `--pcd-compression` of `voxnav simulate` and `voxnav register`
///        (output_formats.h).

#include "output_formats.h"

#include <algorithm>
#include <stdexcept>

namespace voxnav::cli {

OutputFormats parseOutputFormats(const std::string& list, const std::vector<std::string>& allowed) {
  std::string names;
  for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
  OutputFormats f;
  bool any = false;
  std::size_t from = 0;
  while (from <= list.size()) {
    const std::size_t comma = std::min(list.find(',', from), list.size());
    std::string name = list.substr(from, comma - from);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    from = comma + 1;
    if (name.empty()) continue;
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      throw std::invalid_argument("--formats: unknown format '" + name + "' (expected a comma-separated list of " + names + ")");
    }
    any = true;
    f.pcd |= name == "pcd";
    f.e57 |= name == "e57";
    f.ply |= name == "ply";
    f.tiff |= name == "tiff";
    f.png |= name == "png";
    f.merged |= name == "merged";
  }
  if (!any) throw std::invalid_argument("--formats: no format given (expected a comma-separated list of " + names + ")");
  return f;
}

void addOutputFormatOptions(CLI::App& c, std::string& formats, std::string& pcdCompression, const std::string& help) {
  c.add_option("--formats", formats, "The scan files to write, comma-separated: " + help)->capture_default_str();
  c.add_option("--pcd-compression", pcdCompression,
               "PCD point data: none (DATA binary, the points as in memory) or lzf (DATA binary_compressed: PCL's LZF "
               "over the fields one after the other, about 5% smaller for scans, slower to write)")
      ->check(CLI::IsMember({"none", "lzf"}))
      ->capture_default_str();
}

io::PcdEncoding pcdEncodingFor(const std::string& pcdCompression) {
  return pcdCompression == "lzf" ? io::PcdEncoding::BinaryCompressed : io::PcdEncoding::Binary;
}

}  // namespace voxnav::cli

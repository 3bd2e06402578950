#include "cli.h"

#include <voxnav/io/text_file.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace voxnav::cli {

void Context::say(const std::string& line) const {
  if (!quiet && !json) std::fprintf(stderr, "%s\n", line.c_str());
}

Eigen::Vector3d parseVec3(const std::string& text, const std::string& option) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) parts.push_back(part);
  Eigen::Vector3d v;
  bool ok = parts.size() == 3 && text.back() != ',';
  for (std::size_t k = 0; ok && k < 3; ++k) {
    std::size_t used = 0;
    try {
      v[static_cast<int>(k)] = std::stod(parts[k], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    ok = used > 0 && parts[k].find_first_not_of(" \t", used) == std::string::npos;
  }
  if (!ok || !v.allFinite()) {
    throw std::invalid_argument(option + " expects X,Y,Z in metres (e.g. 1.5,2,0.1), got '" + text + "'");
  }
  return v;
}

void MarkdownReport::line(const std::string& s) {
  text_ += s;
  text_ += '\n';
}

void MarkdownReport::write(const std::string& path) const { io::writeTextFile(path, text_); }

void ensureDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::invalid_argument("cannot create output directory '" + dir + "': " + ec.message());
  }
}

}  // namespace voxnav::cli

#pragma once
// Whole-file text helpers for tests: read a file's bytes, write a file's bytes as they are.

#include <fstream>
#include <sstream>
#include <string>

namespace voxnav::test {

/// The bytes of `path` (empty when it cannot be read).
inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `text` to `path` as it is (binary).
inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace voxnav::test

#pragma once
// Helpers for bad-input tests: write a file's text, and catch the InputError a call throws.

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <voxnav/core/errors.h>

namespace voxnav::test {

/// Writes `text` to `path` as it is (binary).
inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The message of the InputError that `f` throws (fails the test when it throws none).
template <typename F>
std::string inputError(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

}  // namespace voxnav::test

#pragma once
// Helpers for bad-input tests: catch the InputError a call throws (and text_files.h's writeText).

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <voxnav/core/errors.h>

#include "text_files.h"

namespace voxnav::test {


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

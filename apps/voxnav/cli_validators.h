#pragma once
/// \file cli_validators.h
/// \brief CLI11 validators of number options with messages a user reads: CLI11's own
///        PositiveNumber prints its range up to 1.8e308 in full for "inf". Include only where
///        options are declared (CLI11 costs seconds per translation unit).

#include <cmath>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace voxnav::cli {

/// Every number option's check (main.cpp gives it to each FLOAT option): CLI11 reads "nan" and
/// "inf" as doubles. Text that is no number is left to CLI11's own conversion error.
inline CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end != text.c_str() && !std::isfinite(v)) return "not a finite number: " + text;
        return {};
      },
      "", "finite");
}

/// A finite number > 0 (`orZero`: >= 0).
inline CLI::Validator positiveNumber(bool orZero = false) {
  return CLI::Validator(
      [orZero](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return "not a number: " + text;
        if (std::string finite = finiteNumber()(text); !finite.empty()) return finite;
        if (orZero ? v < 0.0 : v <= 0.0) return std::string(orZero ? "must be >= 0" : "must be > 0") + ", got " + text;
        return {};
      },
      orZero ? "NONNEGATIVE" : "POSITIVE", orZero ? "non-negative" : "positive");
}

}  // namespace voxnav::cli

#pragma once
/// \file scanner_options.h
/// \brief The scanner options of `voxnav simulate` and `voxnav plan` (one definition, so that a
///        plan is made for the scanner that will scan): a preset and its overrides.

#include <cmath>
#include <cstdint>
#include <string>

#include <voxnav/sensor/scanner.h>

namespace CLI {
class App;
}

namespace voxnav::cli {

/// What the options hold; NaN: the preset's value.
struct ScannerArgs {
  std::string scanner = "terrestrial";
  double hRes = NAN, vRes = NAN, elevationMin = NAN, elevationMax = NAN;
  double minRange = NAN, maxRange = NAN, noise = NAN;
  std::uint64_t seed = 1;
};

/// Registers --scanner, --h-res, --v-res, --elevation-min, --elevation-max, --min-range,
/// --max-range, --noise and --seed on `command`, writing into `args` (kept alive by the caller).
void addScannerOptions(CLI::App& command, ScannerArgs& args);

/// The scanner the options describe. Throws std::invalid_argument (exit code 2) for values out of range.
[[nodiscard]] ScannerModel scannerFrom(const ScannerArgs& args);

}  // namespace voxnav::cli

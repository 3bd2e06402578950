/// \file scanner_options.cpp
/// \brief The scanner options shared by `voxnav simulate` and `voxnav plan` (scanner_options.h).

#include "scanner_options.h"

#include <algorithm>
#include <stdexcept>

#include <CLI/CLI.hpp>

namespace voxnav::cli {

void addScannerOptions(CLI::App& c, ScannerArgs& a) {
  c.add_option("--scanner", a.scanner,
               "Scanner preset: terrestrial (0.1 deg, elevation 90 to -89.9, 0.5-120 m, 2 mm noise) or demo "
               "(0.5 deg, elevation 90 to -60, 0.3-30 m, no noise)")
      ->check(CLI::IsMember({"terrestrial", "demo"}))
      ->capture_default_str();
  c.add_option("--h-res", a.hRes, "Azimuth step (degrees; default: the preset's, 0.1 / 0.5); columns = 360 / step");
  c.add_option("--v-res", a.vRes, "Elevation step (degrees; default: the preset's, 0.1 / 0.5)");
  c.add_option("--elevation-min", a.elevationMin,
               "Lowest beam elevation (degrees above the horizon; default: the preset's, -89.9 / -60)");
  c.add_option("--elevation-max", a.elevationMax, "Highest beam elevation (degrees; default: the preset's, 90)");
  c.add_option("--min-range", a.minRange, "Returns nearer than this are dropped (m; default: the preset's, 0.5 / 0.3)");
  c.add_option("--max-range", a.maxRange, "Beams reach at most this far (m; default: the preset's, 120 / 30)");
  c.add_option("--noise", a.noise, "Gaussian range noise, standard deviation (m; default: the preset's, 0.002 / 0)");
  c.add_option("--seed", a.seed, "Noise seed: the same seed gives the same scans with any --threads")->capture_default_str();
}

ScannerModel scannerFrom(const ScannerArgs& a) {
  ScannerModel s = a.scanner == "demo" ? ScannerModel::demo() : ScannerModel::terrestrial();
  const double presetMin = s.elevationMaxDeg - (s.rows - 1) * s.elevationStepDeg;
  const double hRes = std::isnan(a.hRes) ? s.azimuthStepDeg : a.hRes;
  const double vRes = std::isnan(a.vRes) ? s.elevationStepDeg : a.vRes;
  const double elMax = std::isnan(a.elevationMax) ? s.elevationMaxDeg : a.elevationMax;
  const double elMin = std::isnan(a.elevationMin) ? presetMin : a.elevationMin;
  if (!(hRes > 0.0 && hRes <= 360.0)) throw std::invalid_argument("--h-res must lie in (0, 360] degrees");
  if (!(vRes > 0.0 && vRes <= 180.0)) throw std::invalid_argument("--v-res must lie in (0, 180] degrees");
  if (!(elMax >= -90.0 && elMax <= 90.0 && elMin >= -90.0 && elMin <= elMax)) {
    throw std::invalid_argument("--elevation-min and --elevation-max must satisfy -90 <= min <= max <= 90 degrees");
  }
  // Columns cover the full turn without repeating azimuth 0; rows run from elMax down to elMin.
  s.columns = std::max(1, static_cast<int>(std::floor(360.0 / hRes + 1e-9)));
  s.rows = static_cast<int>(std::floor((elMax - elMin) / vRes + 1e-9)) + 1;
  s.azimuthStepDeg = hRes;
  s.elevationStepDeg = vRes;
  s.elevationMaxDeg = elMax;
  if (!std::isnan(a.minRange)) s.minRange = a.minRange;
  if (!std::isnan(a.maxRange)) s.maxRange = a.maxRange;
  if (!std::isnan(a.noise)) s.rangeNoiseSigma = a.noise;
  s.seed = a.seed;
  s.validate();
  return s;
}

}  // namespace voxnav::cli

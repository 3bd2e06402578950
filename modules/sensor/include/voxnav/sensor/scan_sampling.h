#pragma once
/// \file scan_sampling.h
/// \brief How densely a scan sampled directions, and which directions it could not see: what
///        evidence completion (carving/scan_evidence.h) needs to know about the scanner.
///
/// A terrestrial scanner steps its beams by fixed angles: `elevationStepDeg` between neighbouring
/// rows (scan lines), `azimuthStepDeg` between neighbouring columns. On a floor a height h below the
/// scanner, two beams one elevation step apart land (h^2 + d^2) / h * step apart at horizontal
/// distance d, and two beams one azimuth step apart d * step apart: the far floor is sampled as a
/// sieve, and the gaps a scanner necessarily leaves have a width that follows from these steps.
/// Below `lowestElevationDeg` the scanner sees nothing (the tripod, the robot): the *blind cone*
/// around the nadir, of half-angle 90 + lowestElevationDeg degrees.
///
/// Sources: a scanner model states them (samplingOf); a file that does not is measured from its
/// returns (estimateSampling): the lowest elevation as a low quantile of the returns' elevations in
/// the scanner frame, the steps as the median angle from a beam to its nearest neighbour in
/// elevation and in azimuth.

#include <Eigen/Core>

#include <voxnav/sensor/scanner.h>

namespace voxnav {

struct ScanCloud;

struct ScanSampling {
  double elevationStepDeg = 0.0;     ///< angle between neighbouring scan lines (0: not known)
  double azimuthStepDeg = 0.0;       ///< angle between neighbouring beams of a line (0: not known)
  double lowestElevationDeg = -90.0; ///< scanner frame; nothing is seen below it
  double highestElevationDeg = 90.0; ///< scanner frame; nothing is seen above it
  bool estimated = false;            ///< measured from the returns rather than stated by a scanner model
  [[nodiscard]] bool known() const { return elevationStepDeg > 0.0 && azimuthStepDeg > 0.0; }
  /// Half-angle (degrees) of the cone around the nadir that the scanner does not see (>= 0).
  [[nodiscard]] double blindConeDeg() const { return lowestElevationDeg > -90.0 ? 90.0 + lowestElevationDeg : 0.0; }
};

/// What a scanner model states (its steps and its elevation limits).
[[nodiscard]] ScanSampling samplingOf(const ScannerModel& scanner);

/// The sampling measured from a scan's returns (directions in the scanner frame of scan.pose).
/// The lowest (highest) elevation is the 0.1 % (99.9 %) quantile of the returns' elevations, so a
/// few stray returns do not open the cone; the steps are medians over up to 4,000 evenly spread
/// returns of the angle to the nearest other return whose offset is mostly in elevation (resp.
/// azimuth). Returns nearer than 1e-6 rad (repeated beams) are not neighbours. With fewer than 16
/// returns nothing is measured (known() false). `threads` as in parallelChunks (0: every hardware
/// thread); the result is the same for any count.
[[nodiscard]] ScanSampling estimateSampling(const ScanCloud& scan, int threads = 0);

/// The scan's own sampling when it has one (ScanCloud::sampling), else estimateSampling(scan).
[[nodiscard]] ScanSampling samplingOrEstimate(const ScanCloud& scan);

}  // namespace voxnav

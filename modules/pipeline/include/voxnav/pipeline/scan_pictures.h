#pragma once
/// \file scan_pictures.h
/// \brief The pictures of simulated or real scans (the paper's Figs. 3 and 4): a scan's range
///        image, a scan's returns seen from above the building, and several scans' returns
///        combined, coloured by station. `voxnav simulate` and `voxnav demo` write them.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <voxnav/core/point_set.h>
#include <voxnav/core/image.h>
#include <voxnav/sensor/scan_result.h>

namespace voxnav::pipeline {

/// Cut-away height of a point view: half a metre above the station (below a ceiling 2.2 m or more
/// above the floor when the scanner stands 1.5 m high).
constexpr double kCutAboveStation = 0.5;

/// Points shown in one point view at most: beyond that every k-th point is drawn (a 1600 px picture
/// has 2 M pixels; more points only cost time).
constexpr std::size_t kMaxPicturePoints = 6'000'000;

/// The returns of several scans in one cloud, each point labelled with its station; with a
/// stride, every stride-th return only (counted across the scans), so that a picture of many
/// scans holds no more points than it draws (see strideFor).
struct LabelledReturns {
  PointSet points;                              ///< world frame (m), no NaNs
  std::vector<std::uint32_t> station;           ///< per point: the label given to add()
  std::map<std::uint32_t, std::string> names;   ///< label -> station name
  std::size_t stride = 1;                       ///< keep every stride-th return
  std::size_t total = 0;                        ///< returns added, kept or not

  /// Appends the finite points of `scan` (every stride-th) with `label` (e.g. station index + 1)
  /// named `name`.
  void add(const ScanResult& scan, std::uint32_t label, const std::string& name);
  /// The stride that keeps at most kMaxPicturePoints of `beams` returns (beams bound the returns).
  [[nodiscard]] static std::size_t strideFor(std::size_t beams);
};

/// The colour scale of a scan's pictures: its longest range rounded up to a metre, 1 when it has
/// no return.
[[nodiscard]] double rangeScale(const RangeImage& image);

/// The range image of `scan` for people, on the range colour map over [0, maxRange] (m), titled
/// with the station's name and the beam and return counts.
[[nodiscard]] Image rangePicture(const ScanResult& scan, double maxRange);

/// The returns of `scan` seen from above, coloured by range over [0, maxRange] (m), framed by
/// `frame` (the scene's bounds, m), everything higher than kCutAboveStation above the station cut
/// away, the station marked.
[[nodiscard]] Image scanPointView(const ScanResult& scan, double maxRange, const Eigen::AlignedBox3d& frame);

/// All returns coloured by station, framed by `frame`, cut kCutAboveStation above the highest
/// station, the stations marked; the title counts every return added (returns.total).
[[nodiscard]] Image mergedPointView(const LabelledReturns& returns, const std::vector<Station>& stations,
                                    const Eigen::AlignedBox3d& frame);

}  // namespace voxnav::pipeline

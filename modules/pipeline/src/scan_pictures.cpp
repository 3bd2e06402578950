// Point views of scans: the returns (subsampled to at most kMaxPicturePoints) drawn by
// renderPoints with the stations as markers; range images by renderRangeImage. O(points).

#include <voxnav/pipeline/scan_pictures.h>

#include <algorithm>
#include <cmath>

#include <voxnav/core/format.h>
#include <voxnav/render/point_view.h>
#include <voxnav/render/range_image.h>

namespace voxnav::pipeline {
namespace {

/// A point view of `points` framed by `frame`, cut above maxZ, with the stations as markers.
/// Coloured by `labels` (named by `names`) when given, else by `ranges` on the range images'
/// colour map over [0, maxRange].
Image pointPicture(const PointSet& points, const std::vector<std::uint32_t>* labels,
                   const std::map<std::uint32_t, std::string>& names, const std::vector<float>* ranges,
                   double maxRange, const Eigen::AlignedBox3d& frame, double maxZ, const std::vector<Station>& shown,
                   const std::string& title) {
  const std::size_t stride = std::max<std::size_t>(1, (points.size() + kMaxPicturePoints - 1) / kMaxPicturePoints);
  PointSet sub;
  std::vector<std::uint32_t> subLabels;
  std::vector<float> subRanges;
  const PointSet* p = &points;
  const std::vector<std::uint32_t>* l = labels;
  const std::vector<float>* v = ranges;
  if (stride > 1) {
    for (std::size_t i = 0; i < points.size(); i += stride) {
      sub.push_back(points[i]);
      if (labels) subLabels.push_back((*labels)[i]);
      if (ranges) subRanges.push_back((*ranges)[i]);
    }
    p = &sub;
    l = labels ? &subLabels : nullptr;
    v = ranges ? &subRanges : nullptr;
  }
  PointView view;
  view.frame = frame;
  view.maxZ = maxZ;
  view.title = title;
  PointColouring colouring;
  colouring.labels = l;
  colouring.labelNames = names;
  colouring.values = v;
  colouring.colourMap = RangeImageView{}.colourMap;
  colouring.valueMin = 0.0;
  colouring.valueMax = maxRange;
  colouring.valueName = "range from the scanner (m)";
  Overlay overlay;
  for (const Station& s : shown) {
    overlay.markers.push_back(s.pose.position);
    overlay.markerLabels.push_back(s.name);
  }
  overlay.markerColours = {Rgb{20, 20, 24}};
  return renderPoints(*p, view, colouring, overlay);
}

}  // namespace

void LabelledReturns::add(const ScanResult& scan, std::uint32_t label, const std::string& name) {
  names[label] = name;
  // Return number `total` is kept when total % stride == 0: counted down, without a division per point.
  std::size_t skip = (stride - total % stride) % stride;
  // Room for this station's share at once (growing at least twofold, as push_back would).
  const std::size_t needed = points.size() + scan.hits / stride + 1;
  if (points.capacity() < needed) {
    points.reserve(std::max(needed, 2 * points.capacity()));
    station.reserve(points.capacity());
  }
  for (const auto& p : scan.points) {
    if (!p.allFinite()) continue;
    ++total;
    if (skip > 0) {
      --skip;
      continue;
    }
    skip = stride - 1;
    points.push_back(p);
    station.push_back(label);
  }
}

std::size_t LabelledReturns::strideFor(std::size_t beams) {
  return std::max<std::size_t>(1, (beams + kMaxPicturePoints - 1) / kMaxPicturePoints);
}

double rangeScale(const RangeImage& image) {
  float longest = 0.0f;
  for (const float v : image.range) {
    if (std::isfinite(v)) longest = std::max(longest, v);
  }
  return longest > 0.0f ? std::ceil(static_cast<double>(longest)) : 1.0;
}

Image rangePicture(const ScanResult& scan, double maxRange) {
  RangeImageView rv;
  rv.scanner = &scan.scanner;
  rv.maxRange = maxRange;
  rv.title = "Range image at " + scan.station.name + " (" + std::to_string(scan.image.columns) + " x " +
             std::to_string(scan.image.rows) + " beams, " + withThousandsSeparators(scan.hits) + " returns)";
  return renderRangeImage(scan.image, rv);
}

Image scanPointView(const ScanResult& scan, double maxRange, const Eigen::AlignedBox3d& frame) {
  PointSet hits;
  std::vector<float> ranges;
  hits.reserve(scan.hits);
  ranges.reserve(scan.hits);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (!scan.points[i].allFinite()) continue;
    hits.push_back(scan.points[i]);
    ranges.push_back(scan.image.range[i]);
  }
  const Station& st = scan.station;
  const double maxZ = st.pose.position.z() + kCutAboveStation;
  return pointPicture(hits, nullptr, {}, &ranges, maxRange, frame, maxZ, {st},
                      "Point cloud of the scan at " + st.name + " (" + withThousandsSeparators(scan.hits) + " points; above " +
                          formatted("%.2f", maxZ) + " m cut away)");
}

Image mergedPointView(const LabelledReturns& returns, const std::vector<Station>& stations, const Eigen::AlignedBox3d& frame) {
  double top = -INFINITY;
  for (const Station& s : stations) top = std::max(top, s.pose.position.z());
  const double maxZ = top + kCutAboveStation;
  return pointPicture(returns.points, &returns.station, returns.names, nullptr, 0.0, frame, maxZ, stations,
                      "Point clouds of " + std::to_string(stations.size()) + " scans combined (" +
                          withThousandsSeparators(returns.total) + " points; above " + formatted("%.2f", maxZ) +
                          " m cut away)");
}

}  // namespace voxnav::pipeline

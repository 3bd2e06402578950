#pragma once
/// \file chart.h
/// \brief A simple line chart drawn into an Image: series of (x, y) points, axes with ticks, a
///        title and a legend (e.g. coverage and floor IoU against the number of stations).

#include <string>
#include <vector>

#include <voxnav/core/image.h>

namespace voxnav {

/// One line of a chart: points joined in order, each marked with a dot.
struct ChartSeries {
  std::string name;        ///< legend entry (ASCII)
  std::vector<double> x;   ///< same length as y; non-finite points are skipped (the line breaks)
  std::vector<double> y;
  Rgb colour{31, 119, 180};
  bool dashed = false;
};

struct LineChart {
  std::string title, xLabel, yLabel;  ///< ASCII
  std::vector<ChartSeries> series;
  double yMin = 0.0, yMax = 1.0;      ///< the y axis (values outside are clamped to the frame)
  bool integerX = true;               ///< x ticks at whole numbers (station counts)
  int width = 960, height = 600;      ///< pixels
};

/// Draws `chart`. The x axis spans the finite x values of all series (a unit span when there is
/// one value); y ticks at five equal steps of [yMin, yMax]; the legend lies below the plot.
/// Throws std::invalid_argument for x and y of different lengths, a size under 200 x 150 pixels or
/// yMax <= yMin.
[[nodiscard]] Image renderLineChart(const LineChart& chart);

}  // namespace voxnav

// Line charts (chart.h): plain layout arithmetic over the drawing primitives of canvas.h.

#include <voxnav/render/chart.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "canvas.h"

namespace voxnav {
namespace {

std::string tickLabel(double v, bool integer) {
  char buf[32];
  if (integer) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f", v);
  }
  return buf;
}

}  // namespace

Image renderLineChart(const LineChart& c) {
  using namespace detail;
  if (c.width < 200 || c.height < 150) throw std::invalid_argument("renderLineChart: the chart must be at least 200 x 150 pixels");
  if (!(c.yMax > c.yMin)) throw std::invalid_argument("renderLineChart: yMax must be above yMin");
  double xMin = INFINITY, xMax = -INFINITY;
  for (const ChartSeries& s : c.series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("renderLineChart: series '" + s.name + "' has x and y of different lengths");
    for (double x : s.x) {
      if (std::isfinite(x)) {
        xMin = std::min(xMin, x);
        xMax = std::max(xMax, x);
      }
    }
  }
  if (!std::isfinite(xMin)) {
    xMin = 0.0;
    xMax = 1.0;
  }
  if (xMax - xMin < 1e-12) {
    xMin -= 0.5;
    xMax += 0.5;
  }
  const Rgb ink{40, 40, 44}, grid{225, 225, 228};
  Image img(c.width, c.height, Rgb{255, 255, 255});
  const double font = std::max(11.0, c.width / 70.0);
  const int margin = static_cast<int>(font * 1.2);
  // Title.
  int top = margin;
  if (!c.title.empty()) {
    const TextBox tb = measureText(c.title, font * 1.3, true);
    drawText(img, c.title, margin, top + tb.ascent, font * 1.3, ink, true);
    top += tb.ascent + tb.descent + static_cast<int>(font);
  }
  if (!c.yLabel.empty()) top += static_cast<int>(font * 1.6);  // the y label stands above the axis
  // Legend rows below the plot: one entry per series, wrapped.
  const int swatchW = static_cast<int>(font * 2.2);
  std::vector<int> entryWidth;
  for (const ChartSeries& s : c.series) entryWidth.push_back(swatchW + static_cast<int>(font * 0.6) + measureText(s.name, font).width + static_cast<int>(font * 1.5));
  int legendRows = c.series.empty() ? 0 : 1, rowW = 0;
  for (int w : entryWidth) {
    if (rowW + w > c.width - 2 * margin && rowW > 0) {
      ++legendRows;
      rowW = 0;
    }
    rowW += w;
  }
  const int rowH = static_cast<int>(font * 1.8);
  const int yLabelW = measureText("0.00", font).width + static_cast<int>(font * (c.yLabel.empty() ? 0.8 : 2.4));
  const int left = margin + yLabelW;
  const int right = c.width - margin;
  const int bottom = c.height - margin - legendRows * rowH - static_cast<int>(font * (c.xLabel.empty() ? 2.0 : 3.6));
  if (bottom - top < 40 || right - left < 60) throw std::invalid_argument("renderLineChart: the chart is too small for its text");
  auto X = [&](double x) { return left + (x - xMin) / (xMax - xMin) * (right - left); };
  auto Y = [&](double y) {
    const double t = (std::max(c.yMin, std::min(c.yMax, y)) - c.yMin) / (c.yMax - c.yMin);
    return bottom - t * (bottom - top);
  };
  // Grid and ticks.
  for (int k = 0; k <= 5; ++k) {
    const double v = c.yMin + (c.yMax - c.yMin) * k / 5.0;
    const int py = static_cast<int>(std::lround(Y(v)));
    fillRect(img, left, py, right, py + 1, grid);
    const std::string l = tickLabel(v, false);
    const TextBox tb = measureText(l, font);
    drawText(img, l, left - tb.width - static_cast<int>(font * 0.4), py + tb.ascent / 2, font, ink);
  }
  double step = 1.0;
  if (c.integerX) {
    while ((xMax - xMin) / step > 12) step *= (static_cast<int>(step) % 5 == 0 || step == 1.0) ? 2.0 : 2.5;
  } else {
    step = (xMax - xMin) / 10.0;
  }
  for (double v = c.integerX ? std::ceil(xMin) : xMin; v <= xMax + 1e-9; v += step) {
    const int pxX = static_cast<int>(std::lround(X(v)));
    fillRect(img, pxX, top, pxX + 1, bottom, grid);
    fillRect(img, pxX, bottom, pxX + 1, bottom + static_cast<int>(font * 0.4), ink);
    const std::string l = tickLabel(v, c.integerX);
    const TextBox tb = measureText(l, font);
    drawText(img, l, pxX - tb.width / 2, bottom + static_cast<int>(font * 0.6) + tb.ascent, font, ink);
  }
  fillRect(img, left, bottom, right, bottom + 1, ink);
  fillRect(img, left, top, left + 1, bottom, ink);
  if (!c.xLabel.empty()) {
    const TextBox tb = measureText(c.xLabel, font);
    drawText(img, c.xLabel, (left + right - tb.width) / 2, bottom + static_cast<int>(font * 3.0) + tb.ascent / 2, font, ink);
  }
  if (!c.yLabel.empty()) {
    // No rotated text: the y label stands above the axis.
    const TextBox tb = measureText(c.yLabel, font);
    drawText(img, c.yLabel, std::max(2, left - tb.width / 2), top - static_cast<int>(font * 0.5), font, ink);
  }
  // Series.
  for (const ChartSeries& s : c.series) {
    std::vector<Eigen::Vector2d> run;
    auto flush = [&]() {
      if (run.size() >= 2) {
        if (s.dashed) {
          for (std::size_t i = 0; i + 1 < run.size(); ++i) {
            const Eigen::Vector2d a = run[i], b = run[i + 1];
            const double len = (b - a).norm();
            const int pieces = std::max(1, static_cast<int>(len / (font * 0.7)));
            for (int p = 0; p < pieces; p += 2) {
              drawPolyline(img, {a + (b - a) * (double(p) / pieces), a + (b - a) * (double(p + 1) / pieces)}, s.colour,
                           std::max(2.0, font / 6.0));
            }
          }
        } else {
          drawPolyline(img, run, s.colour, std::max(2.0, font / 6.0));
        }
      }
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      run.emplace_back(X(s.x[i]), Y(s.y[i]));
    }
    flush();
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) drawDisc(img, {X(s.x[i]), Y(s.y[i])}, font / 4.0, s.colour, s.colour, 0.0);
    }
  }
  // Legend.
  int lx = margin, ly = c.height - margin - legendRows * rowH + rowH / 2;
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    if (lx + entryWidth[i] > c.width - margin && lx > margin) {
      lx = margin;
      ly += rowH;
    }
    const ChartSeries& s = c.series[i];
    drawPolyline(img, {Eigen::Vector2d(lx, ly), Eigen::Vector2d(lx + swatchW, ly)}, s.colour, std::max(2.0, font / 6.0));
    const TextBox tb = measureText(s.name, font);
    drawText(img, s.name, lx + swatchW + static_cast<int>(font * 0.6), ly + tb.ascent / 2, font, ink);
    lx += entryWidth[i];
  }
  return img;
}

}  // namespace voxnav

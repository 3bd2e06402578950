// Range images: a false-colour picture with axes and a colour bar. The data files (16-bit PNG,
// float32 TIFF) are io's (io/image_file.h).
//
// The picture samples the range image with nearest-neighbour lookup: output pixel (i, j) of the
// w x h image area shows beam (row floor((j + 0.5) * rows / h), column floor((i + 0.5) * columns
// / w)), mirrored left-right when RangeImageView::asSeen. With a whole magnification factor every
// beam is a block of equal pixels; when reduced, each pixel shows the beam at its centre. Axis
// ticks are placed at the pixel centres of the beams whose angles they name, so they agree with
// the data to the pixel. The furniture (title, colour bar) is the render module's (layout.h).
//
// Cost: O(picture pixels) plus O(beams) for the range maximum.

#include <voxnav/render/range_image.h>
#include <voxnav/sensor/range_image_check.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "canvas.h"
#include "layout.h"

namespace voxnav {
namespace {

constexpr Rgb kBackground{255, 255, 255};

int px(double v) { return static_cast<int>(std::lround(v)); }

/// Multiples of `step` (degrees) in [lo, hi].
std::vector<double> multiplesIn(double lo, double hi, double step) {
  std::vector<double> out;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9; v += step) out.push_back(v);
  return out;
}

std::string degrees(double v) {
  double m = std::fmod(v, 360.0);
  if (m < 0) m += 360.0;
  if (std::abs(m - 360.0) < 1e-9) m = 0.0;
  return detail::formatShort(m);
}

}  // namespace

Image renderRangeImage(const RangeImage& image, const RangeImageView& view) {
  requireConsistentRangeImage(image, "renderRangeImage");
  if (view.width < 0 || view.width > 20000) {
    throw std::invalid_argument("renderRangeImage: width must lie in [0, 20000] pixels, got " + std::to_string(view.width));
  }
  if (!std::isnan(view.maxRange) && !(view.maxRange > 0.0 && std::isfinite(view.maxRange))) {
    throw std::invalid_argument("renderRangeImage: maxRange must be finite and > 0");
  }
  double maxRange = view.maxRange;
  std::size_t returns = 0;
  if (std::isnan(maxRange)) {
    maxRange = 0.0;
    for (const float r : image.range) {
      if (std::isfinite(r)) maxRange = std::max(maxRange, static_cast<double>(r));
    }
    if (!(maxRange > 0.0)) maxRange = 1.0;
  }
  for (const float r : image.range) returns += std::isfinite(r) ? 1 : 0;

  // The image area.
  int imgW = view.width;
  if (imgW == 0) {
    imgW = image.columns > 2000 ? 1800 : image.columns * std::max(1, px(1400.0 / image.columns));
  }
  double aspect = 1.0;  // pixel rows per pixel column per beam
  const ScannerModel* sc = view.scanner;
  if (sc != nullptr && sc->azimuthStepDeg > 0 && sc->elevationStepDeg > 0) aspect = sc->elevationStepDeg / sc->azimuthStepDeg;
  const double colPx = imgW / static_cast<double>(image.columns);
  const int imgH = std::max(1, px(image.rows * colPx * aspect));
  if (imgH > 20000) throw std::invalid_argument("renderRangeImage: the picture would be taller than 20000 pixels");

  // Layout: title, y-axis labels on the left, the image, x-axis labels below, then the legend.
  const int provisionalW = imgW + 200;
  const detail::Style st = detail::styleForWidth(provisionalW, kBackground);
  const double tickFont = st.fontPx * 0.85;
  const int tickLen = std::max(3, px(st.fontPx * 0.35));
  const detail::TextBox tickBox = detail::measureText("0123456789", tickFont);
  int left = st.margin, belowImage = 0, aboveImage = 0;
  const std::string yName = "elevation (deg)";
  const std::string xName = "azimuth (deg, counter-clockwise from the scanner's +x)";
  if (sc != nullptr) {
    left += detail::measureText("-90", tickFont).width + tickLen + px(st.fontPx * 0.4);
    left = std::max(left, st.margin + detail::measureText(yName, st.fontPx * 0.9).width / 2);
    belowImage = tickLen + px(st.fontPx * 0.4) + tickBox.ascent + tickBox.descent + px(st.fontPx * 0.6) +
                 detail::measureText(xName, st.fontPx * 0.9).ascent + px(st.fontPx * 0.3);
    aboveImage = detail::measureText(yName, st.fontPx * 0.9).ascent + px(st.fontPx * 0.7);
  }
  const int W = left + imgW + st.margin + (sc != nullptr ? px(st.fontPx * 1.2) : 0);
  const int titleH = detail::titleHeight(view.title, st);
  const int y0 = titleH + aboveImage;
  const int x0 = left;

  detail::Legend legend;
  legend.bars.push_back({view.colourMap, 0.0, maxRange, "range (m)"});
  legend.swatches.push_back({kNoReturnGrey, "no return (" +
                                                detail::formatShort(100.0 * static_cast<double>(image.range.size() - returns) /
                                                                    static_cast<double>(image.range.size())) +
                                                "% of the beams)"});
  const int legendTop = y0 + imgH + belowImage + st.margin;
  const int H = legendTop + std::max(0, detail::legendHeight(legend, W, st));
  Image out(W, H, kBackground);

  const std::array<Rgb, 256>& table = detail::colourMapTable(view.colourMap);
  std::vector<int> colOf(static_cast<std::size_t>(imgW));
  for (int i = 0; i < imgW; ++i) {
    int c = std::min(image.columns - 1, static_cast<int>((i + 0.5) * image.columns / imgW));
    if (view.asSeen) c = image.columns - 1 - c;
    colOf[static_cast<std::size_t>(i)] = c;
  }
  for (int j = 0; j < imgH; ++j) {
    const int r = std::min(image.rows - 1, static_cast<int>((j + 0.5) * image.rows / imgH));
    for (int i = 0; i < imgW; ++i) {
      const float v = image.at(r, colOf[static_cast<std::size_t>(i)]);
      Rgb c = kNoReturnGrey;
      if (std::isfinite(v)) {
        c = table[static_cast<std::size_t>(px(std::clamp(v / maxRange, 0.0, 1.0) * 255.0))];
      }
      out.at(x0 + i, y0 + j) = c;
    }
  }
  detail::strokeRect(out, x0 - 1, y0 - 1, x0 + imgW + 1, y0 + imgH + 1, st.text);

  if (sc != nullptr) {
    // x axis: azimuth. The pixel centre of column c (mirrored when asSeen).
    auto columnX = [&](double c) {
      const double pos = (c + 0.5) * colPx;
      return x0 + (view.asSeen ? imgW - pos : pos);
    };
    const double azFirst = sc->azimuthStartDeg, azLast = sc->azimuthStartDeg + (image.columns - 1) * sc->azimuthStepDeg;
    const double span = std::abs(azLast - azFirst);
    const double azStep = span > 200 ? (imgW >= 1000 ? 45.0 : 90.0) : (span > 60 ? 30.0 : 10.0);
    const int tickBase = y0 + imgH + tickLen + px(st.fontPx * 0.3) + tickBox.ascent;
    for (double a : multiplesIn(std::min(azFirst, azLast), std::max(azFirst, azLast), azStep)) {
      const int tx = px(columnX((a - azFirst) / sc->azimuthStepDeg));
      detail::fillRect(out, tx, y0 + imgH + 1, tx + 1, y0 + imgH + 1 + tickLen, st.text);
      const std::string s = degrees(a);
      detail::drawText(out, s, tx - detail::measureText(s, tickFont).width / 2, tickBase, tickFont, st.text);
    }
    const detail::TextBox xb = detail::measureText(xName, st.fontPx * 0.9);
    detail::drawText(out, xName, x0 + imgW / 2 - xb.width / 2,
                     tickBase + tickBox.descent + px(st.fontPx * 0.6) + xb.ascent, st.fontPx * 0.9, st.text);

    // y axis: elevation; row r's centre is at y0 + (r + 0.5) * imgH / rows.
    const double elTop = sc->elevationMaxDeg, elBottom = sc->elevationMaxDeg - (image.rows - 1) * sc->elevationStepDeg;
    const double elStep = (elTop - elBottom) > 90 ? 30.0 : 10.0;
    for (double e : multiplesIn(elBottom, elTop, elStep)) {
      const double r = (elTop - e) / sc->elevationStepDeg;
      const int ty = px(y0 + (r + 0.5) * imgH / image.rows);
      detail::fillRect(out, x0 - 1 - tickLen, ty, x0 - 1, ty + 1, st.text);
      const std::string s = detail::formatShort(e);
      const detail::TextBox tb = detail::measureText(s, tickFont);
      detail::drawText(out, s, x0 - 1 - tickLen - px(st.fontPx * 0.25) - tb.width, ty + tb.ascent / 2, tickFont, st.text);
    }
    const detail::TextBox yb = detail::measureText(yName, st.fontPx * 0.9);
    detail::drawText(out, yName, std::max(2, x0 - yb.width / 2), y0 - px(st.fontPx * 0.5), st.fontPx * 0.9, st.text);
  }
  detail::drawTitle(out, view.title, st);
  detail::drawLegend(out, legend, legendTop, st);
  return out;
}

}  // namespace voxnav

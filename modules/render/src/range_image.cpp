// Range images: a false-colour picture with axes and a colour bar, and 16-bit PNG data files.
//
// The picture samples the range image with nearest-neighbour lookup: output pixel (i, j) of the
// w x h image area shows beam (row floor((j + 0.5) * rows / h), column floor((i + 0.5) * columns
// / w)), mirrored left-right when RangeImageView::asSeen. With a whole magnification factor every
// beam is a block of equal pixels; when reduced, each pixel shows the beam at its centre. Axis
// ticks are placed at the pixel centres of the beams whose angles they name, so they agree with
// the data to the pixel. The furniture (title, colour bar) is the render module's (layout.h).
//
// The 16-bit PNG goes through OpenCV's imwrite (CV_16UC1), to a temporary name in the target's
// directory that is then renamed, like writePng. OpenCV is used only for those two codecs here.
//
// Cost: O(picture pixels) plus O(beams) for the range maximum; the PNG: O(beams) and zlib.

#include <voxnav/render/range_image.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <voxnav/core/errors.h>

#include "canvas.h"
#include "layout.h"

namespace voxnav {
namespace {

constexpr Rgb kBackground{255, 255, 255};

void checkImage(const RangeImage& image, const char* who) {
  if (image.rows <= 0 || image.columns <= 0) {
    throw std::invalid_argument(std::string(who) + ": empty range image (" + std::to_string(image.rows) + " x " +
                                std::to_string(image.columns) + ")");
  }
  if (image.range.size() != static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.columns)) {
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(image.range.size()) + " ranges for " +
                                std::to_string(image.rows) + " x " + std::to_string(image.columns) + " beams");
  }
}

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
  checkImage(image, "renderRangeImage");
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

/// Writes `m` through OpenCV to a temporary name beside `path` (keeping its extension, which picks
/// the format) and renames it into place; throws std::runtime_error naming `who` and the path.
/// Reads an image file unchanged (depth and channels as stored); InputError naming the file when it
/// is missing or OpenCV cannot decode it as a `format`.
static cv::Mat readImageFile(const std::string& path, const char* format) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("cannot read the image: ") + e.what());
  }
  if (m.empty()) throw InputError(path, std::string("cannot read the image (not a ") + format + " OpenCV can decode)");
  return m;
}

static void writeMatAtomically(const std::string& path, const cv::Mat& m, const char* who) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                                               "-" + std::to_string(counter.fetch_add(1)) + target.extension().string());
  std::error_code ec;
  try {
    if (!cv::imwrite(tmp.string(), m)) {
      fs::remove(tmp, ec);
      throw std::runtime_error(std::string(who) + ": cannot write '" + path + "'");
    }
  } catch (const cv::Exception& e) {
    fs::remove(tmp, ec);
    throw std::runtime_error(std::string(who) + ": cannot write '" + path + "': " + e.what());
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(std::string(who) + ": cannot write '" + path + "': " + ec.message());
  }
}

void writeRangePng16(const std::string& path, const RangeImage& image) {
  checkImage(image, "writeRangePng16");
  cv::Mat mm(image.rows, image.columns, CV_16UC1);
  for (int r = 0; r < image.rows; ++r) {
    auto* row = mm.ptr<std::uint16_t>(r);
    for (int c = 0; c < image.columns; ++c) {
      const float v = image.at(r, c);
      std::uint16_t q = 0;
      if (std::isfinite(v) && v > 0.0f) {
        const double m = std::round(static_cast<double>(v) * 1000.0);
        q = static_cast<std::uint16_t>(std::clamp(m, 1.0, 65535.0));  // a return never reads as "none"
      }
      row[c] = q;
    }
  }
  writeMatAtomically(path, mm, "writeRangePng16");
}

void writeRangeTiff(const std::string& path, const RangeImage& image) {
  checkImage(image, "writeRangeTiff");
  cv::Mat m(image.rows, image.columns, CV_32FC1);
  for (int r = 0; r < image.rows; ++r) {
    auto* row = m.ptr<float>(r);
    for (int c = 0; c < image.columns; ++c) row[c] = image.at(r, c);
  }
  writeMatAtomically(path, m, "writeRangeTiff");
}

RangeImage readRangeTiff(const std::string& path) {
  const cv::Mat m = readImageFile(path, "TIFF");
  if (m.type() != CV_32FC1) throw InputError(path, "not a single-channel float32 range image");
  RangeImage out;
  out.rows = m.rows;
  out.columns = m.cols;
  out.range.resize(static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols));
  for (int r = 0; r < m.rows; ++r) {
    const auto* row = m.ptr<float>(r);
    std::copy(row, row + m.cols, out.range.begin() + static_cast<std::ptrdiff_t>(r) * m.cols);
  }
  return out;
}

RangeImage readRangePng16(const std::string& path) {
  const cv::Mat m = readImageFile(path, "PNG");
  if (m.type() != CV_16UC1) {
    throw InputError(path, "not a 16-bit single-channel range image (" + std::to_string(m.channels()) + " channels, " +
                               std::to_string(m.elemSize1() * 8) + " bits)");
  }
  RangeImage out;
  out.rows = m.rows;
  out.columns = m.cols;
  out.range.resize(static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols));
  for (int r = 0; r < m.rows; ++r) {
    const auto* row = m.ptr<std::uint16_t>(r);
    for (int c = 0; c < m.cols; ++c) {
      out.range[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.cols) + static_cast<std::size_t>(c)] =
          row[c] == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(row[c]) / 1000.0f;
    }
  }
  return out;
}

}  // namespace voxnav

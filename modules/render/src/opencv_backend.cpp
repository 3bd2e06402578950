// The render module's only OpenCV translation unit: text, anti-aliased 2D primitives and the
// colour-map tables (PNG files are io's, io/image_file.h). Keeping OpenCV here (a TU that includes
// it costs seconds to compile) leaves the voxel rasterizers plain C++ and keeps OpenCV types out
// of every header.
//
// Drawing is done on cv::Mat headers that wrap an Image's pixels without copying; the Image is
// RGB, so colours are passed to OpenCV in (r, g, b) order (io's PNG writer converts to OpenCV's
// BGR). Lines and discs are first drawn as anti-aliased coverage into a small single-channel mask
// covering their bounding box, then blended, which gives one code path for opaque and faint lines.

#include "canvas.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace voxnav {
namespace detail {
namespace {

cv::Mat wrap(Image& image) { return cv::Mat(image.height, image.width, CV_8UC3, image.bytes()); }

constexpr int kShift = 4;  // sub-pixel bits of the coordinates passed to OpenCV
constexpr double kOne = 1 << kShift;

cv::Point fixedPoint(const Eigen::Vector2d& p, double ox, double oy) {
  // OpenCV's sub-pixel coordinates address pixel centres at integers; ours at +0.5.
  return {static_cast<int>(std::lround((p.x() - 0.5 - ox) * kOne)),
          static_cast<int>(std::lround((p.y() - 0.5 - oy) * kOne))};
}

// Blends `colour` into image over mask (coverage 0..255) placed with its corner at (x0, y0).
void blendMask(Image& image, const cv::Mat& mask, int x0, int y0, Rgb colour, double opacity) {
  for (int y = 0; y < mask.rows; ++y) {
    const int iy = y0 + y;
    if (iy < 0 || iy >= image.height) continue;
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      const int ix = x0 + x;
      if (m[x] == 0 || ix < 0 || ix >= image.width) continue;
      Rgb& p = image.at(ix, iy);
      p = mix(p, colour, opacity * m[x] / 255.0);
    }
  }
}

struct MaskBox {
  int x0, y0, w, h;
};
MaskBox boxAround(const std::vector<Eigen::Vector2d>& pts, double pad, const Image& image) {
  double minX = pts[0].x(), maxX = minX, minY = pts[0].y(), maxY = minY;
  for (const auto& p : pts) {
    minX = std::min(minX, p.x());
    maxX = std::max(maxX, p.x());
    minY = std::min(minY, p.y());
    maxY = std::max(maxY, p.y());
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(minX - pad)));
  const int y0 = std::max(0, static_cast<int>(std::floor(minY - pad)));
  const int x1 = std::min(image.width, static_cast<int>(std::ceil(maxX + pad)) + 1);
  const int y1 = std::min(image.height, static_cast<int>(std::ceil(maxY + pad)) + 1);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
double fontScale(double heightPx) { return heightPx / 22.0; }
int fontThickness(double heightPx, bool bold) {
  return std::max(1, static_cast<int>(std::lround(heightPx / 13.0))) + (bold ? 1 : 0);
}

}  // namespace

const std::array<Rgb, 256>& colourMapTable(ColourMap map) {
  auto build = [](int cvMap) {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat bgr;
    cv::applyColorMap(ramp, bgr, cvMap);
    std::array<Rgb, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const cv::Vec3b v = bgr.at<cv::Vec3b>(0, i);
      t[static_cast<std::size_t>(i)] = Rgb{v[2], v[1], v[0]};
    }
    return t;
  };
  static const std::array<Rgb, 256> turbo = build(cv::COLORMAP_TURBO);
  static const std::array<Rgb, 256> viridis = build(cv::COLORMAP_VIRIDIS);
  static const std::array<Rgb, 256> inferno = build(cv::COLORMAP_INFERNO);
  static const std::array<Rgb, 256> cividis = build(cv::COLORMAP_CIVIDIS);
  switch (map) {
    case ColourMap::Viridis: return viridis;
    case ColourMap::Inferno: return inferno;
    case ColourMap::Cividis: return cividis;
    case ColourMap::Turbo: break;
  }
  return turbo;
}

TextBox measureText(const std::string& text, double heightPx, bool bold) {
  int baseline = 0;
  const cv::Size s = cv::getTextSize(text, kFont, fontScale(heightPx), fontThickness(heightPx, bold), &baseline);
  return {s.width, s.height, baseline};
}

void drawText(Image& image, const std::string& text, int x, int baseline, double heightPx, Rgb colour, bool bold,
              bool halo) {
  cv::Mat m = wrap(image);
  const int t = fontThickness(heightPx, bold);
  if (halo) {
    cv::putText(m, text, {x, baseline}, kFont, fontScale(heightPx), cv::Scalar(255, 255, 255), t + 3,
                cv::LINE_AA);
  }
  cv::putText(m, text, {x, baseline}, kFont, fontScale(heightPx), cv::Scalar(colour.r, colour.g, colour.b), t,
              cv::LINE_AA);
}

void fillRect(Image& image, int x0, int y0, int x1, int y1, Rgb colour) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) image.at(x, y) = colour;
  }
}

void strokeRect(Image& image, int x0, int y0, int x1, int y1, Rgb colour) {
  fillRect(image, x0, y0, x1, y0 + 1, colour);
  fillRect(image, x0, y1 - 1, x1, y1, colour);
  fillRect(image, x0, y0, x0 + 1, y1, colour);
  fillRect(image, x1 - 1, y0, x1, y1, colour);
}

void drawPolyline(Image& image, const std::vector<Eigen::Vector2d>& points, Rgb colour, double widthPx,
                  double opacity) {
  if (points.empty() || image.empty() || opacity <= 0.0) return;
  const MaskBox b = boxAround(points, widthPx + 2.0, image);
  if (b.w == 0 || b.h == 0) return;
  cv::Mat mask = cv::Mat::zeros(b.h, b.w, CV_8UC1);
  std::vector<cv::Point> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.push_back(fixedPoint(p, b.x0, b.y0));
  const int thickness = std::max(1, static_cast<int>(std::lround(widthPx)));
  if (pts.size() == 1) {
    cv::circle(mask, pts[0], static_cast<int>(std::lround(widthPx * 0.5 * kOne)), cv::Scalar(255), cv::FILLED,
               cv::LINE_AA, kShift);
  } else {
    cv::polylines(mask, pts, false, cv::Scalar(255), thickness, cv::LINE_AA, kShift);
  }
  blendMask(image, mask, b.x0, b.y0, colour, std::min(1.0, opacity));
}

void drawDisc(Image& image, const Eigen::Vector2d& centre, double radiusPx, Rgb fill, Rgb outline,
              double outlineWidthPx) {
  const double outer = radiusPx + std::max(0.0, outlineWidthPx);
  const MaskBox b = boxAround({centre}, outer + 2.0, image);
  if (b.w == 0 || b.h == 0) return;
  auto disc = [&](double r, Rgb c) {
    cv::Mat mask = cv::Mat::zeros(b.h, b.w, CV_8UC1);
    cv::circle(mask, fixedPoint(centre, b.x0, b.y0), static_cast<int>(std::lround(r * kOne)), cv::Scalar(255),
               cv::FILLED, cv::LINE_AA, kShift);
    blendMask(image, mask, b.x0, b.y0, c, 1.0);
  };
  if (outlineWidthPx > 0.0) disc(outer, outline);
  disc(radiusPx, fill);
}

void fillTriangle(Image& image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  Rgb colour) {
  const MaskBox box = boxAround({a, b, c}, 2.0, image);
  if (box.w == 0 || box.h == 0) return;
  cv::Mat mask = cv::Mat::zeros(box.h, box.w, CV_8UC1);
  const cv::Point pts[3] = {fixedPoint(a, box.x0, box.y0), fixedPoint(b, box.x0, box.y0),
                            fixedPoint(c, box.x0, box.y0)};
  cv::fillConvexPoly(mask, pts, 3, cv::Scalar(255), cv::LINE_AA, kShift);
  blendMask(image, mask, box.x0, box.y0, colour, 1.0);
}

}  // namespace detail
}  // namespace voxnav

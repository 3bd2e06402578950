/// \file wall_extraction.cpp
/// \brief Walls from CAD plan drawings by colour and stroke thickness; scoring against truth.
///
/// What: the manual edit of the paper ("remove annotations, ornaments, furniture, doors, ...
/// basically only keep the walls"), automated for CAD exports where walls have their own layer
/// colour (or are the dark ink) and are thicker than everything else once their outlines are filled.
///
/// How (wall_extraction.h lists the steps): one pass over the drawing (decoded by io::readImage,
/// alpha already composited onto white) tests the colour distance and ORs the result into the
/// reduced mask. Morphology uses exact
/// Euclidean distance transforms (OpenCV's DIST_MASK_PRECISE, Felzenszwalb-Huttenlocher): with
/// rho = (D - 1) / 2 for a disc of diameter D pixels, erosion keeps pixels farther than rho from the
/// background and dilation adds pixels within rho of the set, so opening = erode then dilate and
/// closing = dilate then erode, each two linear-time transforms whatever the disc size (a direct
/// structuring element would cost D^2 per pixel: 900 at the wall width of a 188 px/m drawing).
/// Outlined walls are filled by labelling the 4-connected background pockets and filling those that
/// do not touch the border and whose largest distance to ink (the inscribed radius) is small:
/// a pocket of inscribed width 2 r - 1 <= maxWallThickness is a wall interior, a room is not.
///
/// Cost: O(drawing pixels) for the ink pass; O(output pixels) per transform and for the labelling.
/// Memory: the reduced mask (1 byte), a label image and a distance image (4 bytes each) per output
/// pixel, checked against the budget first, besides the drawing (3 bytes per input pixel) the
/// caller holds.
///
/// Reference: distance-transform morphology, e.g. Fabbri et al., "2D Euclidean distance transform
/// algorithms: a comparative survey", ACM Computing Surveys 40 (2008); the MLStructFP dataset
/// (Pizarro et al., 2023) for the drawings and wall rectangles used in the evaluation.

#include <voxnav/builders/wall_extraction.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

namespace voxnav {
namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Ink test for one composited pixel. A pixel of ink colour c covering a fraction a of the pixel
/// on white paper reads p = a c + (1 - a) w (w = white, whether the drawing had alpha or was
/// anti-aliased onto white), so p - w lies on the line through 0 and c - w: the coverage is
/// a = (p - w).(c - w) / |c - w|^2 and the distance of p from that line says whether it is this
/// ink at all. Ink: a >= minCoverage and the distance <= colourTolerance.
class InkTest {
 public:
  explicit InkTest(const WallExtractionOptions& o) : dark_(o.darkThreshold), minCoverage_(o.minCoverage) {
    tol2_ = o.colourTolerance * o.colourTolerance;
    for (const Rgb& c : o.colours) {
      Ink k;
      k.d = {c.r - 255.0, c.g - 255.0, c.b - 255.0};
      k.norm2 = k.d[0] * k.d[0] + k.d[1] * k.d[1] + k.d[2] * k.d[2];
      inks_.push_back(k);
    }
  }
  [[nodiscard]] bool operator()(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    if (inks_.empty()) return (299 * r + 587 * g + 114 * b + 500) / 1000 < dark_;
    if ((r & g & b) == 255) return false;  // paper
    const double p[3] = {r - 255.0, g - 255.0, b - 255.0};
    for (const Ink& k : inks_) {
      const double a = (p[0] * k.d[0] + p[1] * k.d[1] + p[2] * k.d[2]) / k.norm2;
      if (a < minCoverage_) continue;
      double e2 = 0.0;
      for (int i = 0; i < 3; ++i) e2 += (p[i] - a * k.d[i]) * (p[i] - a * k.d[i]);
      if (e2 <= tol2_) return true;
    }
    return false;
  }

 private:
  struct Ink {
    std::array<double, 3> d{};
    double norm2 = 1.0;
  };
  std::vector<Ink> inks_;
  int dark_;
  double minCoverage_;
  double tol2_ = 0.0;
};

void checkOptions(double pixelsPerMetre, const WallExtractionOptions& o) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("extractWalls: " + m); };
  if (!(pixelsPerMetre > 0.0) || !std::isfinite(pixelsPerMetre)) bad("pixels per metre must be > 0");
  if (o.reduce < 1) bad("reduce must be >= 1");
  if (!(o.colourTolerance >= 0.0)) bad("colour tolerance must be >= 0");
  if (!(o.minCoverage > 0.0) || o.minCoverage > 1.0) bad("minimum coverage must be in (0, 1]");
  for (const Rgb& c : o.colours) {
    if (c.r == 255 && c.g == 255 && c.b == 255) bad("white cannot be a wall colour (it is the paper)");
  }
  if (o.darkThreshold < 0 || o.darkThreshold > 256) bad("dark threshold must be in 0..256");
  if (!(o.closeGap >= 0.0 || o.closeGap == kCloseMeasured) || !(o.maxWallThickness >= 0.0) || !(o.minWallThickness >= 0.0) ||
      !(o.minArea >= 0.0)) {
    bad("thicknesses and gaps must be >= 0 (metres; the closing may be kCloseMeasured)");
  }
}

/// Distance (pixels, exact Euclidean) from every nonzero pixel of `src` to the nearest zero pixel.
cv::Mat distanceToZero(const cv::Mat& src) {
  cv::Mat d;
  cv::distanceTransform(src, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return d;
}

/// mask (CV_8U, 0/255) eroded by the disc {|v| <= rho}: pixels farther than rho from the background.
cv::Mat erode(const cv::Mat& mask, double rho) {
  const cv::Mat d = distanceToZero(mask);
  cv::Mat out;
  cv::threshold(d, out, rho, 255, cv::THRESH_BINARY);  // d > rho
  out.convertTo(out, CV_8U);
  return out;
}
/// mask dilated by the disc {|v| <= rho}: pixels within rho of the set.
cv::Mat dilate(const cv::Mat& mask, double rho) {
  cv::Mat inv;
  cv::bitwise_not(mask, inv);
  const cv::Mat d = distanceToZero(inv);
  cv::Mat out;
  cv::threshold(d, out, rho, 255, cv::THRESH_BINARY_INV);  // d <= rho
  out.convertTo(out, CV_8U);
  return out;
}

/// The spacing (m) of the parallel outlines most of a mask's ink is drawn in, between `minT` and
/// `maxT`; 0 when there is no such pair. Between two parallel strokes a distance s apart the
/// background's distance to ink has a ridge of height s / 2; the ridges' heights are counted per
/// pixel and the most frequent height in [minT / 2, maxT / 2] (weighted by ridge length) wins if
/// its ridges are at least a fifth as long as the ink is.
double outlineSpacing(const cv::Mat& mask, double ppm, double minT, double maxT) {
  cv::Mat background;
  cv::bitwise_not(mask, background);
  const cv::Mat d = distanceToZero(background);
  const int lo = std::max(1, static_cast<int>(std::floor(minT * ppm / 2.0))), hi = static_cast<int>(std::ceil(maxT * ppm / 2.0));
  if (hi <= lo) return 0.0;
  std::vector<double> count(static_cast<std::size_t>(hi + 2), 0.0);
  for (int r = 1; r + 1 < d.rows; ++r) {
    const float* up = d.ptr<float>(r - 1);
    const float* row = d.ptr<float>(r);
    const float* down = d.ptr<float>(r + 1);
    for (int c = 1; c + 1 < d.cols; ++c) {
      const float v = row[c];
      if (v < static_cast<float>(lo) || v > static_cast<float>(hi + 1)) continue;
      const bool ridge = (v >= row[c - 1] && v >= row[c + 1] && (v > row[c - 1] || v > row[c + 1])) ||
                         (v >= up[c] && v >= down[c] && (v > up[c] || v > down[c]));
      if (!ridge) continue;
      // Half a pixel of resolution: a ridge between two pixels has two pixels of height s / 2 - 1/2.
      const int bin = std::min(hi + 1, static_cast<int>(std::lround(v + 0.5f)));
      count[static_cast<std::size_t>(bin)] += 1.0;
    }
  }
  std::size_t best = 0;
  for (std::size_t b = static_cast<std::size_t>(lo); b <= static_cast<std::size_t>(hi); ++b)
    if (count[b] > count[best]) best = b;
  const double ink = static_cast<double>(cv::countNonZero(mask));
  // An outline pair of length L has about L ridge pixels and 2 L w ink pixels (w: the outline's
  // width in pixels, 1 to 3): ridges of at least a fifth of the ink's pixels mean pairs dominate.
  if (best == 0 || count[best] < 0.1 * ink / 2.0) return 0.0;
  return 2.0 * static_cast<double>(best) / ppm;
}

/// The 8-connected pieces of a walls mask (CV_8U, 255 wall) and, per label, whether the piece is
/// wall-like: at least `minLength` pixels across its bounding box, and elongated (second moments'
/// ratio >= `minElongation`: 16 for a straight piece four times as long as thick) or open (covering
/// at most 35 % of its bounding box: a network of walls). Label 0 (background) is false.
std::vector<std::uint8_t> wallLikeLabels(const cv::Mat& mask, double minLength, double minElongation, cv::Mat& labels,
                                         cv::Mat& stats) {
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<std::array<double, 3>> second(static_cast<std::size_t>(n), {0.0, 0.0, 0.0});  // xx, yy, xy about the centroid
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (l[c] == 0) continue;
      const double dx = c - centroids.at<double>(l[c], 0), dy = r - centroids.at<double>(l[c], 1);
      auto& m = second[static_cast<std::size_t>(l[c])];
      m[0] += dx * dx;
      m[1] += dy * dy;
      m[2] += dx * dy;
    }
  }
  std::vector<std::uint8_t> wallLike(static_cast<std::size_t>(n), 0);
  for (int k = 1; k < n; ++k) {
    const double w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    const double area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (std::hypot(w, h) < minLength) continue;
    const auto& m = second[static_cast<std::size_t>(k)];
    const double tr = m[0] + m[1], det = m[0] * m[1] - m[2] * m[2];
    const double disc = std::sqrt(std::max(0.0, tr * tr / 4.0 - det));
    const double l1 = tr / 2.0 + disc, l2 = std::max(tr / 2.0 - disc, 1e-9);
    wallLike[static_cast<std::size_t>(k)] = l1 / l2 >= minElongation || area <= 0.35 * w * h;
  }
  return wallLike;
}

/// Area (pixels) of the wall-like pieces of a walls mask (wallLikeLabels).
double wallLikePixels(const cv::Mat& mask, double minLength) {
  cv::Mat labels, stats;
  const std::vector<std::uint8_t> keep = wallLikeLabels(mask, minLength, 16.0, labels, stats);
  double total = 0.0;
  for (std::size_t k = 1; k < keep.size(); ++k) total += keep[k] ? stats.at<int>(static_cast<int>(k), cv::CC_STAT_AREA) : 0;
  return total;
}

GreyImage finish(cv::Mat mask, double ppm, const WallExtractionOptions& o, WallExtractionReport& rep) {
  const auto t = std::chrono::steady_clock::now();
  requireMemory(checkedBytes(mask.total(), 10, "wall extraction"), "the wall extraction images");
  rep.inkPixels = static_cast<std::size_t>(cv::countNonZero(mask));
  double closeGap = o.closeGap;
  if (closeGap == kCloseMeasured) {
    // Outlines a wall's thickness apart are bridged by a disc a little wider than their spacing.
    rep.outlineSpacing = outlineSpacing(mask, ppm, o.minWallThickness, o.maxWallThickness);
    closeGap = rep.outlineSpacing > 0.0 ? rep.outlineSpacing + 2.0 / ppm : 0.0;
  }
  rep.closeGap = closeGap;
  if (closeGap > 0.0) {
    const double rho = (closeGap * ppm - 1.0) / 2.0;
    if (rho > 0.0) mask = erode(dilate(mask, rho), rho);
  }
  if (o.maxWallThickness > 0.0) {
    cv::Mat background;
    cv::bitwise_not(mask, background);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(background, labels, stats, centroids, 4, CV_32S);
    const cv::Mat dist = distanceToZero(background);
    std::vector<float> radius(static_cast<std::size_t>(n), 0.0f);
    for (int r = 0; r < labels.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      const float* d = dist.ptr<float>(r);
      for (int c = 0; c < labels.cols; ++c) radius[static_cast<std::size_t>(l[c])] = std::max(radius[static_cast<std::size_t>(l[c])], d[c]);
    }
    const double maxWidth = o.maxWallThickness * ppm;
    std::vector<std::uint8_t> fill(static_cast<std::size_t>(n), 0);
    for (int k = 1; k < n; ++k) {
      const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
      const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
      const bool border = x == 0 || y == 0 || x + w == mask.cols || y + h == mask.rows;
      if (!border && 2.0 * radius[static_cast<std::size_t>(k)] - 1.0 <= maxWidth) fill[static_cast<std::size_t>(k)] = 1;
    }
    for (int r = 0; r < labels.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      std::uint8_t* m = mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < labels.cols; ++c) {
        if (m[c] == 0 && fill[static_cast<std::size_t>(l[c])]) {
          m[c] = 255;
          ++rep.filledPixels;
        }
      }
    }
  }
  if (o.minWallThickness > 0.0) {
    const double rho = (o.minWallThickness * ppm - 1.0) / 2.0;
    if (rho > 0.0) mask = dilate(erode(mask, rho), rho);
  }
  if (o.minArea > 0.0) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    const double minPixels = o.minArea * ppm * ppm;
    std::vector<std::uint8_t> drop(static_cast<std::size_t>(n), 0);
    for (int k = 1; k < n; ++k) drop[static_cast<std::size_t>(k)] = stats.at<int>(k, cv::CC_STAT_AREA) < minPixels;
    for (int r = 0; r < labels.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      std::uint8_t* m = mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < labels.cols; ++c) {
        if (drop[static_cast<std::size_t>(l[c])]) m[c] = 0;
      }
    }
  }
  if (o.wallLikeOnly) {
    cv::Mat labels, stats;
    // Solid blocks (a stair's treads or hatching merged by the closing, a column) go; any piece at
    // least three times as long as thick, or open (walls meeting), stays, however short.
    const std::vector<std::uint8_t> keep = wallLikeLabels(mask, 0.0, 9.0, labels, stats);
    for (int r = 0; r < labels.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      std::uint8_t* m = mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < labels.cols; ++c) {
        if (m[c] && !keep[static_cast<std::size_t>(l[c])]) {
          m[c] = 0;
          ++rep.droppedPixels;
        }
      }
    }
  }
  GreyImage out(mask.cols, mask.rows, 255);
  for (int r = 0; r < mask.rows; ++r) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    std::uint8_t* q = out.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(mask.cols);
    for (int c = 0; c < mask.cols; ++c) {
      if (m[c]) {
        q[c] = 0;
        ++rep.wallPixels;
      }
    }
  }
  rep.width = out.width;
  rep.height = out.height;
  rep.pixelsPerMetre = ppm;
  rep.secondsMorphology = since(t);
  return out;
}

/// The reduced ink mask of an image given as a pixel visitor.
template <typename Visit>
cv::Mat inkMask(int width, int height, const WallExtractionOptions& o, Visit&& visit) {
  const int rw = (width + o.reduce - 1) / o.reduce, rh = (height + o.reduce - 1) / o.reduce;
  requireMemory(checkedBytes(static_cast<std::size_t>(rw) * static_cast<std::size_t>(rh), 10, "wall extraction"),
                "the wall extraction images");
  cv::Mat mask(rh, rw, CV_8U, cv::Scalar(0));
  const InkTest ink(o);
  const int k = o.reduce;
  visit([&](int r, int c, std::uint8_t R, std::uint8_t G, std::uint8_t B) {
    if (ink(R, G, B)) mask.at<std::uint8_t>(r / k, c / k) = 255;
  });
  return mask;
}

}  // namespace

Rgb parseColour(const std::string& text) {
  static const std::map<std::string, Rgb> names = {
      {"black", {0, 0, 0}},       {"red", {255, 0, 0}},     {"green", {0, 255, 0}},   {"blue", {0, 0, 255}},
      {"cyan", {0, 255, 255}},    {"magenta", {255, 0, 255}}, {"yellow", {255, 255, 0}}, {"white", {255, 255, 255}}};
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (const auto it = names.find(t); it != names.end()) return it->second;
  if (!t.empty() && t[0] == '#') t.erase(0, 1);
  if (t.size() == 6 && t.find_first_not_of("0123456789abcdef") == std::string::npos) {
    const unsigned long v = std::stoul(t, nullptr, 16);
    return {static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>((v >> 8) & 0xff), static_cast<std::uint8_t>(v & 0xff)};
  }
  throw std::invalid_argument("not a colour: '" + text + "' (expected #RRGGBB or black, red, green, blue, cyan, magenta, yellow)");
}

GreyImage extractWalls(const Image& image, double pixelsPerMetre, const WallExtractionOptions& options,
                       WallExtractionReport* report) {
  checkOptions(pixelsPerMetre, options);
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw std::invalid_argument("extractWalls: empty or inconsistent image");
  }
  WallExtractionReport rep;
  const auto t = std::chrono::steady_clock::now();
  cv::Mat mask = inkMask(image.width, image.height, options, [&](auto&& f) {
    const Rgb* p = image.pixels.data();
    for (int r = 0; r < image.height; ++r)
      for (int c = 0; c < image.width; ++c, ++p) f(r, c, p->r, p->g, p->b);
  });
  rep.secondsInk = since(t);
  GreyImage out = finish(std::move(mask), pixelsPerMetre / options.reduce, options, rep);
  if (report) *report = rep;
  return out;
}

GreyImage rasterizePolygons(const std::vector<std::vector<Eigen::Vector2d>>& polygons, int width, int height,
                            double pixelsPerMetre, const Eigen::Vector2d& topLeft) {
  if (width <= 0 || height <= 0 || !(pixelsPerMetre > 0.0)) throw std::invalid_argument("rasterizePolygons: bad size or scale");
  GreyImage out(width, height);
  // Scanlines through the pixel centres, even-odd within one polygon, union over polygons (the
  // wall rectangles of a plan overlap at their corners). In pixel units u = (x - left) S,
  // v = (top - y) S, pixel (c, r) is inside when its centre (c + 0.5, r + 0.5) is.
  std::vector<double> xs;
  for (const auto& poly : polygons) {
    if (poly.size() < 3) continue;
    std::vector<Eigen::Vector2d> p;
    double vmin = INFINITY, vmax = -INFINITY;
    for (const auto& q : poly) {
      p.emplace_back((q.x() - topLeft.x()) * pixelsPerMetre, (topLeft.y() - q.y()) * pixelsPerMetre);
      vmin = std::min(vmin, p.back().y());
      vmax = std::max(vmax, p.back().y());
    }
    const int r0 = std::max(0, static_cast<int>(std::floor(vmin - 0.5))), r1 = std::min(height - 1, static_cast<int>(std::ceil(vmax)));
    for (int r = r0; r <= r1; ++r) {
      const double v = r + 0.5;
      xs.clear();
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d& a = p[i];
        const Eigen::Vector2d& b = p[(i + 1) % p.size()];
        if ((a.y() > v) != (b.y() > v)) xs.push_back(a.x() + (v - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
      }
      std::sort(xs.begin(), xs.end());
      for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
        const int c0 = std::max(0, static_cast<int>(std::ceil(xs[i] - 0.5)));
        const int c1 = std::min(width, static_cast<int>(std::ceil(xs[i + 1] - 0.5)));
        for (int c = c0; c < c1; ++c) out.at(c, r) = 0;
      }
    }
  }
  return out;
}

WallScore scoreWalls(const GreyImage& extracted, const GreyImage& truth) {
  if (extracted.width != truth.width || extracted.height != truth.height) {
    throw std::invalid_argument("scoreWalls: the images differ in size (" + std::to_string(extracted.width) + " x " +
                                std::to_string(extracted.height) + " vs " + std::to_string(truth.width) + " x " +
                                std::to_string(truth.height) + ")");
  }
  WallScore s;
  for (std::size_t i = 0; i < truth.pixels.size(); ++i) {
    const bool e = extracted.pixels[i] < 128, t = truth.pixels[i] < 128;
    s.truePositive += e && t;
    s.falsePositive += e && !t;
    s.falseNegative += !e && t;
  }
  const auto ratio = [](std::size_t a, std::size_t b) { return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b); };
  s.iou = ratio(s.truePositive, s.truePositive + s.falsePositive + s.falseNegative);
  s.precision = ratio(s.truePositive, s.truePositive + s.falsePositive);
  s.recall = ratio(s.truePositive, s.truePositive + s.falseNegative);
  return s;
}

Image wallOverlay(const GreyImage& extracted, const GreyImage& truth) {
  if (extracted.width != truth.width || extracted.height != truth.height) throw std::invalid_argument("wallOverlay: sizes differ");
  Image out(truth.width, truth.height, Rgb{255, 255, 255});
  for (int r = 0; r < truth.height; ++r) {
    for (int c = 0; c < truth.width; ++c) {
      const bool e = extracted.at(c, r) < 128, t = truth.at(c, r) < 128;
      if (e && t) out.at(c, r) = Rgb{0, 0, 0};
      else if (e) out.at(c, r) = Rgb{230, 0, 0};   // red
      else if (t) out.at(c, r) = Rgb{0, 90, 230};  // blue
    }
  }
  return out;
}

std::vector<MlstructPlan> readMlstructPlans(const std::string& path, const TextReader& reader) {
  if (!reader) throw std::invalid_argument("readMlstructPlan: no reader for " + path + " (io::tryReadTextFile reads files)");
  const std::optional<std::string> text = reader(path);
  if (!text) throw InputError(path, "cannot open the MLStructFP plan");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers beyond a double (out_of_range.406)
    throw InputError(path, std::string("invalid JSON: ") + e.what());
  }
  auto fail = [&](const std::string& key, const std::string& m) -> void { throw InputError(path, key + ": " + m); };
  if (!j.is_object() || !j.contains("floor") || !j["floor"].is_object() || j["floor"].empty()) fail("floor", "missing (expected an object of floors)");
  std::vector<MlstructPlan> plans;
  for (auto floorIt = j["floor"].begin(); floorIt != j["floor"].end(); ++floorIt) {
    const std::string floorKey = "floor." + floorIt.key();
    const nlohmann::json& floor = floorIt.value();
    if (!floor.is_object()) fail(floorKey, "expected an object");
    if (!floor.contains("image") || !floor["image"].is_string()) fail(floorKey + ".image", "expected a file name");
    if (!floor.contains("scale") || !floor["scale"].is_number() || !(floor["scale"].get<double>() > 0.0)) {
      fail(floorKey + ".scale", "expected a positive number (pixels per metre)");
    }
    long floorId = 0;
    try {
      floorId = std::stol(floorIt.key());
    } catch (const std::exception&) {
      fail(floorKey, "expected a numeric floor id");
    }
    MlstructPlan plan;
    plan.floorId = floorIt.key();
    const std::filesystem::path img(floor["image"].get<std::string>());
    plan.image = img.is_absolute() ? img.string() : (std::filesystem::path(path).parent_path() / img).string();
    plan.pixelsPerMetre = floor["scale"].get<double>();
    auto polygons = [&](const char* group, std::vector<std::vector<Eigen::Vector2d>>& out) {
      if (!j.contains(group)) return;
      if (!j[group].is_object()) fail(group, "expected an object");
      for (auto it = j[group].begin(); it != j[group].end(); ++it) {
        const std::string key = std::string(group) + "." + it.key();
        const auto& v = it.value();
        if (!v.is_object()) fail(key, "expected an object");
        if (v.contains("floorID") && v["floorID"].is_number_integer() && v["floorID"].get<long>() != floorId) continue;
        if (!v.contains("x") || !v.contains("y") || !v["x"].is_array() || !v["y"].is_array() || v["x"].size() != v["y"].size() ||
            v["x"].size() < 3) {
          fail(key, "expected arrays x and y of equal length >= 3");
        }
        std::vector<Eigen::Vector2d> poly;
        for (std::size_t i = 0; i < v["x"].size(); ++i) {
          if (!v["x"][i].is_number() || !v["y"][i].is_number()) fail(key, "expected numbers in x and y");
          poly.emplace_back(v["x"][i].get<double>(), v["y"][i].get<double>());
        }
        out.push_back(std::move(poly));
      }
    };
    polygons("rect", plan.walls);
    polygons("slab", plan.slabs);
    plans.push_back(std::move(plan));
  }
  return plans;
}

MlstructPlan readMlstructPlan(const std::string& path, const TextReader& reader) {
  return readMlstructPlans(path, reader).front();
}

// ---- choosing the ink ---------------------------------------------------------------------------

WallExtractionOptions buildingWallOptions(double pixelsPerMetre) {
  WallExtractionOptions o;
  o.reduce = std::max(1, static_cast<int>(std::lround(pixelsPerMetre / 100.0)));
  o.minCoverage = 0.25;
  o.closeGap = kCloseMeasured;
  o.wallLikeOnly = true;
  o.maxWallThickness = 0.45;
  o.minWallThickness = 0.10;
  o.minArea = 0.05;
  return o;
}

Eigen::AlignedBox2i inkBoundingBox(const Image& image, int reduce) {
  Eigen::AlignedBox2i box;
  const int k = std::max(1, reduce);
  for (int r = 0; r < image.height; ++r) {
    const Rgb* p = image.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(image.width);
    for (int c = 0; c < image.width; ++c) {
      if (p[c].r < 232 || p[c].g < 232 || p[c].b < 232) box.extend(Eigen::Vector2i(c / k, r / k));
    }
  }
  return box;
}

std::string formatColour(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

namespace {

/// A walls image (0 wall) as a mask (CV_8U, 255 wall).
cv::Mat wallMask(const GreyImage& walls) {
  cv::Mat mask(walls.height, walls.width, CV_8U);
  for (int r = 0; r < walls.height; ++r) {
    const std::uint8_t* w = walls.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(walls.width);
    std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < walls.width; ++c) m[c] = w[c] < 128 ? 255 : 0;
  }
  return mask;
}

}  // namespace

InkChoice chooseWallInks(const Image& image, double pixelsPerMetre, const WallExtractionOptions& geometry) {
  checkOptions(pixelsPerMetre, geometry);
  // 1. Inks by direction from white.
  struct Group {
    std::size_t pixels = 0;
    int strength = -1;
    Rgb colour{0, 0, 0};
  };
  std::array<Group, 125> groups{};
  std::size_t inkPixels = 0;
  for (const Rgb& p : image.pixels) {
    const int d[3] = {255 - p.r, 255 - p.g, 255 - p.b};
    const int m = std::max({d[0], d[1], d[2]});
    if (m < 48) continue;  // paper, or too faint to be drawn ink
    const int key = ((4 * d[0] + m / 2) / m) * 25 + ((4 * d[1] + m / 2) / m) * 5 + (4 * d[2] + m / 2) / m;
    Group& g = groups[static_cast<std::size_t>(key)];
    ++g.pixels;
    ++inkPixels;
    if (m > g.strength) {
      g.strength = m;
      g.colour = p;
    }
  }
  std::vector<const Group*> inks;
  for (const Group& g : groups) {
    if (g.pixels >= std::max<std::size_t>(200, inkPixels / 500)) inks.push_back(&g);
  }
  std::sort(inks.begin(), inks.end(), [](const Group* a, const Group* b) { return a->pixels > b->pixels; });
  if (inks.size() > 8) inks.resize(8);

  // 2. The walls each ink alone leaves, at about 3 cm per pixel: their wall-like area and rooms.
  InkChoice out;
  WallExtractionOptions o = geometry;
  o.reduce = std::max(geometry.reduce, static_cast<int>(std::floor(pixelsPerMetre * 0.03)));
  const double ppm = pixelsPerMetre / o.reduce;
  const auto evaluate = [&](const std::vector<Rgb>& colours, double& wallArea, double& wallLike, int& rooms) {
    o.colours = colours;
    WallExtractionReport rep;
    const GreyImage walls = extractWalls(image, pixelsPerMetre, o, &rep);
    const cv::Mat mask = wallMask(walls);
    wallArea = static_cast<double>(rep.wallPixels) / (ppm * ppm);
    wallLike = wallLikePixels(mask, 1.5 * ppm) / (ppm * ppm);
    rooms = judgeWalls(walls, ppm).rooms;
  };
  for (const Group* g : inks) {
    InkCandidate cand;
    cand.colour = g->colour;
    cand.pixels = g->pixels;
    evaluate({g->colour}, cand.wallArea, cand.wallLikeArea, cand.rooms);
    out.candidates.push_back(cand);
  }
  // Walls enclose rooms: the ink whose walls enclose the most, then the most wall-like area.
  std::sort(out.candidates.begin(), out.candidates.end(), [](const InkCandidate& a, const InkCandidate& b) {
    return a.rooms != b.rooms ? a.rooms > b.rooms : a.wallLikeArea > b.wallLikeArea;
  });

  // 3. The best, and any other that adds rooms (walls drawn in two colours).
  char line[240];
  if (out.candidates.empty() || out.candidates[0].wallLikeArea <= 0.0) {
    std::snprintf(line, sizeof line, "no ink of the %zu found leaves wall-like strokes (long, thicker than %.2f m)",
                  out.candidates.size(), geometry.minWallThickness);
    out.why = line;
    return out;
  }
  out.candidates[0].chosen = true;
  out.colours = {out.candidates[0].colour};
  int rooms = out.candidates[0].rooms;
  for (std::size_t i = 1; i < out.candidates.size(); ++i) {
    InkCandidate& c = out.candidates[i];
    // Only an ink whose strokes enclose rooms of their own: glazing and railings drawn in another
    // colour close the gaps in a facade too, and are not walls.
    if (c.rooms == 0 || c.wallLikeArea < 0.5 * out.candidates[0].wallLikeArea) continue;
    std::vector<Rgb> both = out.colours;
    both.push_back(c.colour);
    double area = 0.0, like = 0.0;
    int together = 0;
    evaluate(both, area, like, together);
    if (together >= rooms + 2 && together >= 1.25 * rooms) {
      c.chosen = true;
      out.colours = both;
      rooms = together;
    }
  }
  std::string chosen;
  for (const InkCandidate& c : out.candidates) {
    if (!c.chosen) continue;
    std::snprintf(line, sizeof line, "%s%s (%d rooms, %.1f m^2 of long strokes)", chosen.empty() ? "" : ", ",
                  formatColour(c.colour).c_str(), c.rooms, c.wallLikeArea);
    chosen += line;
  }
  std::string next = "no other ink";
  for (const InkCandidate& c : out.candidates) {
    if (c.chosen) continue;
    std::snprintf(line, sizeof line, "next %s with %d rooms, %.1f m^2", formatColour(c.colour).c_str(), c.rooms, c.wallLikeArea);
    next = line;
    break;
  }
  out.why = "wall ink " + chosen + " of " + std::to_string(out.candidates.size()) + " inks; " + next;
  return out;
}

WallPlausibility judgeWalls(const GreyImage& walls, double pixelsPerMetre, const Eigen::AlignedBox2i& inkBox) {
  WallPlausibility j;
  const cv::Mat mask = wallMask(walls);
  const auto wallPixels = static_cast<std::size_t>(cv::countNonZero(mask));
  const double px2 = pixelsPerMetre * pixelsPerMetre;
  j.wallArea = static_cast<double>(wallPixels) / px2;
  const Eigen::AlignedBox2i box = inkBox.isEmpty() ? Eigen::AlignedBox2i(Eigen::Vector2i(0, 0), Eigen::Vector2i(walls.width - 1, walls.height - 1)) : inkBox;
  j.inkBoxArea = static_cast<double>(box.sizes().x() + 1) * static_cast<double>(box.sizes().y() + 1) / px2;
  j.wallFraction = j.inkBoxArea > 0 ? j.wallArea / j.inkBoxArea : 0.0;
  if (wallPixels == 0) {
    j.problem = "no wall at all";
    return j;
  }
  // Rooms: background pockets not touching the border once the walls are grown by 0.5 m
  // (doorways up to 1 m closed), of at least 0.5 m^2 then (a 1.5 x 2 m bathroom keeps 0.5 x 1 m).
  cv::Mat grown = dilate(mask, 0.5 * pixelsPerMetre), background, labels, stats, centroids;
  cv::bitwise_not(grown, background);
  const int n = cv::connectedComponentsWithStats(background, labels, stats, centroids, 4, CV_32S);
  for (int k = 1; k < n; ++k) {
    const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    const bool border = x == 0 || y == 0 || x + w == mask.cols || y + h == mask.rows;
    if (!border && stats.at<int>(k, cv::CC_STAT_AREA) >= 0.5 * px2) ++j.rooms;
  }
  char line[200];
  if (j.wallFraction < 0.005) {
    std::snprintf(line, sizeof line, "the walls cover %.2f %% of the drawing (%.2f m^2): almost nothing", 100 * j.wallFraction, j.wallArea);
    j.problem = line;
  } else if (j.wallFraction > 0.60) {
    std::snprintf(line, sizeof line, "the walls cover %.0f %% of the drawing: almost everything", 100 * j.wallFraction);
    j.problem = line;
  } else if (j.rooms == 0) {
    j.problem = "the walls enclose no room (doorways up to 1 m closed)";
  }
  j.plausible = j.problem.empty();
  return j;
}

}  // namespace voxnav
